// Tick- and event-level scoring of collision warnings (method.md 10; the
// choices are spelled out in docs/evaluation.md "Collision warnings").
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "eval/bootstrap.hpp"
#include "eval/warnings.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ratio(double num, double den) { return den > 0 ? num / den : kNaN; }

// Tolerance on tick spacing, relative to dt: times written with 17 digits
// round-trip exactly, so this only absorbs sums like 0.1 + 0.2.
constexpr double kSpacingTolerance = 1e-3;

void finish_rates(WarningMetrics& m, const WarningConfig& c) {
  m.precision = ratio(static_cast<double>(m.tp), static_cast<double>(m.tp + m.fp));
  m.recall = ratio(static_cast<double>(m.tp), static_cast<double>(m.tp + m.fn));
  // F1 = 2PR / (P + R) = 2TP / (2TP + FP + FN); undefined with no positive at all.
  m.f1 = ratio(2.0 * static_cast<double>(m.tp), static_cast<double>(2 * m.tp + m.fp + m.fn));
  m.false_warnings_per_hour = ratio(static_cast<double>(m.fp), m.ego_hours);
  m.false_warning_episodes_per_hour = ratio(static_cast<double>(m.false_warning_episodes), m.ego_hours);
  m.event_recall = ratio(static_cast<double>(m.caught), static_cast<double>(m.events));
  m.lead = lead_time_stats(m.lead_times, c.lead_time_bin > 0 ? c.lead_time_bin : m.dt);
}

void check_inputs(double dt, double ego_hours) {
  if (!(dt > 0) || !std::isfinite(dt)) throw InputError("score_warnings: tick spacing dt must be positive");
  if (!(ego_hours >= 0) || !std::isfinite(ego_hours)) {
    throw InputError("score_warnings: ego_hours must be finite and >= 0");
  }
}

}  // namespace

LeadTimeStats lead_time_stats(std::span<const double> lead_times, double bin_width) {
  LeadTimeStats s;
  s.count = lead_times.size();
  s.bin_width = bin_width;
  if (lead_times.empty()) {
    s.mean = s.median = s.p10 = s.p90 = s.min = s.max = kNaN;
    return s;
  }
  std::vector<double> sorted(lead_times.begin(), lead_times.end());
  std::sort(sorted.begin(), sorted.end());
  s.mean = std::accumulate(sorted.begin(), sorted.end(), 0.0) / static_cast<double>(sorted.size());
  s.median = sorted_quantile(sorted, 0.5);
  s.p10 = sorted_quantile(sorted, 0.1);
  s.p90 = sorted_quantile(sorted, 0.9);
  s.min = sorted.front();
  s.max = sorted.back();
  if (bin_width > 0) {
    // Lead times are multiples of dt; the 1e-9 keeps k dt / dt from landing in bin k - 1.
    auto bin = [&](double v) { return static_cast<std::size_t>(std::max(0.0, std::floor(v / bin_width + 1e-9))); };
    s.histogram.assign(bin(sorted.back()) + 1, 0);
    for (double v : sorted) ++s.histogram[bin(v)];
  }
  return s;
}

