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

class ConfigKeys {
 public:
  using Rules = std::vector<ValueRule>;
  // Reads the value of one key itself (a name to convert, a list of entries);
  // `map` is the section that holds `key`. Throws through map.fail().
  using CustomRead = std::function<void(YamlMap& map, const std::string& key)>;
  // Reads a whole section itself (it must finish() the map).
  using SectionRead = std::function<void(YamlMap& section)>;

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
  std::unique_ptr<Section> root_;
  std::vector<const Entry*> entries_;  // declaration order, for validate()
};

}  // namespace trajfuse
