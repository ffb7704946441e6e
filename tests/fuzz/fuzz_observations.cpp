// Landmark-pixel files, CSV and JSON lines.
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "dockbench/io/json_text.h"
#include "dockbench/io/observations_io.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string error;
  for (int format = 0; format < 2; ++format) {
    const auto frames =
        format == 0 ? dockbench::io::ParseObservationsCsv(text, "fuzz", &error)
                    : dockbench::io::ParseObservationsJsonLines(text, "fuzz", &error);
    if (!frames) {
      FUZZ_CHECK(error.rfind("fuzz", 0) == 0);
      continue;
    }
    for (const auto& f : *frames) {
      FUZZ_CHECK(f.landmark_ids.size() == f.pixels_px.size());
      // No landmark twice in a frame: a key given twice in JSON, a row twice in CSV, are
      // refused.
      std::set<int> ids(f.landmark_ids.begin(), f.landmark_ids.end());
      FUZZ_CHECK(ids.size() == f.landmark_ids.size());
      for (const auto& p : f.pixels_px) FUZZ_CHECK(p.allFinite());
      // A frame name of any bytes is written to JSON, never an exception;
      // a name that is UTF-8 comes back as it was.
      bool replaced = false;
      const std::string text =
          dockbench::io::JsonText(nlohmann::json{{"frame", f.frame_id}}, -1, &replaced);
      FUZZ_CHECK(dockbench::io::IsValidUtf8(text));
      FUZZ_CHECK(replaced != dockbench::io::IsValidUtf8(f.frame_id));
      if (!replaced)
        FUZZ_CHECK(nlohmann::json::parse(text)["frame"].get<std::string>() == f.frame_id);
    }
  }
  return 0;
}
