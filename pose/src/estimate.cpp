#include "dockbench/pose/estimate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "dockbench/pose/chi_square.h"
#include "dockbench/pose/layout.h"

namespace dockbench {
namespace {

bool SamePose(const Rigid3d& a, const Rigid3d& b, double rot_tol_rad, double rel_t_tol) {
  return RotationDistanceRad(a.rotation, b.rotation) < rot_tol_rad &&
         (a.translation - b.translation).norm() <
             rel_t_tol * std::max(a.translation.norm(), b.translation.norm());
}

PoseEstimate Fail(PoseStatus status, std::string message) {
  PoseEstimate e;
  e.status = status;
  e.message = std::move(message);
  return e;
}

}  // namespace

bool PoseEstimatorOptions::Validate(std::string* error) const {
  if (!rpnp.Validate(error)) return false;
  if (!refine_options.Validate(error)) return false;
  if (!(pixel_sigma_px == 0.0 ||
        (pixel_sigma_px >= kMinPixelSigmaPx && pixel_sigma_px <= 1000.0))) {
    if (error)
      *error =
          "pixel_sigma_px: must be 0 (unknown) or in [1e-06, 1000] px (a smaller sigma "
          "makes the chi-square overflow)";
    return false;
  }
  if (!(consistency_gate_sigmas >= 0.0 && consistency_gate_sigmas <= 100.0) ||
      !(consistency_sigma_px > 0.0 && consistency_sigma_px <= 1000.0)) {
    if (error)
      *error = "consistency_gate_sigmas: in [0, 100]; consistency_sigma_px: in (0, 1000]";
    return false;
  }
  return true;
}

Rigid3d MirrorAboutLineOfSight(const Rigid3d& pose, const Eigen::Vector3d& centroid,
                               const Eigen::Vector3d& normal) {
  const Eigen::Vector3d c_cam = pose * centroid;
  const Eigen::Vector3d v = c_cam.normalized();
  const Eigen::Vector3d n = pose.rotation * normal;
  const Eigen::Vector3d n_mirror = 2.0 * n.dot(v) * v - n;
  // Shortest rotation taking n onto its mirror: about an axis perpendicular to
  // both the normal and the line of sight.
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(n, n_mirror);
  Rigid3d out;
  out.rotation = q.toRotationMatrix() * pose.rotation;
  out.translation = c_cam - out.rotation * centroid;
  return out;
}

PoseEstimate EstimatePose(const CameraModel& camera,
                          const std::vector<Eigen::Vector3d>& P,
                          const std::vector<Eigen::Vector2d>& pixels,
                          const PoseEstimatorOptions& options) {
  std::string why;
  if (!options.Validate(&why)) return Fail(PoseStatus::kInvalidOptions, why);
  if (!camera.Validate(&why)) return Fail(PoseStatus::kInvalidInput, "camera: " + why);
  if (P.size() != pixels.size())
    return Fail(PoseStatus::kInvalidInput, "points and pixels differ in count");
  for (std::size_t i = 0; i < pixels.size(); ++i)
    if (!pixels[i].allFinite() || !P[i].allFinite())
      return Fail(PoseStatus::kNonFiniteInput,
                  "correspondence " + std::to_string(i) + " has a non-finite value");
  std::vector<Eigen::Vector2d> normalized(pixels.size());
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const UndistortResult u = Unproject(camera, pixels[i]);
    if (!u.ok)
      return Fail(PoseStatus::kUndistortFailed,
                  "pixel " + std::to_string(i) + ": " + u.message);
    normalized[i] = u.normalized;
    if (camera.HasPort()) {
      // Behind a port the camera is not central: RPnP starts
      // from the directions of the rays in the water (their origins are
      // within a port distance of the centre), and the refinement projects
      // through the port exactly.
      const PortRay ray = BackProjectWaterRay(camera, pixels[i]);
      if (!ray.ok())
        return Fail(PoseStatus::kUndistortFailed,
                    "pixel " + std::to_string(i) +
                        ": through the port: " + PortStatusName(ray.status));
      normalized[i] = ray.direction.head<2>() / ray.direction.z();
    }
  }
  const RpnpResult rpnp = SolveRpnp(P, normalized, options.rpnp);
  if (!rpnp.ok()) return Fail(rpnp.status, rpnp.message);

  struct Start {
    Rigid3d pose;
    const char* origin;
  };
  std::vector<Start> starts;
  for (const auto& c : rpnp.candidates) starts.push_back({c.cam_from_station, "rpnp"});
  LayoutPlane plane;
  if (options.add_planar_flip_candidates)
    plane = FitLayoutPlane(P, 1e-6 * std::max(1.0, P.front().norm()));
  if (plane.planar && !options.refine) {
    // Unrefined, the mirror of each RPnP pose is the best guess of the
    // other minimum there is.
    const std::size_t num = starts.size();
    for (std::size_t i = 0; i < num; ++i) {
      const Rigid3d flipped =
          MirrorAboutLineOfSight(starts[i].pose, plane.centroid_mm, plane.normal);
      bool duplicate = false;
      for (const auto& s : starts)
        duplicate = duplicate || SamePose(s.pose, flipped, 2.0 * M_PI / 180.0, 0.02);
      if (!duplicate) starts.push_back({flipped, "rpnp-flip"});
    }
  }

