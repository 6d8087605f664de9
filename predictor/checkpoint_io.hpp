#pragma once
// Pieces every checkpoint format shares: strict field reading with key paths
// in messages, a trailing checksum that makes edits and truncation errors,
// and dense-network layers as JSON (docs/checkpoint.md).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "predictor/dense_network.hpp"
#include "predictor/fnv1a.hpp"  // the checksum: fnv1a64_hex

namespace trajfuse {

// Strict access to a parsed document; every failure is an InputError of the
// form "<name>: field '<path>' <what>".
class JsonFieldReader {
 public:
  using Json = nlohmann::ordered_json;
  explicit JsonFieldReader(std::string name) : name_(std::move(name)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const;
  const Json& get(const Json& j, const std::string& key, const std::string& path) const;
  const Json& object(const Json& j, const std::string& key, const std::string& path) const;
  double number(const Json& j, const std::string& key, const std::string& path) const;
  double as_number(const Json& v, const std::string& path) const;
  int integer(const Json& j, const std::string& key, const std::string& path) const;
  bool boolean(const Json& j, const std::string& key, const std::string& path) const;
  std::string string(const Json& j, const std::string& key, const std::string& path) const;
  std::vector<double> numbers(const Json& j, const std::string& key, const std::string& path,
                              std::size_t expected) const;
  static std::string join(const std::string& path, const std::string& key);
  const std::string& name() const { return name_; }

 private:
  std::string name_;
};

// Serialises `doc` (17-digit doubles) and appends a last member
// "checksum": "fnv1a64:<hex>" covering every byte before it. Ends with '\n'.
std::string seal_with_checksum(const nlohmann::ordered_json& doc);
// Parses `text`, checks its "format" equals `format` and that the checksum
// matches; InputError naming `name` otherwise.
nlohmann::ordered_json open_sealed(const std::string& text, const std::string& name, const std::string& format);
// The same accepting any of `formats` (the document's own is in its "format").
nlohmann::ordered_json open_sealed(const std::string& text, const std::string& name,
                                   const std::vector<std::string>& formats);

// Layers as [{"in", "out", "weight": [out rows of in numbers], "bias": [out]}].
nlohmann::ordered_json dense_layers_to_json(const DenseNetwork<double>& net);
// Reads layers that must have exactly `sizes` (inputs, hidden..., outputs).
DenseNetwork<double> dense_layers_from_json(const nlohmann::ordered_json& layers, const std::vector<int>& sizes,
                                            const JsonFieldReader& reader, const std::string& path);

}  // namespace trajfuse
