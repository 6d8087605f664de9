#include "formats/windows.hpp"
#include "formats/time_ms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string_view>
#include <tuple>
#include <unordered_map>

#include "formats/neighbor_grid.hpp"
#include "predictor/errors.hpp"
#include "predictor/fnv1a.hpp"
#include "predictor/math.hpp"

namespace trajfuse {

namespace {

// A counter-based generator: every random number is a pure function of
// (key, counter), so noise does not depend on the order tracks are visited.
// Uniform in the open interval (0, 1).
double unit_uniform(std::uint64_t key, std::uint64_t counter) {
  const std::uint64_t bits = mix64(key ^ mix64(counter)) >> 11;
  return (static_cast<double>(bits) + 0.5) * 0x1.0p-53;
}

// Index of the point of `track` at exactly `t_ms`, or -1.
int find_point(const Track& track, std::int64_t t_ms) {
  const auto& pts = track.points;
  auto it = std::lower_bound(pts.begin(), pts.end(), t_ms,
                             [](const TrackPoint& p, std::int64_t t) { return p.t_ms < t; });
  if (it == pts.end() || it->t_ms != t_ms) return -1;
  return static_cast<int>(it - pts.begin());
}

// find_point of the time `back` steps before point `from`: the pieces have
// a point every dt, so that is usually the point `back` places before, and
// the binary search runs only when it is not. Same answer: times increase.
int find_point_back(const Track& track, int from, int back, std::int64_t t_ms) {
  const int guess = from - back;
  const auto& pts = track.points;
  if (guess >= 0 && pts[static_cast<std::size_t>(guess)].t_ms == t_ms &&
      (guess == 0 || pts[static_cast<std::size_t>(guess - 1)].t_ms < t_ms)) {
    return guess;
  }
  return find_point(track, t_ms);
}

Point2 position(const TrackPoint& p) { return {p.x, p.y}; }

// `s` as Sample{} but keeping its buffers (strings, points, neighbours and
// their histories), so that a live tick refills last tick's samples without
// allocating (build_live_samples_into). Every field of Sample is here.
void clear_sample(Sample& s) {
  s.id.clear();
  s.source.clear();
  s.scene.clear();
  s.agent.clear();
  s.t = 0.0;
  s.dt = Sample{}.dt;
  s.history.clear();
  s.future.clear();
  s.heading = s.length = s.width = 0.0;
  // s.neighbors kept: add_neighbors refills its Neighbor objects and drops the rest.
  s.map.clear();
  s.ego_future.reset();
  s.regime.clear();
}

// The agent id before any "~k" suffix that marks the k-th piece of a split track.
std::string base_agent(const std::string& agent) {
  const auto tilde = agent.rfind('~');
  return tilde == std::string::npos ? agent : agent.substr(0, tilde);
}

// Heading for a point without one: the last truth displacement at least
// `min_step` long (the rule of method.md section 9), else 0.
double heading_or_derived(const Track& track, int idx, double min_step) {
  const TrackPoint& p = track.points[static_cast<std::size_t>(idx)];
  if (p.heading) return *p.heading;
  for (int i = idx; i > 0; --i) {
    const Point2 d = position(track.points[static_cast<std::size_t>(i)]) -
                     position(track.points[static_cast<std::size_t>(i - 1)]);
    if (d.norm() >= min_step) return std::atan2(d.y(), d.x());
  }
  return 0.0;
}

double speed_or_derived(const Track& track, int idx) {
  const TrackPoint& p = track.points[static_cast<std::size_t>(idx)];
  if (p.speed) return *p.speed;
  if (idx == 0) return 0.0;
  const TrackPoint& q = track.points[static_cast<std::size_t>(idx - 1)];
  const double dt = static_cast<double>(p.t_ms - q.t_ms) / 1000.0;
  return dt > 0 ? (position(p) - position(q)).norm() / dt : 0.0;
}

struct PointRef {
  int track;
  int point;
};

class SceneWindows {
 public:
  SceneWindows(const TrackSet& tracks, std::size_t begin, std::size_t end, const WindowConfig& c,
               const WindowContext& ctx)
      : tracks_(tracks), begin_(begin), end_(end), c_(c), ctx_(ctx) {
    dt_ms_ = to_ms(c.dt);
    stride_ms_ = to_ms(c.stride);
    latency_ms_ = to_ms(ctx.perception.latency);
    const bool noisy = ctx.perception.position_sigma > 0 || ctx.perception.drop_probability > 0;
    observed_.resize(end - begin);
    for (std::size_t i = begin; i < end; ++i) {
      const Track& tr = tracks[i];
      if (noisy) {
        observed_[i - begin] = observed_positions(tr, ctx.perception, ctx.seed);
      } else {
        auto& obs = observed_[i - begin];
        obs.reserve(tr.points.size());
        for (const auto& p : tr.points) obs.push_back(position(p));
      }
      for (std::size_t k = 0; k < tr.points.size(); ++k) {
        at_time_[tr.points[k].t_ms].push_back({static_cast<int>(i), static_cast<int>(k)});
      }
      if (!ctx.ego_agent.empty() && base_agent(tr.agent) == ctx.ego_agent) {
        ego_tracks_.push_back(static_cast<int>(i));
      }
    }
  }

