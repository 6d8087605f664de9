#include "predictor/baseline_registry.hpp"

#include <functional>
#include <utility>

#include "predictor/baseline_context_net.hpp"
#include "predictor/baseline_cv.hpp"
#include "predictor/baseline_file.hpp"
#include "predictor/config_reader.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {

namespace {
using Factory = std::function<std::unique_ptr<Predictor>(const BaselineOptions&)>;

const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> entries = {
      {"cv", [](const BaselineOptions&) { return std::make_unique<ConstantVelocityPredictor>(); }},
      {"file",
       [](const BaselineOptions& o) {
         if (o.file.empty()) throw InputError("predictor 'file' needs a predictions file (file.path or --predictions)");
         return std::make_unique<FilePredictor>(o.file);
       }},
      {"context_net", [](const BaselineOptions& o) { return make_context_net_predictor(o.checkpoint); }},
      {"external", [](const BaselineOptions& o) { return std::make_unique<ExternalPredictor>(o.external); }},
  };
  return entries;
}
}  // namespace

std::vector<std::string> predictor_names() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : registry()) names.push_back(name);
  return names;
}

std::unique_ptr<Predictor> make_predictor(const std::string& name, const BaselineOptions& options) {
  for (const auto& [n, factory] : registry()) {
    if (n == name) return factory(options);
  }
  std::string known;
  for (const auto& n : predictor_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown predictor '" + name + "' (known: " + known + ")");
}

BaselineOptions load_baseline_options(const std::string& path) {
  BaselineOptions o;
  YamlMap root(load_yaml_file(path), path, "");
  YamlMap cv = root.child("cv");
  cv.finish();
  YamlMap file = root.child("file");
  file.read("path", o.file);
  file.finish();
  YamlMap net = root.child("context_net");
  net.read("checkpoint", o.checkpoint);
  net.finish();
  YamlMap ext = root.child("external");
  ext.read("command", o.external.command);
  ext.read("timeout_s", o.external.timeout_s);
  ext.read("startup_timeout_s", o.external.startup_timeout_s);
  if (!(o.external.timeout_s > 0)) ext.fail("timeout_s", "must be positive");
  if (!(o.external.startup_timeout_s > 0)) ext.fail("startup_timeout_s", "must be positive");
  ext.finish();
  root.finish();
  return o;
}

nlohmann::ordered_json baseline_options_to_json(const BaselineOptions& o) {
  nlohmann::ordered_json j;
  j["cv"] = nlohmann::ordered_json::object();
  j["file"] = {{"path", o.file}};
  j["context_net"] = {{"checkpoint", o.checkpoint}};
  j["external"] = {{"command", o.external.command}, {"timeout_s", o.external.timeout_s},
                   {"startup_timeout_s", o.external.startup_timeout_s}};
  return j;
}

}  // namespace trajfuse
