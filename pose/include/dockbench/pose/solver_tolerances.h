#pragma once
// The stopping tolerances of every least-squares solve in dockbench, named
// once with the reason for each value. All of them sit far below what pixel
// noise resolves: they only decide when the iterations stop chasing rounding,
// never what the answer is, so a solve that reaches its iteration cap is the
// sign of a problem, not of a tolerance set too fine.
//
// Ceres's function tolerance is a relative cost change, its parameter
// tolerance a step relative to the parameters, its gradient tolerance
// relative to the first gradient. TinySolver's function tolerance is an
// absolute cost change (px^2) and its gradient tolerance an absolute maximum.

namespace dockbench {

struct SolverTolerances {
  double function = 0.0;
  double gradient = 0.0;
  double parameter = 0.0;
};

// Pose refinement without a robust loss (ceres::TinySolver, absolute): 1e-12
// px^2 of cost change and a relative step of 1e-10 stop within a few
// iterations of the minimum at any range the envelope reaches.
inline constexpr SolverTolerances kPoseRefineTinySolverTolerances{1e-12, 1e-12, 1e-10};

// Screening a correspondence hypothesis (RefineOptions: the light matcher's
// search poses up to thousands per frame): a pass stops at a cost change of
// 1e-3 of its starting cost, after 20 iterations, and there are at most two
// passes. A screened pose only has to be near enough to its minimum for the
// assignment gate to decide; whatever passes is refined again with the full
// tolerances. On the pool footage (300 frames searched without a prediction
// and the ten clips tracked, docs/lights.md) every status, identity,
// alternative, hypothesis count and chi-square is the same with 1e-3 as with
// the 1e-6 used until 2026-12-21 (and as with the full tolerances before
// that), the poses the same to 2e-4 mm; the whole frame costs 8 % fewer
// instructions than at 1e-6. (1e-2 still changed nothing there and saved 3.5 %
// more; not taken, as a pass stopped at 1 % of a start far from its minimum
// can leave a right assignment's cost above the gate.)
struct ScreeningTolerances {
  double relative_cost = 0.0;
  int max_iterations = 0;
  int max_passes = 0;
};
inline constexpr ScreeningTolerances kHypothesisScreening{1e-3, 20, 2};

// Pose refinement with a robust loss (ceres::Solver, relative): one pose of
// six parameters, so a tight relative stop costs only an iteration or two.
inline constexpr SolverTolerances kPoseRefineTolerances{1e-14, 1e-14, 1e-12};

// Intrinsic calibration (pinhole intrinsics and distortion, and the in-water
// pinhole fitted to a port's prediction): the report sets the RMS beside
// OpenCV's calibrateCamera on the same corners to six digits, so the minimum
// must be reached to well below that; tens of views make the extra
// iterations cheap.
inline constexpr SolverTolerances kCalibrationTolerances{1e-15, 1e-15, 1e-14};

// Refractive port calibration (flat and dome): every view's pose and a few
// port parameters, each evaluation a ray trace, so one decade looser than
// the calibration.
inline constexpr SolverTolerances kRefractiveTolerances{1e-14, 1e-14, 1e-12};

// Layout fit (bundle adjustment of hundreds of poses and the lights): a
// relative cost change of 1e-12 is far below what the pixels resolve, and
// the larger problem makes each further decade cost whole seconds.
inline constexpr SolverTolerances kLayoutFitTolerances{1e-12, 1e-12, 1e-12};

// Sets the three tolerances on a ceres::Solver::Options or on a TinySolver's
// options (both name them the same way).
template <typename SolverOptions>
void ApplyTolerances(const SolverTolerances& t, SolverOptions* options) {
  options->function_tolerance = t.function;
  options->gradient_tolerance = t.gradient;
  options->parameter_tolerance = t.parameter;
}

}  // namespace dockbench