  void run(WindowStats& stats, const SampleSink& emit) {
    if (at_time_.empty()) return;
    const std::int64_t anchor = at_time_.begin()->first;
    Sample s;
    for (const auto& [t, refs] : at_time_) {
      if ((t - anchor) % stride_ms_ != 0) continue;
      for (const PointRef& ref : refs) {
        const auto regime = make_sample(ref, t, s);
        if (!regime) continue;
        ++stats.samples;
        ++stats.regimes[static_cast<int>(*regime)];
        emit(s);
      }
    }
  }

 private:
  const Track& track(int i) const { return tracks_[static_cast<std::size_t>(i)]; }
  const Point2& observed(int i, int k) const {
    return observed_[static_cast<std::size_t>(i) - begin_][static_cast<std::size_t>(k)];
  }

  // Fills `s` and returns its regime, or nullopt when the window is not full.
  std::optional<Regime> make_sample(const PointRef& ref, std::int64_t t, Sample& s) const {
    const Track& tr = track(ref.track);
    const std::int64_t t_obs = t - latency_ms_;
    const int h = c_.history, n = c_.horizon;
    std::array<int, kMaxSteps> hist{}, truth_hist{}, fut{};
    for (int k = 0; k < h; ++k) {
      hist[k] = find_point(tr, t_obs - (h - 1 - k) * dt_ms_);
      truth_hist[k] = latency_ms_ == 0 ? hist[k] : find_point(tr, t - (h - 1 - k) * dt_ms_);
      if (hist[k] < 0 || truth_hist[k] < 0) return std::nullopt;
    }
    for (int k = 0; k < n; ++k) {
      fut[k] = find_point(tr, t + (k + 1) * dt_ms_);
      if (fut[k] < 0) return std::nullopt;
    }
    const int now = hist[h - 1];
    const TrackPoint& p_now = tr.points[static_cast<std::size_t>(now)];

    s = Sample{};
    s.id = sample_id(tr.scene, tr.agent, t);
    s.source = tr.source;
    s.scene = tr.scene;
    s.agent = tr.agent;
    s.t = static_cast<double>(t) / 1000.0;
    s.dt = c_.dt;
    std::vector<Point2> truth_history;
    for (int k = 0; k < h; ++k) {
      s.history.push_back(observed(ref.track, hist[k]));
      truth_history.push_back(position(tr.points[static_cast<std::size_t>(truth_hist[k])]));
    }
    for (int k = 0; k < n; ++k) s.future.push_back(position(tr.points[static_cast<std::size_t>(fut[k])]));
    s.heading = heading_or_derived(tr, now, c_.regime.min_heading_step);
    s.length = p_now.length.value_or(0.0);
    s.width = p_now.width.value_or(0.0);
    add_neighbors(ref.track, p_now, t_obs, s);
    if (ctx_.map != nullptr) s.map = ctx_.map->lanes_ahead(p_now);
    // The ego's own sample has no other ego: its "ego future" would be its
    // own future, the very target, which a network could learn to copy.
    const bool is_ego = std::find(ego_tracks_.begin(), ego_tracks_.end(), ref.track) != ego_tracks_.end();
    if (!is_ego) s.ego_future = ego_future(t);
    const Regime regime = label_regime(truth_history, s.future, c_.dt, c_.regime);
    s.regime = std::string(regime_name(regime));
    return regime;
  }

