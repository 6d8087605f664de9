// Same scenario and seed -> byte-identical tracks, samples and manifest;
// another seed -> other traffic. The highway family is used because its
// stressors draw random vehicles and magnitudes on top of SUMO's randomness.
#include <gtest/gtest.h>

#include <set>

#include "predictor/sample.hpp"
#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

using namespace test;

std::string run(const TempDir& out, int seed) {
  const auto r = simulate("--scenario " + scenario_file("highway") + " --seed " + std::to_string(seed) +
                          " --warmup 30 --duration 40 --out " + out.path().string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.err;
}

TEST(SimulateDeterminism, SameSeedGivesByteIdenticalOutputsAndOtherSeedsDiffer) {
  TempDir a, b, c;
  run(a, 5);
  run(b, 5);
  run(c, 6);
  for (const char* f : {"tracks.csv", "samples.jsonl", "manifest.json"}) {
    EXPECT_EQ(read_file(a.file(f)), read_file(b.file(f))) << f << " differs between two runs with seed 5";
  }
  EXPECT_NE(read_file(a.file("tracks.csv")), read_file(c.file("tracks.csv")));
  EXPECT_NE(read_file(a.file("samples.jsonl")), read_file(c.file("samples.jsonl")));

  // Ids are scenario/seed/agent/t and unique.
  std::set<std::string> ids;
  for (const auto& s : read_samples(a.file("samples.jsonl"))) {
    EXPECT_EQ(s.id.rfind("highway/5/" + s.agent + "/", 0), 0u) << s.id;
    EXPECT_EQ(s.id, "highway/5/" + s.agent + "/" + std::to_string(std::llround(s.t * 1000)));
    EXPECT_TRUE(ids.insert(s.id).second) << "duplicate id " << s.id;
  }
  EXPECT_FALSE(ids.empty());
}

}  // namespace
}  // namespace trajfuse::sim
