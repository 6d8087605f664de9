// metrics.json and per_sample.csv (docs/evaluation.md, "Outputs").
#include <charconv>
#include <cmath>

#include "formats/csv_field.hpp"
#include "common/hash.hpp"
#include "eval/report.hpp"
#include "predictor/json_io.hpp"
#include "predictor/mode_candidates.hpp"
#include "predictor/version.hpp"

namespace trajfuse {

namespace {

using ojson = nlohmann::ordered_json;

// NaN (an empty group) becomes null: JSON has no NaN.
ojson number_or_null(double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); }

ojson interval_json(const std::optional<Interval>& iv) {
  if (!iv) return nullptr;
  return ojson{{"estimate", iv->estimate}, {"ci_low", iv->low}, {"ci_high", iv->high}};
}

ojson ade_fde(const GroupSummary& g, const ScoreTable& t, const std::string& prefix) {
  return ojson{{"ade", number_or_null(g.mean(t, prefix + "_ade"))},
               {"fde", number_or_null(g.mean(t, prefix + "_fde"))}};
}

ojson top_k_json(const Evaluation& ev, const GroupSummary& g, const std::string& prefix) {
  ojson a = ojson::array();
  for (int k : ev.top_k) {
    const std::string ks = std::to_string(k);
    a.push_back({{"k", k},
                 {"min_ade", number_or_null(g.mean(ev.table, prefix + "_minade_" + ks))},
                 {"min_fde", number_or_null(g.mean(ev.table, prefix + "_minfde_" + ks))},
                 {"miss_rate", number_or_null(g.mean(ev.table, prefix + "_miss_" + ks))}});
  }
  return a;
}

ojson comparison_json(const Comparison& c) {
  return ojson{{"candidate", c.candidate}, {"reference", c.reference},
               {"ade", interval_json(c.ade)}, {"fde", interval_json(c.fde)}};
}

ojson fusion_group(const Evaluation& ev, const GroupSummary& g) {
  const ScoreTable& t = ev.table;
  auto m = [&](const std::string& col) { return g.mean(t, col); };
  ojson j;
  j["table1"] = {{"baseline", ade_fde(g, t, "baseline")},
                 {"fused", ade_fde(g, t, "fused")},
                 {"relative_improvement", comparison_json(g.comparisons.at(0))}};
  j["table3"] = {{"oracle_ekf", ade_fde(g, t, "oracle_ekf")},
                 {"oracle_all", ade_fde(g, t, "oracle_all")},
                 {"weighted_mean_candidate", ade_fde(g, t, "cbar")},
                 {"fused", ade_fde(g, t, "fused")}};
  ojson t4 = ojson::array();
  for (int k = 0; k < kNumFusionCandidates; ++k) {
    const std::string n(kCandidateNames[k]);
    t4.push_back({{"candidate", n},
                  {"oracle_share", number_or_null(m("kstar_" + n))},
                  {"mean_weight", number_or_null(m("w_" + n))},
                  {"ade", number_or_null(m(n + "_ade"))},
                  {"fde", number_or_null(m(n + "_fde"))}});
  }
  j["table4"] = std::move(t4);
  j["beats_baseline"] = {{"some_ekf_candidate", number_or_null(m("ekf_beats_baseline"))},
                         {"fused", number_or_null(m("fused_beats_baseline"))}};
  ojson pi;
  for (auto name : kModeNames) pi[std::string(name)] = number_or_null(m("pi_" + std::string(name)));
  j["mode_probabilities"] = std::move(pi);
  j["mode_probability_groups"] = {{"cv", number_or_null(m("pi_cv"))},
                                  {"longitudinal", number_or_null(m("pi_accel") + m("pi_decel"))},
                                  {"turning", number_or_null(m("pi_left") + m("pi_right"))}};
  ojson fused_topk = ojson::array();
  if (ev.fused_modes) {
    fused_topk = top_k_json(ev, g, "fused");  // K-mode fusion: the fused modes' own metrics
  } else {
    // One fused mode: its minADE_k is its ADE, its miss flag the same for every k.
    for (int k : ev.top_k) {
      fused_topk.push_back({{"k", k},
                            {"min_ade", number_or_null(m("fused_ade"))},
                            {"min_fde", number_or_null(m("fused_fde"))},
                            {"miss_rate", number_or_null(m("fused_miss"))}});
    }
  }
  j["multimodal"] = {{"baseline", {{"modes", ev.max_modes.at(0)}, {"top_k", top_k_json(ev, g, "baseline")}}},
                     {"fused", {{"modes", ev.max_modes.at(1)}, {"top_k", std::move(fused_topk)}}}};
  if (ev.fused_modes) {
    // 1 - fused minADE_k / baseline minADE_k (and FDE), bootstrap intervals.
    ojson rel = ojson::array();
    for (std::size_t c = 1; c < g.comparisons.size(); ++c) {
      ojson e = comparison_json(g.comparisons[c]);
      e["k"] = ev.top_k.at(c - 1);
      rel.push_back(std::move(e));
    }
    j["multimodal"]["relative_improvement"] = std::move(rel);
  }
  return j;
}

ojson predictions_group(const Evaluation& ev, const GroupSummary& g) {
  ojson j;
  ojson preds = ojson::array();
  for (std::size_t p = 0; p < ev.predictors.size(); ++p) {
    const std::string& n = ev.predictors[p];
    ojson e = ade_fde(g, ev.table, n);
    ojson out{{"name", n}, {"modes", ev.max_modes.at(p)}, {"ade", e["ade"]}, {"fde", e["fde"]},
              {"top_k", top_k_json(ev, g, n)}};
    preds.push_back(std::move(out));
  }
  j["predictors"] = std::move(preds);
  ojson cmp = ojson::array();
  for (const auto& c : g.comparisons) cmp.push_back(comparison_json(c));
  j["comparisons"] = std::move(cmp);
  return j;
}

void append_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}


}  // namespace

