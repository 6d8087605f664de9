// nuScenes import: one table of a valid dataset (the hand-counted fixture of
// tests/formats) replaced by the input, then the dataset read and its tracks
// built, as `trajfuse import nuscenes` does. The first byte picks the table.
#include <map>

#include "formats/nuscenes_agents.hpp"
#include "formats/nuscenes_reader.hpp"
#include "formats/nuscenes_tables.hpp"
#include "predictor/json_io.hpp"
#include "tests/formats/nuscenes_fixture.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

using namespace trajfuse;
constexpr const char* kVersion = "v1.0-mini";

struct Dataset {
  std::string dataroot, version_dir;
  std::map<std::string, std::string> tables;  // name -> valid text
};

const Dataset& dataset() {
  static const Dataset d = [] {
    Dataset x;
    x.dataroot = (trajfuse::fuzz::scratch_dir() / "nuscenes").string();
    x.version_dir = x.dataroot + "/" + kVersion;
    test::standard_nuscenes_fixture().write(x.dataroot, kVersion);
    for (const auto& t : nuscenes_tables()) x.tables[t] = read_text_file(table_path(x.version_dir, t));
    return x;
  }();
  return d;
}

void write_table(const std::string& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const Dataset& d = dataset();
  const auto& names = nuscenes_tables();
  const std::string& table = names[data[0] % names.size()];
  const std::string path = table_path(d.version_dir, table);
  write_table(path, fuzz::as_text(data + 1, size - 1));
  fuzz::expect_contract("read_nuscenes", [&] {
    const NuScenesImportConfig config;
    const NuScenesData read = read_nuscenes(d.dataroot, kVersion, config);
    (void)build_nuscenes_tracks(read, std::vector<bool>(read.scenes.size(), true), config);
  });
  write_table(path, d.tables.at(table));
  return 0;
}
