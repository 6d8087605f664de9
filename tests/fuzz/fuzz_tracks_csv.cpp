// Track CSV files: the tracks format of `simulate --tracks` / `import`
// (read_tracks_csv) and generic recorded CSV (`import csv`,
// import_csv_tracks, default column names, 10 Hz). The first byte picks the
// reader.
#include "formats/csv_import.hpp"
#include "formats/tracks_csv.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trajfuse;
  if (size == 0) return 0;
  const std::string path = fuzz::write_input("tracks.csv", fuzz::as_text(data + 1, size - 1));
  if (data[0] % 2 == 0) {
    fuzz::expect_contract("read_tracks_csv", [&] { (void)read_tracks_csv(path); });
  } else {
    fuzz::expect_contract("import_csv_tracks", [&] {
      CsvImportRequest request;
      request.path = path;
      request.rate_hz = 10.0;
      (void)import_csv_tracks(request, CsvImportConfig{}, 0.5);
    });
  }
  return 0;
}
