#include "predictor/baseline_external.hpp"

#include <unordered_map>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"

namespace trajfuse {

namespace {
std::string excerpt(const std::string& s) { return s.size() > 80 ? s.substr(0, 80) + "..." : s; }
}  // namespace

void ExternalPredictor::fail(const std::string& what) {
  if (process_) process_->kill();
  throw RuntimeFailure("external predictor '" + options_.command + "' " + what);
}

ExternalPredictor::ExternalPredictor(ExternalPredictorOptions options) : options_(std::move(options)) {
  if (options_.command.empty()) throw InputError("external predictor: no command given");
  process_ = std::make_unique<LineProcess>(options_.command);
  nlohmann::ordered_json hello;
  hello["type"] = "hello";
  hello["protocol"] = kExternalProtocol;
  hello["dt"] = options_.dt;
  hello["history"] = options_.history;
  if (!process_->write_line(dump_json(hello))) fail("did not accept the handshake (" + process_->status() + ")");
  std::optional<std::string> line;
  try {
    line = process_->read_line(options_.startup_timeout_s);
  } catch (const RuntimeFailure& e) {
    fail(std::string("ended during the handshake: ") + e.what());
  }
  if (!line) fail("did not answer the handshake within " + format_double(options_.startup_timeout_s) + " s");
  nlohmann::json reply;
  try {
    reply = nlohmann::json::parse(*line);
  } catch (const nlohmann::json::exception&) {
    fail("answered the handshake with garbage: " + excerpt(*line));
  }
  if (!reply.is_object() || reply.value("protocol", "") != kExternalProtocol) {
    fail("does not speak " + std::string(kExternalProtocol) + ": " + excerpt(*line));
  }
}

void ExternalPredictor::predict(std::span<const Sample> agents, int horizon, std::vector<Prediction>& out) {
  ++tick_;
  nlohmann::ordered_json req;
  req["type"] = "predict";
  req["tick"] = tick_;
  req["horizon"] = horizon;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& a : agents) {
    nlohmann::ordered_json j = sample_to_json(a);
    j.erase("future");  // a predictor never sees the truth
    j.erase("regime");
    list.push_back(std::move(j));
  }
  req["agents"] = std::move(list);
  const std::string at = " at tick " + std::to_string(tick_);
  if (!process_->write_line(dump_json(req))) fail("stopped reading requests (" + process_->status() + ")" + at);
  std::optional<std::string> line;
  try {
    line = process_->read_line(options_.timeout_s);
  } catch (const RuntimeFailure& e) {
    fail(std::string("crashed or exited: ") + e.what() + at);
  }
  if (!line) fail("did not answer within " + format_double(options_.timeout_s) + " s" + at);

  std::unordered_map<std::string, Prediction> by_id;
  try {
    const nlohmann::json reply = nlohmann::json::parse(*line);
    const auto& preds = reply.at("predictions");
    if (!preds.is_array()) throw InputError("'predictions' is not a list");
    for (const auto& pj : preds) {
      Prediction p = prediction_from_json(pj);
      for (const auto& m : p.modes) {
        if (m.rows() != horizon) throw InputError("prediction '" + p.id + "' does not have " + std::to_string(horizon) + " points");
      }
      by_id[p.id] = std::move(p);
    }
  } catch (const std::exception& e) {
    fail("answered garbage" + at + " (" + e.what() + "): " + excerpt(*line));
  }
  out.resize(agents.size());
  for (std::size_t i = 0; i < agents.size(); ++i) {
    auto it = by_id.find(agents[i].id);
    if (it == by_id.end()) fail("gave no prediction for agent '" + agents[i].id + "'" + at);
    out[i] = std::move(it->second);
  }
}

}  // namespace trajfuse
