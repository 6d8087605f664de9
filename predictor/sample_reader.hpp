#pragma once
// Reads any samples file one sample at a time: JSONL (trajfuse.samples/1),
// the same compressed with zstd, or the compact form
// (predictor/sample_compact.hpp), told apart by content, not by name.
// Errors carry "file:line: ...".
#include <string>

#include "predictor/json_io.hpp"
#include "predictor/sample.hpp"
#include "predictor/sample_compact.hpp"

namespace trajfuse {

class SampleReader {
 public:
  explicit SampleReader(const std::string& path);
  bool next(Sample& sample);  // false at the end
  std::string where() const { return reader_.where(); }
  int line_number() const { return reader_.line_number(); }

 private:
  JsonlReader reader_;
  CompactSampleDecoder decoder_;
};

}  // namespace trajfuse
