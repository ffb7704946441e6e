// Subcommand registration (private to apps/). Each Add*Command adds a CLI11
// subcommand whose callback sets *exit_code.
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <stdexcept>
#include <string>

namespace dockbench {

struct CommandContext {
  std::ostream* out;
  std::ostream* err;
  int exit_code = 0;
};

// Thrown by a command for bad input; RunDockbench prints it as one line, exit 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void AddPoseCommand(CLI::App& app, CommandContext* context);
void AddSimulateCommand(CLI::App& app, CommandContext* context);
void AddGroundtestCommand(CLI::App& app, CommandContext* context);
void AddLayoutCommand(CLI::App& app, CommandContext* context);
void AddCalibCommand(CLI::App& app, CommandContext* context);
void AddCalibWaterCommand(CLI::App& app, CommandContext* context);
void AddRenderCommand(CLI::App& app, CommandContext* context);

}  // namespace dockbench