 public:
  // The online sample of track `index` at `t` (build_live_samples); false
  // when the track has no point at the observation time.
  // `s` is refilled in place (its buffers reused, clear_sample).
  bool make_live_sample(int index, std::int64_t t, Sample& s) const {
    const Track& tr = track(index);
    const std::int64_t t_obs = t - latency_ms_;
    const int now = find_point(tr, t_obs);
    if (now < 0) return false;
    std::array<int, kMaxSteps> hist{};
    int n = 0;
    for (int k = 0; k < c_.history; ++k) {
      const int idx = find_point_back(tr, now, k, t_obs - k * dt_ms_);
      if (idx < 0) break;
      hist[n++] = idx;
    }
    const TrackPoint& p_now = tr.points[static_cast<std::size_t>(now)];
    clear_sample(s);
    s.id = sample_id(tr.scene, tr.agent, t);
    s.source = tr.source;
    s.scene = tr.scene;
    s.agent = tr.agent;
    s.t = static_cast<double>(t) / 1000.0;
    s.dt = c_.dt;
    for (int k = n - 1; k >= 0; --k) s.history.push_back(observed(index, hist[k]));
    s.heading = heading_or_derived(tr, now, c_.regime.min_heading_step);
    s.length = p_now.length.value_or(0.0);
    s.width = p_now.width.value_or(0.0);
    add_neighbors(index, p_now, t_obs, s);
    if (ctx_.map != nullptr) s.map = ctx_.map->lanes_ahead(p_now);
    return true;
  }

 private:

  // The grid of the points at `t` (refs, in order), built once per tick:
  // windows are made tick by tick, so this is the previous call's grid.
  const NeighborGrid& grid_at(std::int64_t t, const std::vector<PointRef>& refs) const {
    if (grid_time_ != t || grid_points_.size() != refs.size()) {
      grid_points_.clear();
      for (const PointRef& r : refs) grid_points_.push_back(position(track(r.track).points[static_cast<std::size_t>(r.point)]));
      grid_.build(grid_points_, c_.neighbor_radius);
      grid_time_ = t;
    }
    return grid_;
  }

  // Sets s.neighbors to the neighbours of `self`, nearest first; the
  // Neighbor objects already in it (a live sample's of the tick before,
  // clear_sample) are refilled, so their buffers are reused.
  void add_neighbors(int self, const TrackPoint& p_now, std::int64_t t_obs, Sample& s) const {
    const auto it = at_time_.find(t_obs);
    if (it == at_time_.end()) {
      s.neighbors.clear();
      return;
    }
    grid_at(t_obs, it->second).within(position(p_now), candidates_);
    std::vector<std::tuple<double, const std::string*, PointRef>>& near = near_;
    near.clear();
    for (const int k : candidates_) {
      const PointRef& other = it->second[static_cast<std::size_t>(k)];
      if (other.track == self) continue;
      const Track& tr = track(other.track);
      const double d = (position(tr.points[static_cast<std::size_t>(other.point)]) - position(p_now)).norm();
      if (d <= c_.neighbor_radius) near.emplace_back(d, &tr.agent, other);
    }
    std::sort(near.begin(), near.end(), [](const auto& a, const auto& b) {
      return std::get<0>(a) != std::get<0>(b) ? std::get<0>(a) < std::get<0>(b)
                                              : *std::get<1>(a) < *std::get<1>(b);
    });
    s.neighbors.resize(near.size());
    std::size_t used = 0;
    for (const auto& [d, agent, ref] : near) {
      const Track& tr = track(ref.track);
      // Every field of Neighbor is set here (a reused one holds last tick's values).
      Neighbor& nb = s.neighbors[used++];
      nb.id = *agent;
      nb.history.clear();
      for (int k = 0; k < c_.neighbor_history; ++k) {
        const int idx = find_point_back(tr, ref.point, k, t_obs - k * dt_ms_);
        if (idx < 0) break;
        nb.history.push_back(observed(ref.track, idx));
      }
      std::reverse(nb.history.begin(), nb.history.end());
      const TrackPoint& q = tr.points[static_cast<std::size_t>(ref.point)];
      nb.heading = heading_or_derived(tr, ref.point, c_.regime.min_heading_step);
      nb.speed = speed_or_derived(tr, ref.point);
      nb.length = q.length.value_or(0.0);
      nb.width = q.width.value_or(0.0);
    }
  }

