// Layout files: any bytes give a layout that validates, or an error naming the file.
#include <string>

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
    // What we write we read back.
    FUZZ_CHECK(dockbench::io::ParseLayoutYaml(dockbench::io::LayoutToYaml(*layout),
                                              "again", &why)
                   .has_value());
  } else {
    FUZZ_CHECK(error.rfind("fuzz.yaml", 0) == 0);
  }
  return 0;
}
