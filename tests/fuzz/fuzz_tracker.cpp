// The tracker on arbitrary frame sequences: the first 13 bytes set the
// options (motion model, noises across and beyond their ranges, the layout's
// error, an attitude prior, the coasting time, a port), then each frame is an
// 8-byte head, 12 with alternatives (its time step, which may go back, repeat or leap; a
// start pose that may be behind the camera, ambiguous alternatives, ids given) and up to
// 10 blobs of 6 bytes (pixel anywhere, or off the image, a sigma from zero to huge, an id
// that may be no light's). Options the tracker refuses are refused with a named field,
// never run; every state it gives is finite with a symmetric covariance, every NIS finite
// and non-negative, every named blob one of the frame's, and the smoother over the whole
// history gives finite states or none. The seeds (approaches that start,
// track, lose lights and coast) are written by make_tracker_seeds.py.
#include <cmath>
#include <string>

#include "dockbench/io/camera_io.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/pose/synthetic.h"
#include "dockbench/track/smoother.h"
#include "dockbench/track/tracker.h"
#include "fuzz_check.h"

namespace {

using dockbench::track::TrackState;

struct Bytes {
  const unsigned char* data;
  std::size_t size;
  std::size_t at = 0;
  unsigned Next() { return at < size ? data[at++] : 0u; }
  bool Has(std::size_t n) const { return at + n <= size; }
};

// A byte as a scale factor over 10^-4 .. 10^4 about a default, with 0 and
// 255 giving the out-of-range values a user might write.
double Scaled(unsigned b, double value) {
  if (b == 0) return 0.0;
  if (b == 255) return -value;
  if (b == 254) return std::nan("");
  if (b == 253) return 1e300;
  return value * std::pow(10.0, (static_cast<double>(b) - 127.0) / 32.0);
}

const dockbench::CameraModel& PoolCamera() {
  static const dockbench::CameraModel camera = [] {
    std::string error;
    return *dockbench::io::ReadCameraFile(
        DOCKBENCH_FIXTURES_DIR "/cameras/donn_pool_720x576.yaml", &error);
  }();
  return camera;
}

const dockbench::Layout& PoolLayout() {
  static const dockbench::Layout layout = [] {
    std::string error;
    return *dockbench::io::ReadLayoutFile(
        DOCKBENCH_FIXTURES_DIR "/layouts/donn_pool_station_drawing.yaml", &error);
  }();
  return layout;
}

dockbench::CameraModel CameraOf(unsigned port) {
  dockbench::CameraModel camera = PoolCamera();
  if (port % 3 == 1) {
    dockbench::FlatPort flat;
    flat.distance_mm = 5.0 + port;
    flat.glass_thickness_mm = 8.0;
    camera.flat_port = flat;
  } else if (port % 3 == 2) {
    std::string error;
    static const auto dome = dockbench::io::ReadPortFile(
        DOCKBENCH_FIXTURES_DIR "/ports/dome_port_set.yaml", &error);
    dome->ApplyTo(&camera);
  }
  return camera;
}

dockbench::track::TrackerOptions OptionsOf(Bytes* in) {
  dockbench::track::TrackerOptions o;
  const unsigned flags = in->Next();
  o.motion_model = (flags & 1) ? dockbench::track::MotionModel::kSinger
                               : dockbench::track::MotionModel::kConstantVelocity;
  o.accel_noise_m_s2 = Scaled(in->Next(), o.accel_noise_m_s2);
  o.angular_accel_noise_deg_s2 = Scaled(in->Next(), o.angular_accel_noise_deg_s2);
  o.manoeuvre_accel_m_s2 = Scaled(in->Next(), o.manoeuvre_accel_m_s2);
  o.manoeuvre_angular_accel_deg_s2 = Scaled(in->Next(), o.manoeuvre_angular_accel_deg_s2);
  o.manoeuvre_time_s = Scaled(in->Next(), o.manoeuvre_time_s);
  o.max_coast_s = Scaled(in->Next(), o.max_coast_s);
  o.sigma_floor_px =
      (flags & 2) ? Scaled(in->Next(), o.sigma_floor_px) : (in->Next(), 0.25);
  o.layout_sigma_mm = (flags & 4) ? Scaled(in->Next(), 40.0) : (in->Next(), 0.0);
  if (flags & 8) {
    const unsigned b = in->Next();
    o.attitude_prior = dockbench::AttitudePrior{static_cast<double>(b % 16) - 8.0,
                                                static_cast<double>(b / 16) - 8.0,
                                                (flags & 16) ? 20.0 : 0.5};
  } else {
    in->Next();
  }
  o.gate_probability = (flags & 32) ? 0.5 + in->Next() / 512.0 : (in->Next(), 0.999);
  o.max_iterations = 1 + static_cast<int>(in->Next() % 8);
  return o;
}

// A start pose from 4 bytes: range 0.1-25 m along the axis (or behind the
// camera), yaw and pitch up to +-127 deg, a lateral offset.
dockbench::Rigid3d PoseOf(Bytes* in) {
  const double range_mm = 100.0 + 100.0 * in->Next();
  const double yaw = static_cast<double>(in->Next()) - 128.0;
  const double pitch = static_cast<double>(in->Next()) - 128.0;
  const unsigned side = in->Next();
  const double z = (side & 128) ? -range_mm : range_mm;
  const double x = (static_cast<double>(side & 127) - 64.0) * 20.0;
  return dockbench::MakeCamFromStation({yaw, pitch, 0.0}, {x, 0.0, z});
}

void CheckState(const TrackState& s, int size) {
  FUZZ_CHECK(s.size() == size);
  FUZZ_CHECK(std::isfinite(s.time_s));
  FUZZ_CHECK(s.R_station_cam.allFinite() && s.p_station_cam_mm.allFinite());
  FUZZ_CHECK(s.w_cam_rad_s.allFinite() && s.v_cam_mm_s.allFinite());
  FUZZ_CHECK(s.alpha_cam_rad_s2.allFinite() && s.a_cam_mm_s2.allFinite());
  FUZZ_CHECK(s.covariance.allFinite());
  const double scale = 1.0 + s.covariance.cwiseAbs().maxCoeff();
  FUZZ_CHECK((s.covariance - s.covariance.transpose()).cwiseAbs().maxCoeff() <=
             1e-6 * scale);
  const dockbench::track::StateMatrix stated = s.StatedCovariance();
  FUZZ_CHECK(stated.allFinite());
  FUZZ_CHECK(s.CamFromStationCovariance().allFinite());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  Bytes in{data, size};
  if (!in.Has(13)) return 0;
  const dockbench::track::TrackerOptions options = OptionsOf(&in);
  const dockbench::CameraModel camera = CameraOf(in.Next());
  std::string error;
  auto tracker = dockbench::track::Tracker::Create(camera, PoolLayout(), options, &error);
  if (!tracker) {
    FUZZ_CHECK(!error.empty());
    return 0;
  }
  std::string valid;
  FUZZ_CHECK(options.Validate(&valid));
  tracker->KeepHistory(true);
  const int state_size = dockbench::track::StateSize(options.motion_model);
  double t = 0.0;
  // At most 40 frames: each is an update of at most 18 states and 10 lights.
  for (int frame_index = 0; frame_index < 40 && in.Has(12); ++frame_index) {
    dockbench::track::TrackFrame frame;
    const unsigned step = in.Next();
    // Steps of 1/60 s mostly; 0 repeats, 255 goes back, 254 leaps 10^5 s,
    // 253 is not a number.
    if (step == 255)
      t -= 0.5;
    else if (step == 254)
      t += 1e5;
    else if (step == 253)
      t = std::nan("");
    else
      t = std::isfinite(t) ? t + step / 60.0 : step / 60.0;
    frame.time_s = t;
    const unsigned flags = in.Next();
    frame.ids_given = (flags & 1) != 0;
    if (flags & 2)
      frame.start_pose = PoseOf(&in);
    else if (flags & 4)
      for (int k = 0; k < 2; ++k) frame.start_alternatives.push_back(PoseOf(&in));
    else
      for (int k = 0; k < 4; ++k) in.Next();
    if (frame.start_pose && (flags & 8)) {
      const double sigma = Scaled(in.Next(), 1e-3);
      frame.start_covariance = dockbench::Matrix6d::Identity() * sigma;
    } else {
      in.Next();
    }
    const unsigned blobs = in.Next() % 11;
    for (unsigned k = 0; k < blobs && in.Has(6); ++k) {
      dockbench::track::TrackBlob b;
      const double u = (in.Next() | in.Next() << 8) / 64.0 - 100.0;
      const double v = (in.Next() | in.Next() << 8) / 64.0 - 100.0;
      b.pixel_px = Eigen::Vector2d(u, v);
      b.sigma_px = Scaled(in.Next(), 0.3);
      const unsigned id = in.Next();
      b.light_id = id < 200 ? static_cast<int>(id % 12) - 1 : static_cast<int>(id);
      frame.blobs.push_back(b);
    }
    const dockbench::track::TrackStep s = tracker->Step(frame);
    FUZZ_CHECK(std::string(dockbench::track::TrackStatusName(s.status)) != "unknown");
    FUZZ_CHECK(std::isfinite(s.nis) && s.nis >= 0.0 && s.nis_dof >= 0);
    FUZZ_CHECK(s.nis_dof % 2 == 0 &&
               s.nis_dof <= 2 * static_cast<int>(frame.blobs.size()));
    if (s.has_state) CheckState(s.state, state_size);
    for (const auto& use : s.lights) {
      FUZZ_CHECK(use.blob >= -1 && use.blob < static_cast<int>(frame.blobs.size()));
      FUZZ_CHECK(std::isfinite(use.mahalanobis_sq) && use.mahalanobis_sq >= 0.0);
    }
    for (int b : s.unassociated_blobs)
      FUZZ_CHECK(b >= 0 && b < static_cast<int>(frame.blobs.size()));
    if (std::isfinite(t))
      for (const auto& p : tracker->PredictLights(t + 0.01))
        FUZZ_CHECK(p.pixel_px.allFinite() && p.covariance.allFinite() &&
                   std::isfinite(p.depth_mm));
  }
  const auto smoothed = dockbench::track::Smooth(tracker->history());
  FUZZ_CHECK(smoothed.size() == tracker->history().size());
  for (const auto& s : smoothed)
    if (s) CheckState(*s, state_size);
  return 0;
}
