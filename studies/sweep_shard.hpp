#pragma once
// Sharding a sweep (`--shard I/N`, I from 0 to N-1 like a Slurm array index):
// a job belongs to shard fnv1a64(id) mod N, a function of its id alone, so
// every machine computes the same partition and reordering or extending the
// grid never moves a job from one shard to another.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "predictor/fnv1a.hpp"  // shard_of hashes the id with it
#include "studies/sweep_grid.hpp"

namespace trajfuse::sim {

struct Shard {
  int index = 0;
  int count = 1;
  bool whole() const { return count == 1; }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

// Parses "I/N" with 0 <= I < N. Throws InputError naming the text.
Shard parse_shard(const std::string& text);

int shard_of(const std::string& job_id, int count);

// The jobs of `shard`, in their given order.
std::vector<SweepJob> select_shard(const std::vector<SweepJob>& jobs, const Shard& shard);

}  // namespace trajfuse::sim
