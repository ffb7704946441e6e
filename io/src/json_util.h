// JSON parsing that refuses a key given twice in one object: nlohmann::json
// keeps the last silently, which would drop a landmark or a setting without a
// word. Shared by the JSON loaders; not part of the stable API.
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace dockbench::io::json_util {

// The parsed value, or a discarded value when the text is malformed or a key
// repeats (then *duplicate names the key).
inline nlohmann::json ParseRejectingDuplicateKeys(const std::string& text,
                                                  std::string* duplicate) {
  std::vector<std::set<std::string>> keys;  // one set per open object
  duplicate->clear();
  nlohmann::json::parser_callback_t check = [&](int, nlohmann::json::parse_event_t event,
                                                nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    if (event == E::object_start) keys.emplace_back();
    if (event == E::object_end && !keys.empty()) keys.pop_back();
    if (event == E::key && !keys.empty() && duplicate->empty()) {
      const std::string key = parsed.get<std::string>();
      if (!keys.back().insert(key).second) *duplicate = key;
    }
    return true;
  };
  nlohmann::json j = nlohmann::json::parse(text, check, false);
  if (!duplicate->empty()) return nlohmann::json(nlohmann::json::value_t::discarded);
  return j;
}

}  // namespace dockbench::io::json_util
