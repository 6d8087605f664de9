// The table-driven strict reader: each expected message is written out by
// hand from the YAML text (line numbers counted in the literal).
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "predictor/config_keys.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {
namespace {

struct Settings {
  double dt = 0.5;
  int history = 8;
  bool on = false;
  std::string name = "a";
  std::string mode = "fast";
  std::vector<int> sizes = {4};
  std::array<double, 3> gains = {1, 1, 1};
};

void declare(ConfigKeys& k, Settings& s) {
  k.add("sample.dt", s.dt, {positive()})
      .add("sample.history", s.history, {between(3, 32)})
      .add("flags.on", s.on)
      .add_required("name", s.name)
      .add_choice("flags.mode", s.mode, {"fast", "slow", "exact"})
      .add("net.sizes", s.sizes, {at_least(1)})
      .add("net.gains", s.gains, {non_negative()});
}

std::string read_error(const std::string& yaml) {
  Settings s;
  ConfigKeys k;
  declare(k, s);
  try {
    k.read(load_yaml_text(yaml, "c.yaml"), "c.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigKeys, ReadsNestedKeysIntoTheirMembers) {
  Settings s;
  ConfigKeys k;
  declare(k, s);
  k.read(load_yaml_text("sample:\n  dt: 0.25\n  history: 4\nflags:\n  on: true\n  mode: slow\nname: b\n"
                        "net:\n  sizes: [2, 3]\n  gains: [0, 0.5, 2]\n",
                        "c.yaml"),
         "c.yaml");
  EXPECT_EQ(s.dt, 0.25);
  EXPECT_EQ(s.history, 4);
  EXPECT_TRUE(s.on);
  EXPECT_EQ(s.mode, "slow");
  EXPECT_EQ(s.name, "b");
  EXPECT_EQ(s.sizes, (std::vector<int>{2, 3}));
  EXPECT_EQ(s.gains, (std::array<double, 3>{0, 0.5, 2}));
}

TEST(ConfigKeys, AbsentKeysKeepTheirDefaults) {
  Settings s;
  ConfigKeys k;
  declare(k, s);
  k.read(load_yaml_text("sample:\n  dt: 1\n", "c.yaml"), "c.yaml");
  EXPECT_EQ(s.dt, 1.0);
  EXPECT_EQ(s.history, 8);
  EXPECT_EQ(s.mode, "fast");
}

TEST(ConfigKeys, UnknownKeysAreRefusedWithTheirLineAndPath) {
  EXPECT_EQ(read_error("sample:\n  dt: 1\n  dtt: 2\n"), "c.yaml:3: unknown key 'sample.dtt'");
  EXPECT_EQ(read_error("sample:\n  dt: 1\nsampel:\n  dt: 1\n"), "c.yaml:3: unknown key 'sampel'");
}

TEST(ConfigKeys, BrokenRulesNameTheLineOfTheValue) {
  EXPECT_EQ(read_error("sample:\n  dt: 0\n"), "c.yaml:2: key 'sample.dt' must be positive");
  EXPECT_EQ(read_error("\nsample:\n  history: 40\n"), "c.yaml:3: key 'sample.history' must be between 3 and 32");
  EXPECT_EQ(read_error("net:\n  sizes: [1, 0]\n"), "c.yaml:2: key 'net.sizes' must be at least 1");
  EXPECT_EQ(read_error("net:\n  gains: [1, -1, 1]\n"), "c.yaml:2: key 'net.gains' must be >= 0");
  EXPECT_EQ(read_error("name: ''\n"), "c.yaml:1: key 'name' must not be empty");
  EXPECT_EQ(read_error("flags:\n  mode: quick\n"), "c.yaml:2: key 'flags.mode' is 'quick', expected fast, slow or exact");
}

TEST(ConfigKeys, WrongTypesAndShapesAreRefused) {
  EXPECT_EQ(read_error("sample:\n  history: 2.5\n"), "c.yaml:2: key 'sample.history' must be a whole number");
  EXPECT_EQ(read_error("net:\n  gains: [1, 2]\n"), "c.yaml:2: key 'net.gains' must be a list of 3 numbers");
  EXPECT_EQ(read_error("sample: 3\n"), "c.yaml:1: 'sample' must be a mapping of keys to values");
}

TEST(ConfigKeys, ValidateChecksAConfigBuiltInCodeWithoutALine) {
  Settings s;
  s.history = 2;
  ConfigKeys k;
  declare(k, s);
  try {
    k.validate("built");
    FAIL() << "history 2 passed";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "built: key 'sample.history' must be between 3 and 32");
  }
  s.history = 3;
  EXPECT_NO_THROW(k.validate("built"));
}

TEST(ConfigKeys, CustomKeysAndSectionsAreReadByTheirOwners) {
  int seen = 0;
  std::string inner;
  ConfigKeys k;
  k.add_custom("a.b", [&](YamlMap& m, const std::string& key) {
     int v = 0;
     m.read(key, v);
     seen = v * 2;
   }).add_section("c", [&](YamlMap& m) {
    m.read("d", inner);
    m.finish();
  });
  k.read(load_yaml_text("a:\n  b: 21\nc:\n  d: x\n", "c.yaml"), "c.yaml");
  EXPECT_EQ(seen, 42);
  EXPECT_EQ(inner, "x");
  ConfigKeys k2;
  k2.add_section("c", [&](YamlMap& m) { m.finish(); });
  try {
    k2.read(load_yaml_text("c:\n  e: 1\n", "c.yaml"), "c.yaml");
    FAIL() << "unknown key in an owned section passed";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "c.yaml:2: unknown key 'c.e'");
  }
}

}  // namespace
}  // namespace trajfuse
