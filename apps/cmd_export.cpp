// trajfuse export samples: any samples file (JSONL, zstd, compact) -> JSONL,
// byte for byte what `simulate --samples-format jsonl` writes for the same run.
#include <memory>
#include <string>

#include "apps/command.hpp"
#include "predictor/json_io.hpp"
#include "predictor/path_guard.hpp"
#include "predictor/sample_json.hpp"
#include "predictor/sample_reader.hpp"

namespace trajfuse::cli {

namespace {

struct ExportOptions {
  std::string in;
  std::string out;
};

int run_export_samples(const ExportOptions& opt) {
  // Checked before reading a byte: --out must not be --in, a FIFO, a device or a link.
  PathGuard().input("--in", opt.in).output_file("--out", opt.out).check();
  // Streams: a city's samples do not fit in memory as Sample values.
  SampleReader reader(opt.in);
  AtomicFileWriter out(opt.out);
  Sample s;
  std::string line;
  while (reader.next(s)) write_sample_line(out.stream(), s, line);
  out.commit();
  return 0;
}

}  // namespace

void add_export_command(CLI::App& app, CommandSet& commands) {
  CLI::App* sub = app.add_subcommand("export", "convert trajfuse files to their plain form");
  sub->require_subcommand(1);
  auto opt = std::make_shared<ExportOptions>();
  CLI::App* samples = sub->add_subcommand("samples", "any samples file (JSONL, .zst, compact) -> samples JSONL");
  samples->add_option("--in", opt->in, "samples file (- = stdin)")->required();
  samples->add_option("--out", opt->out, "JSONL output (- = stdout)")->required();
  commands.add(samples, [opt] { return run_export_samples(*opt); });
}

}  // namespace trajfuse::cli
