#include "outputs.h"

#include <ostream>

#include "dockbench/calib/detect.h"
#include "dockbench/io/image_io.h"

namespace dockbench {

CommandOutputs& CommandOutputs::Input(const std::string& path) {
  set_.AddInput(path);
  return *this;
}

CommandOutputs& CommandOutputs::Images(const std::string& folder_or_glob) {
  if (folder_or_glob.empty()) return *this;
  set_.AddInput(folder_or_glob);
  for (const auto& image : io::ListImages(folder_or_glob)) set_.AddInput(image);
  return *this;
}

CommandOutputs& CommandOutputs::Folder(const std::string& path, const std::string& what) {
  set_.AddFolder(path, what);
  return *this;
}

void CommandOutputs::Check() const {
  std::string error;
  if (!set_.Check(&error)) throw InputError(error);
}

CommandOutputs& CommandOutputs::File(const std::string& path, const std::string& what) {
  set_.AddFile(path, what);
  if (path == "-") stdout_claimed_ = true;
  return *this;
}

void CommandOutputs::Stage(const std::string& path, const std::string& contents) {
  std::string error;
  if (path.empty() && !stdout_claimed_) File("-", "the output");
  if (!set_.StageFile(path.empty() ? "-" : path, contents, &error)) Fail(error);
}

std::ostream& CommandOutputs::Notes() const {
  return stdout_claimed_ ? *context_->err : *context_->out;
}

void CommandOutputs::Fail(const std::string& error) const {
  if (set_.write_failed()) throw RunError(error);
  throw InputError(error);
}

std::ofstream CommandOutputs::StagingStream(const std::string& path) {
  std::string error;
  if (path.empty() && !stdout_claimed_) File("-", "the output");
  const auto file = set_.StagingFile(path.empty() ? "-" : path, &error);
  if (!file) Fail(error);
  return std::ofstream(*file, std::ios::binary | std::ios::trunc);
}

void CommandOutputs::CloseStream(std::ofstream* stream, const std::string& path) {
  stream->close();
  if (!*stream)
    throw RunError((path.empty() ? "-" : path) + ": write failed (disk full?)");
}

std::string CommandOutputs::StagingFolder(const std::string& path) {
  std::string error;
  const auto dir = set_.StagingFolder(path, &error);
  if (!dir) throw InputError(error);
  return *dir;
}

void CommandOutputs::Commit() {
  std::string error;
  if (!set_.Commit(command_, &error, context_->out)) Fail(error);
}

}  // namespace dockbench
