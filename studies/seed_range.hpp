#pragma once
// The one parser of a seed range, "N" or "A..B" (inclusive), in decimal
// digits: `closed-loop --seeds` and the `seeds:` of sweep and stress configs.
// The largest seed is SUMO's (a signed 32-bit int). A range holds at most
// `max_count` seeds, checked before any seed is listed, so "0..2147483647" is
// an error at once instead of 16 GB of seeds (docs/validation.md, "Limits").
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace trajfuse::sim {

inline constexpr std::int64_t kMaxSeed = 2147483647;
// Seeds one `closed-loop --seeds` range may hold (a sweep's limit is its jobs, kMaxSweepJobs).
inline constexpr std::int64_t kMaxSeedsInRange = 100000;

// Throws InputError "<what> '<text>' <reason>" (`what` may be empty), e.g.
// "--seeds: '3..1' is an empty range (the first seed is above the last)".
std::vector<std::int64_t> parse_seed_range(std::string_view text, std::int64_t max_count, const std::string& what);

}  // namespace trajfuse::sim
