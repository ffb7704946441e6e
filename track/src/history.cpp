#include "dockbench/track/history.h"

#include <array>

namespace dockbench::track {
namespace {

// A state as 163 doubles: time, R (row-major), p, w, v, covariance; the
// update's also with its consider share's square root (a flag, 144 doubles;
// Tracker::Record).
constexpr std::size_t kStateDoubles = 1 + 9 + 3 + 3 + 3 + 144;
constexpr std::size_t kShareDoubles = 1 + 144;
constexpr std::size_t kRecordDoubles = 2 + 2 * kStateDoubles + kShareDoubles + 144;
using Flat = std::array<double, kRecordDoubles>;

double* PutState(const TrackState& x, double* d) {
  *d++ = x.time_s;
  for (int i = 0; i < 9; ++i) *d++ = x.R_station_cam(i / 3, i % 3);
  for (const Eigen::Vector3d* v : {&x.p_station_cam_mm, &x.w_cam_rad_s, &x.v_cam_mm_s})
    for (int i = 0; i < 3; ++i) *d++ = (*v)(i);
  for (int i = 0; i < 144; ++i) *d++ = x.covariance(i / 12, i % 12);
  return d;
}

const double* GetState(const double* d, TrackState* x) {
  x->time_s = *d++;
  for (int i = 0; i < 9; ++i) x->R_station_cam(i / 3, i % 3) = *d++;
  for (Eigen::Vector3d* v : {&x->p_station_cam_mm, &x->w_cam_rad_s, &x->v_cam_mm_s})
    for (int i = 0; i < 3; ++i) (*v)(i) = *d++;
  for (int i = 0; i < 144; ++i) x->covariance(i / 12, i % 12) = *d++;
  return d;
}

}  // namespace

std::optional<TrackHistory> TrackHistory::Open(std::string* error) {
  std::FILE* f = std::tmpfile();
  if (!f) {
    *error = "no temporary file for the track's history";
    return std::nullopt;
  }
  return TrackHistory(f);
}

bool TrackHistory::Add(const TrackRecord& r) {
  Flat flat{};
  double* d = flat.data();
  *d++ = r.starts_segment;
  *d++ = r.skipped;
  d = PutState(r.predicted, d);
  d = PutState(r.updated, d);
  const auto& share = r.updated.layout_sensitivity;
  *d++ = share.cols() == 12;
  for (int i = 0; i < 144; ++i) *d++ = share.cols() == 12 ? share(i / 12, i % 12) : 0.0;
  for (int i = 0; i < 144; ++i) *d++ = r.transition(i / 12, i % 12);
  if (std::fseek(file_.get(), 0, SEEK_END) != 0 ||
      std::fwrite(flat.data(), sizeof(double), flat.size(), file_.get()) != flat.size())
    return false;
  ++size_;
  return true;
}

bool TrackHistory::Get(std::size_t k, TrackRecord* r) const {
  Flat flat{};
  const long offset = static_cast<long>(k * sizeof(Flat));
  if (k >= size_ || std::fseek(file_.get(), offset, SEEK_SET) != 0 ||
      std::fread(flat.data(), sizeof(double), flat.size(), file_.get()) != flat.size())
    return false;
  const double* d = flat.data();
  r->starts_segment = *d++ != 0.0;
  r->skipped = *d++ != 0.0;
  d = GetState(d, &r->predicted);
  d = GetState(d, &r->updated);
  const bool has_share = *d++ != 0.0;
  if (has_share) r->updated.layout_sensitivity.resize(12, 12);
  for (int i = 0; i < 144; ++i, ++d)
    if (has_share) r->updated.layout_sensitivity(i / 12, i % 12) = *d;
  for (int i = 0; i < 144; ++i) r->transition(i / 12, i % 12) = *d++;
  return true;
}

}  // namespace dockbench::track
