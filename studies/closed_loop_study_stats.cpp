#include "studies/closed_loop_study_stats.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <tuple>
#include <utility>

#include "predictor/online_chain.hpp"

namespace trajfuse::sim {

using Json = nlohmann::ordered_json;

namespace {

// Ticks are multiples of the tick period in seconds; anything within a
// millisecond of one period apart is "consecutive".
bool consecutive(double earlier, double later, double tick) { return std::abs(later - earlier - tick) < 1e-3; }

Json optional_json(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

Json interval_json(const std::optional<Interval>& iv) {
  if (!iv) return nullptr;
  return Json{{"estimate", iv->estimate}, {"low", iv->low}, {"high", iv->high}};
}

std::optional<double> ratio(double num, double den) {
  if (den == 0.0) return std::nullopt;
  return num / den;
}

void keep_min(std::optional<double>& acc, const std::optional<double>& v) {
  if (v && (!acc || *v < *acc)) acc = v;
}
void keep_max(std::optional<double>& acc, const std::optional<double>& v) {
  if (v && (!acc || *v > *acc)) acc = v;
}

// Index lists of each (ego, other) pair's ticks, ordered by time.
std::map<std::pair<std::string, std::string>, std::vector<std::size_t>> ticks_by_pair(const RunRecord& run) {
  std::map<std::pair<std::string, std::string>, std::vector<std::size_t>> pairs;
  for (std::size_t i = 0; i < run.ticks.size(); ++i) pairs[{run.ticks[i].ego, run.ticks[i].other}].push_back(i);
  for (auto& [key, idx] : pairs) {
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return run.ticks[a].t < run.ticks[b].t; });
  }
  return pairs;
}

}  // namespace

std::optional<double> per_100km(double count, double distance_m) {
  if (!(distance_m > 0.0)) return std::nullopt;
  return count * 1e5 / distance_m;
}

std::optional<Interval> paired_rate_difference(std::span<const double> count_a, std::span<const double> dist_a,
                                               std::span<const double> count_b, std::span<const double> dist_b,
                                               int resamples, std::uint64_t seed, double confidence) {
  const std::size_t n = count_a.size();
  if (n == 0 || resamples < 1) return std::nullopt;
  auto statistic = [](double ca, double da, double cb, double db) -> std::optional<double> {
    if (!(da > 0.0) || !(db > 0.0)) return std::nullopt;
    return 1e5 * (ca / da - cb / db);
  };
  const auto full = statistic(std::accumulate(count_a.begin(), count_a.end(), 0.0),
                              std::accumulate(dist_a.begin(), dist_a.end(), 0.0),
                              std::accumulate(count_b.begin(), count_b.end(), 0.0),
                              std::accumulate(dist_b.begin(), dist_b.end(), 0.0));
  if (!full) return std::nullopt;
  // Same generator and index draw as eval/bootstrap.hpp, so results are
  // reproducible on every platform.
  std::mt19937_64 rng(seed);
  std::vector<double> stats;
  stats.reserve(static_cast<std::size_t>(resamples));
  for (int b = 0; b < resamples; ++b) {
    double ca = 0, da = 0, cb = 0, db = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = uniform_index(rng, n);
      ca += count_a[j];
      da += dist_a[j];
      cb += count_b[j];
      db += dist_b[j];
    }
    const auto s = statistic(ca, da, cb, db);
    if (!s) return std::nullopt;
    stats.push_back(*s);
  }
  std::sort(stats.begin(), stats.end());
  return Interval{*full, sorted_quantile(stats, (1.0 - confidence) / 2.0), sorted_quantile(stats, (1.0 + confidence) / 2.0)};
}

std::vector<WarningTick> warning_ticks(const RunRecord& run) {
  std::vector<WarningTick> out;
  out.reserve(run.ticks.size());
  for (const RunTick& t : run.ticks) out.push_back({t.ego, t.other, t.t, t.predicted_step, t.true_step});
  return out;
}

