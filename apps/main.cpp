#include <iostream>

#include "cli.h"

int main(int argc, char** argv) {
  return dockbench::RunDockbench(argc, argv, std::cout, std::cerr);
}
