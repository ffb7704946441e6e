// The solvers fed arbitrary points: RPnP, the full pipeline and the
// refinement either return a status or finite poses and costs, never NaN
// with ok, never a crash or a hang.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "dockbench/pose/estimate.h"
#include "dockbench/pose/refine.h"
#include "dockbench/pose/rpnp.h"
#include "fuzz_check.h"

namespace {

// Reads doubles from the input; raw bit patterns (NaN, Inf, denormals) included.
struct Reader {
  const unsigned char* data;
  std::size_t size, pos = 0;
  bool Next(double* v) {
    if (pos + 8 > size) return false;
    std::memcpy(v, data + pos, 8);
    pos += 8;
    return true;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  if (size < 1) return 0;
  // Low 5 bits: the point count (0..23); bit 7: distortion; bit 6: a pixel sigma.
  const int n = (data[0] & 0x1f) % 24;
  const bool distorted = data[0] & 0x80;
  Reader r{data + 1, size - 1};
  std::vector<Eigen::Vector3d> P;
  std::vector<Eigen::Vector2d> px, m;
  for (int i = 0; i < n; ++i) {
    double v[5];
    for (double& x : v)
      if (!r.Next(&x)) return 0;
    P.emplace_back(v[0], v[1], v[2]);
    px.emplace_back(v[3], v[4]);
    m.emplace_back(v[3] * 1e-3, v[4] * 1e-3);
  }
  const dockbench::RpnpResult rp = dockbench::SolveRpnp(P, m);
  if (rp.ok()) {
    FUZZ_CHECK(!rp.candidates.empty());
    for (const auto& c : rp.candidates) {
      FUZZ_CHECK(c.cam_from_station.AllFinite());
      FUZZ_CHECK(std::isfinite(c.mean_reprojection_error));
    }
  } else {
    FUZZ_CHECK(rp.candidates.empty());
  }
  dockbench::CameraModel camera = dockbench::MakePinholeCamera(1000.0, 1280, 960);
  if (distorted) {
    camera.distortion_model = dockbench::DistortionModel::kRadTan;
    camera.distortion = {-0.3, 0.1, 0.001, 0.001, 0.0, 0, 0, 0};
    camera.num_distortion = 5;
  }
  dockbench::PoseEstimatorOptions options;
  options.pixel_sigma_px = (data[0] & 0x40) ? 1.0 : 0.0;
  const dockbench::PoseEstimate e = dockbench::EstimatePose(camera, P, px, options);
  if (e.ok() || e.status == dockbench::PoseStatus::kInconsistentFit) {
    // An inconsistent fit keeps its candidates for the user to look at.
    if (!e.ok()) FUZZ_CHECK(e.message.find("chi-square") != std::string::npos);
    FUZZ_CHECK(!e.candidates.empty());
    for (const auto& c : e.candidates) {
      FUZZ_CHECK(c.cam_from_station.AllFinite());
      FUZZ_CHECK(std::isfinite(c.cost) && std::isfinite(c.rms_px));
    }
    if (e.covariance.valid) FUZZ_CHECK(e.covariance.covariance.allFinite());
    // Refining the answer again from itself stays finite.
    const dockbench::RefineResult again =
        dockbench::RefinePose(camera, P, px, e.best().cam_from_station, {});
    if (again.usable)
      FUZZ_CHECK(again.cam_from_station.AllFinite() && std::isfinite(again.cost));
  } else {
    FUZZ_CHECK(e.candidates.empty());
    FUZZ_CHECK(!e.message.empty());
  }
  return 0;
}