std::vector<StudyEvent> run_events(const RunRecord& run, const WarningMetrics& scored, double tick,
                                   const WarningConfig& warnings) {
  std::vector<StudyEvent> out;
  const RunKey& key = run.metrics.key;
  auto base = [&](const std::string& kind) {
    StudyEvent e;
    e.scenario = key.scenario;
    e.seed = key.seed;
    e.variant = key.variant;
    e.kind = kind;
    return e;
  };

  // True-conflict events exactly as eval/warnings.hpp scores them (method.md 10).
  for (const WarningEvent& w : scored.event_list) {
    StudyEvent e = base("conflict");
    e.ego = w.ego;
    e.other = w.other;
    e.start = w.start;
    e.end = w.end;
    e.caught = w.caught;
    if (w.caught) e.lead_time = w.lead_time;
    out.push_back(std::move(e));
  }
  std::stable_sort(out.begin(), out.end(), [](const StudyEvent& a, const StudyEvent& b) {
    return std::tie(a.start, a.ego, a.other) < std::tie(b.start, b.ego, b.other);
  });

  // Collisions: warned when the pair's latest warning at or before the
  // collision is at most warn_ttc old; lead time from that warning run's start.
  const auto pairs = ticks_by_pair(run);
  auto warned = [&](std::size_t i) { return is_warning(run.ticks[i].predicted_step, tick, warnings); };
  for (const CollisionRow& c : run.collisions) {
    const bool collider_is_ego = run.egos.count(c.collider) > 0;
    const bool victim_is_ego = run.egos.count(c.victim) > 0;
    if (!c.involves_ego && !collider_is_ego && !victim_is_ego) {
      StudyEvent e = base("collision_no_ego");
      e.ego = c.collider;
      e.other = c.victim;
      e.start = e.end = c.t;
      out.push_back(std::move(e));
      continue;
    }
    StudyEvent e = base("collision");
    e.ego = collider_is_ego || !victim_is_ego ? c.collider : c.victim;
    e.other = e.ego == c.collider ? c.victim : c.collider;
    e.start = e.end = c.t;
    const auto it = pairs.find({e.ego, e.other});
    if (it != pairs.end()) {
      const auto& idx = it->second;
      for (std::size_t k = idx.size(); k-- > 0;) {
        const RunTick& t = run.ticks[idx[k]];
        if (t.t > c.t + 1e-9 || !warned(idx[k])) continue;
        if (t.t >= c.t - warnings.warn_ttc - 1e-9) {
          std::size_t first = k;  // back over the consecutive warning ticks
          while (first > 0 && warned(idx[first - 1]) &&
                 consecutive(run.ticks[idx[first - 1]].t, run.ticks[idx[first]].t, tick)) {
            --first;
          }
          e.caught = true;
          e.lead_time = c.t - run.ticks[idx[first]].t;
        }
        break;
      }
    }
    out.push_back(std::move(e));
  }
  return out;
}

namespace {

Json ego_collisions_json(const EgoCollisionCounts& c) {
  std::vector<double> sorted = c.lead_times;
  std::sort(sorted.begin(), sorted.end());
  return Json{{"count", c.count},
              {"warned", c.warned},
              {"median_lead_time_s", sorted.empty() ? Json(nullptr) : Json(sorted_quantile(sorted, 0.5))}};
}

}  // namespace

