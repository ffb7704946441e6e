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

CommandOutputs& CommandOutputs::File(const std::string& path, const std::string& what) {
  set_.AddFile(path, what);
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

void CommandOutputs::Stage(const std::string& path, const std::string& contents) {
  if (path.empty() || path == "-") {
    stdout_ += contents;
    return;
  }
  std::string error;
  if (!set_.StageFile(path, contents, &error)) throw InputError(error);
}

std::string CommandOutputs::StagingFolder(const std::string& path) {
  std::string error;
  const auto dir = set_.StagingFolder(path, &error);
  if (!dir) throw InputError(error);
  return *dir;
}

void CommandOutputs::Commit() {
  std::string error;
  if (!set_.Commit(command_, &error)) throw InputError(error);
  *context_->out << stdout_;
  stdout_.clear();
}

}  // namespace dockbench
