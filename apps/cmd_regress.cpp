// trajfuse regress: the CI gate. Reruns the suite's small study from scratch
// (retraining included) and compares its metrics with the committed reference.
#include "apps/command.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "apps/self_executable.hpp"
#include "predictor/checkpoint_io.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/version.hpp"
#include "studies/regression_suite.hpp"
#include "studies/study_pipeline.hpp"
#include "studies/study_report.hpp"

namespace trajfuse::cli {

namespace {

namespace fs = std::filesystem;

struct RegressOptions {
  std::string suite = "configs/regression.yaml";
  std::string reference = "results/reference/regression.json";
  std::string out = "results/runs/regress";
  std::string junit;
  bool update = false;
  bool quiet = false;
};

std::map<std::string, double> read_reference(const std::string& path) {
  if (!fs::exists(path)) {
    throw InputError(path + ": no reference (create it deliberately with --update-reference)");
  }
  const auto j = read_json_file(path);
  // Checked by hand: json's value()/at() throw library errors (exit 3
  // "internal error") on a reference that is, say, [1].
  if (!j.is_object()) throw InputError(path + ":1: expected a JSON object (a regression reference)");
  const auto format = j.find("format");
  if (format == j.end() || !format->is_string() || *format != sim::kRegressionReferenceFormat) {
    throw InputError(path + ": field 'format' is not " + std::string(sim::kRegressionReferenceFormat));
  }
  const auto metrics = j.find("metrics");
  if (metrics == j.end() || !metrics->is_object()) {
    throw InputError(path + ": field 'metrics' is missing or not an object of metric -> number");
  }
  std::map<std::string, double> m;
  for (const auto& [k, v] : metrics->items()) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      throw InputError(path + ": field 'metrics." + k + "' is not a finite number");
    }
    m[k] = v.get<double>();
  }
  return m;
}

// The gate must measure this build: never reuse an earlier run's results.
void fresh_output(const std::string& out) {
  if (!fs::exists(out)) return;
  if (!fs::is_empty(out) && !fs::exists(fs::path(out) / "plan.json")) {
    throw InputError(out + ": exists and is not a regress output folder; choose another --out");
  }
  fs::remove_all(out);
}

int run_regress(const RegressOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  const sim::RegressionSuite suite = sim::load_regression_suite(opt.suite);
  std::map<std::string, double> reference;
  if (!opt.update) reference = read_reference(opt.reference);  // fail before spending minutes
  fresh_output(opt.out);
  sim::StudyOptions so;
  so.out_dir = opt.out;
  so.executable = self_executable();
  so.log = opt.quiet ? nullptr : &std::cerr;
  sim::run_study(suite.study, so);
  const std::map<std::string, double> now = sim::read_study_metrics(opt.out);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (opt.update) {
    nlohmann::ordered_json j;
    j["format"] = sim::kRegressionReferenceFormat;
    j["suite"] = suite.name;
    j["suite_hash"] = "fnv1a64:" + fnv1a64_hex(read_text_file(opt.suite));
    j["provenance"] = {{"trajfuse_version", kVersion}, {"git_commit", kGitCommit}, {"build_type", kBuildType}};
    nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
    for (const auto& row : compare_metrics({}, now, suite.rules)) metrics[row.metric] = *row.now;
    j["metrics"] = metrics;
    fs::create_directories(fs::path(opt.reference).parent_path());
    write_text_file_atomic(opt.reference, j.dump(2) + "\n");
    std::cout << "trajfuse regress: reference rewritten with " << metrics.size() << " gated metrics -> "
              << opt.reference << '\n';
    return 0;
  }
  const auto rows = compare_metrics(reference, now, suite.rules);
  std::cout << gate_table(rows);
  const std::string junit = opt.junit.empty() ? (fs::path(opt.out) / "regression.xml").string() : opt.junit;
  write_text_file_atomic(junit, gate_junit_xml(rows, suite.name, seconds));
  const bool ok = gate_passed(rows);
  std::cout << "trajfuse regress: " << (ok ? "passed" : "FAILED") << " (" << rows.size() << " metrics, JUnit "
            << junit << ")\n";
  return ok ? 0 : static_cast<int>(ExitCode::kGateFailed);
}

}  // namespace

void add_regress_command(CLI::App& app, CommandSet& commands) {
  auto opt = std::make_shared<RegressOptions>();
  CLI::App* sub = app.add_subcommand("regress", "CI gate: rerun the regression suite, compare with the reference");
  sub->add_option("--suite", opt->suite, "regression suite (default configs/regression.yaml)");
  sub->add_option("--reference", opt->reference, "reference metrics (default results/reference/regression.json)");
  sub->add_option("--out", opt->out, "output folder, emptied first (default results/runs/regress)");
  sub->add_option("--junit", opt->junit, "JUnit XML to write (default OUT/regression.xml)");
  sub->add_flag("--update-reference", opt->update, "rewrite the reference from this run (deliberately)");
  sub->add_flag("--quiet", opt->quiet, "no progress lines");
  commands.add(sub, [opt] { return run_regress(*opt); });
}

}  // namespace trajfuse::cli
