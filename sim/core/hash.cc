#include "sim/core/hash.h"

#include <fmt/format.h>

#include <cstdint>

namespace gearsim {

std::string HashText(const std::string& text) {
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a 64 offset basis
  for (const unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;  // FNV-1a 64 prime
  }
  return fmt::format("{:016x}", hash);
}

}  // namespace gearsim
