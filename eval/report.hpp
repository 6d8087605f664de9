#pragma once
// Everything `trajfuse evaluate` writes, built from one Evaluation:
// metrics.json, per_sample.csv, report.md, report.html (self-contained) and
// figures/*.svg (docs/evaluation.md describes each).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/eval_config.hpp"
#include "eval/evaluation.hpp"

namespace trajfuse {

// What the figures need besides the scores: the trajectories of the examples.
// The pointers not used by the evaluation's kind stay null.
struct ReportInputs {
  const SampleSet* samples = nullptr;
  const PredictionSet* baseline = nullptr;             // fusion
  const FusedSet* fused = nullptr;                     // fusion
  const PredictorConfig* predictor = nullptr;          // fusion: regenerates C_1..C_5
  const std::vector<PredictionSet>* sets = nullptr;    // predictions
};

// A table as text cells, rendered to Markdown, HTML and the stdout summary.
struct TextTable {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string note;  // a sentence under the table
};

struct Figure {
  std::string file;     // relative to the output folder, e.g. "figures/regime_ade.svg"
  std::string title;
  std::string caption;
  std::string svg;      // the whole file text
};

// The tables of one group (index into Evaluation::groups; 0 = all samples).
std::vector<TextTable> report_tables(const Evaluation& ev, std::size_t group);
// Tables spanning the regimes (one row a regime).
std::vector<TextTable> regime_tables(const Evaluation& ev);

std::string render_markdown_table(const TextTable& t);
std::string render_text_table(const TextTable& t);  // aligned plain text for stdout

// metrics.json: format "trajfuse.metrics/1", provenance, inputs with their
// SHA-256, the resolved config and its hash, seeds, and every aggregate.
nlohmann::ordered_json metrics_json(const Evaluation& ev, const EvalConfig& config,
                                    const nlohmann::ordered_json& resolved_config);
std::string per_sample_csv(const Evaluation& ev);

// Samples picked for the qualitative plots of each regime (docs/evaluation.md):
// the ranking key's quantiles (j + 0.5) / n, j = 0..n-1, n = examples_per_regime.
std::vector<std::vector<std::size_t>> pick_examples(const Evaluation& ev, int per_regime);

std::vector<Figure> build_figures(const Evaluation& ev, const ReportInputs& in,
                                  const EvalConfig& config);

std::string report_markdown(const Evaluation& ev, const std::vector<Figure>& figures,
                            const nlohmann::ordered_json& metrics);
std::string report_html(const Evaluation& ev, const std::vector<Figure>& figures,
                        const nlohmann::ordered_json& metrics);

// Writes every output into `dir` (created if missing), each file atomically.
// Returns the stdout summary (main table and where the report is).
std::string write_report(const std::string& dir, const Evaluation& ev, const ReportInputs& in,
                         const EvalConfig& config, const nlohmann::ordered_json& resolved_config);

// "0.9035" style numbers for tables; "n/a" for NaN.
std::string fmt_m(double v);
std::string fmt_pct(double fraction);  // "13.74 %"

}  // namespace trajfuse
