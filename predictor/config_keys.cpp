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

std::string line_text(const YAML::Node& n) {
  return n.Mark().line >= 0 ? ":" + std::to_string(n.Mark().line + 1) : "";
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
    SectionRead section_read;          // a sub-section read by its owner, or
    Check check;                       // a rule across the keys read before it
  };
  std::vector<Item> items;

  Section* child(const std::string& name) {
    for (auto& it : items) {
      if (it.section && it.name == name) return it.section.get();
    }
    items.push_back(Item{name, nullptr, std::make_unique<Section>(), nullptr, nullptr});
    return items.back().section.get();
  }
};

ConfigKeys::ConfigKeys() : root_(std::make_unique<Section>()) {}
ConfigKeys::~ConfigKeys() = default;

// The section named by the dotted components of path[0, end), created as needed.
ConfigKeys::Section* ConfigKeys::section_at(const std::string& path, std::size_t end) {
  Section* s = root_.get();
  std::size_t start = 0;
  while (start < end) {
    std::size_t dot = path.find('.', start);
    if (dot == std::string::npos || dot > end) dot = end;
    s = s->child(path.substr(start, dot - start));
    start = dot + 1;
  }
  return s;
}

ConfigKeys& ConfigKeys::add_entry(const std::string& path, Entry entry) {
  const std::size_t dot = path.rfind('.');
  Section* s = section_at(path, dot == std::string::npos ? 0 : dot);
  entry.path = path;
  entry.key = dot == std::string::npos ? path : path.substr(dot + 1);
  s->items.push_back(Section::Item{entry.key, std::make_unique<Entry>(std::move(entry)), nullptr, nullptr, nullptr});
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
  const std::size_t dot = path.rfind('.');
  Section* s = section_at(path, dot == std::string::npos ? 0 : dot);
  s->items.push_back(Section::Item{dot == std::string::npos ? path : path.substr(dot + 1), nullptr, nullptr,
                                   std::move(read), nullptr});
  return *this;
}

ConfigKeys& ConfigKeys::add_check(const std::string& section_path, Check check) {
  Section* s = section_at(section_path, section_path.size());
  s->items.push_back(Section::Item{"", nullptr, nullptr, nullptr, std::move(check)});
  return *this;
}

ConfigKeys& ConfigKeys::add_list(const std::string& path, EntryKeys declare, EntriesRule rule) {
  return add_entries(path, false, std::move(declare), std::move(rule));
}

ConfigKeys& ConfigKeys::add_map(const std::string& path, EntryKeys declare, EntriesRule rule) {
  return add_entries(path, true, std::move(declare), std::move(rule));
}

ConfigKeys& ConfigKeys::add_entries(const std::string& path, bool is_map, EntryKeys declare, EntriesRule rule) {
  if (rule.not_entries.empty()) {
    rule.not_entries = is_map ? "must be a mapping of names to entries" : "must be a list of entries";
  }
  Entry e;
  e.read = [is_map, declare = std::move(declare), rule = std::move(rule)](YamlMap& m, const std::string& k) {
    if (!m.has(k)) {
      if (!rule.missing.empty()) m.fail(k, rule.missing);
      if (rule.min_entries > 0) m.fail(k, rule.not_entries);
      return;
    }
    const YAML::Node n = m.raw(k);
    if (n.IsNull() && rule.min_entries == 0) return;
    if ((is_map ? !n.IsMap() : !n.IsSequence()) || n.size() < rule.min_entries) m.fail(k, rule.not_entries);
    // One table per entry: it binds the entry's own object, and its errors
    // carry the entry's key path.
    auto read_one = [&](const YAML::Node& node, const EntryInfo& info) {
      YamlMap map(node, m.file(), info.path);
      ConfigKeys keys;
      declare(keys, info);
      keys.read_into(map);
      map.finish();
      keys.check_values(info.where, info.path + ".");
    };
    std::size_t i = 0;
    if (is_map) {
      for (const auto& kv : n) {
        // A name is a scalar: a list or map as a key has no name to report.
        if (!kv.first.IsScalar()) {
          throw InputError(m.file() + line_text(kv.first) + ": key '" + m.key_path(k) +
                           "' holds an entry whose name is not a scalar");
        }
        const std::string name = kv.first.as<std::string>();
        read_one(kv.second, EntryInfo{i++, name, m.key_path(k) + "." + name, m.file() + line_text(kv.first)});
      }
    } else {
      for (; i < n.size(); ++i) {
        read_one(n[i], EntryInfo{i, "", m.key_path(k) + "[" + std::to_string(i) + "]", m.file() + line_text(n[i])});
      }
    }
  };
  return add_entry(path, std::move(e));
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
    } else if (it.section_read) {
      YamlMap child = map.child(it.name);
      it.section_read(child);
    } else {
      it.check(map);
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

void ConfigKeys::validate(const std::string& where) const { check_values(where, ""); }

void ConfigKeys::check_values(const std::string& where, const std::string& prefix) const {
  for (const Entry* e : entries_) {
    if (!e->broken) continue;
    const std::string what = e->broken();
    if (!what.empty()) throw InputError(where + ": key '" + prefix + e->path + "' " + what);
  }
}

}  // namespace trajfuse
