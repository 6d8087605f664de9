// report.md, report.html and writing every output of `trajfuse evaluate`.
#include "eval/report.hpp"

#include <filesystem>

#include "eval/html_page.hpp"
#include "eval/svg.hpp"
#include "eval/warnings_report.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"

namespace trajfuse {

namespace {

std::string kind_sentence(const Evaluation& ev) {
  if (ev.kind == EvaluationKind::kFusion) {
    return "Fusion evaluation: baseline (most probable mode C_0), the five EKF candidates "
           "C_1..C_5, their weighted mean C_bar, both oracles and the learned fusion "
           "(method.md section 9).";
  }
  std::string s = "Predictions side by side:";
  for (const auto& n : ev.predictors) s += " " + n;
  return s + ".";
}

std::string provenance_line(const nlohmann::ordered_json& metrics) {
  const auto& p = metrics["provenance"];
  return "trajfuse " + p["trajfuse_version"].get<std::string>() + " (commit " +
         p["git_commit"].get<std::string>() + ", " + p["build_type"].get<std::string>() +
         " build), config sha256 " + metrics["config_sha256"].get<std::string>().substr(0, 16) +
         "..., bootstrap seed " + std::to_string(metrics["seeds"]["bootstrap"].get<unsigned long long>());
}

// "12 samples from sumo (3 scenes), 4 from nuscenes (1 scene)".
std::string sources_line(const Evaluation& ev) {
  if (ev.sources.empty()) return "no samples";
  std::string s;
  for (std::size_t i = 0; i < ev.sources.size(); ++i) {
    const auto& d = ev.sources[i];
    if (i > 0) s += ", ";
    s += std::to_string(d.samples) + (i == 0 ? " samples from " : " from ") + d.name;
    if (d.scenes > 0) s += " (" + std::to_string(d.scenes) + (d.scenes == 1 ? " scene)" : " scenes)");
  }
  return s;
}

}  // namespace

std::string report_markdown(const Evaluation& ev, const std::vector<Figure>& figures,
                            const nlohmann::ordered_json& metrics) {
  std::string s = "# trajfuse evaluation\n\n" + kind_sentence(ev) + "\n\n";
  s += "- " + provenance_line(metrics) + "\n";
  s += "- samples: " + std::to_string(ev.table.rows()) + "\n";
  s += "- data: " + sources_line(ev) + "\n";
  for (const auto& f : ev.inputs) {
    s += "- input " + f.role + ": `" + (f.path.empty() ? std::string("<in-process>") : f.path) + "` (" +
         std::to_string(f.lines.size()) + " records, sha256 " + f.sha256.substr(0, 16) + "...)\n";
  }
  s += "\n## All samples\n\n";
  for (const auto& t : report_tables(ev, 0)) s += render_markdown_table(t);
  s += "## Per regime\n\n";
  for (const auto& t : regime_tables(ev)) s += render_markdown_table(t);
  s += "## Collision warnings\n\n";
  if (ev.warnings.any()) {
    for (const auto& t : warning_tables(ev)) s += render_markdown_table(t);
  } else {
    s += warning_summary_line(ev) + "\n\n";
  }
  s += "## Figures\n\n";
  for (const auto& f : figures) s += "![" + f.title + "](" + f.file + ")\n\n" + f.caption + "\n\n";
  s += "## Details per regime\n\n";
  for (std::size_t g = 1; g < ev.groups.size(); ++g) {
    s += "### Regime " + ev.groups[g].name + " (n = " + std::to_string(ev.groups[g].count) + ")\n\n";
    if (ev.groups[g].count == 0) {
      s += "No samples.\n\n";
      continue;
    }
    for (const auto& t : report_tables(ev, g)) s += render_markdown_table(t);
  }
  return s;
}

std::string report_html(const Evaluation& ev, const std::vector<Figure>& figures,
                        const nlohmann::ordered_json& metrics) {
  // Self-contained: inline CSS and SVG only; no scripts, fonts, images or links.
  std::string s = "<h1>trajfuse evaluation</h1>\n";
  s += "<p>" + xml_escape(kind_sentence(ev)) + "</p>\n<ul>\n";
  s += "<li>" + xml_escape(provenance_line(metrics)) + "</li>\n";
  s += "<li>samples: " + std::to_string(ev.table.rows()) + "</li>\n";
  s += "<li>data: " + xml_escape(sources_line(ev)) + "</li>\n";
  for (const auto& f : ev.inputs) {
    s += "<li>input " + xml_escape(f.role) + ": <code>" +
         xml_escape(f.path.empty() ? std::string("<in-process>") : f.path) + "</code> (" +
         std::to_string(f.lines.size()) + " records, sha256 <code>" + f.sha256.substr(0, 16) +
         "...</code>)</li>\n";
  }
  s += "</ul>\n<h2>All samples</h2>\n";
  for (const auto& t : report_tables(ev, 0)) s += html_table(t);
  s += "<h2>Per regime</h2>\n";
  for (const auto& t : regime_tables(ev)) s += html_table(t);
  s += "<h2>Collision warnings</h2>\n";
  if (ev.warnings.any()) {
    for (const auto& t : warning_tables(ev)) s += html_table(t);
  } else {
    s += "<p>" + xml_escape(warning_summary_line(ev)) + "</p>\n";
  }
  s += "<h2>Figures</h2>\n";
  bool in_examples = false;
  for (const auto& f : figures) {
    const bool example = f.file.rfind("figures/example_", 0) == 0;
    if (example && !in_examples) {
      s += "<h2>Qualitative examples</h2>\n<p>Per regime, the samples at the quantiles (j + 0.5) / n "
           "of the ranking by improvement (docs/evaluation.md).</p>\n<div class=\"examples\">\n";
      in_examples = true;
    }
    s += "<figure>\n" + inline_svg(f.svg) + "<figcaption>" + xml_escape(f.caption) + "</figcaption>\n</figure>\n";
  }
  if (in_examples) s += "</div>\n";
  s += "<h2>Details per regime</h2>\n";
  for (std::size_t g = 1; g < ev.groups.size(); ++g) {
    s += "<details>\n<summary>Regime " + xml_escape(ev.groups[g].name) + " (n = " +
         std::to_string(ev.groups[g].count) + ")</summary>\n";
    if (ev.groups[g].count == 0) {
      s += "<p>No samples.</p>\n";
    } else {
      for (const auto& t : report_tables(ev, g)) s += html_table(t);
    }
    s += "</details>\n";
  }
  return html_page("trajfuse evaluation",
                   std::string(kReportCss) + ".examples{display:flex;flex-wrap:wrap;gap:1em}\n.examples figure{margin:0}\n",
                   s);
}

std::string write_report(const std::string& dir, const Evaluation& ev, const ReportInputs& in,
                         const EvalConfig& config, const nlohmann::ordered_json& resolved_config) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "figures", ec);
  if (ec) throw RuntimeFailure(dir + ": cannot create the output folder: " + ec.message());
  const nlohmann::ordered_json metrics = metrics_json(ev, config, resolved_config);
  const std::vector<Figure> figures = build_figures(ev, in, config);
  const fs::path root(dir);
  // Stale example figures of an earlier run would mislead: only this run's remain.
  for (const auto& entry : fs::directory_iterator(root / "figures", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("example_", 0) == 0 && entry.path().extension() == ".svg") {
      bool ours = false;
      for (const auto& f : figures) ours = ours || fs::path(f.file).filename() == name;
      if (!ours) fs::remove(entry.path(), ec);
    }
  }
  for (const auto& f : figures) write_text_file_atomic((root / f.file).string(), f.svg);
  write_text_file_atomic((root / "per_sample.csv").string(), per_sample_csv(ev));
  write_text_file_atomic((root / "report.md").string(), report_markdown(ev, figures, metrics));
  write_text_file_atomic((root / "report.html").string(), report_html(ev, figures, metrics));
  // metrics.json last: its presence marks a complete output folder.
  write_text_file_atomic((root / "metrics.json").string(), dump_json(metrics) + "\n");

  std::string summary;
  const auto tables = report_tables(ev, 0);
  summary += render_text_table(tables.at(0));
  if (ev.kind == EvaluationKind::kFusion) summary += "\n" + render_text_table(tables.at(1));
  summary += "\n" + render_text_table(regime_tables(ev).at(0));
  summary += "\nreport: " + (root / "report.html").string() + " (also report.md, metrics.json, "
             "per_sample.csv, " + std::to_string(figures.size()) + " figures in figures/)\n";
  return summary;
}

}  // namespace trajfuse
