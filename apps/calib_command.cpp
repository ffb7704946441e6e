// `dockbench calib-air`: intrinsic calibration from images of a target.
#include <array>
#include <optional>
#include <nlohmann/json.hpp>
#include <ostream>

#include <unistd.h>

#include "commands.h"
#include "dockbench/calib/calibrate.h"
#include "dockbench/calib/compare.h"
#include "dockbench/calib/detect.h"
#include "dockbench/calib/target.h"
#include "dockbench/pose/camera_io.h"
#include "dockbench/pose/file_util.h"

namespace dockbench {
namespace {

struct CalibArgs {
  std::string target_path, images, output_path, report_path, format = "ros";
  bool fix_k3 = false, zero_tangent = false, fix_aspect_ratio = false, sector_based = false, quiet = false;
  int subpix_window = 11, subpix_iterations = 30, folds = 0;
  double subpix_epsilon = 1e-4;
};

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

void RunCalibAir(const CalibArgs& a, CommandContext* context) {
  std::string error;
  const auto target = ReadTargetFile(a.target_path, &error);
  if (!target) throw InputError(error);
  if (a.subpix_window < 1 || a.subpix_window > 100) throw InputError("--subpix-window: must be in [1, 100]");
  if (!(a.subpix_epsilon > 0.0) || a.subpix_iterations < 1)
    throw InputError("--subpix-eps / --subpix-iterations: must be positive");
  const std::vector<std::string> images = ListImages(a.images);
  if (images.empty()) throw InputError(a.images + ": no images (png, jpg, bmp, tif, pgm, ppm) found");
  DetectionOptions detection;
  detection.use_sector_based = a.sector_based;
  detection.subpix_half_window = a.subpix_window;
  detection.subpix_max_iterations = a.subpix_iterations;
  detection.subpix_epsilon = a.subpix_epsilon;
  std::vector<ViewDetection> detections;
  std::vector<CalibrationView> views;
  int width = 0, height = 0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (!a.quiet && ::isatty(STDERR_FILENO))
      *context->err << "\rcalib-air: detecting " << i + 1 << "/" << images.size() << std::flush;
    ViewDetection d = DetectTarget(images[i], *target, detection);
    if (!d.readable) throw InputError(images[i] + ": " + d.message);
    if (width == 0) {
      width = d.width_px;
      height = d.height_px;
    } else if (d.width_px != width || d.height_px != height) {
      throw InputError(images[i] + ": image is " + std::to_string(d.width_px) + " x " +
                       std::to_string(d.height_px) + ", the others " + std::to_string(width) + " x " +
                       std::to_string(height));
    }
    if (d.found) views.push_back({images[i], target->ObjectPoints(), d.corners_px});
    detections.push_back(std::move(d));
  }
  if (!a.quiet && ::isatty(STDERR_FILENO)) *context->err << "\n";
  if (views.empty())
    throw InputError(a.images + ": the target (" + std::to_string(target->cols) + " x " +
                     std::to_string(target->rows) + " inner corners) was found in none of " +
                     std::to_string(images.size()) + " images");
  if (views.size() < 3)
    throw InputError(a.images + ": the target was found in only " + std::to_string(views.size()) + " of " +
                     std::to_string(images.size()) + " images; calibration needs at least 3");
  CalibrationOptions options;
  options.fix_k3 = a.fix_k3;
  options.zero_tangent = a.zero_tangent;
  options.fix_aspect_ratio = a.fix_aspect_ratio;
  const CalibrationResult r = CalibrateCamera(views, width, height, options);
  if (!r.ok()) {
    *context->err << "dockbench: calibration failed: " << r.message << "\n";
    context->exit_code = 1;
    return;
  }
  std::optional<CrossValidation> cv;
  if (a.folds != 0) {
    cv = CrossValidateCalibration(views, width, height, options, a.folds);
    if (!cv->ok) throw InputError("--folds: " + cv->message);
  }
  CameraModel camera = r.camera;
  camera.name = "calib-air";
  const std::string yaml = a.format == "opencv" ? CameraToOpenCvYaml(camera) : CameraToRosYaml(camera);
  if (!a.report_path.empty()) {
    nlohmann::json j;
    j["target"] = a.target_path;
    j["images"] = images.size();
    j["views_used"] = views.size();
    j["rms_px"] = Num(r.rms_px);
    j["opencv_calibrateCamera_rms_px"] = Num(r.opencv_rms_px);
    j["iterations"] = r.iterations;
    j["termination"] = r.termination;
    j["flags"] = {{"fix_k3", a.fix_k3}, {"zero_tangent", a.zero_tangent}, {"fix_aspect_ratio", a.fix_aspect_ratio}};
    j["detection"] = {{"sector_based", a.sector_based}, {"subpix_window", a.subpix_window},
                      {"subpix_iterations", a.subpix_iterations}, {"subpix_epsilon", a.subpix_epsilon}};
    j["camera"] = {{"fx", camera.fx_px}, {"fy", camera.fy_px}, {"cx", camera.cx_px}, {"cy", camera.cy_px},
                   {"distortion", std::vector<double>(camera.distortion.begin(), camera.distortion.begin() + 5)}};
    const char* names[9] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};
    nlohmann::json sigma = nlohmann::json::object();
    for (std::size_t i = 0; i < r.parameter_sigma.size(); ++i) sigma[names[i]] = Num(r.parameter_sigma[i]);
    j["parameter_sigma"] = sigma;
    nlohmann::json per_view = nlohmann::json::array();
    std::size_t used = 0;
    for (const auto& d : detections) {
      nlohmann::json v = {{"image", d.image_path}, {"found", d.found}};
      if (d.found) v["rms_px"] = Num(r.per_view_rms_px[used++]);
      else v["message"] = d.message;
      per_view.push_back(v);
    }
    j["views"] = per_view;
    if (cv)
      j["cross_validation"] = {{"folds", cv->folds}, {"train_rms_px", cv->train_rms_px_all},
                               {"test_rms_px", cv->test_rms_px_all}, {"train_rms_px_per_fold", cv->train_rms_px},
                               {"test_rms_px_per_fold", cv->test_rms_px}};
    if (!WriteFileAtomically(a.report_path, j.dump(2) + "\n", &error)) throw InputError(error);
  }
  WriteOutput(a.output_path, yaml, context);
  if (a.output_path != "-" && !a.output_path.empty())
    *context->out << "calib-air: " << views.size() << " of " << images.size() << " views, RMS " << r.rms_px
                  << " px (OpenCV calibrateCamera " << r.opencv_rms_px << " px); fx " << camera.fx_px << ", fy "
                  << camera.fy_px << ", cx " << camera.cx_px << ", cy " << camera.cy_px << "; wrote "
                  << a.output_path << "\n";
  if (cv && a.output_path != "-" && !a.output_path.empty())
    *context->out << "calib-air: " << cv->folds << "-fold cross-validation: train RMS " << cv->train_rms_px_all
                  << " px, held-out RMS " << cv->test_rms_px_all << " px\n";
}

}  // namespace

