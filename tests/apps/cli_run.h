// Runs the `dockbench` command line in-process for the CLI tests.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "cli.h"

namespace dockbench {

// The bundled fixtures the CLI tests run on.
inline const std::string kFixtures = DOCKBENCH_FIXTURES_DIR;
inline const std::string kCamera = kFixtures + "/cameras/synthetic_1280x960.yaml";
inline const std::string kLayout = kFixtures + "/layouts/paper_ring8.yaml";
inline const std::string kPixels = kFixtures + "/pose/approach_pixels.csv";

struct CliRun {
  int code;
  std::string out, err;
};

inline CliRun Dockbench(std::vector<std::string> args) {
  args.insert(args.begin(), "dockbench");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = RunDockbench(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

}  // namespace dockbench
