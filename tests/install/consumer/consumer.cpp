// Uses one entry point of each installed dockbench library, and checks the
// answers, so that a missing header, dependency or link item fails here:
// renders the station, finds its lights, poses it from the rendered
// centres, and reads a calibration target, a study and a layout's symmetry.
//   consumer FIXTURES_DIR
#include <cmath>
#include <cstdio>
#include <string>

#include "dockbench/calib/target.h"
#include "dockbench/groundtest/study.h"
#include "dockbench/io/camera_io.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/lights/detect.h"
#include "dockbench/navigation/survey.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/symmetry.h"
#include "dockbench/render/render.h"

namespace db = dockbench;

static int Fail(const std::string& what) {
  std::fprintf(stderr, "consumer: %s\n", what.c_str());
  return 1;
}

int main(int argc, char** argv) {
  if (argc != 2) return Fail("usage: consumer FIXTURES_DIR");
  const std::string fixtures = argv[1];
  std::string error;
  const auto camera =
      db::io::ReadCameraFile(fixtures + "/cameras/synthetic_1280x960.yaml", &error);
  if (!camera) return Fail(error);
  const auto layout =
      db::io::ReadLayoutFile(fixtures + "/layouts/paper_ring8.yaml", &error);
  if (!layout) return Fail(error);

  db::Rigid3d cam_from_station;
  cam_from_station.translation = Eigen::Vector3d(300.0, -200.0, 8000.0);
  const db::render::RenderedFrame frame = db::render::RenderStation(
      *camera, *layout, cam_from_station, db::render::RenderOptions{}, &error);
  if (frame.image.empty()) return Fail("render: " + error);
  const db::lights::LightDetection lights =
      db::lights::DetectLights(frame.image, db::lights::DetectorOptions{});
  if (lights.blobs.size() != layout->landmarks.size())
    return Fail("detect: " + std::to_string(lights.blobs.size()) + " blobs, expected " +
                std::to_string(layout->landmarks.size()));

  std::vector<Eigen::Vector2d> pixels;
  for (const auto& light : frame.lights) pixels.push_back(light.pixel);
  const db::PoseEstimate pose = db::EstimatePose(*camera, layout->Positions(), pixels);
  if (!pose.ok()) return Fail("pose: " + pose.message);
  const double error_mm =
      (pose.best().cam_from_station.translation - cam_from_station.translation).norm();
  if (!(error_mm < 1e-3)) return Fail("pose: off by " + std::to_string(error_mm) + " mm");

  if (!db::calib::ReadTargetFile(fixtures + "/calib/opencv-left/target.yaml", &error))
    return Fail(error);
  if (!db::groundtest::ReadStudyFile(fixtures + "/groundtest/paper_cases.yaml", &error))
    return Fail(error);
  const auto survey = db::navigation::ParseStationSurveyYaml(
      "latitude_deg: 36.06\nlongitude_deg: 120.32\ndepth_m: 12.5\nheading_deg: 90\n",
      "survey", &error);
  if (!survey) return Fail(error);
  const db::navigation::NavigationFix fix =
      db::navigation::CameraNavigationFix(*survey, Eigen::Vector3d(0.0, 0.0, -10000.0));
  if (!(std::abs(fix.depth_m - 12.5) < 0.01)) return Fail("navigation fix: depth");
  const db::SymmetryReport symmetry = db::FindLayoutSymmetries(*layout, 1.0);
  std::printf("consumer: %zu lights found, pose within %.2g mm, %s\n",
              lights.blobs.size(), error_mm, symmetry.explanation.c_str());
  return 0;
}
