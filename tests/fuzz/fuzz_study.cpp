// Ground-study files; camera and layout paths resolve against fixtures/.
#include <string>

#include "dockbench/groundtest/study.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  std::string error;
  const auto s = dockbench::groundtest::ParseStudyYaml(
      std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml",
      DOCKBENCH_FIXTURES_DIR, &error);
  if (!s) {
    FUZZ_CHECK(error.rfind("fuzz.yaml", 0) == 0);
    return 0;
  }
  FUZZ_CHECK(!s->cases.empty());
  FUZZ_CHECK(static_cast<long long>(s->cases.size()) *
                 static_cast<long long>(s->settings.noise_levels_px.size()) *
                 s->settings.trials <=
             dockbench::groundtest::kMaxGroundTrials);
  for (double sigma : s->settings.noise_levels_px)
    FUZZ_CHECK(sigma >= 0.0 && sigma <= 1000.0);
  for (const auto& c : s->cases) {
    FUZZ_CHECK(c.landmark_ids.size() == s->layout.landmarks.size());
    FUZZ_CHECK(c.truth_cam_from_station.AllFinite());
    FUZZ_CHECK(c.truth_cam_from_station.translation.norm() >=
               1.0);  // the relative error divides by it
    for (const auto& p : c.pixels_px) FUZZ_CHECK(s->camera.InImage(p));
  }
  return 0;
}
