#include <csignal>
#include <iostream>

#include "cli.h"

int main(int argc, char** argv) {
  // A reader that goes away (`dockbench ... | head`) is a failed write to
  // report and roll back, not a signal that kills the run between staging
  // and commit and leaves staged files behind.
  std::signal(SIGPIPE, SIG_IGN);
  return dockbench::RunDockbench(argc, argv, std::cout, std::cerr);
}