StudyAggregate aggregate_study(const std::vector<RunRecord>& runs, const std::vector<std::string>& scenarios,
                               const std::vector<std::string>& variants, const std::vector<std::uint64_t>& seeds,
                               const StudyScoring& scoring) {
  StudyAggregate a;
  a.scenarios = scenarios;
  a.variants = variants;
  a.seeds = seeds;
  a.scoring = scoring;
  std::map<std::tuple<std::string, std::string, std::uint64_t>, const RunRecord*> by_key;
  for (const auto& r : runs) by_key[{r.metrics.key.scenario, r.metrics.key.variant, r.metrics.key.seed}] = &r;

  for (const auto& sc : scenarios) {
    for (const auto& v : variants) {
      VariantSummary s;
      s.scenario = sc;
      s.variant = v;
      std::vector<WarningMetrics> per_run;
      for (std::uint64_t seed : seeds) {
        const auto it = by_key.find({sc, v, seed});
        if (it == by_key.end()) {
          s.missing_seeds.push_back(seed);
          a.failed_runs.push_back(run_label({sc, v, seed}));
          continue;
        }
        const RunRecord& r = *it->second;
        const RunMetrics& m = r.metrics;
        s.seeds.push_back(seed);
        s.egos += m.egos;
        s.ego_distance_m += m.ego_distance_m;
        s.ego_time_s += m.ego_time_s;
        s.progress_m += m.progress_m * m.egos;  // the run's is a mean over its egos
        s.collisions += m.collisions;
        s.collisions_all += m.collisions_all;
        s.hard_brakes += m.hard_brakes;
        s.ticks += m.ticks;
        keep_min(s.min_ttc, m.min_ttc);
        keep_max(s.max_drac, m.max_drac);
        keep_min(s.min_pet, m.min_pet);
        s.predicted_agents.full += m.predicted_agents.full;
        s.predicted_agents.ekf_short += m.predicted_agents.ekf_short;
        s.predicted_agents.cv_short += m.predicted_agents.cv_short;
        s.predicted_agents.standstill += m.predicted_agents.standstill;
        const auto ticks = warning_ticks(r);
        const WarningMetrics scored = score_warnings(ticks, scoring.warnings, scoring.tick, m.ego_time_s / 3600.0);
        for (auto& e : run_events(r, scored, scoring.tick, scoring.warnings)) {
          if (e.kind == "collision") {
            ++s.ego_collisions.count;
            if (e.caught) {
              ++s.ego_collisions.warned;
              s.ego_collisions.lead_times.push_back(*e.lead_time);
            }
          }
          a.events.push_back(std::move(e));
        }
        per_run.push_back(scored);
      }
      s.warnings = merge_warning_metrics(per_run, scoring.warnings);
      a.summaries.push_back(std::move(s));
    }
  }

  // fused against baseline and against cv, on the seeds both finished.
  auto find = [&](const std::string& sc, const std::string& v) -> const VariantSummary* {
    for (const auto& s : a.summaries) {
      if (s.scenario == sc && s.variant == v) return &s;
    }
    return nullptr;
  };
  // The names from the one variant table (predictor/online_chain.hpp).
  const std::string fused_name = to_string(OnlineVariant::fused);
  for (const auto& sc : scenarios) {
    const VariantSummary* fused = find(sc, fused_name);
    if (!fused) continue;
    for (const std::string& ref_name : {to_string(OnlineVariant::baseline), to_string(OnlineVariant::cv)}) {
      const VariantSummary* ref = find(sc, ref_name);
      if (!ref) continue;
      PairedComparison c;
      c.scenario = sc;
      c.variant = fused_name;
      c.reference = ref_name;
      std::vector<double> ca, cb, ha, hb, da, db;
      for (std::uint64_t seed : fused->seeds) {
        if (!std::binary_search(ref->seeds.begin(), ref->seeds.end(), seed)) continue;
        const RunMetrics& mf = by_key.at({sc, fused_name, seed})->metrics;
        const RunMetrics& mr = by_key.at({sc, ref_name, seed})->metrics;
        c.seeds.push_back(seed);
        ca.push_back(static_cast<double>(mf.collisions));
        cb.push_back(static_cast<double>(mr.collisions));
        ha.push_back(static_cast<double>(mf.hard_brakes));
        hb.push_back(static_cast<double>(mr.hard_brakes));
        da.push_back(mf.ego_distance_m);
        db.push_back(mr.ego_distance_m);
        c.collisions_variant += mf.collisions;
        c.collisions_reference += mr.collisions;
        c.hard_brakes_variant += mf.hard_brakes;
        c.hard_brakes_reference += mr.hard_brakes;
        c.distance_variant_m += mf.ego_distance_m;
        c.distance_reference_m += mr.ego_distance_m;
      }
      c.collisions_per_100km_difference = paired_rate_difference(
          ca, da, cb, db, scoring.bootstrap_resamples, scoring.bootstrap_seed, scoring.bootstrap_confidence);
      c.hard_brakes_per_100km_difference = paired_rate_difference(
          ha, da, hb, db, scoring.bootstrap_resamples, scoring.bootstrap_seed, scoring.bootstrap_confidence);
      a.comparisons.push_back(std::move(c));
    }
  }
  return a;
}

