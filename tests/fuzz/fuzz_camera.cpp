// Camera files (with or without a flat_port or dome_port block) and port description
// files, then the camera model on what they describe.
#include <cmath>
#include <cstdint>
#include <string>

#include "dockbench/io/camera_io.h"
#include "dockbench/io/image_io.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  std::string error;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto port = dockbench::io::ParsePortYaml(text, "port.yaml", &error);
  if (port) {
    FUZZ_CHECK(port->Validate(&error));
  } else {
    FUZZ_CHECK(error.rfind("port.yaml", 0) == 0);
  }
  const auto camera = dockbench::io::ParseCameraYaml(text, "fuzz.yaml", &error);
  if (!camera) {
    FUZZ_CHECK(error.rfind("fuzz.yaml", 0) == 0);
    return 0;
  }
  std::string why;
  FUZZ_CHECK(camera->Validate(&why));
  // Within the size and focal bounds every image of it can be processed in.
  FUZZ_CHECK(static_cast<std::int64_t>(camera->width_px) * camera->height_px <=
             dockbench::kMaxImagePixels);
  FUZZ_CHECK(camera->fx_px >= 1.0 && camera->fy_px >= 1.0);
  for (double u : {0.0, 0.5, 1.0})
    for (double v : {0.0, 0.5, 1.0}) {
      const Eigen::Vector2d pixel(u * camera->width_px, v * camera->height_px);
      // Through the port (if any): the pixel's ray in the water, a point
      // on it 1 m out, and that point's pixel.
      const dockbench::PortRay ray = dockbench::BackProjectWaterRay(*camera, pixel);
      if (!ray.ok()) continue;
      FUZZ_CHECK(ray.origin_mm.allFinite() && ray.direction.allFinite());
      const auto back =
          dockbench::Project(*camera, ray.origin_mm + 1000.0 * ray.direction);
      if (camera->HasPort() && !back)
        continue;  // a ray that leaves the camera's front half-space
      FUZZ_CHECK(back.has_value());
      // The refraction point is solved to the last bit of its fraction; in
      // extreme geometry that is a little coarser than a plain projection.
      const double tolerance = camera->HasPort() ? 1e-4 : 1e-6;
      FUZZ_CHECK((*back - pixel).norm() <= tolerance * (1.0 + pixel.norm()) + tolerance);
    }
  const auto again = dockbench::io::ParseCameraYaml(
      dockbench::io::CameraToRosYaml(*camera), "again", &why);
  FUZZ_CHECK(again.has_value());
  return 0;
}
