#include "dockbench/layout/check.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <random>
#include <sstream>

#include "dockbench/io/report_format.h"
#include "dockbench/pose/covariance.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/synthetic.h"
#include "stats.h"

namespace dockbench::layout {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;
constexpr double kGrossDeg = 10.0;

using internal::Quantile;
using internal::Rms;

CellResult RunCell(const Layout& layout, const CameraModel& camera, const Envelope& e,
                   int cell_index, double distance_m, double bearing_deg,
                   double elevation_deg) {
  CellResult c;
  c.distance_m = distance_m;
  c.bearing_deg = bearing_deg;
  c.elevation_deg = elevation_deg;
  c.cam_from_station = CellCamFromStation(distance_m, bearing_deg, elevation_deg);
  const std::vector<Eigen::Vector3d> P = layout.Positions();
  const PoseCovariance bound =
      CramerRaoBound(camera, P, c.cam_from_station, e.pixel_sigma_px);
  c.crlb_valid = bound.valid;
  c.crlb_unobservable = bound.unobservable;
  // A bound that does not exist is not a number in the report (n/a), not 1e9 deg.
  c.crlb_rotation_deg = bound.valid ? bound.rotation_rms_rad / kRadPerDeg : std::nan("");
  c.crlb_position_mm = bound.valid ? bound.position_rms_mm : std::nan("");
  c.detectability =
      EvaluateDetectability(camera, layout, c.cam_from_station, e, e.water.front());

  std::vector<double> rot, pos, rot_good, pos_good;
  int gross = 0, gross_prior = 0, with_prior = 0;
  PoseEstimatorOptions options;
  options.consistency_gate_sigmas =
      0.0;  // the noise is the envelope's own: every fit is consistent
  options.compute_covariance = false;
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < e.trials_per_cell; ++k) {
    std::mt19937_64 rng(DeriveSeed(e.seed, static_cast<std::uint64_t>(cell_index),
                                   static_cast<std::uint64_t>(k)));
    ++c.trials;
    Rigid3d truth = c.cam_from_station;
    if (e.pointing_jitter_deg > 0.0) {
      // The camera's aim wanders about its own x and y axes.
      // One draw per statement: argument order is unspecified (gcc and
      // clang differ), and a seed must give one report.
      const double about_x = unit(rng) * e.pointing_jitter_deg * kRadPerDeg;
      const double about_y = unit(rng) * e.pointing_jitter_deg * kRadPerDeg;
      const Eigen::Vector3d delta(about_x, about_y, 0.0);
      const Eigen::Matrix3d R_jitter = RotationFromAngleAxis(delta);
      truth.rotation = R_jitter * truth.rotation;
      truth.translation = R_jitter * truth.translation;
    }
    const auto clean = ProjectPoints(camera, P, truth);
    if (!clean) continue;
    bool inside = true;
    for (const auto& px : *clean) inside = inside && camera.InImage(px);
    if (!inside) continue;
    const auto pixels = AddPixelNoise(*clean, e.pixel_sigma_px, &rng);
    const PoseEstimate est = EstimatePose(camera, P, pixels, options);
    if (!est.ok()) continue;
    ++c.solved;
    const double r =
        RotationDistanceRad(est.best().cam_from_station.rotation, truth.rotation) /
        kRadPerDeg;
    const double p = (est.best().cam_from_station.translation - truth.translation).norm();
    rot.push_back(r);
    pos.push_back(p);
    if (r > kGrossDeg) {
      ++gross;
    } else {
      rot_good.push_back(r);
      pos_good.push_back(p);
    }
    if (e.attitude_prior_sigma_deg) {
      const YawPitchRollDeg ypr = YawPitchRollFromRotation(truth.rotation);
      PoseEstimatorOptions prior_options = options;
      prior_options.refine_options.attitude_prior =
          AttitudePrior{ypr.pitch_deg + unit(rng) * *e.attitude_prior_sigma_deg,
                        ypr.roll_deg + unit(rng) * *e.attitude_prior_sigma_deg,
                        *e.attitude_prior_sigma_deg};
      prior_options.refine_options.prior_pixel_sigma_px = e.pixel_sigma_px;
      const PoseEstimate ep = EstimatePose(camera, P, pixels, prior_options);
      if (ep.ok()) {
        ++with_prior;
        gross_prior +=
            RotationDistanceRad(ep.best().cam_from_station.rotation, truth.rotation) /
                kRadPerDeg >
            kGrossDeg;
      }
    }
  }
  c.rotation_rms_deg = Rms(rot);
  c.position_rms_mm = Rms(pos);
  c.rotation_p95_deg = Quantile(rot, 0.95);
  c.position_p95_mm = Quantile(pos, 0.95);
  c.gross_rate = c.solved ? static_cast<double>(gross) / c.solved : std::nan("");
  if (e.attitude_prior_sigma_deg)
    c.gross_rate_with_prior =
        with_prior ? static_cast<double>(gross_prior) / with_prior : std::nan("");
  // The bound ignores the jitter, which moves the pose but not its precision much;
  // compare without the gross trials, which the linearisation cannot describe.
  const double rot_ratio = Rms(rot_good) / c.crlb_rotation_deg;
  const double pos_ratio = Rms(pos_good) / c.crlb_position_mm;
  c.linearisation_holds = c.crlb_valid && gross == 0 &&
                          std::abs(rot_ratio - 1.0) <= 0.2 &&
                          std::abs(pos_ratio - 1.0) <= 0.2;
  for (const auto& q : e.requirements) {
    c.rotation_quantile_deg.push_back(Quantile(rot, q.confidence));
    c.position_quantile_mm.push_back(Quantile(pos, q.confidence));
  }
  return c;
}