Json closed_loop_json(const StudyAggregate& a) {
  Json j;
  j["format"] = kClosedLoopStudyFormat;
  j["scenarios"] = a.scenarios;
  j["variants"] = a.variants;
  j["seeds"] = a.seeds;
  j["tick_s"] = a.scoring.tick;
  j["warnings_config"] = warning_config_to_json(a.scoring.warnings);
  j["bootstrap"] = {{"unit", "seed"},
                    {"resamples", a.scoring.bootstrap_resamples},
                    {"seed", a.scoring.bootstrap_seed},
                    {"confidence", a.scoring.bootstrap_confidence}};
  Json results = Json::array();
  for (const auto& s : a.summaries) {
    Json r;
    r["scenario"] = s.scenario;
    r["variant"] = s.variant;
    r["runs"] = s.seeds.size();
    r["seeds"] = s.seeds;
    r["missing_seeds"] = s.missing_seeds;
    r["egos"] = s.egos;
    r["ego_distance_m"] = s.ego_distance_m;
    r["ego_time_s"] = s.ego_time_s;
    r["collisions"] = s.collisions;
    r["collisions_per_100km"] = optional_json(per_100km(static_cast<double>(s.collisions), s.ego_distance_m));
    r["collisions_all"] = s.collisions_all;
    r["collisions_all_per_100km"] = optional_json(per_100km(static_cast<double>(s.collisions_all), s.ego_distance_m));
    r["hard_brakes"] = s.hard_brakes;
    r["hard_brakes_per_100km"] = optional_json(per_100km(static_cast<double>(s.hard_brakes), s.ego_distance_m));
    r["progress_m"] = s.progress_m;
    r["progress_m_per_ego"] = optional_json(ratio(s.progress_m, static_cast<double>(s.egos)));
    r["min_ttc"] = optional_json(s.min_ttc);
    r["max_drac"] = optional_json(s.max_drac);
    r["min_pet"] = optional_json(s.min_pet);
    r["ticks"] = s.ticks;
    r["predicted_agents"] = {{"full", s.predicted_agents.full}, {"ekf_short", s.predicted_agents.ekf_short},
                             {"cv_short", s.predicted_agents.cv_short}, {"standstill", s.predicted_agents.standstill}};
    r["warnings"] = warning_metrics_to_json(s.warnings);
    r["ego_collisions_warned"] = ego_collisions_json(s.ego_collisions);
    results.push_back(std::move(r));
  }
  j["results"] = results;
  Json comparisons = Json::array();
  for (const auto& c : a.comparisons) {
    comparisons.push_back(Json{
        {"scenario", c.scenario},
        {"variant", c.variant},
        {"reference", c.reference},
        {"seeds", c.seeds},
        {"collisions", {{"variant", c.collisions_variant}, {"reference", c.collisions_reference}}},
        {"hard_brakes", {{"variant", c.hard_brakes_variant}, {"reference", c.hard_brakes_reference}}},
        {"ego_distance_m", {{"variant", c.distance_variant_m}, {"reference", c.distance_reference_m}}},
        {"collisions_per_100km_difference", interval_json(c.collisions_per_100km_difference)},
        {"hard_brakes_per_100km_difference", interval_json(c.hard_brakes_per_100km_difference)}});
  }
  j["comparisons"] = comparisons;
  j["failed_runs"] = a.failed_runs;
  j["events"] = a.events.size();
  return j;
}

}  // namespace trajfuse::sim
