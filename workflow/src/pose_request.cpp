#include "dockbench/workflow/pose_request.h"

#include <algorithm>
#include <cmath>

namespace dockbench::workflow {

const char* PoseSolverName(PoseSolver solver) {
  switch (solver) {
    case PoseSolver::kDockbench:
      return "dockbench";
    case PoseSolver::kOpenCvIterative:
      return "opencv-iterative";
    case PoseSolver::kOpenCvEpnp:
      return "opencv-epnp";
    case PoseSolver::kOpenCvSqpnp:
      return "opencv-sqpnp";
    case PoseSolver::kOpenCvIppe:
      return "opencv-ippe";
  }
  return "?";
}

std::optional<peer::OpenCvPnpMethod> OpenCvMethodOf(PoseSolver solver) {
  switch (solver) {
    case PoseSolver::kDockbench:
      return std::nullopt;
    case PoseSolver::kOpenCvIterative:
      return peer::OpenCvPnpMethod::kIterative;
    case PoseSolver::kOpenCvEpnp:
      return peer::OpenCvPnpMethod::kEpnp;
    case PoseSolver::kOpenCvSqpnp:
      return peer::OpenCvPnpMethod::kSqpnp;
    case PoseSolver::kOpenCvIppe:
      return peer::OpenCvPnpMethod::kIppe;
  }
  return std::nullopt;
}

const char* VideoFieldName(VideoField field) {
  switch (field) {
    case VideoField::kFrame:
      return "frame";
    case VideoField::kEven:
      return "even";
    case VideoField::kOdd:
      return "odd";
  }
  return "?";
}

namespace {

using Table = OptionTable<PoseOptions>;
constexpr OptionScope kBoth = kLabelledPixels | kCameraFrames;

// --attitude-prior: three numbers into an AttitudePrior.
OptionEntry<PoseOptions> AttitudePriorOption() {
  OptionEntry<PoseOptions> e;
  e.flag = "--attitude-prior";
  e.keyword = "attitude_prior";
  e.help = "Prior on the station's pitch and roll: PITCH_DEG,ROLL_DEG,SIGMA_DEG";
  e.kind = OptionKind::kReals;
  e.count = 3;
  e.scope = kBoth;
  e.set = [](PoseOptions& o, const OptionValue& v, std::string* why) {
    const auto* list = std::get_if<std::vector<double>>(&v);
    if (!list || list->size() != 3) {
      *why = "expected PITCH_DEG,ROLL_DEG,SIGMA_DEG";
      return false;
    }
    o.attitude_prior = AttitudePrior{(*list)[0], (*list)[1], (*list)[2]};
    return true;
  };
  e.get = [](const PoseOptions& o) {
    std::vector<double> v;
    if (o.attitude_prior)
      v = {o.attitude_prior->pitch_deg, o.attitude_prior->roll_deg,
           o.attitude_prior->sigma_deg};
    return OptionValue(v);
  };
  return e;
}

void AddLabelledPixelOptions(Table* t) {
  using O = PoseOptions;
  const OptionScope s = kLabelledPixels;
  t->push_back(ChoiceOption(
      "--solver", "solver",
      "dockbench, opencv-iterative, opencv-epnp, opencv-sqpnp, opencv-ippe", &O::solver,
      {PoseSolver::kDockbench, PoseSolver::kOpenCvIterative, PoseSolver::kOpenCvEpnp,
       PoseSolver::kOpenCvSqpnp, PoseSolver::kOpenCvIppe},
      PoseSolverName, s));
  t->push_back(SwitchOption("--opencv-refine-lm", "opencv_refine_lm",
                            "With an OpenCV solver: follow it with solvePnPRefineLM",
                            &O::opencv_refine_lm, true, s));
  t->push_back(SwitchOption("--no-refine", "refine",
                            "RPnP only, no least-squares refinement", &O::refine, false,
                            s));
  t->push_back(SwitchOption("--no-flip", "flip",
                            "Do not add the mirrored planar-ambiguity candidates",
                            &O::flip, false, s));
  t->push_back(ChoiceOption(
      "--loss", "loss", "Robust loss: none, huber, cauchy", &O::loss,
      {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}, RobustLossName, s));
  t->push_back(FieldOption("--loss-scale", "loss_scale_px", "Robust loss scale (px)",
                           &O::loss_scale_px, s));
  t->push_back(ListOption("--axis-pair", "axis_pair",
                          "Force RPnP's rotation-axis pair: two landmark ids",
                          &O::axis_pair_ids, 2, s));
  t->push_back(FieldOption(
      "--pixel-sigma", "pixel_sigma_px",
      "Pixel noise sigma for the covariance (px); 0 estimates it from residuals",
      &O::pixel_sigma_px, s));
  t->push_back(FieldOption(
      "--consistency-gate", "consistency_gate",
      "A fit whose chi-square (residuals over --pixel-sigma, or 2 px when none is given) "
      "exceeds the chi-square quantile at this many normal sigmas is 'inconsistent_fit', "
      "not 'ok' (3.09: 0.1 % of consistent fits; 0: off)",
      &O::consistency_gate, s));
}

void AddCameraFrameOptions(Table* t) {
  using O = PoseOptions;
  const OptionScope s = kCameraFrames;
  t->push_back(FieldOption(
      "--survey", "survey",
      "Station survey YAML (latitude, longitude, depth, heading): add the camera's "
      "navigation fix",
      &O::survey_path, s));
  t->push_back(
      SwitchOption("--track", "track",
                   "Seed each frame's correspondence with the previous frame's pose",
                   &O::track, true, s));
  t->push_back(SwitchOption(
      "--no-second-look", "second_look",
      "With a colour key: do not look again, where a frame's pose puts a light the "
      "detection missed, for its white core (docs/lights.md, the second look)",
      &O::second_look, false, s));
  t->push_back(FieldOption(
      "--max-unseen-per-seen", "max_unseen_per_seen",
      "A pose that puts more lights in clear view where the image has none than this "
      "fraction of the lights it matched is not the station: status unseen_lights, no "
      "pose (docs/lights.md, no station where there is none); negative: no such check",
      &O::max_unseen_per_seen, s));
  t->push_back(ListOption(
      "--max-ambiguous-spread", "max_ambiguous_spread",
      "FRACTION,DEG: an ambiguous pose whose alternatives put the station further apart "
      "than FRACTION of its range, or its axis more than DEG, is no pose to steer by: "
      "status undecided (docs/lights.md); a negative value turns that test off",
      &O::max_ambiguous_spread, 2, s));
  t->push_back(ListOption("--roi", "roi",
                          "Region of interest X,Y,WIDTH,HEIGHT (e.g. a detector's box)",
                          &O::roi, 4, s));
  t->push_back(ChoiceOption(
      "--channel", "channel", "auto, gray, blue, green, red, max, weights", &O::channel,
      {lights::ChannelMode::kAuto, lights::ChannelMode::kGray, lights::ChannelMode::kBlue,
       lights::ChannelMode::kGreen, lights::ChannelMode::kRed, lights::ChannelMode::kMax,
       lights::ChannelMode::kWeights},
      lights::ChannelModeName, s));
  t->push_back(ChoiceOption(
      "--colour-key", "colour_key",
      "Find lights by colour instead of the adaptive threshold: saturated light channel "
      "well above the weakest other (for LEDs beside white structure); auto (the "
      "layout's light colour when every light has one, the threshold where it finds "
      "none, or fewer than 4 lights of one pure colour (no white core) of which the "
      "threshold finds every one and more, or "
      "when a threshold option is given), off (the threshold), layout (the "
      "layout's colour, an error without one), blue, green, red",
      &O::colour_key,
      {lights::ColourKeyChoice::kAuto, lights::ColourKeyChoice::kOff,
       lights::ColourKeyChoice::kLayout, lights::ColourKeyChoice::kBlue,
       lights::ColourKeyChoice::kGreen, lights::ColourKeyChoice::kRed},
      lights::ColourKeyChoiceName, s));
  t->push_back(ChoiceOption(
      "--field", "field",
      "Interlaced video: detect and pose on one field (even or odd rows) with that "
      "field's camera (fy and cy halved); pixels in the output are field pixels",
      &O::field, {VideoField::kFrame, VideoField::kEven, VideoField::kOdd},
      VideoFieldName, s));
  t->push_back(FieldOption("--threshold-window", "threshold_window_px",
                           "Bradley-Roth window (px); 0: image size / 8",
                           &O::threshold_window_px, s));
  t->push_back(FieldOption("--threshold-percent", "threshold_percent",
                           "Bradley-Roth percentage", &O::threshold_percent, s));
  t->push_back(ChoiceOption(
      "--merge", "merge", "Blob merging: distance, kmeans (the paper's), none", &O::merge,
      {lights::MergeMethod::kDistance, lights::MergeMethod::kKMeans,
       lights::MergeMethod::kNone},
      lights::MergeMethodName, s));
  t->push_back(
      FieldOption("--centroid-sigma", "centroid_sigma_px",
                  "Centroid sigma for the covariance (px); 0: each blob's own estimate",
                  &O::centroid_sigma_px, s));
  t->push_back(OverrideOption(
      "--centroid-sigma-floor", "centroid_sigma_floor_px",
      "Each blob's centroid sigma is at least this (px), in the pose and --filter alike: "
      "what its noise model leaves out of a real camera's centres (interlacing, "
      "compression, a core's asymmetry; 0.5 on the pool footage, docs/lights.md). "
      "Without it the pose floors at 0.02 px and --filter at 0.25",
      &O::centroid_sigma_floor_px, s));
  t->push_back(FieldOption(
      "--shot-noise", "shot_noise",
      "The camera's shot noise: a pixel's noise sigma at full scale, as a fraction of "
      "full scale (its variance grows with the pixel's level); the centroid sigmas add "
      "it to the background's noise, which alone states a bright light's flanks too "
      "quiet (docs/lights.md). 0: the background's noise only",
      &O::shot_noise, s));
  t->push_back(FieldOption(
      "--layout-sigma", "layout_sigma_mm",
      "How well the layout is known (mm, 1-sigma per light): widens the correspondence "
      "gate by its pixel equivalent at each light's depth, and the pose's covariance "
      "(and --filter's) states the error it leaves (docs/pose.md); 0: exact",
      &O::layout_sigma_mm, s));
}

void AddFilterOptions(Table* t) {
  using O = PoseOptions;
  t->push_back(SwitchOption(
      "--filter", "filter",
      "Track the station over the frames with a Kalman filter on the lights' pixels "
      "(docs/tracking.md): per frame a filtered pose, velocity, covariance, NIS and "
      "status; times from --fps, a video's rate or a pixels file's time_s",
      &O::filter, true, kBoth));
  t->push_back(
      FieldOption("--fps", "fps",
                  "With --filter: the frames' rate, frame k at k / fps seconds "
                  "(a video's frame number / fps; default: the video's own rate, "
                  "a pixels file's time_s column)",
                  &O::fps, kBoth));
  t->push_back(FieldOption(
      "--accel-noise", "accel_noise_m_s2",
      "With --filter: the motion model's white acceleration (m/s^2: the velocity's "
      "sigma one second of it adds)",
      &O::accel_noise_m_s2, kBoth));
  t->push_back(FieldOption("--angular-accel-noise", "angular_accel_noise_deg_s2",
                           "With --filter: the same for the turn rates (deg/s^2)",
                           &O::angular_accel_noise_deg_s2, kBoth));
  t->push_back(ChoiceOption(
      "--motion-model", "motion_model",
      "With --filter: constant-velocity (the rates change by white acceleration only), "
      "singer (the accelerations are states too, returning to zero over "
      "--manoeuvre-time: for a vehicle swaying, heaving and turning over seconds; "
      "docs/tracking.md)",
      &O::motion_model,
      {track::MotionModel::kConstantVelocity, track::MotionModel::kSinger},
      track::MotionModelName, kBoth));
  t->push_back(FieldOption("--manoeuvre-accel", "manoeuvre_accel_m_s2",
                           "With --motion-model singer: the accelerations' RMS (m/s^2)",
                           &O::manoeuvre_accel_m_s2, kBoth));
  t->push_back(
      FieldOption("--manoeuvre-angular-accel", "manoeuvre_angular_accel_deg_s2",
                  "With --motion-model singer: the angular accelerations' RMS (deg/s^2)",
                  &O::manoeuvre_angular_accel_deg_s2, kBoth));
  t->push_back(FieldOption(
      "--manoeuvre-time", "manoeuvre_time_s",
      "With --motion-model singer: the accelerations' correlation time (s; about a "
      "sixth of the oscillation's period)",
      &O::manoeuvre_time_s, kBoth));
  t->push_back(
      FieldOption("--max-coast", "max_coast_s",
                  "With --filter: seconds without a light before the track is lost",
                  &O::max_coast_s, kBoth));
}

Table MakeTable() {
  Table t;
  AddCameraFrameOptions(&t);
  AddLabelledPixelOptions(&t);
  t.push_back(AttitudePriorOption());
  AddFilterOptions(&t);
  return t;
}

}  // namespace

const OptionTable<PoseOptions>& PoseOptionTable() {
  static const Table table = MakeTable();
  return table;
}

bool PoseOptions::Validate(PoseScope run, bool by_keyword, std::string* error) const {
  const Table& table = PoseOptionTable();
  auto given_of = [&](auto select) {
    return GivenOptionNames(table, given, by_keyword, select);
  };
  const std::string other =
      given_of([&](const OptionEntry<PoseOptions>& e) { return (e.scope & run) == 0; });
  if (!other.empty()) {
    *error = other + (run == kLabelledPixels
                          ? ": apply to camera frames (--image, --images, --video), not "
                            "to --pixels"
                          : ": apply to --pixels only; with camera frames the lights "
                            "pipeline solves (its pixel sigma is --centroid-sigma)");
    return false;
  }
  const auto flag = [&](const char* f) { return OptionName(table, f, by_keyword); };
  if (run == kLabelledPixels) {
    if (solver != PoseSolver::kDockbench) {
      const std::set<std::string> dockbench_only = {
          "--no-refine",   "--no-flip",          "--loss",      "--loss-scale",
          "--pixel-sigma", "--consistency-gate", "--axis-pair", "--attitude-prior"};
      const std::string refused = given_of([&](const OptionEntry<PoseOptions>& e) {
        return dockbench_only.count(e.flag) > 0;
      });
      if (!refused.empty()) {
        *error = refused + ": apply to the dockbench solver, not to " + flag("--solver") +
                 " " + PoseSolverName(solver);
        return false;
      }
    } else if (opencv_refine_lm) {
      *error = flag("--opencv-refine-lm") + ": applies to an OpenCV " + flag("--solver");
      return false;
    }
    if (given.count("--loss-scale") && loss == RobustLoss::kNone) {
      *error = flag("--loss-scale") + ": applies to a robust " + flag("--loss") +
               " (huber, cauchy)";
      return false;
    }
  }
  const std::string filter_only = given_of([&](const OptionEntry<PoseOptions>& e) {
    return e.flag == "--fps" || e.flag == "--accel-noise" ||
           e.flag == "--angular-accel-noise" || e.flag == "--max-coast" ||
           e.flag == "--motion-model" || e.flag.rfind("--manoeuvre-", 0) == 0;
  });
  if (!filter && !filter_only.empty()) {
    *error = filter_only + ": apply with " + flag("--filter");
    return false;
  }

  if (filter && run == kLabelledPixels && !(pixel_sigma_px > 0.0)) {
    *error = flag("--filter") + " on labelled pixels needs " + flag("--pixel-sigma") +
             " (the pixels' noise, px): the filter weighs each pixel by it";
    return false;
  }
  // Without --fps the frames' own times (a video's rate, a pixels file's
  // time_s): whether they have them is the run's to say (pose_filter.h).
  if (given.count("--fps") && !(fps > 0.0 && fps <= 1e6)) {
    *error = flag("--fps") + ": must be in (0, 1e6] frames a second";
    return false;
  }
  if (!(layout_sigma_mm >= 0.0 && layout_sigma_mm <= 1e4)) {
    *error = flag("--layout-sigma") + ": must be in [0, 10000] mm";
    return false;
  }
  if (!(centroid_sigma_floor_px >= 0.0 && centroid_sigma_floor_px < 100.0)) {
    *error = flag("--centroid-sigma-floor") + ": must be in [0, 100) px";
    return false;
  }
  if (!(shot_noise >= 0.0 && shot_noise <= 1.0)) {
    *error = flag("--shot-noise") + ": must be in [0, 1] of full scale";
    return false;
  }
  return true;
}

bool PoseRequest::Validate(std::string* error) const {
  if (source_path.empty()) {
    *error = "give exactly one of --pixels, --image, --images, --video";
    return false;
  }
  if (frame_stride < 1) {
    *error = "--frame-stride: must be >= 1";
    return false;
  }
  return options.Validate(scope(), false, error);
}

}  // namespace dockbench::workflow
