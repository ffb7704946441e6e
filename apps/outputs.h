// A command's inputs and outputs under OutputSet's rules (io/output_set.h),
// with "-" (or no path) meaning the standard output. Declared and checked
// before the command reads anything; committed all together at its end.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "commands.h"
#include "dockbench/io/output_set.h"

namespace dockbench {

class CommandOutputs {
 public:
  CommandOutputs(std::string command, CommandContext* context)
      : command_(std::move(command)), context_(context) {
    set_.AllowOverwrite(context->overwrite);
  }

  CommandOutputs& Input(const std::string& path);
  // A folder or glob of images: the folder and every image it lists.
  CommandOutputs& Images(const std::string& folder_or_glob);
  CommandOutputs& File(const std::string& path, const std::string& what);
  CommandOutputs& Folder(const std::string& path, const std::string& what);
  // InputError naming the option and path when a rule is broken.
  void Check() const;

  // A declared file output's contents; "-" or "": the standard output's.
  void Stage(const std::string& path, const std::string& contents);
  // Where a command's human notes ("wrote cam.yaml") go: the standard error
  // when an output is on the standard output, so as not to mix into it.
  std::ostream& Notes() const;
  // A stream to write a declared file output into as the run goes (an
  // output too long to hold in memory); "-" or "": the standard output's
  // spool. Close it with CloseStream before Commit.
  std::ofstream StagingStream(const std::string& path);
  // RunError naming the output when its writes failed (a full disk).
  static void CloseStream(std::ofstream* stream, const std::string& path);
  // A declared folder output's staging folder (InputError if it cannot be made).
  std::string StagingFolder(const std::string& path);
  // Writes the standard output and devices, then moves everything into place;
  // on failure nothing is changed: InputError for a broken rule, RunError
  // for a write that failed (exit 1).
  void Commit();

 private:
  std::string command_;
  CommandContext* context_;
  [[noreturn]] void Fail(const std::string& error) const;

  io::OutputSet set_;
  bool stdout_claimed_ = false;
};

}  // namespace dockbench
