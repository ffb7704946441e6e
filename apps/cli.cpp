#include "cli.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>

#include "commands.h"
#include "dockbench/io/json_text.h"

namespace dockbench {

namespace {

// An error is one line whatever the file names in it hold: control
// characters (a newline in a name) are written as escapes.
std::string OneLine(const std::string& message) {
  std::string line;
  for (unsigned char c : message) {
    if (c == '\n')
      line += "\\n";
    else if (c == '\r')
      line += "\\r";
    else if (c == '\t')
      line += "\\t";
    else if (c < 0x20 || c == 0x7F) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02x", c);
      line += hex;
    } else {
      line += static_cast<char>(c);
    }
  }
  return line;
}

// A number option given as nan, inf or a value that overflows to it would
// pass most range checks (NaN compares false with every bound): every
// argument that reads wholly as a non-finite number is refused up front,
// also inside a comma list or after "--opt=".
std::string NonFiniteArgument(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    const auto eq = arg.find('=');
    if (arg.rfind("--", 0) == 0 && eq != std::string::npos) arg = arg.substr(eq + 1);
    std::size_t start = 0;
    while (start <= arg.size()) {
      const std::size_t comma = std::min(arg.find(',', start), arg.size());
      const std::string piece = arg.substr(start, comma - start);
      if (!piece.empty()) {
        char* end = nullptr;
        const double v = std::strtod(piece.c_str(), &end);
        if (end == piece.c_str() + piece.size() && !std::isfinite(v))
          return (i > 1 && argv[i - 1][0] == '-' && arg == argv[i])
                     ? std::string(argv[i - 1]) + " " + argv[i]
                     : std::string(argv[i]);
      }
      start = comma + 1;
    }
  }
  return "";
}

// A name that is not UTF-8 is valid on Linux; JSON cannot hold it as it is
// (io/json_text.h). Said once, so that a U+FFFD in a JSON output is explained.
void NoteNonUtf8Arguments(int argc, const char* const* argv, std::ostream& err) {
  for (int i = 1; i < argc; ++i)
    if (!io::IsValidUtf8(argv[i])) {
      err << "dockbench: note: " << OneLine(argv[i])
          << " is not UTF-8: JSON outputs write its invalid bytes as U+FFFD; "
             "file names, YAML, CSV and Markdown keep them as they are\n";
      return;
    }
}

}  // namespace

int RunDockbench(int argc, const char* const* argv, std::ostream& out,
                 std::ostream& err) {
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
  const std::string non_finite = NonFiniteArgument(argc, argv);
  if (!non_finite.empty()) {
    err << "dockbench: " << OneLine(non_finite)
        << ": not a finite number (numbers must be finite)\n";
    return 2;
  }
  NoteNonUtf8Arguments(argc, argv, err);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version arrive as "successful" parse errors; CLI11 prints
    // the help of the subcommand they were given to.
    if (e.get_exit_code() == 0) return app.exit(e, out, err);
    err << "dockbench: " << OneLine(e.what()) << " (see --help)\n";
    return 2;
  } catch (const InputError& e) {
    err << "dockbench: " << OneLine(e.what()) << "\n";
    return 2;
  } catch (const RunError& e) {
    err << "dockbench: " << OneLine(e.what()) << "\n";
    return 1;
  } catch (const std::exception& e) {
    err << "dockbench: internal error: " << OneLine(e.what()) << "\n";
    return 1;
  } catch (...) {
    err << "dockbench: internal error of an unknown kind\n";
    return 1;
  }
  // What went to the standard output must have arrived (a full disk, a
  // closed pipe): a lost result is a failure, not a success.
  if (!out.flush()) {
    err << "dockbench: the standard output: write failed (disk full, or the reader "
           "gone?)\n";
    return 1;
  }
  return context.exit_code;
}

}  // namespace dockbench
