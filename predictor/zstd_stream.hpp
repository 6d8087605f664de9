#pragma once
// zstd (RFC 8878) streams for the compact samples files: a compressor that
// writes frames to any std::ostream and a decompressor fed chunk by chunk.
// libzstd stays behind these two classes, so no other header includes it.
#include <cstddef>
#include <fstream>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>

namespace trajfuse {

// The first four bytes of every zstd frame (RFC 8878, 3.1.1).
bool has_zstd_magic(std::string_view first_bytes);

// Opens `path` for reading; when the file starts with the zstd magic number
// the stream decompresses it on the fly. Damaged or cut-short compressed
// data throws InputError naming the file and the last good line from the
// reading call (the stream's badbit exception). Never null; check the
// stream's state for a file that cannot be opened.
std::unique_ptr<std::ifstream> open_input_file(const std::string& path);

class ZstdWriter {
 public:
  // `level` as zstd's command line (1 fast .. 19 small); `window_log`: log2
  // of the match window, large enough to reach the data repeated between
  // samples of one tick. Every frame carries a content checksum, so damage
  // is found on reading.
  ZstdWriter(std::ostream& out, int level, int window_log);
  ~ZstdWriter();
  ZstdWriter(const ZstdWriter&) = delete;
  ZstdWriter& operator=(const ZstdWriter&) = delete;

  void write(std::string_view bytes);
  // Ends the frame; call once, before the stream is committed.
  void finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
  std::ostream& out_;
};

class ZstdReader {
 public:
  ZstdReader();
  ~ZstdReader();
  ZstdReader(const ZstdReader&) = delete;
  ZstdReader& operator=(const ZstdReader&) = delete;

  // Decompresses `in` and appends the result to `out`. Throws InputError
  // (text without a file name; the caller adds it) on damaged data.
  void feed(std::string_view in, std::string& out);
  // True when every frame fed so far is complete: false at the end of the
  // input means the file was cut short.
  bool at_frame_end() const { return frame_done_; }

 private:
  struct State;
  std::unique_ptr<State> state_;
  bool frame_done_ = true;
};

}  // namespace trajfuse
