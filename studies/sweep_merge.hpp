#pragma once
// `trajfuse merge DIR...`: joins the outputs of a sweep's shards (each a
// `sweep --shard I/N` folder with its sweep.json) into the summary a
// single-machine sweep of the same config writes.
#include <string>
#include <vector>

namespace trajfuse::sim {

struct MergeResult {
  std::size_t jobs = 0;
  std::vector<std::string> failed_jobs;  // ids of jobs whose status is not ok
};

// Checks that the folders hold shards of one sweep (same config hash and shard
// count), each shard once, and every shard 0..N-1. A folder without
// sweep.json is an unfinished shard. Throws RuntimeFailure naming the missing
// or unfinished shards (and writes nothing), InputError for folders of
// different sweeps. Writes summary.json/md/csv into `out_dir`.
MergeResult merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace trajfuse::sim
