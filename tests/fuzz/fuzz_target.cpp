// Calibration target files.
#include <string>

#include "dockbench/calib/target.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  std::string error;
  const auto t = dockbench::calib::ParseTargetYaml(
      std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml", &error);
  if (!t) {
    FUZZ_CHECK(error.rfind("fuzz.yaml", 0) == 0);
    return 0;
  }
  FUZZ_CHECK(t->cols >= 2 && t->rows >= 2 && t->square_mm > 0.0);
  // Square grids are accepted and say so (their views' poses hold up to a quarter turn).
  FUZZ_CHECK(
      t->RotationAmbiguous() ==
      (t->cols == t->rows && (t->type == dockbench::calib::TargetType::kChessboard ||
                              t->type == dockbench::calib::TargetType::kCircles)));
  if (t->type == dockbench::calib::TargetType::kCharuco)
    FUZZ_CHECK(t->marker_mm > 0.0 && t->marker_mm < t->square_mm &&
               dockbench::calib::ArucoDictionaryId(t->dictionary) >= 0);
  FUZZ_CHECK(static_cast<int>(t->ObjectPoints().size()) == t->NumPoints());
  return 0;
}
