#include "closedloop/live_tick.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <utility>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"

namespace trajfuse::sim {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool has_point_at(const Track& t, std::int64_t t_ms) { return !t.points.empty() && t.points.back().t_ms == t_ms; }
Point2 last_point(const Track& t) { return Point2(t.points.back().x, t.points.back().y); }

void append_number(std::string& s, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

void append_string(std::string& s, const std::string& text) {
  s.push_back('"');
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      s.push_back('\\');
      s.push_back(c);
    } else if (u < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      s += buf;
    } else {
      s.push_back(c);
    }
  }
  s.push_back('"');
}

}  // namespace

LiveTicker::LiveTicker(std::unique_ptr<OnlineChain> chain, const WindowConfig& windows, const WindowContext& context,
                       const WarningConfig& warnings, LiveSelection selection)
    : chain_(std::move(chain)), windows_(windows), context_(context), warnings_(warnings),
      selection_(std::move(selection)) {
  if (!chain_) throw InputError("live: no online chain");
  if (windows_.history != chain_->config().history) {
    throw InputError("live: the windows' history (" + std::to_string(windows_.history) +
                     ") is not the predictor's (" + std::to_string(chain_->config().history) + ")");
  }
  if (!selection_.egos.empty() && !(selection_.radius > 0)) throw InputError("live: --radius must be > 0 with --egos");
}

void LiveTicker::select(std::int64_t t_ms, const TrackSet& tracks, const std::vector<std::string>& vehicles) {
  std::vector<Point2> egos;
  for (const auto& e : selection_.egos) {
    const auto it = std::find(vehicles.begin(), vehicles.end(), e);
    if (it == vehicles.end()) continue;
    const Track& t = tracks[static_cast<std::size_t>(it - vehicles.begin())];
    if (has_point_at(t, t_ms)) egos.push_back(last_point(t));
  }
  // A full history needs at least H points (the recorder's pieces have no gaps).
  const auto needed = static_cast<std::size_t>(windows_.history);
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const Track& t = tracks[i];
    if (!has_point_at(t, t_ms)) continue;
    ++out_.present;
    if (!selection_.egos.empty()) {
      const Point2 p = last_point(t);
      const bool is_ego = std::find(selection_.egos.begin(), selection_.egos.end(), vehicles[i]) != selection_.egos.end();
      const bool near = std::any_of(egos.begin(), egos.end(), [&](const Point2& e) { return (p - e).norm() <= selection_.radius; });
      if (!is_ego && !near) continue;
    }
    ++out_.selected;
    if (t.points.size() < needed) continue;
    agents_.push_back(t.agent);
    agent_vehicle_.push_back(vehicles[i]);
  }
}

const LiveTickOutput& LiveTicker::tick(std::int64_t t_ms, const TrackSet& tracks,
                                       const std::vector<std::string>& vehicles) {
  if (tracks.size() != vehicles.size()) throw InputError("live: tracks and vehicles differ in count");
  out_.t_ms = t_ms;
  out_.present = out_.selected = 0;
  out_.seconds = {};
  out_.vehicles.clear();
  out_.warnings.clear();
  agents_.clear();
  agent_vehicle_.clear();

  const auto t0 = Clock::now();
  select(t_ms, tracks, vehicles);
  build_live_samples_into(tracks, t_ms, agents_, windows_, context_, out_.samples);  // last tick's buffers reused
  // build_live_samples keeps the order asked for and leaves out agents
  // without a point at the observation time; a perception latency can also
  // shorten a history. Only full histories are predicted.
  std::size_t kept = 0, next = 0;
  for (std::size_t i = 0; i < out_.samples.size(); ++i) {
    Sample& s = out_.samples[i];
    while (next < agents_.size() && agents_[next] != s.agent) ++next;
    if (next == agents_.size()) throw RuntimeFailure("live: a sample of agent '" + s.agent + "' that was not asked for");
    if (static_cast<int>(s.history.size()) != windows_.history) continue;
    out_.vehicles.push_back(agent_vehicle_[next]);
    if (kept != i) std::swap(out_.samples[kept], s);  // a swap, not a move: both keep buffers for the next tick
    ++kept;
  }
  out_.samples.resize(kept);
  out_.seconds.context = since(t0);

  chain_->reset_times();
  const auto tc = Clock::now();
  if (!out_.samples.empty()) chain_->predict(out_.samples, out_.predictions);
  else out_.predictions.clear();
  const double chain = since(tc);
  out_.seconds.candidates = chain_->times().candidates;
  out_.seconds.fusion = chain_->times().fusion;
  // The rest of the chain is the baseline's: its predictor call, or the
  // variant's own rule (cv, none) and the checks around them.
  out_.seconds.baseline = std::max(0.0, chain - out_.seconds.candidates - out_.seconds.fusion);

  const auto t1 = Clock::now();
  if (!selection_.egos.empty()) find_warnings();
  out_.seconds.warnings = since(t1);
  return out_;
}

