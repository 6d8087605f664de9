// The report's figures (docs/evaluation.md, "Figures"): mode-probability bars
// (paper Figure 4), per-regime ADE/FDE bars, the ADE distribution (CDF) and
// qualitative examples in the style of the paper's Figure 5.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "eval/bootstrap.hpp"
#include "eval/metrics.hpp"
#include "eval/report.hpp"
#include "eval/svg.hpp"
#include "eval/warnings_report.hpp"
#include "predictor/mode_candidates.hpp"

namespace trajfuse {

namespace {

constexpr const char* kRed = "#d62728";
constexpr const char* kGreen = "#2ca02c";
constexpr const char* kBlue = "#1f77b4";
const std::array<const char*, 8> kPalette = {"#d62728", "#2ca02c", "#1f77b4", "#ff7f0e",
                                             "#9467bd", "#8c564b", "#e377c2", "#17becf"};

// Colour of predictor p: fusion keeps the paper's red baseline and green fused.
std::string predictor_color(const Evaluation& ev, std::size_t p) {
  if (ev.kind == EvaluationKind::kFusion) return p == 0 ? kRed : kGreen;
  return kPalette[p % kPalette.size()];
}

std::string predictor_label(const Evaluation& ev, std::size_t p) {
  if (ev.kind == EvaluationKind::kFusion) return p == 0 ? "baseline (C_0)" : "fused";
  return ev.predictors[p];
}

void group_axis(const Evaluation& ev, BarChart& c) {
  for (const auto& g : ev.groups) {
    c.categories.push_back(g.name);
    c.category_notes.push_back("n = " + std::to_string(g.count));
  }
}

Figure regime_bars(const Evaluation& ev, const std::string& metric) {
  const std::string upper = metric == "ade" ? "ADE" : "FDE";
  BarChart c;
  c.title = upper + " by regime";
  c.y_label = upper + " (m)";
  group_axis(ev, c);
  for (std::size_t p = 0; p < ev.predictors.size(); ++p) {
    BarSeries s{predictor_label(ev, p), predictor_color(ev, p), {}};
    for (const auto& g : ev.groups) s.values.push_back(g.mean(ev.table, ev.predictors[p] + "_" + metric));
    c.series.push_back(std::move(s));
  }
  return {"figures/regime_" + metric + ".svg", upper + " by regime",
          "Mean " + upper + " of the most probable mode, over all samples and per regime "
          "(labelled from the truth); n under each group. Empty regimes have no bars.",
          render_bar_chart(c)};
}

Figure mode_probability_bars(const Evaluation& ev) {
  BarChart c;
  c.title = "Mean EKF mode probability by group";
  c.y_label = "mean mode probability";
  group_axis(ev, c);
  const ScoreTable& t = ev.table;
  BarSeries cv{"CV", kBlue, {}}, lon{"longitudinal (accel + decel)", "#ff7f0e", {}},
      turn{"turning (left + right)", "#9467bd", {}};
  for (const auto& g : ev.groups) {
    cv.values.push_back(g.mean(t, "pi_cv"));
    lon.values.push_back(g.mean(t, "pi_accel") + g.mean(t, "pi_decel"));
    turn.values.push_back(g.mean(t, "pi_left") + g.mean(t, "pi_right"));
  }
  c.series = {cv, lon, turn};
  c.reference_line = 1.0 / 3.0;
  c.reference_label = "uniform 1/3";
  c.value_decimals = 3;
  return {"figures/mode_probabilities.svg", "Mode probabilities (paper Figure 4)",
          "Mean of the EKF mode probabilities pi grouped as CV, longitudinal and turning, over "
          "all samples (the paper's Figure 4) and per regime. Dashed: a uniform 1/3 per group.",
          render_bar_chart(c)};
}

// (value, fraction <= value) at up to max_points evenly spaced ranks.
std::vector<Point2> cdf_points(std::vector<double> v, int max_points) {
  std::sort(v.begin(), v.end());
  std::vector<Point2> pts;
  const std::size_t n = v.size();
  if (n == 0) return pts;
  const std::size_t m = std::min<std::size_t>(n, static_cast<std::size_t>(max_points));
  pts.emplace_back(v[0], 0.0);
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t i = m == 1 ? n - 1 : (j * (n - 1) + (m - 1) / 2) / (m - 1);
    pts.emplace_back(v[i], static_cast<double>(i + 1) / static_cast<double>(n));
  }
  return pts;
}

Figure ade_cdf(const Evaluation& ev, const EvalConfig& config) {
  LineChart c;
  c.title = "Distribution of ADE (CDF)";
  c.x_label = "ADE of the most probable mode (m)";
  c.y_label = "fraction of samples with ADE <= x";
  double x_cut = 0.0;
  for (std::size_t p = 0; p < ev.predictors.size(); ++p) {
    std::vector<double> v = ev.table.column(ev.predictors[p] + "_ade");
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    if (!sorted.empty()) x_cut = std::max(x_cut, sorted_quantile(sorted, 0.99));
    LineSeries s;
    s.name = predictor_label(ev, p);
    s.color = predictor_color(ev, p);
    s.points = cdf_points(std::move(v), config.cdf_max_points);
    c.series.push_back(std::move(s));
  }
  if (!(x_cut > 0)) x_cut = 1.0;
  c.x_min = 0.0;
  c.x_max = x_cut;
  c.y_min = 0.0;
  c.y_max = 1.0;
  char cap[240];
  std::snprintf(cap, sizeof cap,
                "Empirical CDF of the per-sample ADE over all %zu samples; higher is better. The x "
                "axis ends at the largest 99th percentile (%.2f m).",
                ev.table.rows(), x_cut);
  c.subtitle = "x axis cut at the 99th percentile";
  return {"figures/ade_cdf.svg", "ADE distribution", cap, render_line_chart(c)};
}

std::vector<Point2> from_now(const Point2& now, const Trajectory& t) {
  std::vector<Point2> pts = {now};
  for (Eigen::Index i = 0; i < t.rows(); ++i) pts.emplace_back(t(i, 0), t(i, 1));
  return pts;
}

std::vector<Point2> from_now(const Point2& now, const std::vector<Point2>& t) {
  std::vector<Point2> pts = {now};
  pts.insert(pts.end(), t.begin(), t.end());
  return pts;
}

std::string short_m(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f m", v);
  return buf;
}

Figure example_figure(const Evaluation& ev, const ReportInputs& in, std::size_t i,
                      std::size_t rank, std::size_t picks, std::size_t in_regime) {
  const EvalSample& s = in.samples->records[i];
  const Point2 now = s.history.back();
  const std::string regime(regime_name(ev.table.regimes[i]));
  LineChart c;
  c.equal_aspect = true;
  c.x_label = "x (m)";
  c.y_label = "y (m)";
  char title[160];
  std::snprintf(title, sizeof title, "Regime %s: example %zu of %zu", regime.c_str(), rank + 1, picks);
  c.title = title;
  std::string sub = "sample " + s.id + " (" + std::to_string(in_regime) + " in regime)";
  if (ev.kind == EvaluationKind::kFusion) {
    const PredictionSet& base = *in.baseline;
    const FusedSet& fused = *in.fused;
    // Records are looked up by id again: figures are few, a scan is cheap enough.
    const auto find = [&](const auto& records) -> const auto& {
      for (const auto& r : records) {
        if (r.id == s.id) return r;
      }
      return records.front();
    };
    const Prediction& p = find(base.records);
    const FusedRecord& f = find(fused.records);
    const CandidateGenerator gen(*in.predictor);
    const CandidateSet set = gen.generate(s.history);
    for (int m = 0; m < kNumModes; ++m) {
      LineSeries cs;
      cs.name = "candidate " + std::string(kModeNames[m]);
      cs.legend_group = "EKF candidates C_1..C_5";
      cs.color = "#7f7f7f";
      cs.width = 1.5;
      cs.dash = "5 3";
      cs.opacity = 0.6;
      cs.points = from_now(now, set.candidates[m]);
      c.series.push_back(std::move(cs));
    }
    c.series.push_back({"history", kBlue, s.history, 2.0, "", 1.0, true, ""});
    c.series.push_back({"baseline (C_0)", kRed, from_now(now, p.most_probable()), 2.0, "", 1.0, true, ""});
    c.series.push_back({"fused", kGreen, from_now(now, f.fused), 2.0, "", 1.0, true, ""});
    sub += ", ADE baseline " + short_m(ev.table.column("baseline_ade")[i]) + ", fused " +
           short_m(ev.table.column("fused_ade")[i]);
  } else {
    c.series.push_back({"history", kBlue, s.history, 2.0, "", 1.0, true, ""});
    for (std::size_t q = 0; q < in.sets->size(); ++q) {
      const PredictionSet& set = (*in.sets)[q];
      for (const auto& r : set.records) {
        if (r.id != s.id) continue;
        c.series.push_back({set.name + " (most probable)", predictor_color(ev, q),
                            from_now(now, r.most_probable()), 2.0, "", 1.0, true, ""});
        break;
      }
    }
    sub += ", ADE";
    for (const auto& n : ev.predictors) sub += " " + n + " " + short_m(ev.table.column(n + "_ade")[i]);
  }
  c.series.push_back({"truth", "#000000", from_now(now, s.future), 2.0, "", 1.0, true, ""});
  c.subtitle = sub;
  return {"figures/example_" + regime + "_" + std::to_string(rank + 1) + ".svg", title,
          "History (blue), truth (black) and predictions from \"now\" (the last history point), "
          "equal axis scales in metres. " + sub + ".",
          render_line_chart(c)};
}

}  // namespace