  std::optional<std::vector<Point2>> ego_future(std::int64_t t) const {
    for (int e : ego_tracks_) {
      const Track& tr = track(e);
      std::vector<Point2> f;
      for (int k = 1; k <= c_.horizon; ++k) {
        const int idx = find_point(tr, t + k * dt_ms_);
        if (idx < 0) break;
        f.push_back(position(tr.points[static_cast<std::size_t>(idx)]));
      }
      if (static_cast<int>(f.size()) == c_.horizon) return f;
    }
    return std::nullopt;
  }

  const TrackSet& tracks_;
  std::size_t begin_, end_;
  const WindowConfig& c_;
  const WindowContext& ctx_;
  std::int64_t dt_ms_ = 0, stride_ms_ = 0, latency_ms_ = 0;
  std::vector<std::vector<Point2>> observed_;
  std::map<std::int64_t, std::vector<PointRef>> at_time_;
  std::vector<int> ego_tracks_;
  mutable NeighborGrid grid_;
  mutable std::vector<Point2> grid_points_;
  mutable std::int64_t grid_time_ = std::numeric_limits<std::int64_t>::min();
  mutable std::vector<int> candidates_;
  mutable std::vector<std::tuple<double, const std::string*, PointRef>> near_;  // add_neighbors' scratch
};

}  // namespace

void WindowConfig::validate(const std::string& where) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key '" + key + "' " + what);
  };
  if (!(dt > 0) || !aligned_to_ms(dt)) bad("windows.dt", "must be positive and a whole number of milliseconds");
  if (history < 2 || history > kMaxSteps) bad("windows.history", "must be between 2 and 32");
  if (horizon < 2 || horizon > kMaxSteps) bad("windows.horizon", "must be between 2 and 32");
  if (!(stride > 0) || !aligned_to_ms(stride)) {
    bad("windows.stride", "must be positive and a whole number of milliseconds");
  }
  if (!(neighbor_radius >= 0)) bad("windows.neighbors.radius", "must be >= 0");
  if (neighbor_history < 1 || neighbor_history > kMaxSteps) {
    bad("windows.neighbors.history", "must be between 1 and 32");
  }
  if (!(regime.stationary_speed >= 0)) bad("windows.regime.stationary_speed", "must be >= 0");
  if (!(regime.min_heading_step >= 0)) bad("windows.regime.min_heading_step", "must be >= 0");
  if (!(regime.turn_threshold > 0)) bad("windows.regime.turn_threshold", "must be positive");
  if (!(regime.accel_threshold > 0)) bad("windows.regime.accel_threshold", "must be positive");
}

void PerceptionConfig::validate(const std::string& where) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key '" + key + "' " + what);
  };
  if (!(position_sigma >= 0)) bad("perception.position_sigma", "must be >= 0");
  if (!(drop_probability >= 0 && drop_probability < 1)) {
    bad("perception.drop_probability", "must be in [0, 1)");
  }
  if (!(latency >= 0) || !aligned_to_ms(latency)) {
    bad("perception.latency", "must be >= 0 and a whole number of milliseconds");
  }
}

nlohmann::ordered_json WindowStats::regimes_to_json() const {
  nlohmann::ordered_json counts, shares;
  for (int r = 0; r < kNumRegimes; ++r) {
    const std::string name(kRegimeNames[r]);
    counts[name] = regimes[r];
    shares[name] = samples == 0 ? 0.0 : static_cast<double>(regimes[r]) / static_cast<double>(samples);
  }
  return {{"counts", counts}, {"shares", shares}};
}

std::string sample_id(const std::string& scene, const std::string& agent, std::int64_t t_ms) {
  return scene + "/" + agent + "/" + std::to_string(t_ms);
}

