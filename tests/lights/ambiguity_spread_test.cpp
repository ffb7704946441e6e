// An ambiguous result is a pose to steer by only when its alternatives agree
// on where the station is and which way its axis points
// (lights/ambiguity_spread.h).
#include "dockbench/lights/ambiguity_spread.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "dockbench/lights/frame.h"
#include "fixtures.h"

namespace dockbench::lights {
namespace {

Layout Ring() {
  Layout layout;
  for (int i = 0; i < 8; ++i) {
    const double a = i * M_PI / 4.0;
    Landmark l;
    l.id = i + 1;
    l.position_in_station_mm = {600.0 * std::cos(a), 600.0 * std::sin(a), 0.0};
    layout.landmarks.push_back(l);
  }
  return layout;
}

MatchResult AmbiguousAt(const Rigid3d& best, const Rigid3d& alternative) {
  MatchResult m;
  m.status = MatchStatus::kAmbiguous;
  m.best.cam_from_station = best;
  LightAssignment a;
  a.cam_from_station = alternative;
  m.alternatives.push_back(a);
  return m;
}

Rigid3d Pose(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& t_mm) {
  Rigid3d p;
  p.rotation = rotation;
  p.translation = t_mm;
  return p;
}

TEST(AmbiguitySpread, ARelabelingOfTheRingKeepsItsPoseAndAPlaceMetresAwayDoesNot) {
  const Layout ring = Ring();
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1.0, 0.2, 0.0).normalized())
          .toRotationMatrix();
  const Rigid3d best = Pose(tilt, {200.0, -100.0, 4000.0});
  // The same station turned 45 deg about its own axis: the same place and axis.
  const Rigid3d relabeled = Pose(
      tilt * Eigen::AngleAxisd(M_PI / 4.0, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
      best.translation);
  MatchResult m = AmbiguousAt(best, relabeled);
  const AlternativesSpread same = SpreadOfAlternatives(ring, m);
  EXPECT_LT(same.offset_mm, 1e-9);
  EXPECT_LT(same.axis_deg, 1e-6);
  RefuseUndecided(ring, 0.10, 10.0, &m);
  EXPECT_EQ(m.status, MatchStatus::kAmbiguous);
  EXPECT_TRUE(m.has_pose());

  // 600 mm to the side at 4 m (15 % of the range), axis 5 deg off.
  const Rigid3d aside =
      Pose(tilt * Eigen::AngleAxisd(5.0 * M_PI / 180.0, Eigen::Vector3d::UnitX())
                      .toRotationMatrix(),
           best.translation + Eigen::Vector3d(600.0, 0.0, 0.0));
  m = AmbiguousAt(best, aside);
  const AlternativesSpread apart = SpreadOfAlternatives(ring, m);
  EXPECT_NEAR(apart.offset_mm, 600.0, 1e-6);
  EXPECT_NEAR(apart.offset_fraction, 600.0 / best.translation.norm(), 1e-9);
  EXPECT_NEAR(apart.axis_deg, 5.0, 1e-6);
  MatchResult refused = m;
  RefuseUndecided(ring, 0.10, 10.0, &refused);
  EXPECT_EQ(refused.status, MatchStatus::kUndecided);
  EXPECT_FALSE(refused.has_pose());
  EXPECT_NE(refused.message.find("600 mm"), std::string::npos) << refused.message;
  EXPECT_EQ(refused.alternatives.size(), 1u);
  // Each test on its own: the offset off keeps it, the axis alone at 4 deg
  // refuses it.
  MatchResult kept = m;
  RefuseUndecided(ring, -1.0, 10.0, &kept);
  EXPECT_EQ(kept.status, MatchStatus::kAmbiguous);
  MatchResult by_axis = m;
  RefuseUndecided(ring, -1.0, 4.0, &by_axis);
  EXPECT_EQ(by_axis.status, MatchStatus::kUndecided);
  // An unambiguous result is left alone whatever the limits.
  MatchResult ok = m;
  ok.status = MatchStatus::kOk;
  RefuseUndecided(ring, 0.0, 0.0, &ok);
  EXPECT_EQ(ok.status, MatchStatus::kOk);
}

// A NaN limit would turn its test off without a word: the pipeline refuses
// it by name; a negative one is the documented "off".
TEST(AmbiguitySpread, ANonFiniteLimitIsRefusedByName) {
  const CameraModel camera = test_fixtures::FixtureCamera();
  const Layout layout = test_fixtures::FixtureLayout("paper_ring8");
  std::string error;
  FramePipelineOptions o;
  o.max_ambiguous_axis_deg = -1.0;
  EXPECT_TRUE(FramePipeline::Create(camera, layout, o, &error)) << error;
  o.max_ambiguous_offset = std::nan("");
  EXPECT_FALSE(FramePipeline::Create(camera, layout, o, &error));
  EXPECT_EQ(error, "max_ambiguous_offset: must be finite (negative turns it off)");
  o = {};
  o.max_unseen_per_seen = HUGE_VAL;
  EXPECT_FALSE(FramePipeline::Create(camera, layout, o, &error));
  EXPECT_EQ(error.rfind("max_unseen_per_seen:", 0), 0u) << error;
}

}  // namespace
}  // namespace dockbench::lights
