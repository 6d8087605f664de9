// The built-in nuScenes scene lists (formats/data/nuscenes_splits/*.txt, compiled
// in) and --split without a split file. Expectations are properties stated by
// the devkit and the nuScenes site (700 train, 150 val, disjoint, mini drawn
// from trainval), hashes of the devkit's text computed with Python's hashlib
// from two separately stored copies of splits.py, and Python computations over
// the data files, never the code's own output.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "formats/nuscenes_splits.hpp"
#include "predictor/json_io.hpp"
#include "predictor/sample.hpp"
#include "tests/formats/nuscenes_fixture.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

std::set<std::string> as_set(const std::vector<std::string>& v) { return {v.begin(), v.end()}; }

std::string joined(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (const auto& n : v) s += n + sep;
  return s;
}

std::string data_file(const std::string& list) {
  return test::source_dir() + "/formats/data/nuscenes_splits/" + list + ".txt";
}

// The scene names of a data file as Debian's Python reads them (comments and blank lines skipped).
std::string python_names(const std::string& list) {
  const auto r = test::run_command("/usr/bin/python3 -c \"import sys; print(''.join(l.strip() + chr(10) for l in "
                                   "open(sys.argv[1]) if l.strip() and not l.startswith('#')), end='')\" " +
                                   data_file(list));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out;
}

TEST(NuScenesSplitLists, TrainHasSevenHundredDistinctScenes) {
  const auto& train = nuscenes_train_scenes();
  EXPECT_EQ(train.size(), 700U);
  EXPECT_EQ(as_set(train).size(), 700U);
}

TEST(NuScenesSplitLists, ValHasOneHundredFiftyDistinctScenes) {
  const auto& val = nuscenes_val_scenes();
  EXPECT_EQ(val.size(), 150U);
  EXPECT_EQ(as_set(val).size(), 150U);
}

TEST(NuScenesSplitLists, EveryNameIsSceneAndFourDigits) {
  const std::regex name("scene-[0-9]{4}");
  for (const auto* list : {&nuscenes_train_scenes(), &nuscenes_val_scenes(), &nuscenes_mini_train_scenes(),
                           &nuscenes_mini_val_scenes()}) {
    for (const auto& n : *list) EXPECT_TRUE(std::regex_match(n, name)) << n;
  }
}

TEST(NuScenesSplitLists, TrainAndValAreDisjoint) {
  const auto val = as_set(nuscenes_val_scenes());
  for (const auto& n : nuscenes_train_scenes()) EXPECT_EQ(val.count(n), 0U) << n;
}

// The nuScenes site: "Mini (10 scenes) is a subset of trainval". mini_val lies in
// val; mini_train does not lie in train: the devkit puts scene-0553 and
// scene-0796 in val (its val list, rows 8 and 12), the other six in train.
TEST(NuScenesSplitLists, MiniScenesAreDrawnFromTrainval) {
  const auto train = as_set(nuscenes_train_scenes());
  const auto val = as_set(nuscenes_val_scenes());
  for (const auto& n : nuscenes_mini_val_scenes()) EXPECT_EQ(val.count(n), 1U) << n;
  std::set<std::string> in_train, in_val;
  for (const auto& n : nuscenes_mini_train_scenes()) {
    if (train.count(n) > 0) in_train.insert(n);
    if (val.count(n) > 0) in_val.insert(n);
  }
  EXPECT_EQ(in_train, (std::set<std::string>{"scene-0061", "scene-0655", "scene-0757", "scene-1077", "scene-1094",
                                             "scene-1100"}));
  EXPECT_EQ(in_val, (std::set<std::string>{"scene-0553", "scene-0796"}));
  EXPECT_EQ(nuscenes_mini_train_scenes().size() + nuscenes_mini_val_scenes().size(), 10U);
}

