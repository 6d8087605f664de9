// extended.heldout_fit (docs/fusion.md "Learning where the baseline did not
// learn"): which held-out samples move into training, and that the paper
// variant never moves any.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "predictor/errors.hpp"
#include "predictor/fusion_config.hpp"
#include "predictor/fusion_data.hpp"

namespace trajfuse {
namespace {

Sample sample(const std::string& scene, const std::string& agent, int t) {
  Sample s;
  s.scene = scene;
  s.agent = agent;
  s.id = scene + "/" + agent + "/" + std::to_string(t);
  return s;
}

// The FNV-1a 64 of the bytes (offset basis 0xcbf29ce484222325, prime
// 0x100000001b3) through the splitmix64 finaliser, written out from their
// definitions without predictor/fnv1a.hpp, as a number in [0, 1).
double unit_hash(const std::string& text) {
  unsigned long long h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  h += 0x9E3779B97F4A7C15ULL;
  h = (h ^ (h >> 30)) * 0xBF58476D1CE4E5B9ULL;
  h = (h ^ (h >> 27)) * 0x94D049BB133111EBULL;
  h ^= h >> 31;
  return static_cast<double>(h >> 11) / 9007199254740992.0;  // 2^53
}

std::vector<Sample> agents(int n_agents, int per_agent) {
  std::vector<Sample> out;
  for (int t = 0; t < per_agent; ++t) {
    for (int a = 0; a < n_agents; ++a) out.push_back(sample("town/2", "veh" + std::to_string(a), t));
  }
  return out;
}

TEST(HeldoutFit, MovesWholeAgentsWhoseHashIsBelowTheShareKeepingTheOrder) {
  std::vector<Sample> held = agents(400, 3), train = {sample("town/1", "a", 0)};
  const double fit = 0.75;
  const std::size_t moved = move_heldout_share(fit, held, train, "held.jsonl");
  EXPECT_EQ(moved + held.size(), 1200u);
  EXPECT_EQ(train.size(), 1 + moved);
  EXPECT_EQ(train.front().agent, "a");  // appended after the training samples
  for (std::size_t i = 1; i < train.size(); ++i) {
    EXPECT_LT(unit_hash(train[i].scene + "/" + train[i].agent), fit) << train[i].id;
  }
  for (const Sample& s : held) EXPECT_GE(unit_hash(s.scene + "/" + s.agent), fit) << s.id;
  // Whole agents: every agent's three samples are on one side.
  std::map<std::string, int> moved_per_agent;
  for (std::size_t i = 1; i < train.size(); ++i) ++moved_per_agent[train[i].agent];
  for (const auto& [agent, n] : moved_per_agent) EXPECT_EQ(n, 3) << agent;
  // About the share, over 400 agents (binomial sd 0.022).
  EXPECT_NEAR(static_cast<double>(moved) / 1200.0, fit, 0.07);
  // The order within each side is the file's.
  for (std::size_t i = 2; i < train.size(); ++i) {
    EXPECT_LE(std::stoi(train[i - 1].id.substr(train[i - 1].id.rfind('/') + 1)),
              std::stoi(train[i].id.substr(train[i].id.rfind('/') + 1)));
  }
}

TEST(HeldoutFit, DoesNotDependOnTheFileOrder) {
  std::vector<Sample> a = agents(60, 2), b = a, ta, tb;
  std::reverse(b.begin(), b.end());
  move_heldout_share(0.5, a, ta, "a");
  move_heldout_share(0.5, b, tb, "b");
  auto ids = [](const std::vector<Sample>& v) {
    std::vector<std::string> out;
    for (const auto& s : v) out.push_back(s.id);
    std::sort(out.begin(), out.end());
    return out;
  };
  EXPECT_EQ(ids(ta), ids(tb));
  EXPECT_EQ(ids(a), ids(b));
}

TEST(HeldoutFit, SamplesWithoutSceneAndAgentAreChosenByTheirId) {
  std::vector<Sample> held, train;
  for (int i = 0; i < 200; ++i) {
    Sample s;
    s.id = "rec" + std::to_string(i);
    held.push_back(s);
  }
  move_heldout_share(0.3, held, train, "held.jsonl");
  for (const Sample& s : train) EXPECT_LT(unit_hash(s.id), 0.3) << s.id;
  for (const Sample& s : held) EXPECT_GE(unit_hash(s.id), 0.3) << s.id;
}

TEST(HeldoutFit, ZeroMovesNothingAndLeavingNothingIsRefused) {
  std::vector<Sample> held = agents(10, 1), train;
  EXPECT_EQ(move_heldout_share(0.0, held, train, "held.jsonl"), 0u);
  EXPECT_EQ(held.size(), 10u);
  // One agent below any share above its hash: nothing would be left.
  std::vector<Sample> one = {sample("s", "only", 0)};
  const double h = unit_hash("s/only");
  if (h < 0.999) {
    try {
      move_heldout_share(std::min(0.999, h + 1e-3), one, train, "held.jsonl");
      FAIL() << "every held-out sample moved";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("held.jsonl: extended.heldout_fit"), std::string::npos) << e.what();
    }
  }
}

TEST(HeldoutFit, IsAnExtendedKeyInZeroToOneThatThePaperIgnores) {
  FusionConfig c = fusion_config_from_yaml("variant: extended\nextended:\n  heldout_fit: 0.75\n", "f.yaml");
  EXPECT_EQ(c.heldout_fit(), 0.75);
  EXPECT_EQ(fusion_config_to_json(c)["extended"]["heldout_fit"], 0.75);
  c = fusion_config_from_yaml("variant: paper\nextended:\n  heldout_fit: 0.75\n", "f.yaml");
  EXPECT_EQ(c.heldout_fit(), 0.0);
  // Absent: not written, so checkpoints without it keep their bytes.
  c = fusion_config_from_yaml("variant: extended\n", "f.yaml");
  EXPECT_FALSE(fusion_config_to_json(c)["extended"].contains("heldout_fit"));
  for (const char* bad : {"1", "-0.1", "1.5"}) {
    EXPECT_THROW(fusion_config_from_yaml(std::string("variant: extended\nextended:\n  heldout_fit: ") + bad + "\n",
                                         "f.yaml"),
                 InputError)
        << bad;
  }
}

}  // namespace
}  // namespace trajfuse
