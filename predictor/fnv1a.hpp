#pragma once
// The one FNV-1a (64 bit: offset basis 14695981039346656037 = 0xcbf29ce484222325,
// prime 1099511628211 = 0x100000001b3), in the bottom layer so that every
// library may include it (docs/architecture.md): checkpoint and config
// checksums, sweep shards, window sampling keys, stressor shares. A fast
// non-cryptographic hash that any language computes in a few lines; SHA-256
// (common/hash.hpp) names inputs by content.
#include <cstdint>
#include <string>
#include <string_view>

namespace trajfuse {

inline constexpr std::uint64_t kFnv1a64OffsetBasis = 0xcbf29ce484222325ULL;

// The splitmix64 finaliser (Steele, Lea, Flood 2014). FNV-1a's top bits
// mix poorly for keys that differ only in their last bytes ("veh1", "veh2"):
// a hash cut into shares or used as a seed goes through this first.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// `h` continues an earlier hash (fnv1a64(b, fnv1a64(a)) hashes a then b).
constexpr std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = kFnv1a64OffsetBasis) {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

// As 16 lower-case hex digits.
std::string fnv1a64_hex(std::string_view bytes);

}  // namespace trajfuse
