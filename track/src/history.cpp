#include "dockbench/track/history.h"

#include <vector>

namespace dockbench::track {
namespace {

// A state as doubles: time, R (row-major), p, w, v, Singer's accelerations
// (zero without them), the n x n covariance; a record is two flags, two
// states, the update's consider share's square root (a flag, n x n;
// Tracker::Record) and the transition (n x n). A matrix of another size (a
// skipped record's state, a start's unused transition) is written as zeros.
std::size_t StateDoubles(int n) { return 1 + 9 + 5 * 3 + n * n; }

double* PutMatrix(const Eigen::MatrixXd& m, int n, double* d) {
  const bool fits = m.rows() == n && m.cols() == n;
  for (int i = 0; i < n * n; ++i) *d++ = fits ? m(i / n, i % n) : 0.0;
  return d;
}

const double* GetMatrix(const double* d, int n, Eigen::MatrixXd* m) {
  m->resize(n, n);
  for (int i = 0; i < n * n; ++i) (*m)(i / n, i % n) = *d++;
  return d;
}

double* PutState(const TrackState& x, int n, double* d) {
  *d++ = x.time_s;
  for (int i = 0; i < 9; ++i) *d++ = x.R_station_cam(i / 3, i % 3);
  for (const Eigen::Vector3d* v : {&x.p_station_cam_mm, &x.w_cam_rad_s, &x.v_cam_mm_s,
                                   &x.alpha_cam_rad_s2, &x.a_cam_mm_s2})
    for (int i = 0; i < 3; ++i) *d++ = (*v)(i);
  return PutMatrix(x.covariance, n, d);
}

const double* GetState(const double* d, int n, TrackState* x) {
  x->time_s = *d++;
  for (int i = 0; i < 9; ++i) x->R_station_cam(i / 3, i % 3) = *d++;
  for (Eigen::Vector3d* v : {&x->p_station_cam_mm, &x->w_cam_rad_s, &x->v_cam_mm_s,
                             &x->alpha_cam_rad_s2, &x->a_cam_mm_s2})
    for (int i = 0; i < 3; ++i) (*v)(i) = *d++;
  return GetMatrix(d, n, &x->covariance);
}

}  // namespace

std::optional<TrackHistory> TrackHistory::Open(int state_size, std::string* error) {
  if (state_size != 12 && state_size != 18) {
    *error =
        "a track's history holds states of 12 or 18, not " + std::to_string(state_size);
    return std::nullopt;
  }
  std::FILE* f = std::tmpfile();
  if (!f) {
    *error = "no temporary file for the track's history";
    return std::nullopt;
  }
  return TrackHistory(f, state_size);
}

std::size_t TrackHistory::RecordDoubles() const {
  const std::size_t nn = static_cast<std::size_t>(n_) * n_;
  return 2 + 2 * StateDoubles(n_) + 1 + nn + nn;
}

bool TrackHistory::Add(const TrackRecord& r) {
  std::vector<double> flat(RecordDoubles());
  double* d = flat.data();
  *d++ = r.starts_segment;
  *d++ = r.skipped;
  d = PutState(r.predicted, n_, d);
  d = PutState(r.updated, n_, d);
  const auto& share = r.updated.layout_sensitivity;
  const bool has_share = share.rows() == n_ && share.cols() == n_;
  *d++ = has_share;
  d = PutMatrix(share, n_, d);
  PutMatrix(r.transition, n_, d);
  if (std::fseek(file_.get(), 0, SEEK_END) != 0 ||
      std::fwrite(flat.data(), sizeof(double), flat.size(), file_.get()) != flat.size())
    return false;
  ++size_;
  return true;
}

bool TrackHistory::Get(std::size_t k, TrackRecord* r) const {
  std::vector<double> flat(RecordDoubles());
  const long offset = static_cast<long>(k * flat.size() * sizeof(double));
  if (k >= size_ || std::fseek(file_.get(), offset, SEEK_SET) != 0 ||
      std::fread(flat.data(), sizeof(double), flat.size(), file_.get()) != flat.size())
    return false;
  const double* d = flat.data();
  r->starts_segment = *d++ != 0.0;
  r->skipped = *d++ != 0.0;
  d = GetState(d, n_, &r->predicted);
  d = GetState(d, n_, &r->updated);
  const bool has_share = *d++ != 0.0;
  Eigen::MatrixXd share;
  d = GetMatrix(d, n_, &share);
  r->updated.layout_sensitivity = has_share ? share : Eigen::MatrixXd();
  GetMatrix(d, n_, &r->transition);
  return true;
}

}  // namespace dockbench::track
