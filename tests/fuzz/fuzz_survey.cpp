// Station survey files (pose --survey): any bytes give a survey or an error
// naming the file; a survey gives a finite navigation fix.
#include <cmath>
#include <string>

#include "dockbench/navigation/survey.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  std::string error;
  const auto s = dockbench::navigation::ParseStationSurveyYaml(
      std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml", &error);
  if (!s) {
    FUZZ_CHECK(error.rfind("fuzz.yaml", 0) == 0);
    return 0;
  }
  const auto fix = dockbench::navigation::CameraNavigationFix(
      *s, Eigen::Vector3d(1000.0, -2000.0, 5000.0));
  FUZZ_CHECK(std::isfinite(fix.latitude_deg) && std::isfinite(fix.longitude_deg) &&
             std::isfinite(fix.depth_m));
  return 0;
}
