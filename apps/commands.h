// Subcommand registration (private to apps/). Each Add*Command adds a CLI11
// subcommand whose callback sets *exit_code.
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <stdexcept>
#include <string>

#include "dockbench/io/seed.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/outcome.h"

namespace dockbench {

struct CommandContext {
  std::ostream* out;
  std::ostream* err;
  int exit_code = 0;
  bool overwrite = false;  // --overwrite of the subcommand that runs
};

// --overwrite on a subcommand with file outputs: an existing file that
// dockbench did not write may then be replaced (folders never are).
inline void AddOverwriteFlag(CLI::App* cmd, CommandContext* context) {
  cmd->add_flag("--overwrite", context->overwrite,
                "Replace an existing output file that dockbench did not write (without "
                "it such a file is kept and the run refused; folders are never "
                "replaced unless dockbench wrote them)");
}

// `layout check`'s exit code when the check ran and a layout failed one of
// the envelope's requirements (2: bad input, 1: a failure while running).
constexpr int kExitRequirementsFailed = 3;

// Thrown by a command for bad input; RunDockbench prints it as one line, exit 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Thrown for a failure while running (a solver that did not converge, a
// report that cannot be written); one line, exit 1.
struct RunError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A job that gave no result, as its status's shared outcome (pose/outcome.h)
// says: what the user gave cannot be used (options, input, non-finite
// values, a degenerate geometry: exit 2, change the input) or sound input
// gave no answer (exit 1: no convergence, too few views with the target).
[[noreturn]] inline void RaiseOutcome(Outcome outcome, const std::string& message) {
  switch (outcome) {
    case Outcome::kInvalidOptions:
    case Outcome::kInvalidInput:
    case Outcome::kNonFiniteInput:
    case Outcome::kDegenerate:
      throw InputError(message);
    case Outcome::kOk:
    case Outcome::kNoResult:
      break;
  }
  throw RunError(message);
}

// A layout that reads as a few millimetres across (one written in metres):
// a note on stderr naming the file, once per file read; the run goes on.
inline void NoteLayoutUnits(const Layout& layout, const std::string& path,
                            CommandContext* context) {
  const std::string why = LayoutUnitWarning(layout);
  if (!why.empty()) *context->err << "dockbench: note: " << path << ": " << why << "\n";
}

// CLI11 check for --seed, run on the text before it becomes a number.
inline CLI::Validator SeedText() {
  return CLI::Validator(
      [](std::string& text) {
        std::uint64_t seed;
        return io::ParseSeed(text, &seed)
                   ? std::string()
                   : "expected an integer in [0, 2^64 - 1], got '" + text + "'";
      },
      "SEED");
}

void AddPoseCommand(CLI::App& app, CommandContext* context);
void AddSimulateCommand(CLI::App& app, CommandContext* context);
void AddGroundtestCommand(CLI::App& app, CommandContext* context);
void AddLayoutCommand(CLI::App& app, CommandContext* context);
void AddCalibCommand(CLI::App& app, CommandContext* context);
void AddCalibWaterCommand(CLI::App& app, CommandContext* context);
void AddRenderCommand(CLI::App& app, CommandContext* context);

}  // namespace dockbench
