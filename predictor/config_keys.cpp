#include "predictor/config_keys.hpp"

#include <cmath>
#include <cstdio>

#include "predictor/errors.hpp"

namespace trajfuse {

namespace {

std::string number_text(double x) {
  if (std::floor(x) == x && std::fabs(x) < 1e15) return std::to_string(static_cast<long long>(x));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// The first rule `x` breaks, or nullptr.
const ValueRule* broken_rule(const std::vector<ValueRule>& rules, double x) {
  for (const auto& r : rules) {
    if (!r.ok(x)) return &r;
  }
  return nullptr;
}

std::string choice_list(const std::vector<std::string>& choices) {
  std::string out;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) out += i + 1 == choices.size() ? " or " : ", ";
    out += choices[i];
  }
  return out;
}

// What `broken` of an entry says: the first rule the value (or, for a list,
// the first element) breaks, "" when none. `value` outlives the table.
template <class T>
std::function<std::string()> scalar_check(const T& value, std::vector<ValueRule> rules) {
  return [&value, rules = std::move(rules)] {
    const ValueRule* r = broken_rule(rules, static_cast<double>(value));
    return r ? r->what : std::string();
  };
}

template <class List>
std::function<std::string()> element_check(List values, std::vector<ValueRule> rules) {
  return [values, rules = std::move(rules)] {
    for (const auto& x : *values) {
      if (const ValueRule* r = broken_rule(rules, static_cast<double>(x))) return r->what;
    }
    return std::string();
  };
}

}  // namespace

ValueRule positive() {
  return {[](double x) { return x > 0; }, "must be positive"};
}
ValueRule non_negative() {
  return {[](double x) { return x >= 0; }, "must be >= 0"};
}
ValueRule at_least(double lo) {
  return {[lo](double x) { return x >= lo; }, "must be at least " + number_text(lo)};
}
ValueRule between(double lo, double hi) {
  return {[lo, hi](double x) { return x >= lo && x <= hi; },
          "must be between " + number_text(lo) + " and " + number_text(hi)};
}
ValueRule half_open_unit() {
  return {[](double x) { return x >= 0 && x < 1; }, "must be in [0, 1)"};
}
ValueRule closed_unit() {
  return {[](double x) { return x >= 0 && x <= 1; }, "must be in [0, 1]"};
}
ValueRule rule(std::function<bool(double)> ok, std::string what) { return {std::move(ok), std::move(what)}; }

// One declared key: how to read it from its section and which rule (if any)
// its current value breaks ("" when none).
struct ConfigKeys::Entry {
  std::string path;
  std::string key;
  CustomRead read;
  std::function<std::string()> broken;
};

struct ConfigKeys::Section {
  struct Item {
    std::string name;
    std::unique_ptr<Entry> entry;      // a key of this section, or
    std::unique_ptr<Section> section;  // a declared sub-section, or
    SectionRead section_read;          // a sub-section read by its owner
  };
  std::vector<Item> items;

  Section* child(const std::string& name) {
    for (auto& it : items) {
      if (it.section && it.name == name) return it.section.get();
    }
    items.push_back(Item{name, nullptr, std::make_unique<Section>(), nullptr});
    return items.back().section.get();
  }
};

ConfigKeys::ConfigKeys() : root_(std::make_unique<Section>()) {}
ConfigKeys::~ConfigKeys() = default;

ConfigKeys& ConfigKeys::add_entry(const std::string& path, Entry entry) {
  Section* s = root_.get();
  std::size_t start = 0;
  for (std::size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', start)) {
    s = s->child(path.substr(start, dot - start));
    start = dot + 1;
  }
  entry.path = path;
  entry.key = path.substr(start);
  s->items.push_back(Section::Item{entry.key, std::make_unique<Entry>(std::move(entry)), nullptr, nullptr});
  entries_.push_back(s->items.back().entry.get());
  return *this;
}

ConfigKeys& ConfigKeys::add(const std::string& path, double& value, Rules rules) {
  Entry e;
  e.read = [&value](YamlMap& m, const std::string& k) { m.read(k, value); };
  e.broken = scalar_check(value, std::move(rules));
  return add_entry(path, std::move(e));
}

ConfigKeys& ConfigKeys::add(const std::string& path, int& value, Rules rules) {
  Entry e;
  e.read = [&value](YamlMap& m, const std::string& k) { m.read(k, value); };
  e.broken = scalar_check(value, std::move(rules));
  return add_entry(path, std::move(e));
}