std::vector<Point2> observed_positions(const Track& track, const PerceptionConfig& perception,
                                       std::uint64_t seed) {
  const std::uint64_t key = mix64(seed) ^ fnv1a64(track.scene + '\n' + track.agent);
  std::vector<Point2> out;
  out.reserve(track.points.size());
  for (std::size_t i = 0; i < track.points.size(); ++i) {
    // Keyed by the point's time, not its index: `trajfuse live` trims its
    // tracks to a rolling window, and the same past point must be perceived
    // the same at every tick (an index shifts as the window slides).
    const std::uint64_t c = 3 * static_cast<std::uint64_t>(track.points[i].t_ms);
    if (i > 0 && perception.drop_probability > 0 && unit_uniform(key, c + 2) < perception.drop_probability) {
      out.push_back(out.back());
      continue;
    }
    Point2 p = position(track.points[i]);
    if (perception.position_sigma > 0) {
      // Box-Muller: two independent standard normals from two uniforms.
      const double r = std::sqrt(-2.0 * std::log(unit_uniform(key, c)));
      const double phi = 2.0 * kPi * unit_uniform(key, c + 1);
      p += perception.position_sigma * Point2(r * std::cos(phi), r * std::sin(phi));
    }
    out.push_back(p);
  }
  return out;
}

WindowStats build_windows(const TrackSet& tracks, const WindowConfig& config,
                          const WindowContext& context, const SampleSink& emit) {
  config.validate("windows");
  context.perception.validate("windows");
  WindowStats stats;
  std::size_t begin = 0;
  while (begin < tracks.size()) {
    std::size_t end = begin + 1;
    while (end < tracks.size() && tracks[end].scene == tracks[begin].scene) ++end;
    SceneWindows(tracks, begin, end, config, context).run(stats, emit);
    begin = end;
  }
  return stats;
}

std::vector<Sample> build_samples(const TrackSet& tracks, const WindowConfig& config,
                                  const WindowContext& context) {
  std::vector<Sample> out;
  build_windows(tracks, config, context, [&](const Sample& s) { out.push_back(s); });
  return out;
}

std::vector<Sample> build_live_samples(const TrackSet& tracks, std::int64_t t_ms,
                                       const std::vector<std::string>& agents, const WindowConfig& config,
                                       const WindowContext& context) {
  std::vector<Sample> out;
  build_live_samples_into(tracks, t_ms, agents, config, context, out);
  return out;
}

void build_live_samples_into(const TrackSet& tracks, std::int64_t t_ms, const std::vector<std::string>& agents,
                             const WindowConfig& config, const WindowContext& context, std::vector<Sample>& out) {
  if (tracks.empty()) {
    out.clear();
    return;
  }
  // Hashed, not ordered: a city tick has thousands of agents, and an ordered
  // map's log N string compares made the per-vehicle cost grow with N.
  // emplace keeps the first track of an agent, as the ordered map did.
  std::unordered_map<std::string_view, int> index;
  index.reserve(tracks.size());
  for (std::size_t i = 0; i < tracks.size(); ++i) index.emplace(tracks[i].agent, static_cast<int>(i));
  const SceneWindows scene(tracks, 0, tracks.size(), config, context);
  std::size_t made = 0;
  for (const auto& agent : agents) {
    const auto it = index.find(agent);
    if (it == index.end()) continue;
    if (made == out.size()) out.emplace_back();
    if (scene.make_live_sample(it->second, t_ms, out[made])) ++made;
  }
  out.resize(made);  // an agent left out leaves the slot it was tried in to the next
}

nlohmann::ordered_json window_config_to_json(const WindowConfig& c) {
  nlohmann::ordered_json j;
  j["dt"] = c.dt;
  j["history"] = c.history;
  j["horizon"] = c.horizon;
  j["stride"] = c.stride;
  j["neighbors"] = {{"radius", c.neighbor_radius}, {"history", c.neighbor_history}};
  j["regime"] = {{"stationary_speed", c.regime.stationary_speed},
                 {"min_heading_step", c.regime.min_heading_step},
                 {"turn_threshold", c.regime.turn_threshold},
                 {"accel_threshold", c.regime.accel_threshold}};
  return j;
}

nlohmann::ordered_json perception_config_to_json(const PerceptionConfig& c) {
  nlohmann::ordered_json j;
  j["position_sigma"] = c.position_sigma;
  j["drop_probability"] = c.drop_probability;
  j["latency"] = c.latency;
  return j;
}

}  // namespace trajfuse
