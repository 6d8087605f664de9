#include "studies/sweep_shard.hpp"

#include <charconv>

#include "predictor/errors.hpp"

namespace trajfuse::sim {

namespace {
bool parse_int(std::string_view s, int& v) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}
}  // namespace

Shard parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  Shard s;
  if (slash == std::string::npos || !parse_int(std::string_view(text).substr(0, slash), s.index) ||
      !parse_int(std::string_view(text).substr(slash + 1), s.count) || s.count < 1 || s.index < 0 ||
      s.index >= s.count) {
    throw InputError("--shard " + text + ": expected I/N with 0 <= I < N (e.g. 0/4, the Slurm array index first)");
  }
  return s;
}

int shard_of(const std::string& job_id, int count) {
  return static_cast<int>(fnv1a64(job_id) % static_cast<std::uint64_t>(count));
}

std::vector<SweepJob> select_shard(const std::vector<SweepJob>& jobs, const Shard& shard) {
  std::vector<SweepJob> out;
  for (const auto& j : jobs) {
    if (shard_of(j.id, shard.count) == shard.index) out.push_back(j);
  }
  return out;
}

}  // namespace trajfuse::sim
