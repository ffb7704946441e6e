// Seeds as users write them: a decimal integer in [0, 2^64 - 1], nothing
// else. Generic number parsing turns -1, 2^64 and 1e23 alike into 2^64 - 1
// (or into the nearest double), so two different seeds would give one report.
#pragma once

#include <cstdint>
#include <string>

namespace dockbench::io {

// True and *seed for digits only, without sign, exponent or overflow.
inline bool ParseSeed(const std::string& text, std::uint64_t* seed) {
  if (text.empty() || text.size() > 20) return false;
  std::uint64_t v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    const std::uint64_t digit = static_cast<std::uint64_t>(c - '0');
    if (v > (UINT64_MAX - digit) / 10) return false;
    v = v * 10 + digit;
  }
  *seed = v;
  return true;
}

}  // namespace dockbench::io
