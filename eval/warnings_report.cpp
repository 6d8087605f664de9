#include "eval/warnings_report.hpp"

#include <cmath>
#include <cstdio>

#include "eval/svg.hpp"

namespace trajfuse {

namespace {

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

const std::vector<std::string> kColors = {"#1f77b4", "#ff7f0e", "#d62728", "#2ca02c", "#7f7f7f",
                                          "#9467bd", "#8c564b", "#e377c2", "#17becf"};

}  // namespace

std::string warning_summary_line(const Evaluation& ev) {
  const WarningEvaluation& w = ev.warnings;
  const WarningConfig& c = w.config;
  if (!w.any()) return "No sample carries an ego future: collision warnings were not scored.";
  std::string s = std::to_string(w.scored) + " (ego, agent, tick) pairs within " + fixed(c.radius, 0) +
                  " m from " + std::to_string(w.with_ego_future) + " samples with an ego future (" +
                  std::to_string(w.self) + " of the ego itself, " + std::to_string(w.out_of_radius) +
                  " farther away skipped), " + std::to_string(w.egos) + " egos, " + fixed(w.ego_hours, 3) +
                  " ego hours. Warning: predicted footprint overlap within " + fixed(c.warn_ttc, 1) + " s.";
  if (w.ego_pose_extrapolated > 0) {
    s += " The ego pose now was extrapolated back from its future for " + std::to_string(w.ego_pose_extrapolated) +
         " pairs.";
  }
  for (const auto& n : w.notes) s += " " + n + ".";
  return s;
}

std::vector<TextTable> warning_tables(const Evaluation& ev) {
  const WarningEvaluation& w = ev.warnings;
  if (!w.any() || w.names.empty()) return {};
  TextTable t;
  t.title = "Collision warnings (method.md 10)";
  t.header = {"variant", "tick precision", "tick recall", "tick F1", "false warnings / h", "events caught",
              "median lead (s)"};
  for (std::size_t k = 0; k < w.names.size(); ++k) {
    const WarningMetrics& m = w.metrics[k];
    t.rows.push_back({w.names[k], fixed(m.precision, 3), fixed(m.recall, 3), fixed(m.f1, 3),
                      fixed(m.false_warnings_per_hour, 1),
                      std::to_string(m.caught) + " / " + std::to_string(m.events), fixed(m.lead.median, 2)});
  }
  t.note = warning_summary_line(ev) +
           " False warnings / h: warning ticks without a true conflict per hour of ego driving; an event is a "
           "run of ticks with a true conflict, caught if warned at its first tick.";
  return {t};
}

std::optional<Figure> warning_lead_time_figure(const Evaluation& ev) {
  const WarningEvaluation& w = ev.warnings;
  std::size_t bins = 0;
  double width = 0.0;
  for (const auto& m : w.metrics) {
    bins = std::max(bins, m.lead.histogram.size());
    if (m.lead.bin_width > 0) width = m.lead.bin_width;
  }
  if (bins == 0 || !(width > 0)) return std::nullopt;
  BarChart chart;
  chart.title = "Lead time of caught events";
  chart.y_label = "caught events";
  chart.value_decimals = 0;
  for (std::size_t j = 0; j < bins; ++j) {
    chart.categories.push_back(fixed(static_cast<double>(j) * width, 1) + " s");
    chart.category_notes.push_back("to " + fixed(static_cast<double>(j + 1) * width, 1));
  }
  for (std::size_t k = 0; k < w.names.size(); ++k) {
    BarSeries s{w.names[k], kColors[k % kColors.size()], {}};
    const auto& h = w.metrics[k].lead.histogram;
    for (std::size_t j = 0; j < bins; ++j) s.values.push_back(j < h.size() ? static_cast<double>(h[j]) : 0.0);
    chart.series.push_back(std::move(s));
  }
  Figure f;
  f.file = "figures/warning_lead_times.svg";
  f.title = chart.title;
  f.caption = "Lead time (time of the first truly overlapping step minus the first warning) of every caught "
              "true-conflict event, per variant, in bins of " + fixed(width, 2) + " s.";
  f.svg = render_bar_chart(chart);
  return f;
}

}  // namespace trajfuse
