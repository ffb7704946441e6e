// Layout design specs (and, behind a leading '{', the candidate JSON a Dask
// worker returns): refused with the spec's name, or read within the bounds.
#include <cstdint>
#include <string>

#include "dockbench/io/file_util.h"
#include "dockbench/layout/design_json.h"
#include "dockbench/layout/design_spec.h"
#include "fuzz_check.h"

namespace {

std::string Fixture(const std::string& path) {
  std::string error;
  return dockbench::io::ReadTextFile(std::string(DOCKBENCH_FIXTURES_DIR) + "/" + path,
                                     &error)
      .value_or("");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace dockbench::layout;
  static const std::string camera = Fixture("cameras/pinhole_1280x960_f1000.yaml");
  static const std::string envelope = Fixture("envelopes/envelope_approach.yaml");
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string error;
  if (!text.empty() && text[0] == '{') {
    const auto c = ParseDesignCandidateJson(text, &error);
    if (!c) FUZZ_CHECK(error.rfind("design candidate JSON: ", 0) == 0);
    return 0;
  }
  const auto p = ParseDesignProblem(text, "fuzz.yaml", {camera}, envelope, "", &error);
  if (!p) {
    // The spec's own errors name it; a camera count that does not match
    // the one text given names the spec too.
    FUZZ_CHECK(error.rfind("fuzz.yaml", 0) == 0);
    return 0;
  }
  const DesignSpec& s = p->spec;
  FUZZ_CHECK(s.min_lights >= 4 && s.min_lights <= s.max_lights &&
             s.max_lights <= kMaxDesignLights);
  FUZZ_CHECK(s.min_radius_mm > 0.0 && s.min_radius_mm <= s.max_radius_mm);
  FUZZ_CHECK(s.max_height_mm >= 0.0 && s.min_spacing_mm >= 1.0);
  FUZZ_CHECK(std::int64_t(s.starts) * (s.max_lights - s.min_lights + 1) <=
             kMaxDesignStarts);
  FUZZ_CHECK(p->cameras.size() == 1);
  return 0;
}
