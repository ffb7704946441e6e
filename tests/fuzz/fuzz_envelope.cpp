// Approach-envelope files.
#include <cstdint>
#include <string>

#include "dockbench/layout/envelope.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  std::string error;
  const auto e = dockbench::layout::ParseEnvelopeYaml(
      std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml", &error);
  if (!e) {
    FUZZ_CHECK(error.rfind("fuzz.yaml", 0) == 0);
    return 0;
  }
  FUZZ_CHECK(e->NumCells() > 0);
  FUZZ_CHECK(e->NumCells() <= dockbench::layout::kMaxEnvelopeCells);
  FUZZ_CHECK(static_cast<std::int64_t>(e->NumCells()) * e->trials_per_cell <=
             dockbench::layout::kMaxEnvelopeTrials);
  FUZZ_CHECK(e->pixel_sigma_px <= 1000.0);
  FUZZ_CHECK(!e->water.empty());
  for (double d : e->distances_m) FUZZ_CHECK(d > 0.0);
  FUZZ_CHECK(e->pixel_sigma_px > 0.0);
  return 0;
}
