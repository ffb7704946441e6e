// Layout files: any bytes give a layout that validates, or an error naming the file.
#include <nlohmann/json.hpp>
#include <string>

#include "dockbench/io/json_text.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/pose/layout.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  std::string error;
  const auto layout = dockbench::io::ParseLayoutYaml(
      std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml", &error);
  if (layout) {
    std::string why;
    FUZZ_CHECK(layout->Validate(&why));
    // Names of any bytes are written to JSON (layout check's report), never
    // an exception.
    nlohmann::json names = {{"name", layout->name}};
    for (const auto& l : layout->landmarks)
      names["lights"].push_back({l.colour, l.group});
    FUZZ_CHECK(dockbench::io::IsValidUtf8(dockbench::io::JsonText(names)));
    // What we write we read back.
    FUZZ_CHECK(dockbench::io::ParseLayoutYaml(dockbench::io::LayoutToYaml(*layout),
                                              "again", &why)
                   .has_value());
  } else {
    FUZZ_CHECK(error.rfind("fuzz.yaml", 0) == 0);
  }
  return 0;
}
