// The pose job's option table (workflow/pose_request.h): the one list both
// front-ends build their flags and keywords from.
#include "dockbench/workflow/pose_request.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "dockbench/workflow/pose_pixels.h"
#include "option_table_check.h"

namespace dockbench::workflow {
namespace {

using Entry = OptionEntry<PoseOptions>;

const Entry& EntryOf(const std::string& flag) {
  for (const auto& e : PoseOptionTable())
    if (e.flag == flag) return e;
  ADD_FAILURE() << flag << " is not in the table";
  return PoseOptionTable().front();
}

TEST(PoseOptionTable, EachOptionHasOneFlagOneKeywordAHelpAndSetsItsField) {
  testing::ExpectEachEntrySetsItsFieldOnly(PoseOptionTable());
  for (const Entry& e : PoseOptionTable())
    EXPECT_NE(e.scope & (kLabelledPixels | kCameraFrames), 0u) << e.flag;
  // Every field of PoseOptions but `given` has its entry: 9 of labelled
  // pixels, 16 of camera frames, the attitude prior and the filter's 9 of both. A new
  // field without an entry fails here (and has neither a flag nor a keyword).
  EXPECT_EQ(PoseOptionTable().size(), 35u);
}

TEST(PoseOptionTable, ABadValueIsRefusedByTheFlagOrTheKeyword) {
  PoseOptions o;
  std::string error;
  EXPECT_FALSE(ApplyOption(EntryOf("--merge"), std::string("median"), false, &o, &error));
  EXPECT_EQ(error, "--merge: unknown merge 'median' (distance, kmeans, none)");
  EXPECT_FALSE(
      ApplyOption(EntryOf("--colour-key"), std::string("cyan"), true, &o, &error));
  EXPECT_EQ(
      error,
      "colour_key: unknown colour key 'cyan' (auto, off, layout, blue, green, red)");
  EXPECT_FALSE(
      ApplyOption(EntryOf("--solver"), std::string("opencv-magic"), true, &o, &error));
  EXPECT_EQ(error.rfind("solver: unknown solver 'opencv-magic' (dockbench, opencv-", 0),
            0u)
      << error;
  EXPECT_FALSE(
      ApplyOption(EntryOf("--roi"), std::vector<int>{1, 2, 3}, false, &o, &error));
  EXPECT_EQ(error, "--roi: expected 4 values, got 3");
  EXPECT_FALSE(ApplyOption(EntryOf("--attitude-prior"), std::vector<double>{1.0}, true,
                           &o, &error));
  EXPECT_EQ(error, "attitude_prior: expected PITCH_DEG,ROLL_DEG,SIGMA_DEG");
  EXPECT_TRUE(o.given.empty());
  EXPECT_FALSE(o.attitude_prior);
}

TEST(PoseOptionTable, AnOptionGivenToARunItDoesNotActInIsRefusedByName) {
  std::string error;
  PoseOptions o;
  o.given = {"--track", "--roi"};
  EXPECT_TRUE(o.Validate(kCameraFrames, false, &error)) << error;
  EXPECT_FALSE(o.Validate(kLabelledPixels, false, &error));
  EXPECT_EQ(error.rfind("--track, --roi: apply to camera frames", 0), 0u) << error;
  o = {};
  o.given = {"--loss"};
  EXPECT_FALSE(o.Validate(kCameraFrames, true, &error));
  EXPECT_EQ(error.rfind("loss: apply to --pixels only", 0), 0u) << error;
  o = {};
  o.solver = PoseSolver::kOpenCvIppe;
  o.given = {"--solver", "--no-refine", "--attitude-prior"};
  EXPECT_FALSE(o.Validate(kLabelledPixels, true, &error));
  EXPECT_EQ(error,
            "refine, attitude_prior: apply to the dockbench solver, not to solver "
            "opencv-ippe");
  o = {};
  o.opencv_refine_lm = true;
  EXPECT_FALSE(o.Validate(kLabelledPixels, false, &error));
  EXPECT_EQ(error, "--opencv-refine-lm: applies to an OpenCV --solver");
  o = {};
  o.given = {"--loss-scale"};
  EXPECT_FALSE(o.Validate(kLabelledPixels, false, &error));
  EXPECT_EQ(error, "--loss-scale: applies to a robust --loss (huber, cauchy)");
  o = {};
  o.layout_sigma_mm = 2e4;
  EXPECT_FALSE(o.Validate(kCameraFrames, false, &error));
  EXPECT_EQ(error, "--layout-sigma: must be in [0, 10000] mm");
  o = {};
  o.centroid_sigma_floor_px = -0.1;
  EXPECT_FALSE(o.Validate(kCameraFrames, false, &error));
  EXPECT_EQ(error, "--centroid-sigma-floor: must be in [0, 100) px");
  o.centroid_sigma_floor_px = std::nan("");
  EXPECT_FALSE(o.Validate(kCameraFrames, true, &error));
  EXPECT_EQ(error, "centroid_sigma_floor_px: must be in [0, 100) px");
  o = {};
  o.shot_noise = 1.5;
  EXPECT_FALSE(o.Validate(kCameraFrames, false, &error));
  EXPECT_EQ(error, "--shot-noise: must be in [0, 1] of full scale");
  o.shot_noise = std::nan("");
  EXPECT_FALSE(o.Validate(kCameraFrames, true, &error));
  EXPECT_EQ(error, "shot_noise: must be in [0, 1] of full scale");
}

TEST(PoseOptionTable, PixelPoseOptionsOfCarriesEachOptionToTheSolvers) {
  PoseOptions o;
  o.refine = false;
  o.flip = false;
  o.pixel_sigma_px = 0.7;
  o.consistency_gate = 2.5;
  o.loss = RobustLoss::kCauchy;
  o.loss_scale_px = 0.4;
  o.attitude_prior = AttitudePrior{1.0, 2.0, 5.0};
  o.axis_pair_ids = {3, 7};
  o.opencv_refine_lm = true;
  o.solver = PoseSolver::kOpenCvEpnp;
  const PixelPoseOptions p = PixelPoseOptionsOf(o);
  EXPECT_FALSE(p.estimator.refine);
  EXPECT_FALSE(p.estimator.add_planar_flip_candidates);
  EXPECT_EQ(p.estimator.pixel_sigma_px, 0.7);
  EXPECT_EQ(p.estimator.consistency_gate_sigmas, 2.5);
  EXPECT_EQ(p.estimator.refine_options.loss, RobustLoss::kCauchy);
  EXPECT_EQ(p.estimator.refine_options.loss_scale_px, 0.4);
  ASSERT_TRUE(p.estimator.refine_options.attitude_prior);
  EXPECT_EQ(p.estimator.refine_options.attitude_prior->roll_deg, 2.0);
  // The prior is weighed against the stated pixel noise.
  EXPECT_EQ(p.estimator.refine_options.prior_pixel_sigma_px, 0.7);
  EXPECT_EQ(p.axis_pair_ids, (std::vector<int>{3, 7}));
  EXPECT_TRUE(p.opencv_refine_lm);
  EXPECT_EQ(p.opencv_method, peer::OpenCvPnpMethod::kEpnp);
  EXPECT_FALSE(PixelPoseOptionsOf(PoseOptions{}).opencv_method);
}

}  // namespace
}  // namespace dockbench::workflow
