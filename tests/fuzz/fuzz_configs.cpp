// Every strict YAML config reader. The first byte picks the reader; the rest
// is written as configs/<name>.yaml in a scratch copy of the source tree's
// layout (configs/ and scenarios/ linked from the source), so relative paths
// in the seeds (`../scenarios/...`, `predictor.yaml`) resolve as they do for
// a user.
#include <array>
#include <functional>
#include <system_error>

#include "closedloop/closed_loop_config.hpp"
#include "eval/eval_config.hpp"
#include "formats/import_config.hpp"
#include "predictor/baseline_registry.hpp"
#include "predictor/context_net.hpp"
#include "predictor/fusion_config.hpp"
#include "predictor/predictor_config.hpp"
#include "scenario/scenario.hpp"
#include "scenario/sim_config.hpp"
#include "studies/regression_suite.hpp"
#include "studies/stress_config.hpp"
#include "studies/study_config.hpp"
#include "studies/sweep_grid.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace trajfuse;

struct Reader {
  const char* name;  // what the seeds' first byte selects, and the file's stem
  std::function<void(const std::string&)> read;
};

const std::array<Reader, 14>& readers() {
  static const std::array<Reader, 14> r = {{
      {"predictor", [](const std::string& p) { (void)load_predictor_config(p); }},
      {"fusion", [](const std::string& p) { (void)load_fusion_config(p); }},
      {"context_net", [](const std::string& p) { (void)load_context_net_config(p); }},
      {"baselines", [](const std::string& p) { (void)load_baseline_options(p); }},
      {"import", [](const std::string& p) { (void)load_import_config(p); }},
      {"eval", [](const std::string& p) { (void)load_eval_config(p); }},
      {"regime", [](const std::string& p) { (void)load_regime_config(p); }},
      {"sim", [](const std::string& p) { (void)sim::load_sim_config(p); }},
      {"closed_loop", [](const std::string& p) { (void)sim::load_closed_loop_config(p); }},
      {"scenario", [](const std::string& p) { (void)sim::load_scenario(p); }},
      {"regression", [](const std::string& p) { (void)sim::load_regression_suite(p); }},
      {"stress", [](const std::string& p) { (void)sim::load_stress_config(p); }},
      {"run", [](const std::string& p) { (void)sim::load_study_config(p); }},
      {"sweep", [](const std::string& p) { (void)sim::load_sweep_config(p); }},
  }};
  return r;
}

// scratch/configs holds links to every file of the source's configs/ and
// configs/sweeps/ (the fuzzed file is written beside them under its own
// name, a sweep in sweeps/); scratch/scenarios links to the source's.
const fs::path& config_dir() {
  static const fs::path dir = [] {
    const fs::path root = trajfuse::fuzz::scratch_dir();
    const fs::path source = TRAJFUSE_SOURCE_DIR;
    std::error_code ec;
    fs::create_directory_symlink(source / "scenarios", root / "scenarios", ec);
    for (const char* sub : {"configs", "configs/sweeps"}) {
      fs::create_directories(root / sub);
      for (const auto& e : fs::directory_iterator(source / sub)) {
        if (e.is_regular_file()) fs::create_symlink(e.path(), root / sub / e.path().filename(), ec);
      }
    }
    return root / "configs";
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const Reader& reader = readers()[data[0] % readers().size()];
  const std::string sub = std::string(reader.name) == "sweep" ? "sweeps/" : "";
  const std::string path = (config_dir() / (sub + "fuzzed-" + reader.name + ".yaml")).string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  fuzz::expect_contract(reader.name, [&] { reader.read(path); });
  return 0;
}
