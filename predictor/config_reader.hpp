#pragma once
// Strict reading of YAML configs: every key is checked against what the code
// knows, and every value against its type, so a typo is an error naming the
// file, line and key path instead of a silently ignored setting.
#include <yaml-cpp/yaml.h>

#include <array>
#include <set>
#include <string>
#include <vector>

namespace trajfuse {

class YamlMap {
 public:
  // `node` must be a mapping (or null/undefined, read as empty). `path` is the
  // dotted key path of the node ("" for the document root).
  YamlMap(const YAML::Node& node, std::string file, std::string path);

  bool has(const std::string& key) const;

  // Each reads `key` into `value` when present and leaves the default otherwise.
  void read(const std::string& key, double& value);
  void read(const std::string& key, int& value);
  void read(const std::string& key, bool& value);
  void read(const std::string& key, std::string& value);
  void read(const std::string& key, std::vector<double>& value);
  void read(const std::string& key, std::vector<int>& value);
  void read(const std::string& key, std::vector<std::string>& value);
  template <std::size_t N>
  void read(const std::string& key, std::array<double, N>& value) {
    if (!has(key)) return;
    std::vector<double> v;
    read(key, v);
    if (v.size() != N) fail(key, "must be a list of " + std::to_string(N) + " numbers");
    for (std::size_t i = 0; i < N; ++i) value[i] = v[i];
  }

  // A nested mapping (empty when absent); marks `key` as known.
  YamlMap child(const std::string& key);
  // The raw node, for callers with their own structure; marks `key` as known.
  YAML::Node raw(const std::string& key);

  // Throws InputError naming the first key that nothing read.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  std::string key_path(const std::string& key) const;
  const std::string& file() const { return file_; }

 private:
  YAML::Node node(const std::string& key);
  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::set<std::string> seen_;
};

// Loads a YAML file, turning syntax errors into InputError with file and line.
YAML::Node load_yaml_file(const std::string& path);
YAML::Node load_yaml_text(const std::string& text, const std::string& name);

}  // namespace trajfuse
