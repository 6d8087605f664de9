// trajfuse candidates: histories JSONL -> EKF candidates JSONL (method.md 2-5).
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "apps/command.hpp"
#include "predictor/candidates_io.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/path_guard.hpp"
#include "predictor/mode_candidates.hpp"

namespace trajfuse::cli {

namespace {

struct CandidatesOptions {
  std::string in;
  std::string out;
  std::string config;
  bool skip_invalid = false;
  bool summary = false;
};

void print_summary_row(std::ostream& os, const std::string& id, const CandidateSet& set) {
  int best = 0;
  for (int k = 1; k < kNumModes; ++k) {
    if (set.mode_probs[k] > set.mode_probs[best]) best = k;
  }
  const auto& end = set.candidates[best];
  char line[256];
  std::snprintf(line, sizeof line, "  %-16s %6.2f m/s  a_rep %+6.2f  omega_rep %+6.3f  %-5s %5.1f %%  ends (%.1f, %.1f)\n",
                id.c_str(), set.state[3], set.a_rep, set.omega_rep,
                std::string(kModeNames[best]).c_str(), 100.0 * set.mode_probs[best],
                end(end.rows() - 1, 0), end(end.rows() - 1, 1));
  os << line;
}

int run_candidates(const CandidatesOptions& opt) {
  const PredictorConfig config = opt.config.empty() ? PredictorConfig{} : load_predictor_config(opt.config);
  PathGuard().input("--in", opt.in).input("--config", opt.config).output_file("--out", opt.out).check();
  const CandidateGenerator generator(config);
  JsonlReader reader(opt.in);
  AtomicFileWriter writer(opt.out);
  std::ostream& summary = opt.out == "-" ? std::cerr : std::cout;
  if (opt.summary) {
    summary << "EKF candidates (history " << config.history << ", horizon " << config.horizon
            << ", dt " << config.dt << " s)\n  id               speed       controls"
            << "                    most probable mode\n";
  }

  std::map<std::string, int> skipped;  // reason -> count
  std::string first_skip;
  int written = 0;
  CandidateSet set;
  nlohmann::json record;
  std::string parse_error;
  while (reader.next(record, opt.skip_invalid ? &parse_error : nullptr)) {
    std::string problem;
    HistoryRecord h;
    if (record.is_null()) {
      problem = parse_error;
    } else {
      try {
        h = history_record_from_json(record, config.history);
      } catch (const InputError& e) {
        problem = e.what();
      }
    }
    if (!problem.empty()) {
      if (!opt.skip_invalid) throw InputError(reader.where() + ": " + problem);
      if (first_skip.empty()) first_skip = reader.where() + ": " + problem;
      ++skipped[problem];
      continue;
    }
    generator.generate(h.history, set);
    writer.stream() << dump_json(candidates_to_json(h.id, set)) << '\n';
    if (opt.summary) print_summary_row(summary, h.id, set);
    ++written;
  }
  writer.commit();

  if (!skipped.empty()) {
    int total = 0;
    for (const auto& [reason, count] : skipped) total += count;
    std::cerr << "trajfuse candidates: skipped " << total << " invalid record(s) (first: "
              << first_skip << ")\n";
    for (const auto& [reason, count] : skipped) std::cerr << "  " << count << " x " << reason << '\n';
  }
  if (opt.summary) {
    summary << written << " agent(s) -> " << (opt.out == "-" ? "<stdout>" : opt.out) << '\n';
  }
  return 0;
}

}  // namespace

void add_candidates_command(CLI::App& app, CommandSet& commands) {
  auto opt = std::make_shared<CandidatesOptions>();
  CLI::App* sub = app.add_subcommand("candidates", "histories -> EKF multi-mode candidates");
  sub->add_option("--in", opt->in, "history records JSONL ({\"id\", \"history\": [[x, y], ...]}), - for stdin")
      ->required();
  sub->add_option("--out", opt->out, "candidates JSONL, - for stdout")->required();
  sub->add_option("--config", opt->config, "predictor config YAML (default: built-in, = configs/predictor.yaml)");
  sub->add_flag("--skip-invalid", opt->skip_invalid, "skip invalid records, report them on stderr");
  sub->add_flag("--summary", opt->summary, "print a readable table of the most probable modes");
  commands.add(sub, [opt] { return run_candidates(*opt); });
}

}  // namespace trajfuse::cli
