// Per-image detection results kept in a JSON file, so that a re-run with
// other solver options does not detect again. An entry is used only when
// the detection settings (target and detector options) are the ones it was
// made with and its image file still has the same size and modification
// time; anything else is detected afresh and the cache rewritten.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "dockbench/calib/detect.h"
#include "dockbench/calib/target.h"

namespace dockbench::calib {

// Everything a detection depends on besides the image.
std::string DetectionSettingsKey(const CalibrationTarget& target,
                                 const DetectionOptions& options);
// "size:mtime" of a file, or "" when it cannot be read.
std::string FileStamp(const std::string& path);

class DetectionCache {
 public:
  // A missing file is an empty cache; a cache of other settings (other
  // target or options) or with corrupt entries too, with *note saying why. A
  // file that is not a detection cache at all (another file named by
  // mistake), or that cannot be read, is refused (nullopt, *error): saving
  // would overwrite it.
  static std::optional<DetectionCache> Load(const std::string& path,
                                            const std::string& settings_key,
                                            std::string* note, std::string* error);
  // The same from the file's text; `source` names it in the note.
  static DetectionCache Parse(const std::string& text, const std::string& source,
                              const std::string& settings_key, std::string* note);
  // An entry whose ids exceed the target's num_points is not used.
  std::optional<ViewDetection> Find(const std::string& name, const std::string& stamp,
                                    int num_points) const;
  void Store(const std::string& name, const std::string& stamp,
             const ViewDetection& detection);
  // The file's text, and writing it atomically.
  std::string ToJson() const;
  bool Save(const std::string& path, std::string* error) const;
  int size() const { return static_cast<int>(entries_.size()); }

 private:
  std::string key_;
  std::map<std::string, std::pair<std::string, ViewDetection>>
      entries_;  // name -> (stamp, detection)
};

}  // namespace dockbench::calib
