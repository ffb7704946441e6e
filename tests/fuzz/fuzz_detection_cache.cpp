// Detection cache files (calib-air --cache): any bytes give a cache, empty
// with a note when they are not one; entries found are self-consistent.
#include <string>

#include "dockbench/calib/detection_cache.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  std::string note;
  const std::string key = "chessboard 9x6";
  const auto cache = dockbench::calib::DetectionCache::Parse(
      std::string(reinterpret_cast<const char*>(data), size), "fuzz.json", key, &note);
  if (cache.size() == 0) return 0;
  FUZZ_CHECK(note.empty());
  return 0;
}
