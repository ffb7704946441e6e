#include "dockbench/groundtest/metrics.h"

#include <gtest/gtest.h>

#include "dockbench/pose/euler.h"
#include "dockbench/pose/rigid3.h"

namespace dockbench::groundtest {
namespace {

// Ground truth and the paper's mean estimates (../shared/docs/system.md):
// yaw, pitch, roll (deg), x, y, z (mm).
const double kTruth[8][6] = {{0.0, 4.5, -0.8, 99.2, -73.6, 3686.5},
                             {6.8, -9.2, -1.3, 98.1, 839.8, 3598.1},
                             {2.7, 12.2, -1.2, 435.8, -1036.2, 3553.8},
                             {18.9, -0.4, -2.3, -1212.8, -167.8, 3453.7},
                             {-37.0, 1.9, -2.9, 515.5, -422.3, 4098.4},
                             {-28.3, 2.5, -1.2, -393.6, -374.2, 3307.9},
                             {-12.0, 2.6, -1.9, -1296.5, -327.8, 3102.0},
                             {10.4, 22.8, -3.0, -59.8, -966.9, 3728.8}};

const double kPaper[3][8][6] = {{{1.231, 2.809, -1.273, 100.366, -71.517,
                                  3687.955},  // case a's printed x 10.366 read as 100.366
                                 {2.115, -11.302, -2.142, 96.559, 837.126, 3590.579},
                                 {-3.714, 16.827, -1.915, 433.207, -1029.845, 3538.244},
                                 {22.741, 3.573, -2.042, -1213.576, -168.660, 3460.211},
                                 {-35.471, 2.576, -2.571, 513.549, -427.395, 4088.068},
                                 {-27.256, 3.573, -1.363, -394.989, -374.406, 3304.232},
                                 {-11.813, 3.991, -2.317, -1284.283, -323.670, 3073.298},
                                 {4.375, 25.979, -3.420, -62.959, -972.440, 3745.472}},
                                {{0.960, 1.932, -1.258, 99.916, -72.216, 3679.886},
                                 {1.196, -11.911, -2.135, 95.318, 834.394, 3598.303},
                                 {-4.509, 16.277, -1.841, 431.473, -1028.301, 3531.964},
                                 {22.503, 3.067, -2.237, -1211.537, -168.734, 3453.575},
                                 {-33.238, 2.563, -2.624, 518.459, -430.459, 4115.437},
                                 {-26.977, 3.472, -1.328, -395.335, -375.174, 3309.443},
                                 {-11.366, 4.033, -2.326, -1285.865, -324.082, 3078.568},
                                 {4.274, 23.945, -3.508, -63.164, -973.179, 3741.764}},
                                {{0.293, 2.069, -1.244, 98.862, -71.717, 3666.954},
                                 {1.127, -12.314, -2.128, 95.288, 832.257, 3572.824},
                                 {-4.443, 16.198, -1.898, 430.364, -1024.642, 3518.536},
                                 {22.265, 3.050, -2.183, -1206.448, -167.966, 3438.054},
                                 {-29.508, 3.374, -2.817, 522.176, -430.230, 4120.387},
                                 {-25.288, 3.615, -1.402, -396.326, -377.715, 3329.823},
                                 {-10.421, 4.006, -2.331, -1290.430, -325.703, 3090.632},
                                 {3.078, 22.672, -3.665, -63.927, -971.425, 3730.413}}};

std::vector<Vector6d> Rows(const double (*rows)[6]) {
  std::vector<Vector6d> out;
  for (int i = 0; i < 8; ++i) out.push_back(Eigen::Map<const Vector6d>(rows[i]));
  return out;
}

TEST(PaperMetric, ReproducesThePapersFigures) {
  const auto truth = Rows(kTruth);
  const PaperMetric s0 = ComputePaperMetric(truth, Rows(kPaper[0]));
  const PaperMetric s3 = ComputePaperMetric(truth, Rows(kPaper[1]));
  const PaperMetric s5 = ComputePaperMetric(truth, Rows(kPaper[2]));
  EXPECT_NEAR(s0.orientation_deg, 1.970, 5e-4);
  EXPECT_NEAR(s0.position_mm, 5.923, 5e-4);
  EXPECT_NEAR(s3.orientation_deg, 2.066, 5e-4);
  EXPECT_NEAR(s3.position_mm, 6.095, 5e-4);
  EXPECT_NEAR(s5.orientation_deg, 2.353, 5e-4);
  EXPECT_NEAR(s5.position_mm, 9.432, 5e-4);
  // As printed, case (a)'s x of 10.366 gives 9.576 mm: the typo system.md names.
  auto printed = Rows(kPaper[0]);
  printed[0][3] = 10.366;
  EXPECT_NEAR(ComputePaperMetric(truth, printed).position_mm, 9.576, 5e-4);
}

TEST(PaperMetric, WrapsAnglesAt180) {
  Vector6d t, m;
  t << 179, 0, -179, 0, 0, 1000;
  m << -179, 0, 179, 0, 0, 1000;
  EXPECT_NEAR(ComputePaperMetric({t}, {m}).orientation_deg, 4.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(AngleDifferenceDeg(-179, 179), 2.0);
  EXPECT_DOUBLE_EQ(AngleDifferenceDeg(180, -180), 0.0);
}

TEST(Summarize, NearestRankPercentiles) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(101 - i);
  const Distribution d = Summarize(v);
  EXPECT_EQ(d.count, 100);
  EXPECT_DOUBLE_EQ(d.median, 50);
  EXPECT_DOUBLE_EQ(d.p95, 95);
  EXPECT_DOUBLE_EQ(d.max, 100);
  EXPECT_DOUBLE_EQ(d.mean, 50.5);
  EXPECT_TRUE(std::isnan(Summarize({}).median));
}

TEST(Boresight, RecoversAConstantMisalignment) {
  const Eigen::Matrix3d B = RotationFromYawPitchRoll({1.5, -0.7, 0.3});
  std::vector<Eigen::Matrix3d> truth, est;
  for (int i = 0; i < 8; ++i) {
    truth.push_back(RotationFromYawPitchRoll({kTruth[i][0], kTruth[i][1], kTruth[i][2]}));
    est.push_back(B * truth.back());
  }
  const Boresight b = EstimateBoresight(truth, est);
  ASSERT_TRUE(b.valid);
  EXPECT_LT(RotationDistanceRad(b.rotation, B), 1e-12);
  EXPECT_LT(b.standard_error_deg.norm(), 1e-9);
  EXPECT_NEAR(b.angle_deg, AngleAxisFromRotation(B).norm() * 180 / M_PI, 1e-9);
  EXPECT_FALSE(EstimateBoresight({truth[0]}, {est[0]}).valid);
}

}  // namespace
}  // namespace dockbench::groundtest