ConfigKeys& ConfigKeys::add(const std::string& path, bool& value) {
  Entry e;
  e.read = [&value](YamlMap& m, const std::string& k) { m.read(k, value); };
  return add_entry(path, std::move(e));
}

ConfigKeys& ConfigKeys::add(const std::string& path, std::string& value) {
  Entry e;
  e.read = [&value](YamlMap& m, const std::string& k) { m.read(k, value); };
  return add_entry(path, std::move(e));
}

ConfigKeys& ConfigKeys::add_required(const std::string& path, std::string& value) {
  Entry e;
  e.read = [&value](YamlMap& m, const std::string& k) { m.read(k, value); };
  e.broken = [&value] { return value.empty() ? std::string("must not be empty") : std::string(); };
  return add_entry(path, std::move(e));
}

ConfigKeys& ConfigKeys::add(const std::string& path, std::vector<double>& value, Rules rules) {
  Entry e;
  e.read = [&value](YamlMap& m, const std::string& k) { m.read(k, value); };
  e.broken = element_check(&value, std::move(rules));
  return add_entry(path, std::move(e));
}

ConfigKeys& ConfigKeys::add(const std::string& path, std::vector<int>& value, Rules rules) {
  Entry e;
  e.read = [&value](YamlMap& m, const std::string& k) { m.read(k, value); };
  e.broken = element_check(&value, std::move(rules));
  return add_entry(path, std::move(e));
}

ConfigKeys& ConfigKeys::add(const std::string& path, std::vector<std::string>& value) {
  Entry e;
  e.read = [&value](YamlMap& m, const std::string& k) { m.read(k, value); };
  return add_entry(path, std::move(e));
}

ConfigKeys& ConfigKeys::add_fixed(const std::string& path, std::span<double> value, Rules rules) {
  Entry e;
  e.read = [value](YamlMap& m, const std::string& k) {
    if (!m.has(k)) return;
    std::vector<double> v;
    m.read(k, v);
    if (v.size() != value.size()) m.fail(k, "must be a list of " + std::to_string(value.size()) + " numbers");
    for (std::size_t i = 0; i < v.size(); ++i) value[i] = v[i];
  };
  e.broken = element_check(std::make_shared<std::span<double>>(value), std::move(rules));
  return add_entry(path, std::move(e));
}

ConfigKeys& ConfigKeys::add_choice(const std::string& path, std::string& value, std::vector<std::string> choices) {
  Entry e;
  e.read = [&value](YamlMap& m, const std::string& k) { m.read(k, value); };
  e.broken = [&value, choices = std::move(choices)] {
    for (const auto& c : choices) {
      if (value == c) return std::string();
    }
    return "is '" + value + "', expected " + choice_list(choices);
  };
  return add_entry(path, std::move(e));
}

ConfigKeys& ConfigKeys::add_custom(const std::string& path, CustomRead read) {
  Entry e;
  e.read = std::move(read);
  return add_entry(path, std::move(e));
}

ConfigKeys& ConfigKeys::add_section(const std::string& path, SectionRead read) {
  Section* s = root_.get();
  std::size_t start = 0;
  for (std::size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', start)) {
    s = s->child(path.substr(start, dot - start));
    start = dot + 1;
  }
  s->items.push_back(Section::Item{path.substr(start), nullptr, nullptr, std::move(read)});
  return *this;
}

void ConfigKeys::read_section(YamlMap& map, const Section& section) const {
  for (const auto& it : section.items) {
    if (it.entry) {
      it.entry->read(map, it.name);
      // A value the document gave is checked where it stands, so the error has its line.
      if (it.entry->broken && map.has(it.name)) {
        const std::string what = it.entry->broken();
        if (!what.empty()) map.fail(it.name, what);
      }
    } else if (it.section) {
      YamlMap child = map.child(it.name);
      read_section(child, *it.section);
      child.finish();
    } else {
      YamlMap child = map.child(it.name);
      it.section_read(child);
    }
  }
}

void ConfigKeys::read_into(YamlMap& root) { read_section(root, *root_); }

void ConfigKeys::read(const YAML::Node& root, const std::string& file) {
  YamlMap map(root, file, "");
  read_section(map, *root_);
  map.finish();
  // Defaults are checked too: a default is a promise the table must keep.
  validate(file);
}

void ConfigKeys::validate(const std::string& where) const {
  for (const Entry* e : entries_) {
    if (!e->broken) continue;
    const std::string what = e->broken();
    if (!what.empty()) throw InputError(where + ": key '" + e->path + "' " + what);
  }
}

}  // namespace trajfuse
