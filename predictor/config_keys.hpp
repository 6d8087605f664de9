#pragma once
// One table of a config's keys, declared once and used twice: to read a YAML
// document strictly (every key known, every value of the right type and within
// its rules, errors with file, line and key path) and to validate a config
// built in code (errors with the key path). Each config reader declares its
// keys here instead of repeating the read / finish / validate shape by hand.
//
//   FusionConfig c;
//   ConfigKeys keys;
//   keys.add("training.epochs", c.epochs, {at_least(1)})
//       .add("training.adam.beta1", c.adam.beta1, {half_open_unit()});
//   keys.read(doc, file);     // or keys.validate(where) for a config built in code
//
// The table holds references: it lives no longer than the config it describes.
#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "predictor/config_reader.hpp"

namespace trajfuse {

// A rule a number obeys, with the words an error uses ("must be positive").
struct ValueRule {
  std::function<bool(double)> ok;
  std::string what;
};

ValueRule positive();                        // > 0
ValueRule non_negative();                    // >= 0
ValueRule at_least(double lo);               // >= lo, "must be at least lo"
ValueRule between(double lo, double hi);     // [lo, hi]
ValueRule half_open_unit();                  // [0, 1)
ValueRule closed_unit();                     // [0, 1]
ValueRule rule(std::function<bool(double)> ok, std::string what);

// One entry of a list or map of entries: its index (document order), its
// name (a map's key, "" in a list), its key path ("gate[2]",
// "families.cut_in") and where it stands ("file:line" of the entry, of its
// name for a map).
struct ConfigEntryInfo {
  std::size_t index = 0;
  std::string name;
  std::string path;
  std::string where;
};
// The shape a list or map of entries must have. `not_entries` is what an
// error says when the value is not a list (map) or has fewer than
// `min_entries` entries ("" = a generic wording); `missing`, when not "",
// makes the key required and is what its absence says.
struct ConfigEntriesRule {
  std::string not_entries;
  std::size_t min_entries = 0;
  std::string missing;
};

class ConfigKeys {
 public:
  using Rules = std::vector<ValueRule>;
  // Reads the value of one key itself (a name to convert, a list of entries);
  // `map` is the section that holds `key`. Throws through map.fail().
  using CustomRead = std::function<void(YamlMap& map, const std::string& key)>;
  // Reads a whole section itself (it must finish() the map).
  using SectionRead = std::function<void(YamlMap& section)>;
  // A rule across keys of one section, run where it is declared (after the
  // keys declared before it are read); it reports through section.fail(), so
  // the error has the file, line and key path. Reading only: validate() of a
  // config built in code does not run it.
  using Check = std::function<void(YamlMap& section)>;

  using EntryInfo = ConfigEntryInfo;
  using EntriesRule = ConfigEntriesRule;
  // Declares the keys of one entry into `keys`, bound to an object the
  // callback owns (say list.emplace_back()); it may throw InputError naming
  // entry.where (a bad name, say).
  using EntryKeys = std::function<void(ConfigKeys& keys, const EntryInfo& entry)>;

  ConfigKeys();
  ~ConfigKeys();
  ConfigKeys(const ConfigKeys&) = delete;
  ConfigKeys& operator=(const ConfigKeys&) = delete;

  // `path` is dotted ("training.adam.beta1"); its sections are declared with it.
  // Rules on a list or array apply to every element.
  ConfigKeys& add(const std::string& path, double& value, Rules rules = {});
  ConfigKeys& add(const std::string& path, int& value, Rules rules = {});
  ConfigKeys& add(const std::string& path, bool& value);
  ConfigKeys& add(const std::string& path, std::string& value);
  ConfigKeys& add(const std::string& path, std::vector<double>& value, Rules rules = {});
  ConfigKeys& add(const std::string& path, std::vector<int>& value, Rules rules = {});
  ConfigKeys& add(const std::string& path, std::vector<std::string>& value);
  template <std::size_t N>
  ConfigKeys& add(const std::string& path, std::array<double, N>& value, Rules rules = {}) {
    return add_fixed(path, std::span<double>(value), std::move(rules));
  }
  // A string that must not be empty ("must not be empty").
  ConfigKeys& add_required(const std::string& path, std::string& value);
  // A string that must be one of `choices` ("is 'x', expected a, b or c").
  ConfigKeys& add_choice(const std::string& path, std::string& value, std::vector<std::string> choices);
  ConfigKeys& add_custom(const std::string& path, CustomRead read);
  ConfigKeys& add_section(const std::string& path, SectionRead read);
  // A list of mappings (a map of names to mappings), each entry read strictly
  // with its own table: unknown keys, types and rules are errors naming the
  // file, the line and the entry's key path ("transfer.predictors[1].top_k");
  // a default that breaks a rule names the entry's line. Null or absent is an
  // empty list unless `rule` says otherwise.
  ConfigKeys& add_list(const std::string& path, EntryKeys declare, EntriesRule rule = {});
  ConfigKeys& add_map(const std::string& path, EntryKeys declare, EntriesRule rule = {});
  // `section_path` is the dotted path of a section ("" = the table's root).
  ConfigKeys& add_check(const std::string& section_path, Check check);

  // Strict read of a whole document (`file` names it in errors).
  void read(const YAML::Node& root, const std::string& file);
  // The same inside a map the caller owns (the caller calls root.finish()).
  void read_into(YamlMap& root);
  // Throws InputError("<where>: key '<path>' <what>") for the first value that
  // breaks one of its rules (choices included), in declaration order.
  void validate(const std::string& where) const;

 private:
  struct Section;
  struct Entry;
  ConfigKeys& add_fixed(const std::string& path, std::span<double> value, Rules rules);
  ConfigKeys& add_entry(const std::string& path, Entry entry);
  void read_section(YamlMap& map, const Section& section) const;
  Section* section_at(const std::string& path, std::size_t end);
  ConfigKeys& add_entries(const std::string& path, bool is_map, EntryKeys declare, EntriesRule rule);
  // validate() with `where` and a key-path prefix (an entry's "gate[2].").
  void check_values(const std::string& where, const std::string& prefix) const;
  std::unique_ptr<Section> root_;
  std::vector<const Entry*> entries_;  // declaration order, for validate()
};

}  // namespace trajfuse
