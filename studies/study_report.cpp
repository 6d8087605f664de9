#include "studies/study_report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "formats/regime.hpp"
#include "eval/html_page.hpp"
#include "eval/svg.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/version.hpp"
#include "studies/sweep_runner.hpp"
#include "studies/ablation_report.hpp"
#include "studies/transfer_report.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace {

// The report as blocks rendered twice (Markdown and self-contained HTML), so
// the two files cannot say different things.
struct Block {
  enum class Kind { kHeading, kParagraph, kTable, kFigure, kCode, kMarkdown } kind;
  std::string text;                             // heading, paragraph, caption, code, markdown
  std::vector<std::string> header;              // table
  std::vector<std::vector<std::string>> rows;   // table
  std::string link;                             // figure: path relative to the report
};

Block make_block(Block::Kind kind, std::string text, std::string link = "") {
  Block b{kind, std::move(text), {}, {}, std::move(link)};
  return b;
}
Block make_table(std::vector<std::string> header) {
  Block b = make_block(Block::Kind::kTable, "");
  b.header = std::move(header);
  return b;
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

std::string percent(double v) { return std::isfinite(v) ? fixed(100.0 * v, 1) + " %" : "n/a"; }

// A step's JSON output, or nothing when the step did not write it.
std::optional<ojson> read_optional_json(const fs::path& p) {
  if (!fs::exists(p)) return std::nullopt;
  try {
    return ojson::parse(read_text_file(p.string()));
  } catch (const std::exception& e) {
    throw RuntimeFailure(p.string() + ": not valid JSON: " + e.what());
  }
}

double number_at(const ojson& j, std::initializer_list<const char*> path) {
  const ojson* cur = &j;
  for (const char* key : path) {
    if (!cur->is_object() || !cur->contains(key)) return NAN;
    cur = &(*cur)[key];
  }
  return cur->is_number() ? cur->get<double>() : NAN;
}

// ADE/FDE of a named predictor in a `--predictions` evaluation group.
double predictor_metric(const ojson& group, const std::string& name, const char* metric) {
  if (!group.contains("predictors")) return NAN;
  for (const auto& p : group["predictors"]) {
    if (p.value("name", std::string()) == name && p.contains(metric) && p[metric].is_number()) {
      return p[metric].get<double>();
    }
  }
  return NAN;
}

std::vector<std::string> group_names() {
  std::vector<std::string> g = {"all"};
  for (auto r : kRegimeNames) g.emplace_back(r);
  return g;
}

// Markdown of a section written in `subdir`, included in the run's report:
// headings pushed one level down, its relative figure links made relative to the report.
std::string include_section(const std::string& md, const std::string& subdir) {
  std::istringstream in(md);
  std::string line, out;
  while (std::getline(in, line)) {
    for (std::size_t at = line.find("](figures/"); at != std::string::npos; at = line.find("](figures/", at + 2)) {
      line.insert(at + 2, subdir + "/");
    }
    out += (line.rfind('#', 0) == 0 ? "#" + line : line) + "\n";
  }
  return out;
}

std::string render_markdown(const std::vector<Block>& blocks) {
  std::string s;
  for (const auto& b : blocks) {
    switch (b.kind) {
      case Block::Kind::kHeading: s += b.text + "\n\n"; break;
      case Block::Kind::kParagraph: s += b.text + "\n\n"; break;
      case Block::Kind::kCode: s += "```\n" + b.text + "```\n\n"; break;
      case Block::Kind::kMarkdown: s += b.text + "\n"; break;
      case Block::Kind::kFigure: s += "- [" + b.text + "](" + b.link + ")\n"; break;
      case Block::Kind::kTable: {
        std::string sep;
        for (std::size_t i = 0; i < b.header.size(); ++i) {
          s += "| " + b.header[i] + " ";
          sep += i == 0 ? "|---" : "|---:";
        }
        s += "|\n" + sep + "|\n";
        for (const auto& row : b.rows) {
          for (const auto& cell : row) s += "| " + cell + " ";
          s += "|\n";
        }
        s += "\n";
        break;
      }
    }
  }
  return s;
}

std::string render_html(const std::vector<Block>& blocks) {
  // Its own style: blocks of Markdown as text, figures as linked images.
  const char* css =
      "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em}\n"
      "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:.25em .6em;"
      "text-align:right}td:first-child,th:first-child{text-align:left}\npre{background:#f6f6f6;padding:.6em;"
      "overflow-x:auto}\nfigure{display:inline-block;margin:.5em}img{max-width:520px}\n";
  std::string s;
  for (const auto& b : blocks) {
    switch (b.kind) {
      case Block::Kind::kHeading: {
        const auto level = std::to_string(std::count(b.text.begin(), b.text.begin() + b.text.find(' '), '#'));
        s += "<h" + level + ">" + xml_escape(b.text.substr(b.text.find(' ') + 1)) + "</h" + level + ">\n";
        break;
      }
      case Block::Kind::kParagraph: s += "<p>" + xml_escape(b.text) + "</p>\n"; break;
      case Block::Kind::kCode: s += "<pre>" + xml_escape(b.text) + "</pre>\n"; break;
      case Block::Kind::kMarkdown: s += "<pre>" + xml_escape(b.text) + "</pre>\n"; break;
      case Block::Kind::kFigure:
        s += "<figure><a href=\"" + xml_escape(b.link) + "\"><img src=\"" + xml_escape(b.link) + "\" alt=\"" +
             xml_escape(b.text) + "\"></a><figcaption>" + xml_escape(b.text) + "</figcaption></figure>\n";
        break;
      case Block::Kind::kTable: {
        s += "<table>\n<tr>";
        for (const auto& h : b.header) s += "<th>" + xml_escape(h) + "</th>";
        s += "</tr>\n";
        for (const auto& row : b.rows) {
          s += "<tr>";
          for (const auto& cell : row) s += "<td>" + xml_escape(cell) + "</td>";
          s += "</tr>\n";
        }
        s += "</table>\n";
        break;
      }
    }
  }
  return html_page("trajfuse run", css, s);
}

// Samples of one split per regime, from the simulations' manifests.
ojson split_counts(const SweepConfig& sims, const std::string& sim_out, const StudyConfig& c,
                   const std::vector<std::int64_t>& seeds) {
  ojson counts = ojson::object();
  counts["samples"] = 0;
  ojson regimes = ojson::object();
  for (auto r : kRegimeNames) regimes[std::string(r)] = 0;
  const auto jobs = expand_grid(sims);
  for (const auto& family : c.families) {
    for (auto seed : seeds) {
      for (const auto& job : jobs) {
        if (job.scenario != family || job.seed != seed) continue;
        const auto m = read_json_file((fs::path(job_dir(sim_out, job)) / "manifest.json").string());
        counts["samples"] = counts["samples"].get<std::int64_t>() + m["counts"]["samples"].get<std::int64_t>();
        for (auto r : kRegimeNames) {
          const std::string n(r);
          regimes[n] = regimes[n].get<std::int64_t>() + m["counts"]["regimes"]["counts"][n].get<std::int64_t>();
        }
      }
    }
  }
  counts["regimes"] = regimes;
  return counts;
}

std::vector<std::string> figures_under(const fs::path& root, const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".svg") {
      out.push_back(fs::relative(e.path(), root).generic_string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string join_seeds(const std::vector<std::int64_t>& s) {
  std::string out;
  for (auto v : s) out += (out.empty() ? "" : ", ") + std::to_string(v);
  return out;
}

}  // namespace

std::map<std::string, double> read_study_metrics(const std::string& out_dir) {
  const fs::path out(out_dir);
  std::map<std::string, double> m;
  auto put = [&](const std::string& key, double v) {
    if (std::isfinite(v)) m[key] = v;
  };
  const auto fused = read_optional_json(out / "evaluation" / "fused" / "metrics.json");
  const auto base = read_optional_json(out / "evaluation" / "baselines" / "metrics.json");
  for (const auto& g : group_names()) {
    if (fused && (*fused)["groups"].contains(g)) {
      const auto& t1 = (*fused)["groups"][g]["table1"];
      put("ade." + g + ".baseline", number_at(t1, {"baseline", "ade"}));
      put("ade." + g + ".fused", number_at(t1, {"fused", "ade"}));
      put("fde." + g + ".baseline", number_at(t1, {"baseline", "fde"}));
      put("fde." + g + ".fused", number_at(t1, {"fused", "fde"}));
    }
    if (base && (*base)["groups"].contains(g)) {
      put("ade." + g + ".cv", predictor_metric((*base)["groups"][g], "cv", "ade"));
      put("fde." + g + ".cv", predictor_metric((*base)["groups"][g], "cv", "fde"));
    }
  }
  if (fused) {
    put("improvement.ade.all", number_at((*fused)["groups"]["all"]["table1"], {"relative_improvement", "ade", "estimate"}));
  }
  // Open-loop warnings (samples with an ego future): the fused evaluation
  // scores cv, ekf_mean, baseline, fused and the oracle side by side.
  if (fused && fused->contains("warnings") && (*fused)["warnings"].is_object()) {
    for (const auto& [variant, w] : (*fused)["warnings"]["variants"].items()) {
      for (const char* k : {"f1", "precision", "recall", "false_warnings_per_hour", "event_recall"}) {
        put("warnings." + variant + "." + k, number_at(w, {k}));
      }
    }
  }
  // Closed loop: per scenario and variant, over the paired seeds.
  if (const auto cl = read_optional_json(out / "closed_loop" / "closed_loop.json"); cl && cl->contains("results")) {
    for (const auto& r : (*cl)["results"]) {
      const std::string prefix =
          "closed_loop." + r.value("scenario", std::string("?")) + "." + r.value("variant", std::string("?")) + ".";
      for (const char* k : {"collisions", "collisions_per_100km", "hard_brakes", "hard_brakes_per_100km",
                            "progress_m", "min_ttc", "max_drac"}) {
        put(prefix + k, number_at(r, {k}));
      }
      put(prefix + "warning_f1", number_at(r, {"warnings", "f1"}));
    }
  }
  return m;
}

namespace {

// Paper Table 2: the fusion applied to several frozen predictors.
void add_transfer_section(const StudyConfig& c, const std::string& out_dir, StudyReport& r, std::vector<Block>& b) {
  if (!c.transfer.enabled) return;
  const fs::path out(out_dir);
  using K = Block::Kind;
  const std::vector<TransferRow> rows = read_transfer_rows(c, out_dir);
  for (const auto& [k, v] : transfer_metrics(rows)) r.metrics[k] = v;
  write_text_file_atomic((out / "transfer" / "transfer.json").string(), dump_json(transfer_json(c, rows)) + "\n");
  b.push_back(make_block(K::kHeading, "## Applicability across predictors (paper Table 2)"));
  b.push_back(make_block(K::kParagraph,
      "Each frozen predictor fused with the EKF candidates by fusion models trained with seeds " +
      join_seeds(c.transfer.seeds) + " like the run's fusion step (the training split, and the part of the "
      "held-out split that the fusion config's extended.heldout_fit trains on; the checkpoint chosen on the rest); "
      "reduction = 1 - fused / predictor on the evaluation seeds, mean +- sample std over the seeds. "
      "minADE_k rows fuse every mode of the predictor (K-mode fusion), or as the row's mode policy says "
      "(docs/fusion.md \"Mode policies\"). Per seed: transfer/transfer.json."));
  Block t = make_table({"predictor", "kind", "metric", "predictor ADE", "fused ADE", "ADE reduction",
                        "predictor FDE", "fused FDE", "FDE reduction", "seeds"});
  auto pm = [](const MeanStd& m) {
    return std::isfinite(m.mean) ? fixed(100.0 * m.mean, 2) + " +- " + fixed(100.0 * m.std, 2) + " %" : "n/a";
  };
  for (const auto& row : rows) {
    const MeanStd a = mean_std(row.ade_reduction);
    t.rows.push_back({row.name, row.predictor, row.metric, fixed(row.baseline_ade, 3),
                      fixed(mean_std(row.fused_ade).mean, 3), pm(a), fixed(row.baseline_fde, 3),
                      fixed(mean_std(row.fused_fde).mean, 3), pm(mean_std(row.fde_reduction)),
                      std::to_string(a.n) + " / " + std::to_string(c.transfer.seeds.size())});
  }
  b.push_back(t);
}

// Issue 16 item 6: every ablation variant x regime, on the evaluation seeds and the noisy families'.
void add_ablation_section(const StudyConfig& c, const std::string& out_dir, StudyReport& r, std::vector<Block>& b) {
  if (!c.ablation.enabled) return;
  const std::vector<AblationTable> tables = read_ablation_tables(c, out_dir);
  for (const auto& [k, v] : ablation_metrics(tables)) r.metrics[k] = v;
  write_text_file_atomic((fs::path(out_dir) / "ablation" / "ablation.json").string(),
                         dump_json(ablation_json(c, tables)) + "\n");
  using K = Block::Kind;
  b.push_back(make_block(K::kHeading, "## Ablation: fusion variants per regime"));
  b.push_back(make_block(K::kParagraph,
      "Each variant's fusion YAML trained like the run's fusion step (training and held-out splits, the frozen "
      "baseline; the checkpoint chosen on the held-out split, or on the part of it that the variant's "
      "extended.heldout_fit does not train on); cells: relative ADE improvement of the fused output over C_0, "
      "% [seeded bootstrap 95 % interval of the evaluation config], from each variant's `trajfuse evaluate`. "
      "Numbers: ablation/ablation.json."));
  for (const auto& t : tables) {
    std::string noisy;
    for (const auto& f : c.ablation.noisy_families) noisy += (noisy.empty() ? "" : ", ") + f;
    b.push_back(make_block(K::kParagraph, t.data == "clean"
        ? "Evaluation seeds " + join_seeds(c.seeds.eval) + " of the run's families:"
        : "Noisy families " + noisy + ", evaluation seeds " + join_seeds(c.seeds.eval) +
              " (models trained on the clean study, the same frozen baseline):"));
    Block tb = make_table({"variant"});
    const AblationCell* counts = t.cells.empty() ? nullptr : t.cells.front().data();
    for (std::size_t g = 0; g < t.groups.size(); ++g) {
      tb.header.push_back(t.groups[g] + (counts ? " (n " + std::to_string(counts[g].count) + ")" : ""));
    }
    for (std::size_t v = 0; v < t.variants.size(); ++v) {
      std::vector<std::string> row = {t.variants[v]};
      for (const auto& cell : t.cells[v]) row.push_back(ablation_cell_text(cell));
      tb.rows.push_back(row);
    }
    b.push_back(tb);
  }
}

}  // namespace

StudyReport write_study_report(const StudyConfig& c, const std::string& out_dir, const SweepConfig& sims,
                               const std::vector<std::string>& commands) {
  const fs::path out(out_dir);
  const std::string sim_out = (out / "sim").string();
  StudyReport r;
  r.samples = {{"train", split_counts(sims, sim_out, c, c.seeds.train)},
               {"heldout", split_counts(sims, sim_out, c, c.seeds.heldout)},
               {"eval", split_counts(sims, sim_out, c, c.seeds.eval)}};
  r.metrics = read_study_metrics(out_dir);
  auto metric = [&](const std::string& k) {
    const auto it = r.metrics.find(k);
    return it == r.metrics.end() ? NAN : it->second;
  };

  std::vector<Block> b;
  using K = Block::Kind;
  b.push_back(make_block(K::kHeading, "# trajfuse run"));
  std::string families;
  for (const auto& f : c.families) families += (families.empty() ? "" : ", ") + f;
  b.push_back(make_block(K::kParagraph,
               "Scenario families " + families + "; " + fixed(c.duration, 0) +
                   " s recorded per simulation. Seeds: training " + join_seeds(c.seeds.train) + ", held-out " +
                   join_seeds(c.seeds.heldout) + " (baseline epoch and fusion checkpoint chosen on these), "
                   "evaluation " + join_seeds(c.seeds.eval) + " (never used for a choice). Built by trajfuse " +
                   kVersion + " (" + kGitCommit + ", " + kBuildType + ")."));
  Block split = make_table({"split", "samples"});
  for (auto reg : kRegimeNames) split.header.emplace_back(reg);
  for (const char* s : {"train", "heldout", "eval"}) {
    std::vector<std::string> row = {s, std::to_string(r.samples[s]["samples"].get<std::int64_t>())};
    for (auto reg : kRegimeNames) row.push_back(std::to_string(r.samples[s]["regimes"][std::string(reg)].get<std::int64_t>()));
    split.rows.push_back(row);
  }
  b.push_back(split);

  b.push_back(make_block(K::kHeading, "## Prediction on the evaluation seeds"));
  b.push_back(make_block(K::kParagraph, "ADE / FDE in metres over the 3 s horizon; regimes labelled from the truth "
                              "(method.md section 9). C_0 is the built-in context_net baseline, fused its fusion "
                              "with the five EKF candidates."));
  Block pred = make_table({"regime", "n", "cv ADE", "C_0 ADE", "fused ADE", "cv FDE", "C_0 FDE", "fused FDE",
                           "fused vs C_0 (ADE)"});
  const std::vector<std::string> groups = group_names();
  const auto fused_json = read_optional_json(out / "evaluation" / "fused" / "metrics.json");
  for (const auto& g : groups) {
    std::string n = "0";
    if (fused_json && (*fused_json)["groups"].contains(g) && (*fused_json)["groups"][g].contains("count")) {
      n = std::to_string((*fused_json)["groups"][g]["count"].get<std::int64_t>());
    }
    const double ab = metric("ade." + g + ".baseline"), af = metric("ade." + g + ".fused");
    pred.rows.push_back({g, n, fixed(metric("ade." + g + ".cv"), 3), fixed(ab, 3), fixed(af, 3),
                         fixed(metric("fde." + g + ".cv"), 3), fixed(metric("fde." + g + ".baseline"), 3),
                         fixed(metric("fde." + g + ".fused"), 3), percent(1.0 - af / ab)});
  }
  b.push_back(pred);
  b.push_back(make_block(K::kParagraph, "Full tables (paper Tables 1, 3, 4, Figure 4, bootstrap intervals, warnings): "
                              "evaluation/fused/report.html; the baselines side by side: "
                              "evaluation/baselines/report.html."));

  // Open-loop warnings, when the evaluation samples carry an ego future.
  if (fused_json && fused_json->contains("warnings") && (*fused_json)["warnings"].is_object()) {
    b.push_back(make_block(K::kHeading, "## Collision warnings, open loop"));
    b.push_back(make_block(K::kParagraph, "Every evaluation sample with an ego future is one (ego, other, tick); "
                                          "a warning is a predicted footprint overlap within the warning horizon "
                                          "(method.md section 10). The oracle uses the true future."));
    Block w = make_table({"variant", "precision", "recall", "F1", "false warnings / h", "events caught"});
    for (const auto& [variant, m] : (*fused_json)["warnings"]["variants"].items()) {
      w.rows.push_back({variant, fixed(number_at(m, {"precision"}), 3), fixed(number_at(m, {"recall"}), 3),
                        fixed(number_at(m, {"f1"}), 3), fixed(number_at(m, {"false_warnings_per_hour"}), 1),
                        fixed(number_at(m, {"caught"}), 0) + " / " + fixed(number_at(m, {"events"}), 0)});
    }
    b.push_back(w);
  }

  add_transfer_section(c, out_dir, r, b);
  add_ablation_section(c, out_dir, r, b);

  const fs::path cl_md = out / "closed_loop" / "closed_loop.md";
  if (c.closed_loop.enabled) {
    b.push_back(make_block(K::kHeading, "## Closed loop"));
    if (fs::exists(cl_md)) {
      b.push_back(make_block(K::kParagraph, "The closed-loop section as the closed-loop step wrote it "
                                            "(closed_loop/closed_loop.html, closed_loop/closed_loop.json):"));
      b.push_back(make_block(K::kMarkdown, include_section(read_text_file(cl_md.string()), "closed_loop")));
    } else {
      b.push_back(make_block(K::kParagraph, "The closed-loop step wrote no closed_loop.md."));
    }
  }

  b.push_back(make_block(K::kHeading, "## Figures"));
  for (const auto& dir : {out / "evaluation" / "fused" / "figures", out / "evaluation" / "baselines" / "figures",
                          out / "closed_loop" / "figures"}) {
    for (const auto& f : figures_under(out, dir)) b.push_back(make_block(K::kFigure, f, f));
  }
  b.push_back(make_block(K::kHeading, "## How it was produced"));
  std::string cmds;
  for (const auto& cmd : commands) cmds += cmd + "\n";
  b.push_back(make_block(K::kParagraph, "After the simulations (sim/, one `trajfuse simulate` per family and seed) and the "
                              "splits (data/), each step ran this command; logs are in logs/."));
  b.push_back(make_block(K::kCode, cmds));

  write_text_file_atomic((out / "report.md").string(), render_markdown(b));
  write_text_file_atomic((out / "report.html").string(), render_html(b));
  ojson mj;
  mj["format"] = kStudyMetricsFormat;
  ojson flat = ojson::object();
  for (const auto& [k, v] : r.metrics) flat[k] = v;
  mj["metrics"] = flat;
  write_text_file_atomic((out / "study_metrics.json").string(), dump_json(mj) + "\n");
  return r;
}

}  // namespace trajfuse::sim
