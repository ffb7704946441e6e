// The light matcher's stages one at a time (lights/src/match_stages.h and
// the assignment search, assignment_search.h), on exact projections of a
// ring: what each stage keeps, drops and decides.
#include "match_stages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "assignment_search.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/synthetic.h"
#include "fixtures.h"

namespace dockbench::lights::match_stages {
namespace {

using test_fixtures::FixtureCamera;

Blob BlobAt(const Eigen::Vector2d& px, double sigma = 0.05) {
  Blob b;
  b.centroid_px = px;
  b.centroid_sigma_px = sigma;
  b.area_px = 40;
  b.colour_bgr = Eigen::Vector3d(200.0, 200.0, 200.0);
  return b;
}

std::vector<Blob> RingBlobs(const CameraModel& camera, const Layout& layout,
                            const Rigid3d& cam_from_station) {
  std::vector<Blob> blobs;
  const auto pixels = ProjectPoints(camera, layout.Positions(), cam_from_station);
  EXPECT_TRUE(pixels);
  if (pixels)
    for (const auto& p : *pixels) blobs.push_back(BlobAt(p));
  return blobs;
}

LightAssignment Assignment(std::vector<int> blob_of_light, double y_mm, double score,
                           double roll_deg = 0.0) {
  LightAssignment a;
  a.blob_of_light = std::move(blob_of_light);
  for (int b : a.blob_of_light) a.matched += b >= 0;
  a.cam_from_station = MakeCamFromStation({0.0, 0.0, roll_deg}, {0.0, y_mm, 8000.0});
  a.score = score;
  return a;
}

TEST(MatchStages, UsableViewsNameEachBlobTheyDrop) {
  const CameraModel camera = FixtureCamera();
  MatchOptions o;
  o.max_blobs = 4;
  o.sigma_floor_px = 0.1;
  std::vector<Blob> blobs = {BlobAt({100.0, 200.0}, 0.01), BlobAt({640.0, 480.0}, 0.3),
                             BlobAt({std::nan(""), 3.0}),  BlobAt({-50.0, 10.0}),
                             BlobAt({700.0, 500.0}),       BlobAt({800.0, 500.0}),
                             BlobAt({900.0, 500.0})};
  const UsableViews u = MakeUsableViews(camera, blobs, o);
  ASSERT_EQ(u.views.size(), 4u);
  EXPECT_EQ(u.views[0].index, 0);
  EXPECT_EQ(u.views[3].index, 5);
  EXPECT_DOUBLE_EQ(u.views[0].sigma, 0.1);        // floored
  EXPECT_DOUBLE_EQ(u.views[0].gate_sigma, 0.25);  // the gate's floor
  EXPECT_DOUBLE_EQ(u.views[1].sigma, 0.3);
  // The fixture camera has no distortion: ideal pixels are the detected ones.
  EXPECT_LT((u.views[1].ideal - u.views[1].pixel).norm(), 1e-9);
  ASSERT_EQ(u.unusable.size(), 3u);
  EXPECT_EQ(u.unusable[0].blob, 2);
  EXPECT_EQ(u.unusable[0].reason, "non-finite centroid");
  EXPECT_EQ(u.unusable[1].reason, "outside the image");
  EXPECT_EQ(u.unusable[2].blob, 6);
  EXPECT_EQ(u.unusable[2].reason, "beyond the brightest max_blobs");
}

TEST(MatchStages, TheRingsSetIsFoundAmongClutter) {
  const CameraModel camera = FixtureCamera();
  const Layout layout = MakePaperStationLayout();
  std::vector<Blob> blobs =
      RingBlobs(camera, layout, MakeCamFromStation({10.0, -5.0, 20.0}, {100, 50, 6000}));
  for (const Eigen::Vector2d& p :
       {Eigen::Vector2d(50, 60), Eigen::Vector2d(1200, 900), Eigen::Vector2d(640, 470)})
    blobs.push_back(BlobAt(p));
  const UsableViews u = MakeUsableViews(camera, blobs, MatchOptions{});
  const RingSets sets = RingCandidateSets(u.views, 8, MatchOptions{});
  EXPECT_TRUE(sets.searched);
  ASSERT_FALSE(sets.sets.empty());
  EXPECT_EQ(sets.sets[0], (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));  // largest first
  for (std::size_t i = 1; i < sets.sets.size(); ++i)
    EXPECT_LE(sets.sets[i].size(), sets.sets[i - 1].size());
  // Four lights: every four blobs in convex position.
  const RingSets four = RingCandidateSets(
      std::vector<BlobView>(u.views.begin(), u.views.begin() + 5), 4, MatchOptions{});
  EXPECT_TRUE(four.searched);
  EXPECT_EQ(four.sets.size(), 5u);  // C(5, 4), all convex on an ellipse
  // Four blobs of the ring of eight, too few for an ellipse through five:
  // the convex sets of four are searched as a partial view.
  const RingSets partial = RingCandidateSets(
      std::vector<BlobView>(u.views.begin(), u.views.begin() + 4), 8, MatchOptions{});
  EXPECT_TRUE(partial.searched);
  EXPECT_EQ(partial.sets, (std::vector<std::vector<int>>{{0, 1, 2, 3}}));
}

TEST(MatchStages, TheLowerOfTwoImagesWinsAndTheUpperIsTheReflection) {
  // Two disjoint images of a 4-light station; the upper one (smaller y,
  // camera +y is down) scored better and comes first.
  const std::vector<LightAssignment> passing = {Assignment({0, 1, 2, 3}, -3000.0, 1.0),
                                                Assignment({4, 5, 6, 7}, 500.0, 2.0)};
  MatchOptions o;
  o.min_lights = 4;
  std::vector<bool> reflection(8, false);
  const LightAssignment best = ChooseLowerImage(passing, o, &reflection);
  EXPECT_EQ(best.blob_of_light, passing[1].blob_of_light);
  EXPECT_EQ(reflection,
            (std::vector<bool>{true, true, true, true, false, false, false, false}));
  o.prefer_lower_of_two_images = false;
  std::vector<bool> none(8, false);
  EXPECT_EQ(ChooseLowerImage(passing, o, &none).blob_of_light, passing[0].blob_of_light);
  EXPECT_EQ(none, std::vector<bool>(8, false));
}

TEST(MatchStages, AlternativesShareBlobsMatchAsManyAndScoreClose) {
  const LightAssignment best = Assignment({0, 1, 2, 3}, 0.0, 1.0);
  const std::vector<LightAssignment> passing = {
      best, Assignment({1, 2, 3, 0}, 0.0, 5.0),  // the ring turned: an alternative
      Assignment({2, 3, 0, 1}, 0.0, 20.0),       // too far behind (ambiguity_chi2 9)
      Assignment({4, 5, 6, 7}, 0.0, 1.5),        // other blobs: another image, not this
      Assignment({0, 1, 2, -1}, 0.0, 1.0)};      // fewer lights
  const auto alternatives = Alternatives(passing, best, MatchOptions{});
  ASSERT_EQ(alternatives.size(), 1u);
  EXPECT_EQ(alternatives[0].blob_of_light, passing[1].blob_of_light);
}

TEST(MatchStages, ContinuityPicksTheOneNearThePrediction) {
  MatchResult r;
  r.status = MatchStatus::kAmbiguous;
  r.method = "ring";
  r.best = Assignment({0, 1, 2, 3}, 0.0, 1.0, 0.0);
  r.alternatives = {Assignment({1, 2, 3, 0}, 0.0, 1.0, 90.0)};
  MatchResult near = r;
  ContinuityDecides(MakeCamFromStation({0.0, 0.0, 85.0}, {0, 0, 8000}), &near);
  EXPECT_EQ(near.status, MatchStatus::kOk);
  EXPECT_EQ(near.method, "ring+track");
  EXPECT_EQ(near.best.blob_of_light, r.alternatives[0].blob_of_light);
  EXPECT_TRUE(near.alternatives.empty());
  MatchResult between = r;  // 45 degrees from both: continuity cannot say
  ContinuityDecides(MakeCamFromStation({0.0, 0.0, 45.0}, {0, 0, 8000}), &between);
  EXPECT_EQ(between.status, MatchStatus::kAmbiguous);
  EXPECT_EQ(between.alternatives.size(), 1u);
}

TEST(MatchStages, TheFinalPoseHasItsMirrorRatioAndCovariance) {
  const CameraModel camera = FixtureCamera();
  const Layout layout = MakePaperStationLayout();
  const Rigid3d truth = MakeCamFromStation({10.0, -5.0, 20.0}, {100, 50, 6000});
  std::vector<Blob> blobs = RingBlobs(camera, layout, truth);
  blobs.push_back(BlobAt({50.0, 60.0}));  // not used
  const UsableViews u = MakeUsableViews(camera, blobs, MatchOptions{});
  MatchResult r;
  r.method = "ring";
  r.best.blob_of_light = {0, 1, 2, 3, 4, 5, 6, 7};
  r.best.matched = 8;
  r.best.cam_from_station = truth;
  const std::vector<bool> used =
      FinishPose(camera, layout, blobs, u.views, {},
                 std::vector<double>(layout.landmarks.size(), 1.0), 0.0, &r);
  EXPECT_EQ(used,
            (std::vector<bool>{true, true, true, true, true, true, true, true, false}));
  // Every centroid sigma is 0.05, floored at 0.02: their RMS.
  EXPECT_DOUBLE_EQ(r.pixel_sigma_px, 0.05);
  ASSERT_GE(r.estimate.candidates.size(), 1u);
  EXPECT_EQ(r.estimate.candidates[0].origin, "ring");
  EXPECT_LT(r.estimate.candidates[0].rms_px, 1e-6);  // exact pixels
  EXPECT_TRUE(r.estimate.covariance.valid) << r.estimate.covariance.message;
  if (r.estimate.candidates.size() > 1) {
    EXPECT_EQ(r.estimate.candidates[1].origin, "refined-flip");
    EXPECT_GT(r.estimate.second_to_best_cost_ratio, 1.0);
  }
}

TEST(MatchStages, CombinationsAndAngularOrder) {
  int count = 0;
  ForEachCombination(8, 3, [&](const std::vector<int>&) { return ++count > 0; });
  EXPECT_EQ(count, Binomial(8, 3));
  EXPECT_EQ(Binomial(8, 3), 56);
  std::vector<BlobView> views(4);
  views[0].ideal = {1.0, 0.0};   // angle 0
  views[1].ideal = {0.0, -1.0};  // -90
  views[2].ideal = {-1.0, 0.0};  // 180
  views[3].ideal = {0.0, 1.0};   // 90
  EXPECT_EQ(OrderByAngle(views, {0, 1, 2, 3}), (std::vector<int>{1, 0, 3, 2}));
  EXPECT_TRUE(ConvexPosition(views, {0, 1, 2, 3}));
  views[3].ideal = {0.0, 0.0};  // inside the triangle of the others
  EXPECT_FALSE(ConvexPosition(views, {0, 1, 2, 3}));
}

// The paper's ring of 8, its lights in angular order as LightMatcher finds
// them, and exact views of it from truth.
struct RingScene {
  CameraModel camera = FixtureCamera();
  Layout layout = MakePaperStationLayout();
  Rigid3d truth = MakeCamFromStation({10.0, -5.0, 20.0}, {100, 50, 6000});
  LayoutCues cues;
  std::vector<BlobView> views;
  MatchOptions options;
  RingScene() {
    for (int i = 0; i < static_cast<int>(layout.landmarks.size()); ++i)
      cues.ring.push_back(i);
    std::sort(cues.ring.begin(), cues.ring.end(), [&](int a, int b) {
      const Eigen::Vector3d& pa = layout.landmarks[a].position_in_station_mm;
      const Eigen::Vector3d& pb = layout.landmarks[b].position_in_station_mm;
      return std::atan2(pa.y(), pa.x()) < std::atan2(pb.y(), pb.x());
    });
    cues.colour_class.assign(layout.landmarks.size(), -1);
    views = MakeUsableViews(camera, RingBlobs(camera, layout, truth), options).views;
  }
  int ViewOfBlob(int blob) const {
    for (int v = 0; v < static_cast<int>(views.size()); ++v)
      if (views[v].index == blob) return v;
    return -1;
  }
  std::vector<LightViewPair> TruePairs() const {
    std::vector<LightViewPair> pairs;
    for (int l = 0; l < static_cast<int>(layout.landmarks.size()); ++l)
      pairs.push_back({l, ViewOfBlob(l)});
    return pairs;
  }
};

TEST(AssignmentSearch, TheTruePairsPassAndASwapFailsAsTheBestFailing) {
  const RingScene s;
  ASSERT_EQ(s.views.size(), 8u);
  AssignmentSearch search(s.camera, s.layout, s.options, s.cues, false, s.views);
  LightAssignment a;
  ASSERT_TRUE(
      search.Score(s.TruePairs(), s.truth, AssignmentSearch::ScoreMode::kRefine, &a));
  EXPECT_EQ(a.matched, 8);
  EXPECT_EQ(a.dof, 10);
  EXPECT_LT(a.chi2, 1e-3);  // exact pixels
  for (int l = 0; l < 8; ++l) EXPECT_EQ(a.blob_of_light[l], l);
  EXPECT_FALSE(search.best_failing());
  std::vector<LightViewPair> swapped = s.TruePairs();
  std::swap(swapped[0].second, swapped[1].second);  // neighbours
  LightAssignment b;
  EXPECT_FALSE(search.Score(swapped, s.truth, AssignmentSearch::ScoreMode::kRefine, &b));
  EXPECT_EQ(b.matched, 8);
  EXPECT_TRUE(search.LitSide(b.cam_from_station))
      << b.cam_from_station.translation.transpose();
  ASSERT_TRUE(search.best_failing());
  EXPECT_EQ(search.best_failing()->matched, 8);
  EXPECT_GT(search.best_failing()->chi2, 100.0);
}

TEST(AssignmentSearch, ReprojectionPairsEachLightWithItsOwnBlobAndNoneFarOff) {
  const RingScene s;
  AssignmentSearch search(s.camera, s.layout, s.options, s.cues, false, s.views);
  std::vector<LightViewPair> pairs = {{0, s.ViewOfBlob(0)}};
  search.AddByReprojection(s.truth, &pairs, 2.0);
  ASSERT_EQ(pairs.size(), 8u);
  for (const auto& [l, v] : pairs) EXPECT_EQ(s.views[v].index, l);
  Rigid3d off = s.truth;
  off.translation.x() += 500.0;  // about 60 px at 6 m
  std::vector<LightViewPair> none;
  search.AddByReprojection(off, &none, 2.0);
  EXPECT_TRUE(none.empty());
}

TEST(AssignmentSearch, AHypothesisIsKeptOnceAndTheBudgetTruncatesTheSearch) {
  RingScene s;
  s.options.max_hypotheses = 2;
  AssignmentSearch search(s.camera, s.layout, s.options, s.cues, false, s.views);
  const std::vector<int> lights = {0, 1, 2, 3};
  const std::vector<int> views = {s.ViewOfBlob(0), s.ViewOfBlob(1), s.ViewOfBlob(2),
                                  s.ViewOfBlob(3)};
  ASSERT_TRUE(search.Evaluate(lights, views));
  ASSERT_EQ(search.passing().size(), 1u);
  EXPECT_EQ(search.passing()[0].matched, 8);  // completed by reprojection
  ASSERT_TRUE(search.Evaluate(lights, views));
  EXPECT_EQ(search.passing().size(), 1u);  // the same assignment again
  EXPECT_FALSE(search.truncated());
  EXPECT_FALSE(search.Evaluate(lights, views));
  EXPECT_TRUE(search.truncated());
  EXPECT_EQ(search.hypotheses(), 2);
}

TEST(AssignmentSearch, TrackingFromANearPredictionFindsEveryLightAndAFarOneNothing) {
  const RingScene s;
  AssignmentSearch search(s.camera, s.layout, s.options, s.cues, false, s.views);
  Rigid3d near = s.truth;
  near.translation += Eigen::Vector3d(20.0, -10.0, 50.0);
  ASSERT_TRUE(search.Track(near));
  ASSERT_EQ(search.passing().size(), 1u);
  EXPECT_EQ(search.passing()[0].matched, 8);
  EXPECT_LT(
      (search.passing()[0].cam_from_station.translation - s.truth.translation).norm(),
      1.0);
  AssignmentSearch far_search(s.camera, s.layout, s.options, s.cues, false, s.views);
  Rigid3d far = s.truth;
  far.translation.x() += 2000.0;
  EXPECT_FALSE(far_search.Track(far));
  EXPECT_TRUE(far_search.passing().empty());
}

TEST(AssignmentSearch, TheRingSearchFindsTheEightRotationsOfASymmetricRing) {
  const RingScene s;
  AssignmentSearch search(s.camera, s.layout, s.options, s.cues, false, s.views);
  search.SearchRing(RingCandidateSets(s.views, 8, s.options));
  // Eight-fold symmetry: every rotation of the ring explains the image.
  EXPECT_EQ(search.passing().size(), 8u);
  for (const auto& a : search.passing()) EXPECT_EQ(a.matched, 8);
  EXPECT_FALSE(search.truncated());
  EXPECT_FALSE(search.SearchExhaustive());  // 8 lights: more than 7
}

// The search poses one hypothesis of each family related by a rotation of
// the layout onto itself and turns its poses for the others: with the
// rotations (the matcher finds the paper ring's seven) the search finds the
// same assignments, figures and poses as without, on noisy blobs (0.1 px)
// with a lamp and an attitude prior.
TEST(AssignmentSearch, HypothesesRelatedByARotationOfTheLayoutShareTheirPoses) {
  const RingScene s;
  MatchOptions options = s.options;
  options.attitude_prior = AttitudePrior{-5.0, 20.0, 15.0};
  std::string error;
  const auto matcher = LightMatcher::Create(s.camera, s.layout, options, &error);
  ASSERT_TRUE(matcher) << error;
  ASSERT_EQ(matcher->cues().rotations.size(), 7u);
  LayoutCues shared = s.cues;
  shared.rotations = matcher->cues().rotations;
  std::mt19937_64 rng(20261218);
  // Well inside the gate (sigma floor 0.25 px): at 0.3 px the eight lights'
  // chi-square sat at the gate and compilers' rounding decided.
  std::normal_distribution<double> noise(0.0, 0.1);
  std::vector<Blob> blobs = RingBlobs(s.camera, s.layout, s.truth);
  for (auto& b : blobs) b.centroid_px += Eigen::Vector2d(noise(rng), noise(rng));
  blobs.push_back(BlobAt(blobs[2].centroid_px + Eigen::Vector2d(60.0, 45.0)));  // a lamp
  const std::vector<BlobView> views = MakeUsableViews(s.camera, blobs, options).views;
  const RingSets sets = RingCandidateSets(views, 8, options);
  AssignmentSearch plain(s.camera, s.layout, options, s.cues, false, views);
  AssignmentSearch turned(s.camera, s.layout, options, shared, false, views);
  for (AssignmentSearch* search : {&plain, &turned}) {
    search->SearchRing(sets);
    search->PolishPassing();
  }
  EXPECT_EQ(plain.hypotheses(), turned.hypotheses());
  ASSERT_EQ(plain.passing().size(), 8u);
  ASSERT_EQ(turned.passing().size(), plain.passing().size());
  for (const auto& a : plain.passing()) {
    const LightAssignment* b = nullptr;
    for (const auto& c : turned.passing())
      if (c.blob_of_light == a.blob_of_light) b = &c;
    ASSERT_NE(b, nullptr);
    EXPECT_NEAR(b->chi2, a.chi2, 1e-6 * (1.0 + a.chi2));
    EXPECT_NEAR(b->score, a.score, 1e-6 * (1.0 + a.score));
    EXPECT_LT(
        RotationDistanceRad(a.cam_from_station.rotation, b->cam_from_station.rotation),
        1e-7);
    EXPECT_LT((a.cam_from_station.translation - b->cam_from_station.translation).norm(),
              1e-3);
  }
}

}  // namespace
}  // namespace dockbench::lights::match_stages