std::string Fmt(double v, int digits) { return io::report_format::Fixed(v, digits); }

}  // namespace

Rigid3d CellCamFromStation(double distance_m, double bearing_deg, double elevation_deg) {
  const double b = bearing_deg * kRadPerDeg, el = elevation_deg * kRadPerDeg;
  const Eigen::Vector3d dir(std::sin(b) * std::cos(el), -std::sin(el),
                            -std::cos(b) * std::cos(el));
  const Eigen::Vector3d camera_in_station = 1000.0 * distance_m * dir;
  const Eigen::Vector3d z = -dir;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitY().cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Rigid3d station_from_cam;
  station_from_cam.rotation << x, y, z;
  station_from_cam.translation = camera_in_station;
  return station_from_cam.Inverse();
}

LayoutCheckResult RunLayoutCheck(const Layout& layout, const CameraModel& camera,
                                 const Envelope& e, const LayoutCheckOptions& options) {
  LayoutCheckResult result;
  result.layout_name = layout.name;
  result.num_lights = static_cast<int>(layout.landmarks.size());
  result.planar = FitLayoutPlane(layout.Positions(), 1e-6).planar;
  // Near-symmetry: lights within three pixel sigmas at the farthest range
  // cannot be told apart by their positions.
  const double far_mm =
      1000.0 * *std::max_element(e.distances_m.begin(), e.distances_m.end());
  result.symmetry =
      FindLayoutSymmetries(layout, 3.0 * e.pixel_sigma_px * far_mm / camera.fx_px);
  for (const auto& w : e.water)
    result.max_usable_range_m.push_back(MaxUsableRangeM(e, w));

  const int nb = static_cast<int>(e.bearings_deg.size()),
            ne = static_cast<int>(e.elevations_deg.size());
  const int total = e.NumCells();
  result.cells.resize(total);
  std::mutex progress_mutex;
  int done = 0;
  auto work = [&](const tbb::blocked_range<int>& range) {
    for (int i = range.begin(); i != range.end(); ++i) {
      const int di = i / (nb * ne), bi = (i / ne) % nb, ei = i % ne;
      result.cells[i] = RunCell(layout, camera, e, i, e.distances_m[di],
                                e.bearings_deg[bi], e.elevations_deg[ei]);
      if (options.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        options.progress(++done, total);
      }
    }
  };
  tbb::task_arena arena(options.threads > 0 ? options.threads
                                            : tbb::task_arena::automatic);
  arena.execute([&] { tbb::parallel_for(tbb::blocked_range<int>(0, total, 1), work); });

  for (const auto& c : result.cells) {
    for (std::size_t r = 0; r < e.requirements.size(); ++r) {
      const Requirement& q = e.requirements[r];
      if (c.distance_m > q.range_m + 1e-9 || c.distance_m < q.min_range_m - 1e-9)
        continue;
      std::string why;
      if (!c.detectability.all_usable())
        why = "lights not all detectable and separable (" +
              std::to_string(c.detectability.detected) + "/" +
              std::to_string(c.detectability.num_lights) + " detected, separation " +
              Fmt(c.detectability.min_separation_px, 1) + " px vs blob " +
              Fmt(c.detectability.blob_diameter_px, 1) + " px)";
      else if (c.solved == 0)
        why = "no trial solved";
      else if (!(c.rotation_quantile_deg[r] <= q.max_rotation_error_deg))
        why = "rotation " + Fmt(100 * q.confidence, 0) + "% quantile " +
              Fmt(c.rotation_quantile_deg[r], 2) + " deg > " +
              Fmt(q.max_rotation_error_deg, 2);
      else if (!(c.position_quantile_mm[r] <= q.max_position_error_mm))
        why = "position " + Fmt(100 * q.confidence, 0) + "% quantile " +
              Fmt(c.position_quantile_mm[r], 1) + " mm > " +
              Fmt(q.max_position_error_mm, 1);
      if (!why.empty()) {
        result.pass = false;
        result.failures.push_back("requirement " + std::to_string(r + 1) + " at " +
                                  Fmt(c.distance_m, 2) + " m, bearing " +
                                  Fmt(c.bearing_deg, 1) + " deg, elevation " +
                                  Fmt(c.elevation_deg, 1) + " deg: " + why);
      }
    }
  }
  return result;
}

}  // namespace dockbench::layout