// SHA-256 of the devkit's lists written one name a line (what the export one-liner
// of docs/datasets.md writes), computed with hashlib from splits.py at commit
// 0334132b (train and val also checked name by name against a second stored copy).
TEST(NuScenesSplitLists, ListsEqualTheDevkitTextByHash) {
  EXPECT_EQ(scene_list_sha256(nuscenes_train_scenes()),
            "80e7f1b38e4973cc7531ab7df4a37a86b98b5140dcaf1c7600df7db553357314");
  EXPECT_EQ(scene_list_sha256(nuscenes_val_scenes()),
            "d93d05f110816360b4e7cd7f413241e3ef0de90d47adc2987becaf4a230d4359");
}

// The compiled-in lists are the data files, in order (no stale generated source).
TEST(NuScenesSplitLists, CompiledInListsEqualTheDataFiles) {
  EXPECT_EQ(joined(nuscenes_train_scenes(), "\n"), python_names("train"));
  EXPECT_EQ(joined(nuscenes_val_scenes(), "\n"), python_names("val"));
  EXPECT_EQ(joined(nuscenes_mini_train_scenes(), "\n"), python_names("mini_train"));
  EXPECT_EQ(joined(nuscenes_mini_val_scenes(), "\n"), python_names("mini_val"));
}

TEST(NuScenesSplitLists, TrainAndValResolveWithoutASplitFile) {
  const auto val = resolve_split("val", "", 0.1, 0);
  EXPECT_EQ(val.scenes.size(), 150U);
  EXPECT_EQ(as_set(val.scenes), as_set(nuscenes_val_scenes()));
  EXPECT_EQ(val.list_source, "built-in (nuScenes devkit splits.py)");
  EXPECT_EQ(val.use, "evaluation");
  const auto train = resolve_split("train", "", 0.1, 0);
  EXPECT_EQ(as_set(train.scenes), as_set(nuscenes_train_scenes()));
  EXPECT_EQ(train.use, "training");
}

TEST(NuScenesSplitLists, ASplitFileReplacesTheBuiltInList) {
  test::TempDir dir;
  test::write_file(dir.file("val.txt"), "# my own val\nscene-0077\nscene-0003\n");
  const auto sel = resolve_split("val", dir.file("val.txt"), 0.1, 0);
  EXPECT_EQ(sel.scenes, (std::vector<std::string>{"scene-0003", "scene-0077"}));
  EXPECT_EQ(sel.list_source, dir.file("val.txt"));
  const auto fit = resolve_split("train_fit", dir.file("val.txt"), 0.5, 0);
  EXPECT_EQ(fit.scenes.size(), 1U);  // round-half-up(0.5 * 2) = 1 held out of the file's 2
}

// round-half-up(0.1 x 700) = 70 held out; fit and held-out partition train.
TEST(NuScenesSplitLists, HeldOutCarveOfTrainHoldsSeventyScenes) {
  const auto fit = resolve_split("train_fit", "", 0.1, 0);
  const auto held = resolve_split("train_held_out", "", 0.1, 0);
  EXPECT_EQ(held.scenes.size(), 70U);
  EXPECT_EQ(fit.scenes.size(), 630U);
  std::vector<std::string> both;
  std::set_intersection(fit.scenes.begin(), fit.scenes.end(), held.scenes.begin(), held.scenes.end(),
                        std::back_inserter(both));
  EXPECT_TRUE(both.empty());
  std::set<std::string> all = as_set(fit.scenes);
  all.insert(held.scenes.begin(), held.scenes.end());
  EXPECT_EQ(all, as_set(nuscenes_train_scenes()));
  EXPECT_EQ(held.use, "checkpoint selection");
  EXPECT_EQ(fit.use, "training");
}