std::vector<std::vector<std::size_t>> pick_examples(const Evaluation& ev, int per_regime) {
  const ScoreTable& t = ev.table;
  // Ranking key, ascending: fusion improvement baseline - fused ADE; predictions
  // first minus last predictor's ADE, or the single predictor's ADE.
  std::vector<double> key(t.rows());
  if (ev.kind == EvaluationKind::kFusion) {
    const auto &b = t.column("baseline_ade"), &f = t.column("fused_ade");
    for (std::size_t i = 0; i < t.rows(); ++i) key[i] = b[i] - f[i];
  } else {
    const auto& first = t.column(ev.predictors.front() + "_ade");
    const auto& last = t.column(ev.predictors.back() + "_ade");
    for (std::size_t i = 0; i < t.rows(); ++i) key[i] = ev.predictors.size() > 1 ? first[i] - last[i] : first[i];
  }
  std::vector<std::vector<std::size_t>> picks(kNumRegimes);
  for (int r = 0; r < kNumRegimes; ++r) {
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < t.rows(); ++i) {
      if (static_cast<int>(t.regimes[i]) == r) members.push_back(i);
    }
    std::stable_sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
    const std::size_t n = members.size();
    for (int j = 0; j < per_regime && n > 0; ++j) {
      const auto pos = static_cast<std::size_t>((static_cast<double>(j) + 0.5) / per_regime * static_cast<double>(n));
      const std::size_t idx = members[std::min(pos, n - 1)];
      if (picks[r].empty() || picks[r].back() != idx) picks[r].push_back(idx);
    }
  }
  return picks;
}

std::vector<Figure> build_figures(const Evaluation& ev, const ReportInputs& in,
                                  const EvalConfig& config) {
  std::vector<Figure> figs;
  if (ev.kind == EvaluationKind::kFusion) figs.push_back(mode_probability_bars(ev));
  figs.push_back(regime_bars(ev, "ade"));
  figs.push_back(regime_bars(ev, "fde"));
  figs.push_back(ade_cdf(ev, config));
  if (auto lead = warning_lead_time_figure(ev)) figs.push_back(std::move(*lead));
  if (in.samples == nullptr) return figs;
  const auto picks = pick_examples(ev, config.examples_per_regime);
  for (int r = 0; r < kNumRegimes; ++r) {
    const std::size_t in_regime = ev.groups[1 + static_cast<std::size_t>(r)].count;
    for (std::size_t j = 0; j < picks[r].size(); ++j) {
      figs.push_back(example_figure(ev, in, picks[r][j], j, picks[r].size(), in_regime));
    }
  }
  return figs;
}

}  // namespace trajfuse