void AddCalibCommand(CLI::App& app, CommandContext* context) {
  auto args = std::make_shared<CalibArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calib-air", "In-air intrinsic calibration from chessboard images (OpenCV start, Ceres refinement)");
  cmd->add_option("--target", args->target_path, "Target YAML (type: chessboard, inner_corners, square_mm)")
      ->required();
  cmd->add_option("--images", args->images, "Folder or glob of images")->required();
  cmd->add_option("-o,--output", args->output_path, "Camera file to write ('-' for stdout)")->required();
  cmd->add_option("--format", args->format, "ros (camera_info) or opencv (FileStorage)")
      ->check(CLI::IsMember({"ros", "opencv"}));
  cmd->add_option("--report", args->report_path, "JSON report: per-view RMS, parameter sigmas, settings");
  cmd->add_flag("--fix-k3", args->fix_k3, "Keep k3 at 0");
  cmd->add_flag("--zero-tangent", args->zero_tangent, "Keep p1 = p2 = 0");
  cmd->add_flag("--fix-aspect-ratio", args->fix_aspect_ratio, "fy = fx");
  cmd->add_flag("--sb", args->sector_based, "findChessboardCornersSB instead of the classic detector");
  cmd->add_option("--subpix-window", args->subpix_window, "cornerSubPix half window (11: a 23 x 23 window)");
  cmd->add_option("--subpix-iterations", args->subpix_iterations, "cornerSubPix iterations");
  cmd->add_option("--subpix-eps", args->subpix_epsilon, "cornerSubPix termination epsilon");
  cmd->add_option("--folds", args->folds, "k-fold cross-validation over views (k >= 2; 0: off)");
  cmd->add_flag("--quiet", args->quiet, "No progress display");
  cmd->callback([args, context]() { RunCalibAir(*args, context); });

  auto compare = std::make_shared<std::array<std::string, 2>>();
  auto step = std::make_shared<double>(20.0);
  CLI::App* cmp = app.add_subcommand(
      "calib-compare", "Difference in projection (px) between two calibrations over the image");
  cmp->add_option("first", (*compare)[0], "Camera file A")->required();
  cmp->add_option("second", (*compare)[1], "Camera file B")->required();
  cmp->add_option("--step", *step, "Grid spacing (px)")->check(CLI::PositiveNumber);
  cmp->callback([compare, step, context]() {
    std::string error;
    const auto a = ReadCameraFile((*compare)[0], &error);
    if (!a) throw InputError(error);
    const auto b = ReadCameraFile((*compare)[1], &error);
    if (!b) throw InputError(error);
    const ProjectionDifference d = CompareProjections(*a, *b, *step);
    if (d.compared == 0) throw InputError((*compare)[0] + " vs " + (*compare)[1] + ": " + d.message);
    nlohmann::json j = {{"first", (*compare)[0]},     {"second", (*compare)[1]},   {"grid_points", d.grid_points},
                        {"compared", d.compared},     {"mean_px", d.mean_px},      {"rms_px", d.rms_px},
                        {"max_px", d.max_px},         {"max_at_px", {d.max_at_u_px, d.max_at_v_px}}};
    *context->out << j.dump() << "\n";
  });
}

}  // namespace dockbench
