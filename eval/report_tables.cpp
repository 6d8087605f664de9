// The report's tables as text cells (paper Tables 1, 3, 4 and Figure 4's
// numbers, per regime, multimodal metrics), rendered to Markdown and plain text.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "eval/report.hpp"
#include "predictor/mode_candidates.hpp"

namespace trajfuse {

std::string fmt_m(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

std::string fmt_pct(double fraction) {
  if (!std::isfinite(fraction)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f %%", 100.0 * fraction);
  return buf;
}

namespace {

std::string fmt_interval(const std::optional<Interval>& iv) {
  if (!iv) return "n/a";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.2f %% [%.2f, %.2f]", 100.0 * iv->estimate, 100.0 * iv->low,
                100.0 * iv->high);
  return buf;
}

std::string group_label(const GroupSummary& g) {
  return (g.name == "all" ? std::string("all samples") : "regime " + g.name) + ", n = " +
         std::to_string(g.count);
}

const std::array<const char*, kNumFusionCandidates> kCandidateLabels = {
    "C_0 baseline", "C_1 CV", "C_2 Accel", "C_3 Decel", "C_4 Left", "C_5 Right"};

std::vector<TextTable> fusion_tables(const Evaluation& ev, const GroupSummary& g) {
  const ScoreTable& t = ev.table;
  auto m = [&](const std::string& col) { return g.mean(t, col); };
  std::vector<TextTable> out;
  const std::string where = " (" + group_label(g) + ")";

  TextTable t1;
  t1.title = "Table 1: baseline vs fused" + where;
  t1.header = {"Model", "ADE (m)", "FDE (m)"};
  t1.rows.push_back({"Baseline (C_0)", fmt_m(m("baseline_ade")), fmt_m(m("baseline_fde"))});
  t1.rows.push_back({"Fused", fmt_m(m("fused_ade")), fmt_m(m("fused_fde"))});
  const Comparison& cmp = g.comparisons.at(0);
  t1.rows.push_back({"Relative improvement [95 % CI]", fmt_interval(cmp.ade), fmt_interval(cmp.fde)});
  t1.note = "Relative improvement = 1 - mean(fused) / mean(baseline); interval: percentile bootstrap over samples.";
  out.push_back(std::move(t1));

  TextTable t3;
  t3.title = "Table 3: oracles and the non-learned weighted mean" + where;
  t3.header = {"Method", "ADE (m)", "FDE (m)"};
  t3.rows.push_back({"EKF-mode oracle (best of C_1..C_5)", fmt_m(m("oracle_ekf_ade")), fmt_m(m("oracle_ekf_fde"))});
  t3.rows.push_back({"Baseline + EKF-mode oracle (best of C_0..C_5)", fmt_m(m("oracle_all_ade")), fmt_m(m("oracle_all_fde"))});
  t3.rows.push_back({"Weighted mean C_bar = sum pi_k C_k (non-learned)", fmt_m(m("cbar_ade")), fmt_m(m("cbar_fde"))});
  t3.rows.push_back({"Learned fusion", fmt_m(m("fused_ade")), fmt_m(m("fused_fde"))});
  t3.note = "Oracles pick the candidate with the lowest ADE per sample (ties: lowest k) and report its FDE.";
  out.push_back(std::move(t3));

  TextTable t4;
  t4.title = "Table 4: per candidate" + where;
  t4.header = {"Candidate", "Oracle selection", "Mean fusion weight", "ADE (m)", "FDE (m)"};
  for (int k = 0; k < kNumFusionCandidates; ++k) {
    const std::string name(kCandidateNames[k]);
    t4.rows.push_back({kCandidateLabels[k], fmt_pct(m("kstar_" + name)), fmt_pct(m("w_" + name)),
                       fmt_m(m(name + "_ade")), fmt_m(m(name + "_fde"))});
  }
  t4.note = "Some EKF candidate beats the baseline on ADE in " + fmt_pct(m("ekf_beats_baseline")) +
            " of samples; the fused output beats it in " + fmt_pct(m("fused_beats_baseline")) + ".";
  out.push_back(std::move(t4));

  TextTable mp;
  mp.title = "Figure 4: mean EKF mode probabilities" + where;
  mp.header = {"Group", "Mean probability", "Modes"};
  mp.rows.push_back({"CV", fmt_m(m("pi_cv")), "cv " + fmt_m(m("pi_cv"))});
  mp.rows.push_back({"Longitudinal", fmt_m(m("pi_accel") + m("pi_decel")),
                     "accel " + fmt_m(m("pi_accel")) + ", decel " + fmt_m(m("pi_decel"))});
  mp.rows.push_back({"Turning", fmt_m(m("pi_left") + m("pi_right")),
                     "left " + fmt_m(m("pi_left")) + ", right " + fmt_m(m("pi_right"))});
  out.push_back(std::move(mp));

  TextTable mm;
  mm.title = "Multimodal metrics (nuScenes definitions)" + where;
  mm.header = {"Predictor", "Modes"};
  for (int k : ev.top_k) {
    const std::string ks = std::to_string(k);
    mm.header.push_back("minADE_" + ks + " (m)");
    mm.header.push_back("minFDE_" + ks + " (m)");
    mm.header.push_back("MR_" + ks);
  }
  std::vector<std::string> base = {"Baseline", std::to_string(ev.max_modes.at(0))};
  std::vector<std::string> fused = {"Fused", std::to_string(ev.max_modes.at(1))};
  for (int k : ev.top_k) {
    const std::string ks = std::to_string(k);
    base.push_back(fmt_m(m("baseline_minade_" + ks)));
    base.push_back(fmt_m(m("baseline_minfde_" + ks)));
    base.push_back(fmt_pct(m("baseline_miss_" + ks)));
    // K-mode fusion has per-k columns; one fused mode is its own minimum for every k.
    const bool kmode = ev.fused_modes;
    fused.push_back(fmt_m(m(kmode ? "fused_minade_" + ks : "fused_ade")));
    fused.push_back(fmt_m(m(kmode ? "fused_minfde_" + ks : "fused_fde")));
    fused.push_back(fmt_pct(m(kmode ? "fused_miss_" + ks : "fused_miss")));
  }
  mm.rows = {base, fused};
  if (ev.fused_modes) {
    std::vector<std::string> rel = {"Fused vs baseline [95 % CI]", ""};
    for (std::size_t c = 1; c < g.comparisons.size(); ++c) {
      rel.push_back(fmt_interval(g.comparisons[c].ade));
      rel.push_back(fmt_interval(g.comparisons[c].fde));
      rel.push_back("");
    }
    mm.rows.push_back(rel);
  }
  char note[400];
  std::snprintf(note, sizeof note,
                "min over the k most probable modes; MR_k: share of samples whose k most probable "
                "modes all have a max pointwise error > %g m. %s",
                ev.miss_threshold,
                ev.fused_modes ? "Fused: every baseline mode fused with the EKF candidates, the baseline's "
                                 "probabilities (fuse --all-modes)."
                               : "The fused output is one mode.");
  mm.note = note;
  out.push_back(std::move(mm));
  return out;
}

std::vector<TextTable> prediction_tables(const Evaluation& ev, const GroupSummary& g) {
  const ScoreTable& t = ev.table;
  auto m = [&](const std::string& col) { return g.mean(t, col); };
  std::vector<TextTable> out;
  const std::string where = " (" + group_label(g) + ")";
  TextTable side;
  side.title = "Predictors side by side" + where;
  side.header = {"Predictor", "Modes", "ADE (m)", "FDE (m)"};
  for (int k : ev.top_k) {
    const std::string ks = std::to_string(k);
    side.header.push_back("minADE_" + ks + " (m)");
    side.header.push_back("minFDE_" + ks + " (m)");
    side.header.push_back("MR_" + ks);
  }
  for (std::size_t p = 0; p < ev.predictors.size(); ++p) {
    const std::string& n = ev.predictors[p];
    std::vector<std::string> row = {n, std::to_string(ev.max_modes.at(p)), fmt_m(m(n + "_ade")),
                                    fmt_m(m(n + "_fde"))};
    for (int k : ev.top_k) {
      const std::string ks = std::to_string(k);
      row.push_back(fmt_m(m(n + "_minade_" + ks)));
      row.push_back(fmt_m(m(n + "_minfde_" + ks)));
      row.push_back(fmt_pct(m(n + "_miss_" + ks)));
    }
    side.rows.push_back(std::move(row));
  }
  char note[200];
  std::snprintf(note, sizeof note,
                "ADE/FDE of the most probable mode; minADE_k/minFDE_k over the k most probable "
                "modes; MR_k: all k modes miss by more than %g m somewhere.",
                ev.miss_threshold);
  side.note = note;
  out.push_back(std::move(side));
  if (!g.comparisons.empty()) {
    TextTable imp;
    imp.title = "Relative improvement over " + g.comparisons[0].reference + where;
    imp.header = {"Predictor", "ADE [95 % CI]", "FDE [95 % CI]"};
    for (const auto& c : g.comparisons) imp.rows.push_back({c.candidate, fmt_interval(c.ade), fmt_interval(c.fde)});
    imp.note = "1 - mean(predictor) / mean(reference), most probable mode; percentile bootstrap over samples.";
    out.push_back(std::move(imp));
  }
  return out;
}

}  // namespace

std::vector<TextTable> report_tables(const Evaluation& ev, std::size_t group) {
  const GroupSummary& g = ev.groups.at(group);
  return ev.kind == EvaluationKind::kFusion ? fusion_tables(ev, g) : prediction_tables(ev, g);
}

std::vector<TextTable> regime_tables(const Evaluation& ev) {
  const ScoreTable& t = ev.table;
  std::vector<TextTable> out;
  if (ev.kind == EvaluationKind::kFusion) {
    TextTable r;
    r.title = "Per regime: baseline vs fused";
    r.header = {"Regime", "n", "Baseline ADE (m)", "Fused ADE (m)", "ADE improvement [95 % CI]",
                "Baseline FDE (m)", "Fused FDE (m)", "EKF oracle ADE (m)", "Fused beats baseline"};
    for (const auto& g : ev.groups) {
      r.rows.push_back({g.name, std::to_string(g.count), fmt_m(g.mean(t, "baseline_ade")),
                        fmt_m(g.mean(t, "fused_ade")), fmt_interval(g.comparisons.at(0).ade),
                        fmt_m(g.mean(t, "baseline_fde")), fmt_m(g.mean(t, "fused_fde")),
                        fmt_m(g.mean(t, "oracle_ekf_ade")), fmt_pct(g.mean(t, "fused_beats_baseline"))});
    }
    r.note = "Regimes are labelled from the truth (method.md section 9).";
    out.push_back(std::move(r));
    return out;
  }
  for (const char* metric : {"ade", "fde"}) {
    TextTable r;
    r.title = std::string("Per regime: ") + (metric[0] == 'a' ? "ADE" : "FDE") + " (m) of the most probable mode";
    r.header = {"Regime", "n"};
    for (const auto& n : ev.predictors) r.header.push_back(n);
    for (const auto& g : ev.groups) {
      std::vector<std::string> row = {g.name, std::to_string(g.count)};
      for (const auto& n : ev.predictors) row.push_back(fmt_m(g.mean(t, n + "_" + metric)));
      r.rows.push_back(std::move(row));
    }
    r.note = "Regimes are labelled from the truth (method.md section 9).";
    out.push_back(std::move(r));
  }
  return out;
}

std::string render_markdown_table(const TextTable& t) {
  std::string s = "**" + t.title + "**\n\n|";
  for (const auto& h : t.header) s += " " + h + " |";
  s += "\n|";
  for (std::size_t i = 0; i < t.header.size(); ++i) s += i == 0 ? "---|" : "---:|";
  s += "\n";
  for (const auto& row : t.rows) {
    s += "|";
    for (const auto& c : row) s += " " + c + " |";
    s += "\n";
  }
  if (!t.note.empty()) s += "\n" + t.note + "\n";
  return s + "\n";
}

std::string render_text_table(const TextTable& t) {
  std::vector<std::size_t> w(t.header.size(), 0);
  for (std::size_t c = 0; c < t.header.size(); ++c) w[c] = t.header[c].size();
  for (const auto& row : t.rows) {
    for (std::size_t c = 0; c < row.size() && c < w.size(); ++c) w[c] = std::max(w[c], row[c].size());
  }
  auto line = [&](const std::vector<std::string>& cells) {
    std::string s = " ";
    for (std::size_t c = 0; c < cells.size() && c < w.size(); ++c) {
      const std::string pad(w[c] - cells[c].size(), ' ');
      s += " " + (c == 0 ? cells[c] + pad : pad + cells[c]) + " ";
    }
    return s + "\n";
  };
  std::string s = t.title + "\n" + line(t.header);
  for (const auto& row : t.rows) s += line(row);
  return s;
}

}  // namespace trajfuse
