// The pose job's option table (workflow/pose_request.h): the one list both
// front-ends build their flags and keywords from.
#include "dockbench/workflow/pose_request.h"

#include <gtest/gtest.h>

#include <cctype>
#include <set>

#include "dockbench/workflow/pose_pixels.h"

namespace dockbench::workflow {
namespace {

using Entry = OptionEntry<PoseOptions>;

const Entry& EntryOf(const std::string& flag) {
  for (const auto& e : PoseOptionTable())
    if (e.flag == flag) return e;
  ADD_FAILURE() << flag << " is not in the table";
  return PoseOptionTable().front();
}

// A value of the entry's kind other than its default.
OptionValue OtherValue(const Entry& e) {
  const OptionValue current = e.get(PoseOptions{});
  switch (e.kind) {
    case OptionKind::kSwitch:
      return e.switch_sets;
    case OptionKind::kInt:
      return std::get<int>(current) + 7;
    case OptionKind::kReal:
      return std::get<double>(current) + 1.25;
    case OptionKind::kText:
      return std::string("other.yaml");
    case OptionKind::kChoice:
      for (const auto& c : e.choices)
        if (c != std::get<std::string>(current)) return c;
      break;
    case OptionKind::kInts: {
      std::vector<int> v;
      for (int i = 0; i < e.count; ++i) v.push_back(10 * (i + 1));
      return v;
    }
    case OptionKind::kReals: {
      std::vector<double> v;
      for (int i = 0; i < e.count; ++i) v.push_back(1.5 * (i + 1));
      return v;
    }
  }
  return current;
}

bool IsKeyword(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!(std::islower(static_cast<unsigned char>(c)) ||
          std::isdigit(static_cast<unsigned char>(c)) || c == '_'))
      return false;
  return true;
}

TEST(PoseOptionTable, EachOptionHasOneFlagOneKeywordAHelpAndSetsItsField) {
  std::set<std::string> flags, keywords;
  for (const Entry& e : PoseOptionTable()) {
    EXPECT_EQ(e.flag.rfind("--", 0), 0u) << e.flag;
    EXPECT_TRUE(IsKeyword(e.keyword)) << e.keyword;
    EXPECT_FALSE(e.help.empty()) << e.flag;
    EXPECT_NE(e.scope & (kLabelledPixels | kCameraFrames), 0u) << e.flag;
    EXPECT_TRUE(flags.insert(e.flag).second) << "two entries of " << e.flag;
    EXPECT_TRUE(keywords.insert(e.keyword).second) << "two entries of " << e.keyword;
    if (e.kind == OptionKind::kChoice) {
      EXPECT_GE(e.choices.size(), 2u) << e.flag;
    }
    // Setting a value other than the default reaches the field and is
    // recorded as given; nothing else changes.
    PoseOptions o;
    std::string error;
    const OptionValue other = OtherValue(e);
    ASSERT_TRUE(ApplyOption(e, other, false, &o, &error)) << e.flag << ": " << error;
    EXPECT_EQ(e.get(o), other) << e.flag;
    EXPECT_NE(e.get(o), e.get(PoseOptions{})) << e.flag;
    EXPECT_EQ(o.given, std::set<std::string>{e.flag});
    for (const Entry& rest : PoseOptionTable()) {
      if (rest.flag == e.flag) continue;
      EXPECT_EQ(rest.get(o), rest.get(PoseOptions{})) << rest.flag;
    }
  }
  // Every field of PoseOptions but `given` has its entry: 9 of labelled
  // pixels, 13 of camera frames, the attitude prior of both. A new field
  // without an entry fails here (and has neither a flag nor a keyword).
  EXPECT_EQ(PoseOptionTable().size(), 23u);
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
