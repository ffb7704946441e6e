#include "dockbench/calib/detection_cache.h"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "dockbench/io/file_util.h"
#include "dockbench/io/json_text.h"

namespace dockbench::calib {

std::string DetectionSettingsKey(const CalibrationTarget& t, const DetectionOptions& o) {
  std::ostringstream s;
  s.precision(17);
  s << TargetTypeName(t.type) << " " << t.cols << "x" << t.rows << " square "
    << t.square_mm << " marker " << t.marker_mm << " " << t.dictionary << "; sb "
    << o.use_sector_based << " window " << o.subpix_half_window << " iterations "
    << o.subpix_max_iterations << " eps " << o.subpix_epsilon << " charuco_min "
    << o.charuco_min_corners
    << "; v2";  // v2: the classic detector's full check after the fast one
  return s.str();
}

std::string FileStamp(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return "";
  const auto time = std::filesystem::last_write_time(path, ec);
  if (ec) return "";
  return std::to_string(size) + ":" + std::to_string(time.time_since_epoch().count());
}

std::optional<DetectionCache> DetectionCache::Load(const std::string& path,
                                                   const std::string& key,
                                                   std::string* note,
                                                   std::string* error) {
  DetectionCache cache;
  cache.key_ = key;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return cache;
  const auto text = io::ReadTextFile(path, error);
  if (!text) return std::nullopt;
  // Saving replaces the file: only a file that is a detection cache may be replaced.
  const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("settings") ||
      !j["settings"].is_string() || !j.contains("images") || !j["images"].is_array()) {
    if (error)
      *error = path +
               ": exists and is not a detection cache: not overwritten (name a new "
               "--cache file)";
    return std::nullopt;
  }
  return Parse(*text, path, key, note);
}

DetectionCache DetectionCache::Parse(const std::string& text, const std::string& path,
                                     const std::string& key, std::string* note) {
  DetectionCache cache;
  cache.key_ = key;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (j.at("settings").get<std::string>() != key) {
      if (note)
        *note = path + ": made with another target or detector settings; detecting again";
      return cache;
    }
    for (const auto& e : j.at("images")) {
      ViewDetection d;
      d.image_path = e.at("name").get<std::string>();
      d.readable = e.at("readable").get<bool>();
      d.found = e.at("found").get<bool>();
      d.width_px = io::JsonInt(e.at("width"), "width");
      d.height_px = io::JsonInt(e.at("height"), "height");
      d.message = e.at("message").get<std::string>();
      if (!e.at("ids").is_array()) throw std::runtime_error("ids: expected a list");
      for (const auto& id : e.at("ids")) d.point_ids.push_back(io::JsonInt(id, "ids"));
      for (const auto& c : e.at("corners"))
        d.corners_px.emplace_back(c.at(0).get<double>(), c.at(1).get<double>());
      if (d.point_ids.size() != d.corners_px.size())
        throw std::runtime_error("ids and corners differ in number");
      for (std::size_t i = 0; i < d.point_ids.size(); ++i)
        if (d.point_ids[i] < 0 || !d.corners_px[i].allFinite())
          throw std::runtime_error("a negative point id or a non-finite corner");
      if (d.found != !d.point_ids.empty() || d.width_px <= 0 || d.height_px <= 0)
        throw std::runtime_error("an entry contradicts itself");
      cache.entries_[d.image_path] = {e.at("stamp").get<std::string>(), d};
    }
  } catch (const std::exception& e) {
    cache.entries_.clear();
    if (note)
      *note = path + ": not a detection cache (" + e.what() + "); detecting again";
  }
  return cache;
}

std::optional<ViewDetection> DetectionCache::Find(const std::string& name,
                                                  const std::string& stamp,
                                                  int num_points) const {
  const auto it = entries_.find(name);
  if (it == entries_.end() || stamp.empty() || it->second.first != stamp)
    return std::nullopt;
  for (int id : it->second.second.point_ids)
    if (id >= num_points) return std::nullopt;  // not of this target: detect again
  return it->second.second;
}

void DetectionCache::Store(const std::string& name, const std::string& stamp,
                           const ViewDetection& d) {
  if (!stamp.empty()) entries_[name] = {stamp, d};
}

std::string DetectionCache::ToJson() const {
  nlohmann::json images = nlohmann::json::array();
  for (const auto& [name, entry] : entries_) {
    const ViewDetection& d = entry.second;
    nlohmann::json corners = nlohmann::json::array();
    for (const auto& c : d.corners_px) corners.push_back({c.x(), c.y()});
    images.push_back({{"name", name},
                      {"stamp", entry.first},
                      {"readable", d.readable},
                      {"found", d.found},
                      {"width", d.width_px},
                      {"height", d.height_px},
                      {"message", d.message},
                      {"ids", d.point_ids},
                      {"corners", corners}});
  }
  const nlohmann::json j = {{"settings", key_}, {"images", images}};
  return io::JsonText(j) + "\n";
}

bool DetectionCache::Save(const std::string& path, std::string* error) const {
  return io::WriteFileAtomically(path, ToJson(), error);
}

}  // namespace dockbench::calib