nlohmann::ordered_json metrics_json(const Evaluation& ev, const EvalConfig& config,
                                    const nlohmann::ordered_json& resolved_config) {
  ojson j;
  j["format"] = "trajfuse.metrics/1";
  j["kind"] = ev.kind == EvaluationKind::kFusion ? "fusion" : "predictions";
  j["provenance"] = {{"trajfuse_version", kVersion}, {"git_commit", kGitCommit}, {"build_type", kBuildType}};
  j["config_sha256"] = sha256_hex(dump_json(resolved_config));
  j["config"] = resolved_config;
  j["seeds"] = {{"bootstrap", config.bootstrap_seed}};
  ojson inputs = ojson::array();
  for (const auto& f : ev.inputs) {
    inputs.push_back({{"role", f.role}, {"path", f.path}, {"sha256", f.sha256}, {"records", f.lines.size()}});
  }
  j["inputs"] = std::move(inputs);
  j["samples"] = ev.table.rows();
  ojson sources = ojson::array();
  for (const auto& d : ev.sources) sources.push_back({{"source", d.name}, {"samples", d.samples}, {"scenes", d.scenes}});
  j["sources"] = std::move(sources);
  j["predictors"] = ev.predictors;
  j["top_k"] = ev.top_k;
  j["miss_threshold"] = ev.miss_threshold;
  ojson groups;
  for (const auto& g : ev.groups) {
    ojson gj;
    gj["count"] = g.count;
    ojson body = ev.kind == EvaluationKind::kFusion ? fusion_group(ev, g) : predictions_group(ev, g);
    for (auto it = body.begin(); it != body.end(); ++it) gj[it.key()] = it.value();
    ojson cols;
    for (std::size_t c = 0; c < ev.table.columns.size(); ++c) cols[ev.table.columns[c]] = number_or_null(g.means[c]);
    gj["column_means"] = std::move(cols);
    groups[g.name] = std::move(gj);
  }
  j["groups"] = std::move(groups);
  // Collision warnings (docs/evaluation.md): null when no sample has an ego future.
  j["warnings"] = ev.warnings.any() ? warning_evaluation_to_json(ev.warnings) : ojson(nullptr);
  return j;
}

std::string per_sample_csv(const Evaluation& ev) {
  const ScoreTable& t = ev.table;
  std::string out = "id,regime";
  for (const auto& c : t.columns) out += "," + c;
  out += "\n";
  out.reserve(t.rows() * (t.columns.size() * 12 + 32));
  for (std::size_t i = 0; i < t.rows(); ++i) {
    append_csv_field(out, t.ids[i]);
    out.push_back(',');
    out += regime_name(t.regimes[i]);
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      out.push_back(',');
      append_number(out, t.values[c][i]);
    }
    out.push_back('\n');
  }
  return out;
}

}  // namespace trajfuse
