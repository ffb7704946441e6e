// The `dockbench` command line, callable from tests.
#pragma once

#include <iosfwd>

namespace dockbench {

// Parses argv, runs the subcommand, returns the process exit code:
// 0 success, 1 a failure while running, 2 bad usage or bad input. Errors are
// one line on `err`, beginning "dockbench: ".
int RunDockbench(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace dockbench
