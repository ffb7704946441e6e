#include "dockbench/calib/water_calibration.h"

#include <algorithm>
#include <utility>

#include "dockbench/calib/compare.h"
#include "dockbench/calib/port_prediction.h"
#include "dockbench/calib/uncertainty.h"

namespace dockbench::calib {
namespace {

WaterCalibration Failed(WaterCalibration w, WaterCalibrationStatus status,
                        std::string message) {
  w.status = status;
  w.message = std::move(message);
  return w;
}

bool IsDome(const WaterReportInput& r) {
  return r.port_description && r.port_description->dome;
}

// The pinhole a user would take without any port model: the in-air one
// behind a dome (a centred dome changes nothing), focal x n behind a flat
// port (the hand rule).
std::pair<std::string, CameraModel> NaivePinhole(const WaterReportInput& r,
                                                 double water_index) {
  if (IsDome(r)) {
    CameraModel c = *r.in_air;
    c.name = "in-air intrinsics unchanged";
    return {"in-air intrinsics unchanged (a centred dome's pinhole)", c};
  }
  return {"focal x " + std::to_string(water_index).substr(0, 5) + " (hand rule)",
          ScaledFocalPinhole(*r.in_air, water_index)};
}

EquivalentPinholeOptions FitOptions(const WaterCalibrationOptions& o) {
  EquivalentPinholeOptions fit;
  fit.min_range_mm = *std::min_element(o.ranges_mm.begin(), o.ranges_mm.end());
  fit.max_range_mm = *std::max_element(o.ranges_mm.begin(), o.ranges_mm.end());
  return fit;
}

// The range table of a port camera against its best pinhole (fitted once,
// by the caller, who also shows it among the predictions).
bool RangeStudy(const CameraModel& port_camera, const std::string& of,
                const EquivalentPinhole& best, const WaterCalibrationOptions& o,
                WaterCalibration* w) {
  if (!best.ok) {
    w->status = WaterCalibrationStatus::kPinholeApproximationFailed;
    w->message = "pinhole approximation of the " + of + ": " + best.message;
    return false;
  }
  w->report.range_study_of = of;
  w->report.best_pinhole = best;
  w->report.ranges =
      PinholeErrorByRange(port_camera, best.pinhole, o.ranges_mm, o.landmarks_mm);
  return true;
}

}  // namespace

bool MakePinholeReportInput(const ViewSet& d, const CalibrationTarget& target,
                            const DetectionOptions& detection,
                            const CalibrationOptions& options, const CalibrationResult& r,
                            const PinholeReportOptions& o, CalibrationReportInput* in,
                            std::string* error) {
  in->target_path = o.target_path;
  in->images_source = o.images_source;
  in->target = target;
  in->detection = detection;
  in->options = options;
  in->detections = d.all;
  in->detection_of_view = d.detection_of_view;
  in->result = r;
  if (o.folds != 0) {
    in->cross_validation =
        CrossValidateCalibration(d.views, d.width_px, d.height_px, options, o.folds);
    if (!in->cross_validation->ok) {
      *error = in->cross_validation->message;
      return false;
    }
  }
  in->uncertainty =
      ProjectionUncertaintyMap(r.camera, r.cam_from_target, r.state_covariance,
                               o.uncertainty_distance_mm, o.uncertainty_step_px);
  if (!in->uncertainty.ok && !r.covariance_note.empty())
    in->uncertainty.message = r.covariance_note;
  return true;
}

WaterCalibration PredictInWater(const WaterReportInput& described,
                                const WaterCalibrationOptions& o) {
  WaterCalibration w;
  w.report = described;
  WaterReportInput& report = w.report;
  if (!report.in_air || !report.port_description)
    return Failed(std::move(w), WaterCalibrationStatus::kMissingInput,
                  "the prediction needs the in-air calibration and the port description");
  CameraModel port_camera = *report.in_air;
  report.port_description->ApplyTo(&port_camera);
  const EquivalentPinhole predicted = FitEquivalentPinhole(port_camera, FitOptions(o));
  if (!predicted.ok)
    return Failed(std::move(w), WaterCalibrationStatus::kPinholeApproximationFailed,
                  predicted.message);
  report.predicted = predicted;
  report.checks.push_back(
      {"predicted (port description)", predicted.pinhole, {}, 0.0, {}});
  const auto naive = NaivePinhole(report, report.port_description->WaterIndex());
  report.checks.push_back(
      {IsDome(report) ? naive.first : "focal x water index", naive.second, {}, 0.0, {}});
  if (!RangeStudy(port_camera, "described port camera", predicted, o, &w)) return w;
  w.camera = predicted.pinhole;
  w.camera.name = "calib-water-predicted";
  return w;
}

WaterCalibration CalibrateInWater(const WaterReportInput& described, const ViewSet& d,
                                  const CalibrationTarget& target,
                                  const DetectionOptions& detection,
                                  const WaterCalibrationOptions& o) {
  WaterCalibration w;
  w.report = described;
  WaterReportInput& report = w.report;
  const bool dome = IsDome(report);
  if ((o.refractive && !report.in_air) || (!o.pinhole && !o.refractive))
    return Failed(std::move(w), WaterCalibrationStatus::kMissingInput,
                  o.refractive ? "the refractive model needs the in-air calibration"
                               : "no model to run");
  const EquivalentPinholeOptions fit = FitOptions(o);

  if (o.pinhole) {
    const CalibrationResult r =
        CalibrateCamera(d.views, d.width_px, d.height_px, o.pinhole_options);
    if (!r.ok())
      return Failed(std::move(w), WaterCalibrationStatus::kPinholeFailed, r.message);
    w.pinhole = r;
    CalibrationReportInput in;
    std::string error;
    if (!MakePinholeReportInput(d, target, detection, o.pinhole_options, r,
                                o.pinhole_report, &in, &error))
      return Failed(std::move(w), WaterCalibrationStatus::kCrossValidationFailed, error);
    report.pinhole = std::move(in);
  }
  if (o.refractive) {
    const RefractiveResult r =
        dome ? CalibrateDomePort(*report.in_air, d.views, o.dome_options)
             : CalibrateFlatPort(*report.in_air, d.views, o.flat_options);
    if (!r.ok())
      return Failed(std::move(w), WaterCalibrationStatus::kRefractiveFailed, r.message);
    report.refractive = r;
    for (const auto& v : d.views) report.view_names.push_back(v.name);
    if (o.folds != 0) {
      report.refractive_cv =
          dome ? CrossValidateDomePort(*report.in_air, d.views, o.dome_options, o.folds)
               : CrossValidateFlatPort(*report.in_air, d.views, o.flat_options, o.folds);
      if (!report.refractive_cv->ok)
        return Failed(std::move(w), WaterCalibrationStatus::kCrossValidationFailed,
                      report.refractive_cv->message);
    }
  }
  std::optional<CameraModel> described_camera;
  if (report.in_air && report.port_description) {
    described_camera = *report.in_air;
    report.port_description->ApplyTo(&*described_camera);
  }
  std::optional<EquivalentPinhole> from_estimate;
  if (report.refractive)
    from_estimate = FitEquivalentPinhole(report.refractive->camera, fit);
  if (report.in_air) {
    // Each prediction scored against the water pinhole and on the water views.
    auto check = [&](const std::string& name, const CameraModel& c) {
      PredictionCheck k{name, c, {}, 0.0, {}};
      if (w.pinhole)
        k.vs_water =
            CompareProjectionsAligned(c, w.pinhole->camera, 20.0, &k.rotation_deg);
      const PosedViews posed = PoseViewsWithCamera(c, d.views);
      if (posed.ok) k.views_rms_px = posed.rms_px;
      report.checks.push_back(k);
    };
    if (described_camera) {
      const EquivalentPinhole predicted = FitEquivalentPinhole(*described_camera, fit);
      if (predicted.ok) {
        report.predicted = predicted;
        check("predicted from the port description (no water images)", predicted.pinhole);
      }
    }
    if (from_estimate && from_estimate->ok)
      check("pinhole of the estimated port", from_estimate->pinhole);
    const double n = report.refractive         ? report.refractive->camera.WaterIndex()
                     : report.port_description ? report.port_description->WaterIndex()
                                               : 1.333;
    const auto naive = NaivePinhole(report, n);
    check(naive.first, naive.second);
  }
  if (report.refractive) {
    if (!RangeStudy(report.refractive->camera, "estimated port camera", *from_estimate, o,
                    &w))
      return w;
  } else if (report.predicted && described_camera) {
    if (!RangeStudy(*described_camera, "described port camera", *report.predicted, o, &w))
      return w;
  }
  w.camera = report.refractive ? report.refractive->camera : w.pinhole->camera;
  w.camera.name = report.refractive ? "calib-water-refractive" : "calib-water-pinhole";
  return w;
}

}  // namespace dockbench::calib
