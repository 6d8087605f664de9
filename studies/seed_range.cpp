#include "studies/seed_range.hpp"

#include <charconv>

#include "predictor/errors.hpp"

namespace trajfuse::sim {

namespace {

bool parse_seed(std::string_view s, std::int64_t& v) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && s.front() != '-' && ec == std::errc() && end == s.data() + s.size();
}

}  // namespace

std::vector<std::int64_t> parse_seed_range(std::string_view text, std::int64_t max_count, const std::string& what) {
  const std::string quoted = (what.empty() ? "" : what + " ") + "'" + std::string(text) + "'";
  std::int64_t a = 0, b = 0;
  const auto dots = text.find("..");
  const bool ok = dots == std::string_view::npos
                      ? parse_seed(text, a) && (b = a, true)
                      : parse_seed(text.substr(0, dots), a) && parse_seed(text.substr(dots + 2), b);
  if (!ok) throw InputError(quoted + " is not a seed N or a range A..B (whole numbers from 0 to 2147483647)");
  if (a > kMaxSeed || b > kMaxSeed) throw InputError(quoted + ": seeds go up to 2147483647");
  if (a > b) throw InputError(quoted + " is an empty range (the first seed is above the last)");
  if (b - a + 1 > max_count) {
    throw InputError(quoted + " holds " + std::to_string(b - a + 1) + " seeds; at most " + std::to_string(max_count) +
                     " are allowed (docs/validation.md, \"Limits\")");
  }
  std::vector<std::int64_t> seeds;
  seeds.reserve(static_cast<std::size_t>(b - a + 1));
  for (std::int64_t s = a; s <= b; ++s) seeds.push_back(s);
  return seeds;
}

}  // namespace trajfuse::sim
