#include "dockbench/io/camera_io.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

namespace dockbench::io {
namespace {

const char* kRos = R"(image_width: 720
image_height: 576
camera_name: nose
camera_matrix:
  rows: 3
  cols: 3
  data: [699.5, 0, 360.2, 0, 700.1, 288.4, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.1, 0.02, 0.001, -0.002, 0.003]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [699.5, 0, 360.2, 0, 0, 700.1, 288.4, 0, 0, 0, 1, 0]
)";

// As OpenCV's calibration sample writes it (trimmed).
const char* kOpenCv = R"(%YAML:1.0
---
calibration_time: "Sat Dec 12 2026"
image_width: 640
image_height: 480
flags: 2
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.3591573396163199e+02, 0., 3.4228315473308373e+02, 0.,
       5.3591573396163199e+02, 2.3557082909788173e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -2.6637260909660682e-01, -3.8588898922304653e-02,
       1.7831947042852964e-03, -2.8122100441115472e-04,
       2.3839153080878486e-01 ]
avg_reprojection_error: 3.9259098975581252e-01
)";

TEST(CameraIo, ReadsRosCameraInfo) {
  std::string error;
  const auto c = ParseCameraYaml(kRos, "ros.yaml", &error);
  ASSERT_TRUE(c) << error;
  EXPECT_EQ(c->name, "nose");
  EXPECT_EQ(c->width_px, 720);
  EXPECT_DOUBLE_EQ(c->fx_px, 699.5);
  EXPECT_DOUBLE_EQ(c->fy_px, 700.1);
  EXPECT_DOUBLE_EQ(c->cy_px, 288.4);
  EXPECT_EQ(c->distortion_model, DistortionModel::kRadTan);
  EXPECT_EQ(c->num_distortion, 5);
  EXPECT_DOUBLE_EQ(c->distortion[4], 0.003);
}

TEST(CameraIo, ReadsOpenCvFileStorage) {
  std::string error;
  const auto c = ParseCameraYaml(kOpenCv, "left_intrinsics.yml", &error);
  ASSERT_TRUE(c) << error;
  EXPECT_NEAR(c->fx_px, 535.9157, 1e-4);
  EXPECT_NEAR(c->cx_px, 342.2832, 1e-4);
  EXPECT_EQ(c->num_distortion, 5);
  EXPECT_NEAR(c->distortion[0], -0.26637, 1e-5);
}

TEST(CameraIo, RoundTripsThroughBothWriters) {
  std::string error;
  auto c = ParseCameraYaml(kRos, "ros.yaml", &error);
  ASSERT_TRUE(c);
  for (const std::string& text : {CameraToRosYaml(*c), CameraToOpenCvYaml(*c)}) {
    const auto back = ParseCameraYaml(text, "written", &error);
    ASSERT_TRUE(back) << error << "\n" << text;
    EXPECT_EQ(back->fx_px, c->fx_px);
    EXPECT_EQ(back->cy_px, c->cy_px);
    EXPECT_EQ(back->distortion, c->distortion);
    EXPECT_EQ(back->distortion_model, c->distortion_model);
  }
  c->name = "nose: left # 1";  // needs quoting
  const auto named = ParseCameraYaml(CameraToRosYaml(*c), "named", &error);
  ASSERT_TRUE(named) << error << CameraToRosYaml(*c);
  EXPECT_EQ(named->name, c->name);
  c->distortion_model = DistortionModel::kFisheye;
  c->num_distortion = 4;
  c->distortion = {0.1, 0.01, 0.001, 0.0001, 0, 0, 0, 0};
  const auto fisheye = ParseCameraYaml(CameraToRosYaml(*c), "fisheye", &error);
  ASSERT_TRUE(fisheye) << error;
  EXPECT_EQ(fisheye->distortion_model, DistortionModel::kFisheye);
  EXPECT_EQ(fisheye->distortion, c->distortion);
}

struct BadCase {
  std::string text;
  std::string expected_in_error;
};

TEST(CameraIo, BadFilesNameTheField) {
  std::string ros = kRos;
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = ros;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  const std::vector<BadCase> cases = {
      {"", "expected a mapping"},
      {"camera_matrix: [1, 2", "malformed YAML"},
      {replace("image_width: 720\n", ""), "image_width: missing"},
      {replace("image_width: 720", "image_width: wide"),
       "image_width: expected an integer"},
      {replace("699.5, 0, 360.2", "699.5, 0, .nan"),
       "camera_matrix.data[2]: must be finite"},
      {replace("699.5, 0, 360.2, 0, 700.1", "699.5, 0, 360.2, 0"), "camera_matrix"},
      {replace("plumb_bob", "pinhole-magic"), "distortion_model: unknown model"},
      {replace("699.5, 0, 360.2", "-699.5, 0, 360.2"), "focal"},
      {replace("cols: 5", "cols: 4"), "distortion_coefficients: rows x cols"},
      {replace("699.5, 0, 360.2", "6.995e9, 0, 360.2"), "focal lengths above"},
      {replace("image_width: 720", "image_width: 7200000"), "above 65535 px"},
      {[&] {
         std::string s = replace("image_width: 720", "image_width: 60000");
         return s.replace(s.find("image_height: 576"), 17, "image_height: 60000");
       }(),
       "above 100 megapixels"},
      {replace("image_width: 720", "image_width: 720\nimage_width: 640"),
       "image_width: given twice"},
      {replace("-0.1, 0.02", "-1e9, 0.02"), "magnitude above"},
  };
  for (const auto& c : cases) {
    std::string error;
    EXPECT_FALSE(ParseCameraYaml(c.text, "cam.yaml", &error)) << c.text;
    EXPECT_NE(error.find("cam.yaml"), std::string::npos) << error;
    EXPECT_NE(error.find(c.expected_in_error), std::string::npos)
        << "error '" << error << "' should contain '" << c.expected_in_error << "'";
  }
}

TEST(CameraIo, MissingFileNamesThePath) {
  std::string error;
  EXPECT_FALSE(ReadCameraFile("/nonexistent/cam.yaml", &error));
  EXPECT_NE(error.find("/nonexistent/cam.yaml"), std::string::npos);
}

}  // namespace
}  // namespace dockbench::io
