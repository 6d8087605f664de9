#include "predictor/checkpoint_io.hpp"

#include <cmath>
#include <cstdio>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"

namespace trajfuse {

namespace {
constexpr double kMaxCheckpointMagnitude = 1e12;
constexpr std::string_view kChecksumMember = ",\"checksum\":\"";
}  // namespace

void JsonFieldReader::fail(const std::string& path, const std::string& what) const {
  throw InputError(name_ + ": field '" + path + "' " + what);
}

std::string JsonFieldReader::join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

const JsonFieldReader::Json& JsonFieldReader::get(const Json& j, const std::string& key,
                                                  const std::string& path) const {
  if (!j.is_object()) fail(path, "must be an object");
  auto it = j.find(key);
  if (it == j.end()) fail(join(path, key), "is missing");
  return *it;
}

const JsonFieldReader::Json& JsonFieldReader::object(const Json& j, const std::string& key,
                                                     const std::string& path) const {
  const Json& v = get(j, key, path);
  if (!v.is_object()) fail(join(path, key), "must be an object");
  return v;
}

double JsonFieldReader::as_number(const Json& v, const std::string& path) const {
  if (!v.is_number()) fail(path, "must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(path, "must be finite");
  // A finite but huge weight or statistic (1e300) overflows in the first
  // forward pass and surfaces far away as "non-finite number": refuse it here.
  if (std::abs(x) > kMaxCheckpointMagnitude) fail(path, "is beyond the bound of 1e12 (a damaged checkpoint)");
  return x;
}

double JsonFieldReader::number(const Json& j, const std::string& key, const std::string& path) const {
  return as_number(get(j, key, path), join(path, key));
}

int JsonFieldReader::integer(const Json& j, const std::string& key, const std::string& path) const {
  const Json& v = get(j, key, path);
  if (!v.is_number_integer()) fail(join(path, key), "must be a whole number");
  return v.get<int>();
}

bool JsonFieldReader::boolean(const Json& j, const std::string& key, const std::string& path) const {
  const Json& v = get(j, key, path);
  if (!v.is_boolean()) fail(join(path, key), "must be true or false");
  return v.get<bool>();
}

std::string JsonFieldReader::string(const Json& j, const std::string& key, const std::string& path) const {
  const Json& v = get(j, key, path);
  if (!v.is_string()) fail(join(path, key), "must be a string");
  return v.get<std::string>();
}

std::vector<double> JsonFieldReader::numbers(const Json& j, const std::string& key, const std::string& path,
                                             std::size_t expected) const {
  const Json& v = get(j, key, path);
  const std::string p = join(path, key);
  if (!v.is_array()) fail(p, "must be a list of numbers");
  if (v.size() != expected) {
    fail(p, "has " + std::to_string(v.size()) + " numbers, expected " + std::to_string(expected));
  }
  std::vector<double> out;
  out.reserve(expected);
  for (std::size_t i = 0; i < v.size(); ++i) out.push_back(as_number(v[i], p + "[" + std::to_string(i) + "]"));
  return out;
}

std::string seal_with_checksum(const nlohmann::ordered_json& doc) {
  std::string body = dump_json(doc);
  body.pop_back();  // the closing '}': the checksum member goes last
  const std::string hash = fnv1a64_hex(body);
  return body + std::string(kChecksumMember) + "fnv1a64:" + hash + "\"}\n";
}

nlohmann::ordered_json open_sealed(const std::string& text, const std::string& name, const std::string& format) {
  return open_sealed(text, name, std::vector<std::string>{format});
}

nlohmann::ordered_json open_sealed(const std::string& text, const std::string& name,
                                   const std::vector<std::string>& formats) {
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(name + ": not a complete JSON document (truncated or corrupted checkpoint?): " + e.what());
  }
  JsonFieldReader r(name);
  if (!j.is_object()) throw InputError(name + ": a checkpoint must be a JSON object");
  const std::string got = r.string(j, "format", "");
  bool known = false;
  std::string list;
  for (const auto& f : formats) {
    known = known || got == f;
    list += (list.empty() ? "'" : " or '") + f + "'";
  }
  if (!known) throw InputError(name + ": field 'format' is '" + got + "', this build reads " + list);
  const std::string stored = r.string(j, "checksum", "");
  const std::size_t at = text.rfind(kChecksumMember);
  if (at == std::string::npos) r.fail("checksum", "must be the last member of the document");
  const std::string expected = "fnv1a64:" + fnv1a64_hex(std::string_view(text).substr(0, at));
  if (stored != expected) {
    throw InputError(name + ": checksum mismatch (stored " + stored + ", content hashes to " + expected +
                     "): the checkpoint was edited or corrupted");
  }
  return j;
}

nlohmann::ordered_json dense_layers_to_json(const DenseNetwork<double>& net) {
  nlohmann::ordered_json layers = nlohmann::ordered_json::array();
  for (int l = 0; l < net.num_layers(); ++l) {
    const auto& layer = net.layer(l);
    nlohmann::ordered_json weight = nlohmann::ordered_json::array();
    for (Eigen::Index r = 0; r < layer.weight.rows(); ++r) {
      nlohmann::ordered_json row = nlohmann::ordered_json::array();
      for (Eigen::Index c = 0; c < layer.weight.cols(); ++c) row.push_back(layer.weight(r, c));
      weight.push_back(std::move(row));
    }
    nlohmann::ordered_json bias = nlohmann::ordered_json::array();
    for (Eigen::Index r = 0; r < layer.bias.size(); ++r) bias.push_back(layer.bias(r));
    layers.push_back({{"in", layer.weight.cols()}, {"out", layer.weight.rows()}, {"weight", std::move(weight)},
                      {"bias", std::move(bias)}});
  }
  return layers;
}

DenseNetwork<double> dense_layers_from_json(const nlohmann::ordered_json& layers, const std::vector<int>& sizes,
                                            const JsonFieldReader& r, const std::string& path) {
  if (!layers.is_array() || layers.size() + 1 != sizes.size()) {
    r.fail(path, "must hold " + std::to_string(sizes.size() - 1) + " layers");
  }
  DenseNetwork<double> net(sizes);
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const std::string lp = path + "[" + std::to_string(l) + "]";
    const auto& layer = layers[l];
    const int in = r.integer(layer, "in", lp), out = r.integer(layer, "out", lp);
    if (in != sizes[l] || out != sizes[l + 1]) {
      r.fail(lp, "is " + std::to_string(in) + " -> " + std::to_string(out) + ", expected " +
                     std::to_string(sizes[l]) + " -> " + std::to_string(sizes[l + 1]));
    }
    const auto& weight = r.get(layer, "weight", lp);
    if (!weight.is_array() || weight.size() != static_cast<std::size_t>(out)) {
      r.fail(lp + ".weight", "must hold " + std::to_string(out) + " rows");
    }
    auto& target = net.layer(static_cast<int>(l));
    for (int row = 0; row < out; ++row) {
      const auto& w = weight[row];
      const std::string wp = lp + ".weight[" + std::to_string(row) + "]";
      if (!w.is_array() || w.size() != static_cast<std::size_t>(in)) {
        r.fail(wp, "must hold " + std::to_string(in) + " numbers");
      }
      for (int c = 0; c < in; ++c) target.weight(row, c) = r.as_number(w[c], wp);
    }
    const std::vector<double> bias = r.numbers(layer, "bias", lp, static_cast<std::size_t>(out));
    for (int row = 0; row < out; ++row) target.bias(row) = bias[row];
  }
  return net;
}

}  // namespace trajfuse
