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

// Limits of the decompressor (docs/validation.md, "Limits"). A few KB of
// zstd can stand for gigabytes (200 MB of zeros compress to 6 KB, 32,000x):
// decoding is done in steps of at most kZstdDecodeStepBytes, so that the
// readers' 64 MiB line limit (predictor/json_io.hpp) bounds the memory, and
// a stream that expands more than kMaxZstdExpansion times its compressed
// size, once past kZstdExpansionFloorBytes, is refused as a decompression
// bomb instead of being read for minutes (the most repetitive samples file
// measured, 200,000 stationary samples differing only in id and t,
// compresses 154x at level 3; JSON text of real runs 6x).
inline constexpr std::size_t kZstdDecodeStepBytes = std::size_t{4} << 20;       // 4 MiB
inline constexpr std::size_t kMaxZstdExpansion = 2000;                          // decompressed / compressed
inline constexpr std::size_t kZstdExpansionFloorBytes = std::size_t{256} << 20;  // 256 MiB

class ZstdReader {
 public:
  ZstdReader();
  ~ZstdReader();
  ZstdReader(const ZstdReader&) = delete;
  ZstdReader& operator=(const ZstdReader&) = delete;

  // Decompresses from `in`, appending to `out`, until `in` is used up or
  // about `max_out` bytes were appended (one zstd output block more at
  // most); returns how many bytes of `in` it consumed. Call again with the
  // rest of `in` (an empty view once all is consumed) while more_output().
  // Throws InputError (text without a file name; the caller adds it) on
  // damaged data or past kMaxZstdExpansion.
  std::size_t feed(std::string_view in, std::string& out, std::size_t max_out = kZstdDecodeStepBytes);
  // True when decoded bytes may still wait inside zstd for the input given.
  bool more_output() const { return more_output_; }
  // True when every frame fed so far is complete: false at the end of the
  // input means the file was cut short.
  bool at_frame_end() const { return frame_done_; }

 private:
  struct State;
  std::unique_ptr<State> state_;
  bool frame_done_ = true;
  bool more_output_ = false;
  std::size_t total_in_ = 0;
  std::size_t total_out_ = 0;
};

}  // namespace trajfuse
