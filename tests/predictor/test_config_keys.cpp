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

// A document of entries for the list and map tables: each entry has a name,
// a weight > 0 (default 1) and a "must" flag.
struct Item {
  std::string name;
  double weight = 1;
  bool must = false;
};

struct Doc {
  std::vector<Item> list;
  std::vector<std::pair<std::string, Item>> named;
  double scale = 1;
};

void declare_item(ConfigKeys& k, Item& it) {
  k.add("name", it.name).add("weight", it.weight, {positive()}).add("must", it.must);
}

void declare_doc(ConfigKeys& k, Doc& d, ConfigKeys::EntriesRule list_rule = {}) {
  k.add("scale", d.scale, {positive()})
      .add_list("items", [&d](ConfigKeys& e, const ConfigKeys::EntryInfo&) { declare_item(e, d.list.emplace_back()); },
                list_rule)
      .add_map("sets.named", [&d](ConfigKeys& e, const ConfigKeys::EntryInfo& info) {
        if (info.name == "bad name") throw InputError(info.where + ": name '" + info.name + "' has a space");
        d.named.emplace_back(info.name, Item{});
        declare_item(e, d.named.back().second);
      });
}

std::string doc_error(const std::string& yaml, ConfigKeys::EntriesRule list_rule = {}) {
  Doc d;
  ConfigKeys k;
  declare_doc(k, d, std::move(list_rule));
  try {
    k.read(load_yaml_text(yaml, "d.yaml"), "d.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigKeys, ListAndMapEntriesAreReadInDocumentOrder) {
  Doc d;
  ConfigKeys k;
  declare_doc(k, d);
  k.read(load_yaml_text("items:\n  - name: a\n    weight: 2\n  - name: b\n    must: true\n"
                        "sets:\n  named:\n    z: {weight: 3}\n    y: {}\n",
                        "d.yaml"),
         "d.yaml");
  ASSERT_EQ(d.list.size(), 2u);
  EXPECT_EQ(d.list[0].name, "a");
  EXPECT_EQ(d.list[0].weight, 2.0);
  EXPECT_FALSE(d.list[0].must);
  EXPECT_EQ(d.list[1].name, "b");
  EXPECT_EQ(d.list[1].weight, 1.0);  // the default
  EXPECT_TRUE(d.list[1].must);
  ASSERT_EQ(d.named.size(), 2u);
  EXPECT_EQ(d.named[0].first, "z");  // document order, not sorted
  EXPECT_EQ(d.named[0].second.weight, 3.0);
  EXPECT_EQ(d.named[1].first, "y");
  EXPECT_EQ(d.named[1].second.weight, 1.0);
}

TEST(ConfigKeys, AbsentOrNullEntriesAreAnEmptyListUnlessRequired) {
  Doc d;
  ConfigKeys k;
  declare_doc(k, d);
  k.read(load_yaml_text("items:\nscale: 2\n", "d.yaml"), "d.yaml");
  EXPECT_TRUE(d.list.empty());
  EXPECT_TRUE(d.named.empty());
  EXPECT_EQ(doc_error("scale: 2\n", {"must list items", 1, "is required here"}), "d.yaml:1: key 'items' is required here");
  EXPECT_EQ(doc_error("items: null\n", {"must list items", 1, ""}), "d.yaml:1: key 'items' must list items");
  EXPECT_EQ(doc_error("items: []\n", {"must list items", 1, ""}), "d.yaml:1: key 'items' must list items");
}

TEST(ConfigKeys, EntryErrorsNameFileLineAndTheEntrysKeyPath) {
  // Line numbers counted in the literals: items starts on line 1.
  EXPECT_EQ(doc_error("items:\n  - name: a\n  - name: b\n    wieght: 2\n"), "d.yaml:4: unknown key 'items[1].wieght'");
  EXPECT_EQ(doc_error("items:\n  - name: a\n    weight: -1\n"), "d.yaml:3: key 'items[0].weight' must be positive");
  EXPECT_EQ(doc_error("items:\n  - name: a\n  - must: 3\n"), "d.yaml:3: key 'items[1].must' must be true or false");
  EXPECT_EQ(doc_error("\nsets:\n  named:\n    x: {}\n    y:\n      name: q\n      extra: 1\n"),
            "d.yaml:7: unknown key 'sets.named.y.extra'");
  EXPECT_EQ(doc_error("sets:\n  named:\n    x:\n      weight: 0\n"), "d.yaml:4: key 'sets.named.x.weight' must be positive");
  EXPECT_EQ(doc_error("sets:\n  named:\n    ok: {}\n    bad name: {}\n"), "d.yaml:4: name 'bad name' has a space");
}

TEST(ConfigKeys, EntriesOfTheWrongShapeAreRefused) {
  EXPECT_EQ(doc_error("items: 3\n"), "d.yaml:1: key 'items' must be a list of entries");
  EXPECT_EQ(doc_error("items:\n  a: 1\n"), "d.yaml:2: key 'items' must be a list of entries");
  EXPECT_EQ(doc_error("sets:\n  named: [1]\n"), "d.yaml:2: key 'sets.named' must be a mapping of names to entries");
  EXPECT_EQ(doc_error("items:\n  - name: a\n  - 7\n"), "d.yaml:3: 'items[1]' must be a mapping of keys to values");
  EXPECT_EQ(doc_error("sets:\n  named:\n    ? [a, b]\n    : {}\n"),
            "d.yaml:3: key 'sets.named' holds an entry whose name is not a scalar");
}

TEST(ConfigKeys, AnEntrysDefaultThatBreaksARuleNamesTheEntrysLine) {
  std::vector<std::string> names;
  ConfigKeys k2;
  k2.add_list("items", [&names](ConfigKeys& e, const ConfigKeys::EntryInfo&) { e.add_required("name", names.emplace_back()); });
  try {
    k2.read(load_yaml_text("items:\n  - name: a\n  - {}\n", "d.yaml"), "d.yaml");
    FAIL() << "an entry without its required name passed";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "d.yaml:3: key 'items[1].name' must not be empty");
  }
}

TEST(ConfigKeys, ChecksRunWhereTheyAreDeclaredAndNameTheLine) {
  double lo = 0, hi = 1;
  ConfigKeys k;
  k.add("range.lo", lo).add("range.hi", hi).add_check("range", [&](YamlMap& m) {
    if (!(lo < hi)) m.fail("hi", "must be above lo");
  });
  k.read(load_yaml_text("range:\n  lo: 1\n  hi: 2\n", "r.yaml"), "r.yaml");
  EXPECT_EQ(lo, 1.0);
  EXPECT_EQ(hi, 2.0);
  try {
    k.read(load_yaml_text("range:\n  lo: 3\n  hi: 2\n", "r.yaml"), "r.yaml");
    FAIL() << "lo above hi passed";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "r.yaml:3: key 'range.hi' must be above lo");
  }
  // A check on the root sees the whole document's keys.
  ConfigKeys root;
  std::string mode = "a";
  root.add("mode", mode).add_check("", [&](YamlMap& m) {
    if (mode == "b") m.fail("mode", "b is retired");
  });
  try {
    root.read(load_yaml_text("\nmode: b\n", "r.yaml"), "r.yaml");
    FAIL() << "mode b passed";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "r.yaml:2: key 'mode' b is retired");
  }
}

}  // namespace
}  // namespace trajfuse
