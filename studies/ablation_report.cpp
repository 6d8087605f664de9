#include "studies/ablation_report.hpp"

#include <cstdio>
#include <filesystem>

#include "formats/regime.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "studies/ablation_steps.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace {

// The member at `path` as a number, NaN when any step is missing (an interval
// is null when a group is empty; a metrics.json of another version lacks keys).
double number_in(const ojson& j, std::initializer_list<const char*> path) {
  const ojson* p = &j;
  for (const char* key : path) {
    if (!p->is_object() || !p->contains(key)) return NAN;
    p = &(*p)[key];
  }
  return p->is_number() ? p->get<double>() : NAN;
}

AblationTable read_table(const StudyConfig& c, const std::string& out_dir, bool noisy) {
  AblationTable t;
  t.data = noisy ? "noisy" : "clean";
  t.groups = {"all"};
  for (auto r : kRegimeNames) t.groups.emplace_back(r);
  for (const AblationFiles& f : ablation_files(c, out_dir)) {
    t.variants.push_back(f.name);
    std::vector<AblationCell>& row = t.cells.emplace_back(t.groups.size());
    const fs::path file = fs::path(noisy ? f.evaluation_noisy : f.evaluation) / "metrics.json";
    if (!fs::exists(file)) continue;
    ojson m;
    try {
      m = ojson::parse(read_text_file(file.string()));
    } catch (const std::exception& e) {
      throw RuntimeFailure(file.string() + ": not valid JSON: " + e.what());
    }
    for (std::size_t g = 0; g < t.groups.size(); ++g) {
      const ojson& group = m.contains("groups") && m["groups"].contains(t.groups[g]) ? m["groups"][t.groups[g]] : ojson();
      AblationCell& cell = row[g];
      const double n = number_in(group, {"count"});
      cell.count = std::isfinite(n) ? static_cast<std::int64_t>(n) : 0;
      cell.estimate = number_in(group, {"table1", "relative_improvement", "ade", "estimate"});
      cell.low = number_in(group, {"table1", "relative_improvement", "ade", "ci_low"});
      cell.high = number_in(group, {"table1", "relative_improvement", "ade", "ci_high"});
      cell.baseline_ade = number_in(group, {"table1", "baseline", "ade"});
      cell.fused_ade = number_in(group, {"table1", "fused", "ade"});
    }
  }
  return t;
}

ojson finite_or_null(double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); }

}  // namespace

std::vector<AblationTable> read_ablation_tables(const StudyConfig& c, const std::string& out_dir) {
  std::vector<AblationTable> tables;
  if (!c.ablation.enabled) return tables;
  tables.push_back(read_table(c, out_dir, false));
  if (!c.ablation.noisy_families.empty()) tables.push_back(read_table(c, out_dir, true));
  return tables;
}

std::map<std::string, double> ablation_metrics(const std::vector<AblationTable>& tables) {
  std::map<std::string, double> m;
  for (const auto& t : tables) {
    for (std::size_t v = 0; v < t.variants.size(); ++v) {
      for (std::size_t g = 0; g < t.groups.size(); ++g) {
        const AblationCell& cell = t.cells[v][g];
        const std::string p = "ablation." + t.data + "." + t.variants[v] + "." + t.groups[g] + ".";
        if (std::isfinite(cell.estimate)) m[p + "ade_improvement"] = cell.estimate;
        if (std::isfinite(cell.low)) m[p + "ci_low"] = cell.low;
        if (std::isfinite(cell.high)) m[p + "ci_high"] = cell.high;
      }
    }
  }
  return m;
}

ojson ablation_json(const StudyConfig& c, const std::vector<AblationTable>& tables) {
  ojson j;
  j["format"] = kAblationFormat;
  j["metric"] = "relative ADE improvement of fused over C_0, 1 - mean(fused ADE) / mean(C_0 ADE)";
  j["eval_seeds"] = c.seeds.eval;
  j["noisy_families"] = c.ablation.noisy_families;
  ojson variants = ojson::array();
  for (const auto& v : c.ablation.variants) variants.push_back({{"name", v.name}, {"config", v.config}});
  j["variants"] = std::move(variants);
  ojson list = ojson::array();
  for (const auto& t : tables) {
    ojson rows = ojson::array();
    for (std::size_t v = 0; v < t.variants.size(); ++v) {
      ojson groups = ojson::object();
      for (std::size_t g = 0; g < t.groups.size(); ++g) {
        const AblationCell& cell = t.cells[v][g];
        groups[t.groups[g]] = {{"count", cell.count},
                               {"estimate", finite_or_null(cell.estimate)},
                               {"ci_low", finite_or_null(cell.low)},
                               {"ci_high", finite_or_null(cell.high)},
                               {"baseline_ade", finite_or_null(cell.baseline_ade)},
                               {"fused_ade", finite_or_null(cell.fused_ade)}};
      }
      rows.push_back({{"variant", t.variants[v]}, {"groups", std::move(groups)}});
    }
    list.push_back({{"data", t.data}, {"rows", std::move(rows)}});
  }
  j["tables"] = std::move(list);
  return j;
}

std::string ablation_cell_text(const AblationCell& cell) {
  if (!std::isfinite(cell.estimate)) return "n/a";
  char buf[96];
  if (std::isfinite(cell.low) && std::isfinite(cell.high)) {
    std::snprintf(buf, sizeof buf, "%.2f [%.2f, %.2f]", 100.0 * cell.estimate, 100.0 * cell.low, 100.0 * cell.high);
  } else {
    std::snprintf(buf, sizeof buf, "%.2f", 100.0 * cell.estimate);
  }
  return buf;
}

}  // namespace trajfuse::sim
