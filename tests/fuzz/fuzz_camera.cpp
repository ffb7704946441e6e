// Camera files, then the camera model on what they describe.
#include <cmath>
#include <string>

#include "dockbench/pose/camera_io.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  std::string error;
  const auto camera = dockbench::ParseCameraYaml(std::string(reinterpret_cast<const char*>(data), size),
                                                 "fuzz.yaml", &error);
  if (!camera) {
    FUZZ_CHECK(error.rfind("fuzz.yaml", 0) == 0);
    return 0;
  }
  std::string why;
  FUZZ_CHECK(camera->Validate(&why));
  for (double u : {0.0, 0.5, 1.0})
    for (double v : {0.0, 0.5, 1.0}) {
      const Eigen::Vector2d pixel(u * camera->width_px, v * camera->height_px);
      const dockbench::UndistortResult r = dockbench::Unproject(*camera, pixel);
      if (!r.ok) continue;
      FUZZ_CHECK(r.normalized.allFinite());
      const auto back = dockbench::Project(*camera, Eigen::Vector3d(r.normalized.x(), r.normalized.y(), 1.0));
      FUZZ_CHECK(back.has_value());
      FUZZ_CHECK((*back - pixel).norm() <= 1e-6 * (1.0 + pixel.norm()) + 1e-6);
    }
  const auto again = dockbench::ParseCameraYaml(dockbench::CameraToRosYaml(*camera), "again", &why);
  FUZZ_CHECK(again.has_value());
  return 0;
}
