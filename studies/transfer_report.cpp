#include "studies/transfer_report.hpp"

#include <cmath>
#include <filesystem>
#include <initializer_list>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "studies/transfer_steps.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace {

double number(const ojson& j) { return j.is_number() ? j.get<double>() : NAN; }

// The member at `path`, or a null when any step is missing or not an object
// (an interval is null when a group is empty): a metrics.json from another
// version gives NaN, not an exception.
const ojson& member(const ojson& j, std::initializer_list<const char*> path) {
  static const ojson none;
  const ojson* p = &j;
  for (const char* key : path) {
    if (!p->is_object() || !p->contains(key)) return none;
    p = &(*p)[key];
  }
  return *p;
}

// The entry of a list with "k": k (top_k lists, relative_improvement), or a null.
const ojson& find_k(const ojson& list, int k) {
  static const ojson none;
  if (!list.is_array()) return none;
  for (const auto& e : list) {
    if (e.is_object() && e.value("k", -1) == k) return e;
  }
  return none;
}

// One seed's evaluation into the row: reductions, the predictor's own and the fused numbers.
void add_seed(TransferRow& row, int top_k, const ojson* metrics) {
  double ade = NAN, fde = NAN, base_ade = NAN, base_fde = NAN, fused_ade = NAN, fused_fde = NAN;
  static const ojson none;
  const ojson& all = metrics ? member(*metrics, {"groups", "all"}) : none;
  if (top_k == 1) {
    const ojson& t1 = member(all, {"table1"});
    ade = number(member(t1, {"relative_improvement", "ade", "estimate"}));
    fde = number(member(t1, {"relative_improvement", "fde", "estimate"}));
    base_ade = number(member(t1, {"baseline", "ade"}));
    base_fde = number(member(t1, {"baseline", "fde"}));
    fused_ade = number(member(t1, {"fused", "ade"}));
    fused_fde = number(member(t1, {"fused", "fde"}));
  } else {
    const ojson& mm = member(all, {"multimodal"});
    const ojson& rel = find_k(member(mm, {"relative_improvement"}), top_k);
    ade = number(member(rel, {"ade", "estimate"}));
    fde = number(member(rel, {"fde", "estimate"}));
    const ojson& b = find_k(member(mm, {"baseline", "top_k"}), top_k);
    base_ade = number(member(b, {"min_ade"}));
    base_fde = number(member(b, {"min_fde"}));
    const ojson& f = find_k(member(mm, {"fused", "top_k"}), top_k);
    fused_ade = number(member(f, {"min_ade"}));
    fused_fde = number(member(f, {"min_fde"}));
  }
  row.ade_reduction.push_back(ade);
  row.fde_reduction.push_back(fde);
  row.fused_ade.push_back(fused_ade);
  row.fused_fde.push_back(fused_fde);
  if (std::isnan(row.baseline_ade)) row.baseline_ade = base_ade;
  if (std::isnan(row.baseline_fde)) row.baseline_fde = base_fde;
}

}  // namespace

MeanStd mean_std(const std::vector<double>& values) {
  MeanStd m;
  double sum = 0.0;
  for (double v : values) {
    if (std::isfinite(v)) {
      sum += v;
      ++m.n;
    }
  }
  if (m.n == 0) return m;
  m.mean = sum / m.n;
  double sq = 0.0;
  for (double v : values) {
    if (std::isfinite(v)) sq += (v - m.mean) * (v - m.mean);
  }
  m.std = m.n > 1 ? std::sqrt(sq / (m.n - 1)) : 0.0;
  return m;
}

std::vector<TransferRow> read_transfer_rows(const StudyConfig& c, const std::string& out_dir) {
  std::vector<TransferRow> rows(c.transfer.predictors.size());
  for (const TransferSource& s : transfer_sources(c, out_dir)) {
    for (std::size_t i : s.entries) {
      const TransferPredictor& p = c.transfer.predictors[i];
      TransferRow& row = rows[i];
      row.name = p.name;
      row.predictor = p.predictor;
      const std::string k = std::to_string(p.top_k);
      row.metric = p.top_k == 1 ? "ADE / FDE" : "minADE_" + k + " / minFDE_" + k;
      if (p.top_k > 1 && p.mode_policy != "all") row.metric += ", mode policy " + p.mode_policy;
      for (const std::int64_t seed : c.transfer.seeds) {
        const fs::path file = fs::path(s.evaluation(seed)) / "metrics.json";
        if (!fs::exists(file)) {
          add_seed(row, p.top_k, nullptr);
          continue;
        }
        ojson m;
        try {
          m = ojson::parse(read_text_file(file.string()));
        } catch (const std::exception& e) {
          throw RuntimeFailure(file.string() + ": not valid JSON: " + e.what());
        }
        add_seed(row, p.top_k, &m);
      }
    }
  }
  return rows;
}

std::map<std::string, double> transfer_metrics(const std::vector<TransferRow>& rows) {
  std::map<std::string, double> m;
  auto put = [&](const std::string& key, double v) {
    if (std::isfinite(v)) m[key] = v;
  };
  for (const auto& r : rows) {
    const std::string p = "transfer." + r.name + ".";
    const MeanStd a = mean_std(r.ade_reduction), f = mean_std(r.fde_reduction);
    put(p + "ade_reduction.mean", a.mean);
    put(p + "ade_reduction.std", a.std);
    put(p + "fde_reduction.mean", f.mean);
    put(p + "fde_reduction.std", f.std);
    put(p + "baseline_ade", r.baseline_ade);
    put(p + "baseline_fde", r.baseline_fde);
    put(p + "fused_ade", mean_std(r.fused_ade).mean);
    put(p + "fused_fde", mean_std(r.fused_fde).mean);
  }
  return m;
}

ojson transfer_json(const StudyConfig& c, const std::vector<TransferRow>& rows) {
  auto numbers = [](const std::vector<double>& v) {
    ojson a = ojson::array();
    for (double x : v) a.push_back(std::isfinite(x) ? ojson(x) : ojson(nullptr));
    return a;
  };
  auto stat = [](const MeanStd& s) {
    return ojson{{"mean", std::isfinite(s.mean) ? ojson(s.mean) : ojson(nullptr)},
                 {"std", std::isfinite(s.std) ? ojson(s.std) : ojson(nullptr)},
                 {"n", s.n}};
  };
  ojson j;
  j["format"] = kTransferFormat;
  j["seeds"] = c.transfer.seeds;
  ojson list = ojson::array();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const TransferRow& r = rows[i];
    list.push_back({{"name", r.name},
                    {"predictor", r.predictor},
                    {"top_k", c.transfer.predictors[i].top_k},
                    {"metric", r.metric},
                    {"baseline", {{"ade", std::isfinite(r.baseline_ade) ? ojson(r.baseline_ade) : ojson(nullptr)},
                                  {"fde", std::isfinite(r.baseline_fde) ? ojson(r.baseline_fde) : ojson(nullptr)}}},
                    {"fused", {{"ade", numbers(r.fused_ade)}, {"fde", numbers(r.fused_fde)}}},
                    {"ade_reduction", numbers(r.ade_reduction)},
                    {"fde_reduction", numbers(r.fde_reduction)},
                    {"ade_reduction_summary", stat(mean_std(r.ade_reduction))},
                    {"fde_reduction_summary", stat(mean_std(r.fde_reduction))}});
  }
  j["predictors"] = std::move(list);
  return j;
}

}  // namespace trajfuse::sim
