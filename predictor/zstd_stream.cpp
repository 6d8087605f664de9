#include "predictor/zstd_stream.hpp"

#include <zstd.h>

#include <algorithm>
#include <streambuf>
#include <vector>

#include "predictor/errors.hpp"

namespace trajfuse {

bool has_zstd_magic(std::string_view b) {
  return b.size() >= 4 && static_cast<unsigned char>(b[0]) == 0x28 && static_cast<unsigned char>(b[1]) == 0xB5 &&
         static_cast<unsigned char>(b[2]) == 0x2F && static_cast<unsigned char>(b[3]) == 0xFD;
}

namespace {
void check(std::size_t code, const char* what) {
  if (ZSTD_isError(code)) throw RuntimeFailure(std::string("zstd: ") + what + ": " + ZSTD_getErrorName(code));
}
}  // namespace

struct ZstdWriter::State {
  ZSTD_CCtx* cctx = nullptr;
  std::vector<char> buffer;
  ~State() { ZSTD_freeCCtx(cctx); }
};

ZstdWriter::ZstdWriter(std::ostream& out, int level, int window_log) : state_(std::make_unique<State>()), out_(out) {
  state_->cctx = ZSTD_createCCtx();
  if (state_->cctx == nullptr) throw RuntimeFailure("zstd: cannot create a compression context");
  check(ZSTD_CCtx_setParameter(state_->cctx, ZSTD_c_compressionLevel, level), "compression level");
  check(ZSTD_CCtx_setParameter(state_->cctx, ZSTD_c_windowLog, window_log), "window log");
  check(ZSTD_CCtx_setParameter(state_->cctx, ZSTD_c_checksumFlag, 1), "checksum flag");
  state_->buffer.resize(ZSTD_CStreamOutSize());
}

ZstdWriter::~ZstdWriter() = default;

void ZstdWriter::write(std::string_view bytes) {
  ZSTD_inBuffer in{bytes.data(), bytes.size(), 0};
  while (in.pos < in.size) {
    ZSTD_outBuffer o{state_->buffer.data(), state_->buffer.size(), 0};
    check(ZSTD_compressStream2(state_->cctx, &o, &in, ZSTD_e_continue), "compressing");
    out_.write(state_->buffer.data(), static_cast<std::streamsize>(o.pos));
  }
}

void ZstdWriter::finish() {
  ZSTD_inBuffer in{nullptr, 0, 0};
  std::size_t left = 0;
  do {
    ZSTD_outBuffer o{state_->buffer.data(), state_->buffer.size(), 0};
    left = ZSTD_compressStream2(state_->cctx, &o, &in, ZSTD_e_end);
    check(left, "ending the frame");
    out_.write(state_->buffer.data(), static_cast<std::streamsize>(o.pos));
  } while (left != 0);
}

struct ZstdReader::State {
  ZSTD_DCtx* dctx = nullptr;
  std::vector<char> buffer;
  ~State() { ZSTD_freeDCtx(dctx); }
};

ZstdReader::ZstdReader() : state_(std::make_unique<State>()) {
  state_->dctx = ZSTD_createDCtx();
  if (state_->dctx == nullptr) throw RuntimeFailure("zstd: cannot create a decompression context");
  // Accept the writer's window (ZstdWriter, up to 2^27) but refuse a frame
  // that would ask for more memory than that.
  check(ZSTD_DCtx_setParameter(state_->dctx, ZSTD_d_windowLogMax, 27), "window log");
  state_->buffer.resize(ZSTD_DStreamOutSize());
}

ZstdReader::~ZstdReader() = default;

std::size_t ZstdReader::feed(std::string_view bytes, std::string& out, std::size_t max_out) {
  ZSTD_inBuffer in{bytes.data(), bytes.size(), 0};
  const std::size_t start = out.size();
  for (;;) {
    ZSTD_outBuffer o{state_->buffer.data(), state_->buffer.size(), 0};
    const std::size_t taken = in.pos;
    const std::size_t r = ZSTD_decompressStream(state_->dctx, &o, &in);
    if (ZSTD_isError(r)) throw InputError(std::string("damaged zstd data (") + ZSTD_getErrorName(r) + ")");
    out.append(state_->buffer.data(), o.pos);
    // A call that found nothing to do (empty input after a frame's end)
    // answers with the next frame's header size: not a frame cut short.
    if (o.pos > 0 || in.pos > taken) frame_done_ = r == 0;
    // A full output buffer may leave decoded bytes inside zstd: call again.
    more_output_ = o.pos == o.size;
    if (in.pos == in.size && !more_output_) break;
    if (out.size() - start >= max_out) {
      // Stopped at the step: zstd may hold input it took but has not decoded.
      more_output_ = true;
      break;
    }
  }
  total_in_ += in.pos;
  total_out_ += out.size() - start;
  if (total_out_ > kZstdExpansionFloorBytes && total_out_ / kMaxZstdExpansion > total_in_) {
    throw InputError("zstd data expands more than " + std::to_string(kMaxZstdExpansion) + "x (" +
                     std::to_string(total_in_) + " bytes to over " + std::to_string(total_out_ >> 20) +
                     " MiB): a decompression bomb, not a samples file (kMaxZstdExpansion)");
  }
  return in.pos;
}

namespace {

// Decompresses what it reads from `source` (the file's own buffer). Its
// errors name neither the file nor the line: the reader of the stream
// (JsonlReader) prefixes both, so that the file is named once.
class ZstdStreambuf : public std::streambuf {
 public:
  explicit ZstdStreambuf(std::streambuf* source) : source_(source), in_(1 << 16) {}

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    out_.clear();
    // Decoded one step at a time (ZstdReader::feed), never a whole chunk of
    // input at once: 64 KiB of zstd can stand for gigabytes.
    while (out_.empty()) {
      if (in_pos_ == in_len_ && !reader_.more_output()) {
        const std::streamsize got = source_->sgetn(in_.data(), static_cast<std::streamsize>(in_.size()));
        if (got <= 0) {
          if (!reader_.at_frame_end()) {
            throw InputError("truncated zstd stream (the file ends inside a compressed frame)");
          }
          return traits_type::eof();
        }
        in_pos_ = 0;
        in_len_ = static_cast<std::size_t>(got);
      }
      in_pos_ += reader_.feed(std::string_view(in_.data() + in_pos_, in_len_ - in_pos_), out_);
    }
    setg(out_.data(), out_.data(), out_.data() + out_.size());
    return traits_type::to_int_type(*gptr());
  }

 private:
  std::streambuf* source_;
  std::vector<char> in_;
  std::size_t in_pos_ = 0, in_len_ = 0;  // the part of in_ not yet given to zstd
  std::string out_;
  ZstdReader reader_;
};

// An ifstream whose reads go through ZstdStreambuf, so that every caller of
// open_input_file keeps one stream type.
class ZstdFile : public std::ifstream {
 public:
  explicit ZstdFile(const std::string& path) : std::ifstream(path, std::ios::binary), zbuf_(std::ifstream::rdbuf()) {
    std::istream::rdbuf(&zbuf_);
    // Lets the InputError of a damaged file out of getline instead of a
    // silent end of input.
    exceptions(std::ios::badbit);
  }

 private:
  ZstdStreambuf zbuf_;
};

}  // namespace

std::unique_ptr<std::ifstream> open_input_file(const std::string& path) {
  auto file = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*file) return file;
  char magic[4] = {0, 0, 0, 0};
  const std::streamsize got = file->rdbuf()->sgetn(magic, 4);
  if (has_zstd_magic(std::string_view(magic, static_cast<std::size_t>(got)))) return std::make_unique<ZstdFile>(path);
  file->rdbuf()->pubseekpos(0);
  return file;
}

}  // namespace trajfuse
