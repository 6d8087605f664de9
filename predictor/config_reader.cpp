#include "predictor/config_reader.hpp"

#include <cmath>
#include <filesystem>

#include "predictor/errors.hpp"

namespace trajfuse {

namespace {
std::string line_of(const YAML::Node& n) {
  if (!n.IsDefined() || n.Mark().line < 0) return "";
  return ":" + std::to_string(n.Mark().line + 1);
}
}  // namespace

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw InputError(file_ + line_of(node_) + ": '" + (path_.empty() ? "<root>" : path_) +
                     "' must be a mapping of keys to values");
  }
}

std::string YamlMap::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void YamlMap::fail(const std::string& key, const std::string& what) const {
  YAML::Node n = (node_.IsMap() && node_[key]) ? node_[key] : node_;
  throw InputError(file_ + line_of(n) + ": key '" + key_path(key) + "' " + what);
}

bool YamlMap::has(const std::string& key) const { return node_.IsMap() && node_[key]; }

YAML::Node YamlMap::node(const std::string& key) {
  seen_.insert(key);
  if (!node_.IsMap()) return YAML::Node();
  return node_[key];
}

void YamlMap::read(const std::string& key, double& value) {
  if (!has(key)) return;
  YAML::Node n = node(key);
  try {
    if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "not a scalar");
    value = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "must be a number");
  }
  if (!std::isfinite(value)) fail(key, "must be a finite number");
}

void YamlMap::read(const std::string& key, int& value) {
  if (!has(key)) return;
  YAML::Node n = node(key);
  try {
    if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "not a scalar");
    value = n.as<int>();
  } catch (const YAML::Exception&) {
    fail(key, "must be a whole number");
  }
}

void YamlMap::read(const std::string& key, bool& value) {
  if (!has(key)) return;
  YAML::Node n = node(key);
  try {
    if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "not a scalar");
    value = n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "must be true or false");
  }
}

void YamlMap::read(const std::string& key, std::string& value) {
  if (!has(key)) return;
  YAML::Node n = node(key);
  if (!n.IsScalar()) fail(key, "must be a string");
  value = n.as<std::string>();
}

void YamlMap::read(const std::string& key, std::vector<double>& value) {
  if (!has(key)) return;
  YAML::Node n = node(key);
  if (!n.IsSequence()) fail(key, "must be a list of numbers");
  std::vector<double> out;
  for (const auto& e : n) {
    try {
      if (!e.IsScalar()) throw YAML::Exception(e.Mark(), "not a scalar");
      out.push_back(e.as<double>());
    } catch (const YAML::Exception&) {
      fail(key, "must be a list of numbers");
    }
    if (!std::isfinite(out.back())) fail(key, "must hold finite numbers");
  }
  value = std::move(out);
}

void YamlMap::read(const std::string& key, std::vector<int>& value) {
  if (!has(key)) return;
  YAML::Node n = node(key);
  if (!n.IsSequence()) fail(key, "must be a list of whole numbers");
  std::vector<int> out;
  for (const auto& e : n) {
    try {
      if (!e.IsScalar()) throw YAML::Exception(e.Mark(), "not a scalar");
      out.push_back(e.as<int>());
    } catch (const YAML::Exception&) {
      fail(key, "must be a list of whole numbers");
    }
  }
  value = std::move(out);
}

void YamlMap::read(const std::string& key, std::vector<std::string>& value) {
  if (!has(key)) return;
  YAML::Node n = node(key);
  if (n.IsScalar()) {
    value = {n.as<std::string>()};
    return;
  }
  if (!n.IsSequence()) fail(key, "must be a list of strings");
  std::vector<std::string> out;
  for (const auto& e : n) {
    if (!e.IsScalar()) fail(key, "must be a list of strings");
    out.push_back(e.as<std::string>());
  }
  value = std::move(out);
}

YamlMap YamlMap::child(const std::string& key) {
  return YamlMap(node(key), file_, key_path(key));
}

YAML::Node YamlMap::raw(const std::string& key) { return node(key); }

void YamlMap::finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    std::string key = kv.first.as<std::string>();
    if (!seen_.count(key)) {
      throw InputError(file_ + line_of(kv.first) + ": unknown key '" + key_path(key) + "'");
    }
  }
}

namespace {
// yaml-cpp keeps the first of two equal keys and drops the second without a
// word; a config that says a thing twice is ambiguous, so it is an error.
void reject_duplicate_keys(const YAML::Node& n, const std::string& name, int depth = 0) {
  if (depth > 200) throw InputError(name + line_of(n) + ": nested more than 200 levels deep");
  if (n.IsMap()) {
    std::set<std::string> keys;
    for (const auto& kv : n) {
      if (kv.first.IsScalar() && !keys.insert(kv.first.Scalar()).second) {
        throw InputError(name + line_of(kv.first) + ": key '" + kv.first.Scalar() + "' appears twice in one mapping");
      }
      reject_duplicate_keys(kv.second, name, depth + 1);
    }
  } else if (n.IsSequence()) {
    for (const auto& e : n) reject_duplicate_keys(e, name, depth + 1);
  }
}
}  // namespace

YAML::Node load_yaml_text(const std::string& text, const std::string& name) {
  try {
    YAML::Node doc = YAML::Load(text);
    reject_duplicate_keys(doc, name);
    return doc;
  } catch (const YAML::Exception& e) {
    throw InputError(name + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML (" + e.msg +
                     ")");
  }
}

YAML::Node load_yaml_file(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path + ": config file not found");
  try {
    YAML::Node doc = YAML::LoadFile(path);
    reject_duplicate_keys(doc, path);
    return doc;
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML (" + e.msg +
                     ")");
  }
}

}  // namespace trajfuse