WarningMetrics score_warnings(std::span<const WarningTick> ticks, const WarningConfig& c, double dt,
                              double ego_hours) {
  check_inputs(dt, ego_hours);
  WarningMetrics m;
  m.dt = dt;
  m.ego_hours = ego_hours;
  m.ticks = ticks.size();

  std::vector<std::size_t> order(ticks.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    const WarningTick &a = ticks[i], &b = ticks[j];
    if (a.ego != b.ego) return a.ego < b.ego;
    if (a.other != b.other) return a.other < b.other;
    if (a.t != b.t) return a.t < b.t;
    return i < j;
  });

  const double tol = kSpacingTolerance * dt;
  const WarningTick* prev = nullptr;
  bool prev_warning = false;
  double warn_start = 0.0;      // first tick of the current run of warnings
  bool warn_run_true = false;   // that run touched a true conflict
  WarningEvent* event = nullptr;  // the event the previous tick belongs to
  auto close_warning_run = [&] {
    if (prev_warning && !warn_run_true) ++m.false_warning_episodes;
    prev_warning = false;
  };

  for (std::size_t idx : order) {
    const WarningTick& k = ticks[idx];
    if (!std::isfinite(k.t)) throw InputError("score_warnings: tick of pair (" + k.ego + ", " + k.other + ") has a non-finite time");
    if (k.predicted_step < 0 || k.true_step < 0) {
      throw InputError("score_warnings: negative conflict step for pair (" + k.ego + ", " + k.other + ")");
    }
    const bool same_pair = prev != nullptr && prev->ego == k.ego && prev->other == k.other;
    if (same_pair && k.t - prev->t < tol) {
      throw InputError("score_warnings: pair (" + k.ego + ", " + k.other + ") has two ticks at t = " +
                       std::to_string(k.t));
    }
    const bool consecutive = same_pair && std::abs(k.t - prev->t - dt) <= tol;
    if (!consecutive) {
      close_warning_run();
      event = nullptr;
    }

    const bool warning = is_warning(k, dt, c);
    const bool conflict = k.true_step > 0;
    if (warning && conflict) ++m.tp;
    else if (warning) ++m.fp;
    else if (conflict) ++m.fn;
    else ++m.tn;

    if (warning && !prev_warning) {
      warn_start = k.t;
      warn_run_true = false;
    }
    if (!warning) close_warning_run();
    if (warning) {
      prev_warning = true;
      warn_run_true = warn_run_true || conflict;
    }

    if (conflict && event == nullptr) {
      WarningEvent e;
      e.ego = k.ego;
      e.other = k.other;
      e.start = e.end = k.t;
      e.ticks = 1;
      e.true_step = k.true_step;
      e.conflict_time = k.t + dt * k.true_step;
      // Caught: warned at the first tick; the warning run holding that tick
      // may have started earlier, and its start is the first warning.
      e.caught = warning;
      if (warning) {
        e.first_warning = warn_start;
        e.lead_time = e.conflict_time - warn_start;
      }
      m.event_list.push_back(std::move(e));
      event = &m.event_list.back();
    } else if (conflict) {
      ++event->ticks;
      event->end = k.t;
    }
    if (!conflict) event = nullptr;
    prev = &k;
  }
  close_warning_run();

  m.events = m.event_list.size();
  for (const WarningEvent& e : m.event_list) {
    if (!e.caught) continue;
    ++m.caught;
    m.lead_times.push_back(e.lead_time);
  }
  finish_rates(m, c);
  return m;
}

WarningMetrics merge_warning_metrics(std::span<const WarningMetrics> parts, const WarningConfig& c) {
  WarningMetrics m;
  for (const WarningMetrics& p : parts) {
    if (m.dt == 0.0) m.dt = p.dt;
    if (std::abs(p.dt - m.dt) > kSpacingTolerance * m.dt) {
      throw InputError("merge_warning_metrics: parts scored with different tick spacings");
    }
    m.ticks += p.ticks;
    m.tp += p.tp;
    m.fp += p.fp;
    m.fn += p.fn;
    m.tn += p.tn;
    m.ego_hours += p.ego_hours;
    m.false_warning_episodes += p.false_warning_episodes;
    m.events += p.events;
    m.caught += p.caught;
    m.lead_times.insert(m.lead_times.end(), p.lead_times.begin(), p.lead_times.end());
    m.event_list.insert(m.event_list.end(), p.event_list.begin(), p.event_list.end());
  }
  finish_rates(m, c);
  return m;
}

nlohmann::ordered_json warning_metrics_to_json(const WarningMetrics& m) {
  using J = nlohmann::ordered_json;
  auto num = [](double v) { return std::isfinite(v) ? J(v) : J(nullptr); };
  J lead;
  lead["count"] = m.lead.count;
  lead["mean"] = num(m.lead.mean);
  lead["median"] = num(m.lead.median);
  lead["p10"] = num(m.lead.p10);
  lead["p90"] = num(m.lead.p90);
  lead["min"] = num(m.lead.min);
  lead["max"] = num(m.lead.max);
  lead["bin_width"] = m.lead.bin_width;
  lead["histogram"] = m.lead.histogram;
  J j;
  j["dt"] = m.dt;
  j["ticks"] = m.ticks;
  j["tp"] = m.tp;
  j["fp"] = m.fp;
  j["fn"] = m.fn;
  j["tn"] = m.tn;
  j["precision"] = num(m.precision);
  j["recall"] = num(m.recall);
  j["f1"] = num(m.f1);
  j["ego_hours"] = m.ego_hours;
  j["false_warnings_per_hour"] = num(m.false_warnings_per_hour);
  j["false_warning_episodes"] = m.false_warning_episodes;
  j["false_warning_episodes_per_hour"] = num(m.false_warning_episodes_per_hour);
  j["events"] = m.events;
  j["caught"] = m.caught;
  j["event_recall"] = num(m.event_recall);
  j["lead_time_s"] = std::move(lead);
  return j;
}

}  // namespace trajfuse
