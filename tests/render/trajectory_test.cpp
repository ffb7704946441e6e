// The rendered docking approach over time (render/trajectory.h): its
// buffeting is the white acceleration it says, held near the line by its
// spring, drawn from its seed, and refused when out of range; its
// oscillation scales about the straight line.
#include "dockbench/render/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dockbench::render {
namespace {

// The camera in the station frame, as the trajectory draws it: position and
// R_station_cam.
struct CameraInStation {
  Eigen::Vector3d p_mm;
  Eigen::Matrix3d R_station_cam;
};

CameraInStation Camera(const TimedPose& pose) {
  const Rigid3d& c = pose.cam_from_station;
  return {-c.rotation.transpose() * c.translation, c.rotation.transpose()};
}

DockingTrajectory LongApproach() {
  DockingTrajectory d;
  d.from_m = 100.0;
  d.to_m = 0.4;
  d.speed_m_s = 0.5;  // 199 s, 5976 frames
  d.fps = 30.0;
  return d;
}

TEST(Trajectory, BuffetingIsTheWhiteAccelerationItSaysHeldNearTheLine) {
  DockingTrajectory d = LongApproach();
  const auto line = DockingApproach(d);
  d.buffeting_accel_m_s2 = 0.1;
  d.buffeting_angular_deg_s2 = 1.0;
  d.seed = 7;
  const auto buffeted = DockingApproach(d);
  ASSERT_EQ(buffeted.size(), line.size());
  // The offsets from the line: position (mm, station axes) and turn (rad,
  // camera axes).
  std::vector<Eigen::Vector3d> x, phi;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const CameraInStation a = Camera(line[k]), b = Camera(buffeted[k]);
    EXPECT_EQ(buffeted[k].time_s, line[k].time_s);
    x.push_back(b.p_mm - a.p_mm);
    phi.push_back(AngleAxisFromRotation(a.R_station_cam.transpose() * b.R_station_cam));
  }
  // A white acceleration of density q moves a second difference over T by
  // 2 q T^3 / 3 (the spring's pull over 1/30 s is a thousandth of that).
  const double T = 1.0 / d.fps;
  double xx = 0.0, pp = 0.0, x_sq = 0.0, p_sq = 0.0;
  int n = 0;
  for (std::size_t k = 1; k + 1 < x.size(); ++k, ++n) {
    xx += (x[k + 1] - 2.0 * x[k] + x[k - 1]).squaredNorm() / 3.0;
    pp += (phi[k + 1] - 2.0 * phi[k] + phi[k - 1]).squaredNorm() / 3.0;
    x_sq += x[k].squaredNorm() / 3.0;
    p_sq += phi[k].squaredNorm() / 3.0;
  }
  const double accel = std::sqrt(xx / n / (2.0 * T * T * T / 3.0)) / 1000.0;
  const double angular = std::sqrt(pp / n / (2.0 * T * T * T / 3.0)) * 180.0 / M_PI;
  std::printf("density %.4f m/s^2, %.4f deg/s^2; offsets %.1f mm, %.3f deg RMS\n", accel,
              angular, std::sqrt(x_sq / n), std::sqrt(p_sq / n) * 180.0 / M_PI);
  EXPECT_NEAR(accel, 0.1, 0.005);
  EXPECT_NEAR(angular, 1.0, 0.05);
  // The spring's steady state: sqrt(q / (4 zeta omega^3)), a 10 s period
  // and damping 0.7: 120 mm and 1.2 deg (about 90 correlation times per
  // axis over the run: a quarter either way).
  const double omega = 2.0 * M_PI / 10.0;
  const double spread = std::sqrt(1.0 / (4.0 * 0.7 * omega * omega * omega));
  EXPECT_NEAR(std::sqrt(x_sq / n), 100.0 * spread, 25.0 * spread);
  EXPECT_NEAR(std::sqrt(p_sq / n) * 180.0 / M_PI, spread, 0.25 * spread);
}

TEST(Trajectory, TheSameSeedDrawsTheSameBuffetingAndNoneIgnoresTheSeed) {
  DockingTrajectory d;
  d.seed = 3;
  const auto line = DockingApproach(d);
  d.seed = 4;
  const auto line_other_seed = DockingApproach(d);
  d.buffeting_accel_m_s2 = 0.05;
  const auto a = DockingApproach(d), b = DockingApproach(d);
  d.seed = 5;
  const auto c = DockingApproach(d);
  double line_diff = 0.0, same = 0.0, other = 0.0, from_line = 0.0;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const auto p = [](const TimedPose& t) { return Camera(t).p_mm; };
    line_diff = std::max(line_diff, (p(line[k]) - p(line_other_seed[k])).norm());
    same = std::max(same, (p(a[k]) - p(b[k])).norm());
    other = std::max(other, (p(a[k]) - p(c[k])).norm());
    from_line = std::max(from_line, (p(a[k]) - p(line[k])).norm());
  }
  EXPECT_EQ(line_diff, 0.0);
  EXPECT_EQ(same, 0.0);
  EXPECT_GT(other, 1.0);
  EXPECT_GT(from_line, 1.0);
}

TEST(Trajectory, BuffetingOutOfRangeIsRefusedWithItsField) {
  std::string error;
  EXPECT_TRUE(DockingTrajectory{}.Validate(&error)) << error;
  for (double bad : {-0.1, 1.5, std::nan(""), HUGE_VAL}) {
    DockingTrajectory d;
    d.buffeting_accel_m_s2 = bad;
    error.clear();
    EXPECT_FALSE(d.Validate(&error)) << bad;
    EXPECT_NE(error.find(std::isfinite(bad) ? "buffeting_accel_m_s2" : "finite"),
              std::string::npos)
        << error;
    d = DockingTrajectory{};
    d.buffeting_angular_deg_s2 = bad * 10.0;
    error.clear();
    EXPECT_FALSE(d.Validate(&error)) << bad;
    EXPECT_NE(error.find(std::isfinite(bad) ? "buffeting_angular_deg_s2" : "finite"),
              std::string::npos)
        << error;
  }
}

// The oscillation scaled: by 0 a straight line at a fixed attitude, by 2
// twice its deviation from that line.
TEST(Trajectory, TheOscillationScalesAboutTheStraightApproach) {
  DockingTrajectory d;
  d.from_m = 12.0;
  d.to_m = 0.5;
  auto scaled = [&](double scale) {
    DockingTrajectory s = d;
    s.ScaleOscillation(scale);
    return DockingApproach(s);
  };
  const auto line = scaled(0.0), once = scaled(1.0), twice = scaled(2.0);
  ASSERT_EQ(line.size(), once.size());
  double deviation = 0.0;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const CameraInStation l = Camera(line[k]), o = Camera(once[k]), t = Camera(twice[k]);
    EXPECT_NEAR(l.p_mm.x(), Camera(line[0]).p_mm.x(), 1e-9);
    EXPECT_NEAR(l.p_mm.y(), Camera(line[0]).p_mm.y(), 1e-9);
    EXPECT_NEAR((l.R_station_cam - Camera(line[0]).R_station_cam).norm(), 0.0, 1e-12);
    EXPECT_NEAR((t.p_mm - l.p_mm).norm(), 2.0 * (o.p_mm - l.p_mm).norm(), 1e-6) << k;
    deviation = std::max(deviation, (o.p_mm - l.p_mm).norm());
  }
  EXPECT_GT(deviation, 100.0);  // the sway's 150 mm
}

}  // namespace
}  // namespace dockbench::render
