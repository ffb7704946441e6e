#include "cli.h"

#include <CLI/CLI.hpp>
#include <ostream>

#include "commands.h"

namespace dockbench {

int RunDockbench(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"dockbench: vision-based underwater docking workbench", "dockbench"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "dockbench 0.1.0");
  CommandContext context{&out, &err};
  AddPoseCommand(app, &context);
  AddSimulateCommand(app, &context);
  AddGroundtestCommand(app, &context);
  AddLayoutCommand(app, &context);
  AddCalibCommand(app, &context);
  AddCalibWaterCommand(app, &context);
  AddRenderCommand(app, &context);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version arrive as "successful" parse errors; CLI11 prints
    // the help of the subcommand they were given to.
    if (e.get_exit_code() == 0) return app.exit(e, out, err);
    err << "dockbench: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const InputError& e) {
    err << "dockbench: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "dockbench: internal error: " << e.what() << "\n";
    return 1;
  }
  return context.exit_code;
}

}  // namespace dockbench