void LiveTicker::find_warnings() {
  const std::size_t n = out_.samples.size();
  steps_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Trajectory& f = out_.predictions[i].future;
    steps_[i].clear();
    for (int k = 0; k < f.rows(); ++k) steps_[i].emplace_back(f(k, 0), f(k, 1));
  }
  auto footprint = [&](std::size_t i) {
    const Sample& s = out_.samples[i];
    // SUMO gives every size; the warning defaults stand in where a source has none.
    return FootprintPath{s.history.back(), s.heading, steps_[i], s.length > 0 ? s.length : warnings_.other_length,
                         s.width > 0 ? s.width : warnings_.other_width};
  };
  for (const auto& ego : selection_.egos) {
    const auto it = std::find(out_.vehicles.begin(), out_.vehicles.end(), ego);
    if (it == out_.vehicles.end()) continue;  // no full history yet: no path to warn on
    const auto e = static_cast<std::size_t>(it - out_.vehicles.begin());
    const FootprintPath ego_fp = footprint(e);
    for (std::size_t j = 0; j < n; ++j) {
      if (j == e) continue;
      const double d = (out_.samples[j].history.back() - ego_fp.now).norm();
      if (d > warnings_.radius) continue;
      const int step = first_conflict_step(ego_fp, footprint(j), warnings_);
      if (step > 0 && is_warning(step, windows_.dt, warnings_)) out_.warnings.push_back({ego, out_.vehicles[j], step, d});
    }
  }
}

void append_live_prediction(std::string& s, double t, const std::string& vehicle, const std::string& track,
                            const Trajectory& future) {
  s += "{\"t\":";
  append_number(s, t);
  s += ",\"id\":";
  append_string(s, vehicle);
  s += ",\"track\":";
  append_string(s, track);
  s += ",\"future\":[";
  for (int k = 0; k < future.rows(); ++k) {
    s += k == 0 ? "[" : ",[";
    append_number(s, future(k, 0));
    s.push_back(',');
    append_number(s, future(k, 1));
    s.push_back(']');
  }
  s += "]}";
}

LivePredictionWriter::LivePredictionWriter(std::ostream& out, const nlohmann::ordered_json& header)
    : zstd_(out, 3, 23) {
  nlohmann::ordered_json h{{"format", kLivePredictionsFormat}};
  for (const auto& [k, v] : header.items()) h[k] = v;
  zstd_.write(dump_json(h) + "\n");
}

void LivePredictionWriter::write(const LiveTickOutput& tick) {
  buffer_.clear();
  const double t = static_cast<double>(tick.t_ms) / 1000.0;
  for (std::size_t i = 0; i < tick.predictions.size(); ++i) {
    append_live_prediction(buffer_, t, tick.vehicles[i], tick.samples[i].agent, tick.predictions[i].future);
    buffer_.push_back('\n');
  }
  zstd_.write(buffer_);
  records_ += tick.predictions.size();
}

}  // namespace trajfuse::sim
