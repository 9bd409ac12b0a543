#pragma once
// FNV-1a, 64 bits: a fingerprint of bytes that stays the same across builds and machines
// (checkpoint sections, the product a service session was opened on).
#include <cstdint>
#include <string_view>

namespace rarl {

inline uint64_t fnv1a(std::string_view bytes, uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace rarl
