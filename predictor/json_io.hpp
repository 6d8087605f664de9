#pragma once
// JSON at the edges: line-numbered JSONL reading, deterministic writing with
// full double precision (17 significant digits), and files that appear only
// when complete (written to a temporary name, renamed on commit).
#include <cstddef>
#include <cstdio>
#include <fstream>
#include <istream>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "predictor/errors.hpp"

namespace trajfuse {

// "%.17g": every double printed so that it parses back to the same bits.
// Throws InputError on a non-finite value (JSON has no NaN or infinity).
std::string format_double(double value);
void append_double(std::string& out, double value);
// The same characters into `buf` (no terminating NUL); returns their count.
std::size_t format_double_chars(double value, char (&buf)[32]);

// Serialises compactly, doubles with 17 significant digits, object keys in the
// json type's own order. Throws InputError on a non-finite number.
std::string dump_json(const nlohmann::json& value);
std::string dump_json(const nlohmann::ordered_json& value);

// The longest line a JSONL reader takes (samples, predictions, histories,
// compact samples after decompression). A city sample with every neighbour
// and its map points is about 100 kB; a line beyond this is a damaged or
// wrong file (a binary, a JSON array on one line), refused with exit 2 once
// this many bytes are read instead of being held whole in memory
// (docs/validation.md, "Limits").
inline constexpr std::size_t kMaxJsonlLineBytes = std::size_t{64} << 20;  // 64 MiB

// One line of `in` without its '\n' into `line`; false at the end of input.
// Throws InputError "longer than 64 MiB ..." (the caller adds file and line)
// past kMaxJsonlLineBytes, having read no more than that.
bool read_bounded_line(std::istream& in, std::string& line);
// "longer than 64 MiB (kMaxJsonlLineBytes): not one JSON record a line"
std::string jsonl_line_too_long_message();

// Reads one JSON object per line from a file or "-" (stdin). Blank lines are
// skipped. Errors name the file and line; a line is at most kMaxJsonlLineBytes.
class JsonlReader {
 public:
  explicit JsonlReader(const std::string& path);
  // Returns false at end of input. On a malformed line throws InputError
  // unless `error` is given, in which case it is filled and true is returned
  // with `value` null, so that callers can skip bad records.
  bool next(nlohmann::json& value, std::string* error = nullptr);
  int line_number() const { return line_; }
  const std::string& path() const { return path_; }
  // "path:line" for messages.
  std::string where() const;

 private:
  std::string path_;
  std::unique_ptr<std::ifstream> file_;
  std::istream* in_ = nullptr;
  std::string buffer_;
  int line_ = 0;
};

// Writes to `path` + ".tmp-<pid>" and renames onto `path` in commit(). A writer
// destroyed without commit() removes its temporary file, so no partial output
// that looks complete is ever left behind. "-" writes to stdout directly.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  std::ostream& stream();
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string temp_path_;
  std::unique_ptr<std::ofstream> file_;
  bool committed_ = false;
};

// Whole-file helpers built on the two above.
std::string read_text_file(const std::string& path);
void write_text_file_atomic(const std::string& path, const std::string& text);
// The same for a document that can fail to serialise (a model whose training
// produced a non-finite number): an InputError while making the text is
// prefixed with `path`, and nothing is written.
template <class MakeText>
void write_made_text_file_atomic(const std::string& path, MakeText make_text);
nlohmann::json read_json_file(const std::string& path);

template <class MakeText>
void write_made_text_file_atomic(const std::string& path, MakeText make_text) {
  std::string text;
  try {
    text = make_text();
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  write_text_file_atomic(path, text);
}

}  // namespace trajfuse
