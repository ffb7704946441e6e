#include "dockbench/lights/sequence_log.h"

#include <cstdint>

#include "dockbench/io/file_util.h"

namespace dockbench::lights {
namespace {

// A frame as a fixed record and its name's bytes after it.
struct Record {
  std::uint32_t name_bytes = 0;
  std::int32_t status = 0, tracking = 0, lights = 0;
  double rms_px = 0.0, time_ms = 0.0;
  std::int32_t has_pose = 0;
  double rotation[9] = {}, translation[3] = {};
  std::int32_t filter = 0, has_filtered = 0, nis_dof = 0;
  double nis = 0.0;
  double filtered_rotation[9] = {}, filtered_translation[3] = {};
};

void Put(const Rigid3d& pose, double* rotation, double* translation) {
  for (int i = 0; i < 9; ++i) rotation[i] = pose.rotation(i / 3, i % 3);
  for (int i = 0; i < 3; ++i) translation[i] = pose.translation(i);
}

Rigid3d Get(const double* rotation, const double* translation) {
  Rigid3d pose;
  for (int i = 0; i < 9; ++i) pose.rotation(i / 3, i % 3) = rotation[i];
  for (int i = 0; i < 3; ++i) pose.translation(i) = translation[i];
  return pose;
}

}  // namespace

SequenceLog::~SequenceLog() {
  if (file_) std::fclose(file_);
  if (!path_.empty()) std::remove(path_.c_str());
}

bool SequenceLog::Open(std::string* error) {
  std::string why;
  const auto path = io::MakeTemporaryFile("dockbench-sequence", &why);
  if (!path || !(file_ = std::fopen(path->c_str(), "w+b"))) {
    if (path) {
      why = *path + ": cannot open";
      std::remove(path->c_str());
    }
    if (error) *error = "no temporary file for the sequence report: " + why;
    return false;
  }
  path_ = *path;
  return true;
}

bool SequenceLog::Add(const SequenceFrame& f) {
  if (!file_ || failed_) return false;
  Record r;
  r.name_bytes = static_cast<std::uint32_t>(f.name.size());
  r.status = static_cast<std::int32_t>(f.status);
  r.tracking = static_cast<std::int32_t>(f.tracking);
  r.lights = f.lights;
  r.rms_px = f.rms_px;
  r.time_ms = f.time_ms;
  if (f.cam_from_station) {
    r.has_pose = 1;
    Put(*f.cam_from_station, r.rotation, r.translation);
  }
  r.filter = f.filter;
  r.nis = f.nis;
  r.nis_dof = f.nis_dof;
  if (f.filtered_cam_from_station) {
    r.has_filtered = 1;
    Put(*f.filtered_cam_from_station, r.filtered_rotation, r.filtered_translation);
  }
  failed_ = std::fwrite(&r, sizeof(r), 1, file_) != 1 ||
            std::fwrite(f.name.data(), 1, f.name.size(), file_) != f.name.size();
  if (!failed_) ++frames_;
  return !failed_;
}

bool SequenceLog::ForEach(const std::function<void(const SequenceFrame&)>& visit,
                          std::string* error) const {
  auto fail = [&](const char* why) {
    if (error) *error = std::string("sequence report: ") + why;
    return false;
  };
  if (!file_ || failed_) return fail("its temporary file could not be written");
  if (std::fflush(file_) != 0 || std::fseek(file_, 0, SEEK_SET) != 0)
    return fail("its temporary file cannot be read back");
  SequenceFrame f;
  for (int k = 0; k < frames_; ++k) {
    Record r;
    if (std::fread(&r, sizeof(r), 1, file_) != 1)
      return fail("its temporary file is short");
    f.name.resize(r.name_bytes);
    if (r.name_bytes > 0 &&
        std::fread(f.name.data(), 1, r.name_bytes, file_) != r.name_bytes)
      return fail("its temporary file is short");
    f.status = static_cast<FrameStatus>(r.status);
    f.tracking = static_cast<TrackingState>(r.tracking);
    f.lights = r.lights;
    f.rms_px = r.rms_px;
    f.time_ms = r.time_ms;
    f.cam_from_station.reset();
    if (r.has_pose) f.cam_from_station = Get(r.rotation, r.translation);
    f.filter = r.filter != 0;
    f.nis = r.nis;
    f.nis_dof = r.nis_dof;
    f.filtered_cam_from_station.reset();
    if (r.has_filtered)
      f.filtered_cam_from_station = Get(r.filtered_rotation, r.filtered_translation);
    visit(f);
  }
  std::fseek(file_, 0, SEEK_END);  // further frames append
  return true;
}

}  // namespace dockbench::lights
