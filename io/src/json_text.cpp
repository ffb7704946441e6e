#include "dockbench/io/json_text.h"

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace dockbench::io {

std::string JsonText(const nlohmann::json& j, int indent, bool* replaced) {
  if (replaced) *replaced = false;
  try {
    return j.dump(indent);
  } catch (const nlohmann::json::type_error& e) {
    if (e.id != 316) throw;  // 316: invalid UTF-8; anything else is a bug
  }
  if (replaced) *replaced = true;
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

bool IsValidUtf8(const std::string& text) {
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (i < n) {
    const auto c = static_cast<unsigned char>(text[i]);
    int more;
    unsigned cp;
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      more = 1, cp = c & 0x1F;
    } else if (c >= 0xE0 && c <= 0xEF) {
      more = 2, cp = c & 0x0F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      more = 3, cp = c & 0x07;
    } else {
      return false;
    }
    if (i + more >= n) return false;  // cut short
    for (int k = 1; k <= more; ++k) {
      const auto d = static_cast<unsigned char>(text[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    // Overlong forms, surrogates and code points above U+10FFFF.
    if ((more == 2 && cp < 0x800) || (more == 3 && cp < 0x10000) || cp > 0x10FFFF ||
        (cp >= 0xD800 && cp <= 0xDFFF))
      return false;
    i += more + 1;
  }
  return true;
}

int JsonInt(const nlohmann::json& j, const char* field) {
  if (j.is_number_integer()) {
    // Compared as the stored type: an unsigned one above int's range too.
    if (j.is_number_unsigned()
            ? j.get<std::uint64_t>() <=
                  static_cast<std::uint64_t>(std::numeric_limits<int>::max())
            : j.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                  j.get<std::int64_t>() <= std::numeric_limits<int>::max())
      return static_cast<int>(j.get<std::int64_t>());
    throw std::runtime_error(std::string(field) + ": beyond an int's range");
  }
  throw std::runtime_error(std::string(field) + ": expected a whole number");
}

}  // namespace dockbench::io