  PoseEstimate estimate;
  estimate.rpnp_axis_i1 = rpnp.axis_i1;
  estimate.rpnp_axis_i2 = rpnp.axis_i2;
  auto refine_start = [&](const Start& s) {
    const RefineResult r =
        options.refine ? RefinePose(camera, P, pixels, s.pose, options.refine_options)
                       : EvaluatePose(camera, P, pixels, s.pose, options.refine_options);
    if (!r.usable) return;
    PoseCandidateResult c;
    c.cam_from_station = r.cam_from_station;
    c.cost = r.cost;
    c.rms_px = r.rms_px;
    c.residuals_px = r.residuals_px;
    c.iterations = r.iterations;
    c.termination = options.refine ? r.termination : Termination::kNotRun;
    c.termination_message = options.refine ? r.termination_message : "not refined";
    c.origin = s.origin;
    estimate.candidates.push_back(std::move(c));
  };
  for (const auto& s : starts) refine_start(s);
  if (plane.planar && options.refine && !estimate.candidates.empty()) {
    // The mirror of the best refined pose starts much closer to the other
    // minimum than the mirror of a raw RPnP pose; refine it unless a
    // candidate is already there.
    const auto best =
        std::min_element(estimate.candidates.begin(), estimate.candidates.end(),
                         [](const PoseCandidateResult& a, const PoseCandidateResult& b) {
                           return a.cost < b.cost;
                         });
    const Rigid3d mirrored =
        MirrorAboutLineOfSight(best->cam_from_station, plane.centroid_mm, plane.normal);
    // Only a converged candidate stands for the other minimum: one that
    // stopped on its way must not keep the mirror from being refined.
    bool present = false;
    for (const auto& c : estimate.candidates)
      present =
          present || (c.termination == Termination::kConverged &&
                      SamePose(c.cam_from_station, mirrored, 2.0 * M_PI / 180.0, 0.02));
    if (!present) refine_start({mirrored, "refined-flip"});
  }
  std::sort(estimate.candidates.begin(), estimate.candidates.end(),
            [](const PoseCandidateResult& a, const PoseCandidateResult& b) {
              return a.cost < b.cost;
            });
  // Starts that converged to the same minimum count once.
  std::vector<PoseCandidateResult> distinct;
  for (auto& c : estimate.candidates) {
    bool seen = false;
    for (const auto& d : distinct)
      seen = seen || SamePose(d.cam_from_station, c.cam_from_station, 1e-5, 1e-6);
    if (!seen) distinct.push_back(std::move(c));
  }
  estimate.candidates = std::move(distinct);
  if (estimate.candidates.empty())
    return Fail(PoseStatus::kNoSolution, "no candidate pose survived refinement");

  estimate.status = PoseStatus::kOk;
  const int dof = 2 * static_cast<int>(P.size()) - 6 +
                  (options.refine_options.attitude_prior ? 2 : 0);
  // The test holds for a least-squares fit; an unrefined RPnP pose is not one.
  if (options.refine && options.consistency_gate_sigmas > 0.0 && dof > 0) {
    const double sigma = options.pixel_sigma_px > 0.0 ? options.pixel_sigma_px
                                                      : options.consistency_sigma_px;
    const double chi2 = 2.0 * estimate.best().cost / (sigma * sigma);
    const double gate = ChiSquareQuantile(dof, options.consistency_gate_sigmas);
    if (!(chi2 <= gate)) {
      estimate.status = PoseStatus::kInconsistentFit;
      char buf[256];
      std::snprintf(buf, sizeof(buf),
                    "the best pose leaves %.3g px RMS: chi-square %.4g above %.4g (%d "
                    "dof, %.2f sigma gate) for a "
                    "pixel sigma of %.3g px: wrong correspondences, layout or intrinsics",
                    estimate.best().rms_px, chi2, gate, dof,
                    options.consistency_gate_sigmas, sigma);
      estimate.message = buf;
    }
  }
  if (estimate.candidates.size() > 1 && estimate.candidates[0].cost > 0.0)
    estimate.second_to_best_cost_ratio =
        estimate.candidates[1].cost / estimate.candidates[0].cost;
  else
    estimate.second_to_best_cost_ratio = std::numeric_limits<double>::infinity();
  if (!options.compute_covariance) {
    estimate.covariance.message = "not computed (compute_covariance = false)";
    return estimate;
  }
  estimate.covariance =
      ComputePoseCovariance(camera, P, pixels, estimate.best().cam_from_station,
                            options.pixel_sigma_px, options.refine_options);
  return estimate;
}

}  // namespace dockbench