// The documented rule (docs/datasets.md, "Splits") run by hashlib over the data file.
TEST(NuScenesSplitLists, HeldOutCarveOfTrainMatchesPython) {
  const auto r = test::run_command(
      "/usr/bin/python3 -c \"import sys, hashlib; n=[l.strip() for l in open(sys.argv[1]) if l.strip() and not "
      "l.startswith('#')]; h=sorted(n, key=lambda s: (hashlib.sha256(('0:'+s).encode()).hexdigest(), s))"
      "[:int(0.1*len(n)+0.5)]; print(' '.join(sorted(h)))\" " +
      data_file("train"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto held = resolve_split("train_held_out", "", 0.1, 0).scenes;
  std::string mine = joined(held, " ");
  mine.back() = '\n';
  EXPECT_EQ(mine, r.out);
}

// Import with --split val and no split file. Fixture scenes renamed by hand from
// the lists: scene-0001 (train, the first train name), scene-0003 and scene-1073
// (val, its first and last names), scene-0553 (val), scene-0077 (the devkit's
// test list: neither). Samples per scene from the standard fixture's hand count
// (test_nuscenes_import.cpp): the 24-frame scene 19, the 16-frame scene 4, the
// 10-frame scene 0.
class NuScenesBuiltInSplitImport : public ::testing::Test {
 protected:
  void SetUp() override {
    auto fx = test::standard_nuscenes_fixture();
    ASSERT_EQ(fx.scenes.size(), 3U);
    fx.scenes[0].name = "scene-0001";  // 24 frames: 19 samples
    fx.scenes[1].name = "scene-1073";  // 16 frames: 4 samples
    fx.scenes[2].name = "scene-0553";  // 10 frames: 0 samples
    auto copy = fx.scenes[1];
    copy.name = "scene-0003";
    fx.scenes.push_back(copy);  // 4 samples
    copy.name = "scene-0077";
    fx.scenes.push_back(copy);  // 4 samples, in no built-in list
    fx.write(dir_.path().string(), "v1.0-trainval");
  }
  test::CommandResult import(const std::string& split, const std::string& extra = "") const {
    return test::run_cli("import nuscenes --dataroot " + dir_.path().string() + " --version v1.0-trainval --split " +
                         split + extra + " --out " + dir_.file("samples.jsonl"));
  }
  std::set<std::string> scenes_of_samples() const {
    std::set<std::string> s;
    for (const auto& sample : read_samples(dir_.file("samples.jsonl"))) s.insert(sample.scene);
    return s;
  }
  test::TempDir dir_;
};

TEST_F(NuScenesBuiltInSplitImport, ValTakesExactlyTheFixtureScenesInVal) {
  const auto r = import("val");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_samples(dir_.file("samples.jsonl")).size(), 4U + 4U + 0U);
  EXPECT_EQ(scenes_of_samples(), (std::set<std::string>{"scene-0003", "scene-1073"}));
  const auto m = read_json_file(dir_.file("samples.jsonl.manifest.json"));
  EXPECT_EQ(m["split"]["list_source"], "built-in (nuScenes devkit splits.py)");
  EXPECT_EQ(m["split"]["scenes_listed"], 150);
  EXPECT_EQ(m["split"]["scenes_present"], 3);  // 0003, 0553, 1073
  EXPECT_EQ(m["split"]["use"], "evaluation");
  EXPECT_EQ(m["split"]["list_sha256"], "d93d05f110816360b4e7cd7f413241e3ef0de90d47adc2987becaf4a230d4359");
}

TEST_F(NuScenesBuiltInSplitImport, TrainTakesExactlyTheFixtureScenesInTrain) {
  const auto r = import("train");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_samples(dir_.file("samples.jsonl")).size(), 19U);
  EXPECT_EQ(scenes_of_samples(), (std::set<std::string>{"scene-0001"}));
}

TEST_F(NuScenesBuiltInSplitImport, SplitFileStillOverridesTheBuiltInList) {
  test::write_file(dir_.file("val.txt"), "scene-0077\n");
  const auto r = import("val", " --split-file " + dir_.file("val.txt"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(scenes_of_samples(), (std::set<std::string>{"scene-0077"}));
  const auto m = read_json_file(dir_.file("samples.jsonl.manifest.json"));
  EXPECT_EQ(m["split"]["list_source"], dir_.file("val.txt"));
  // sha256 of the bytes "scene-0077\n" (coreutils: printf 'scene-0077\n' | sha256sum)
  const auto sum = test::run_command("printf 'scene-0077\\n' | sha256sum | cut -c1-64");
  EXPECT_EQ(m["split"]["list_sha256"].get<std::string>() + "\n", sum.out);
}

}  // namespace
}  // namespace trajfuse
