// zstd decompression bombs (issue 17 item 3): a few KB of .zst that stand
// for a gigabyte. Both samples readers (predictor/json_io.hpp through the
// zstd stream, for export, predict, fuse, train-*; the evaluation's block
// reader) must stop with exit 2 naming the file, within seconds and without
// holding the expansion: a line past 64 MiB is refused by the line limit, a
// stream of blank lines by the expansion limit (predictor/zstd_stream.hpp,
// docs/validation.md "Limits"). Before the fix, both read a whole 64 KiB of
// input at once, that is the whole gigabyte, into memory: at main 2e8902b,
// `export samples` on the endless line took 2.1 GB and 17 s, on the blank
// lines 2.1 GB and 32 s, and exited 0.
#include <chrono>
#include <fstream>

#include "predictor/zstd_stream.hpp"
#include "tests/hostile/hostile_support.hpp"

namespace trajfuse::hostile {
namespace {

using test::TempDir;

// The sanitizer build (Makefile `san-build`) runs this suite too, for the
// memory safety of the decompression path; ASan and UBSan make the CLI
// several times slower, so there the child gets 120 s and the 20 s target
// is not asserted. The main build's ctest asserts it.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif
constexpr const char* kChildTimeout = kSanitized ? "timeout 120 " : "timeout 20 ";

constexpr std::size_t kBombBytes = std::size_t{1} << 30;  // 1 GiB decompressed
constexpr long kMaxRssKb = 400 * 1024;                    // far below the 1 GiB a reader that held it would take

// `bytes` copies of `fill`, after `prefix`, as one zstd frame (the project's
// own writer, zstd level 1).
void write_bomb(const std::string& path, const std::string& prefix, char fill, std::size_t bytes) {
  std::ofstream out(path, std::ios::binary);
  ZstdWriter w(out, 1, 24);
  w.write(prefix);
  const std::string piece(std::size_t{1} << 20, fill);
  for (std::size_t done = 0; done < bytes; done += piece.size()) w.write(piece);
  w.finish();
}

struct Timed {
  test::CommandResult result;
  double seconds = 0.0;
  long max_rss_kb = 0;
};

// Runs the CLI under `timeout` (kChildTimeout) and GNU time, which writes the peak
// resident memory to its own file so that stderr stays the CLI's.
Timed run_measured(const TempDir& dir, const std::string& args) {
  const std::string rss = dir.file("rss.txt");
  const auto start = std::chrono::steady_clock::now();
  Timed t;
  t.result = test::run_command("/usr/bin/time -f %M -o " + rss + " " + kChildTimeout + test::cli_path() + " " + args);
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The last line (GNU time writes "Command exited with non-zero status 2" before it).
  std::string text = test::read_file(rss);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  t.max_rss_kb = std::stol(text.substr(text.rfind('\n') + 1));
  return t;
}

void expect_bounded(const Timed& t) {
  // The target; unbounded readers took 17 s and 32 s (exit 0) at main.
  if (!kSanitized) {
    EXPECT_LT(t.seconds, 20.0);
  }
  EXPECT_LT(t.max_rss_kb, kMaxRssKb) << "peak resident memory " << t.max_rss_kb << " KB";
}

// The message names the file once, with the line the decoder stopped in.
void expect_file_named_once(const std::string& err, const std::string& file) {
  const auto first = err.find(file + ":");
  ASSERT_NE(first, std::string::npos) << err;
  EXPECT_EQ(err.find(file, first + file.size()), std::string::npos) << "named twice: " << err;
}

TEST(HostileZstdBomb, TheBombIsSmall) {
  // The premise of the cases below: the whole gigabyte fits in one 64 KiB
  // read of the compressed file.
  TempDir dir;
  write_bomb(dir.file("bomb.jsonl.zst"), "", '\0', kBombBytes);
  EXPECT_LT(std::filesystem::file_size(dir.file("bomb.jsonl.zst")), 64u * 1024u);
}

TEST(HostileZstdBomb, OneEndlessLineIsRefusedByTheLineLimit) {
  TempDir dir;
  const std::string bomb = dir.file("bomb.jsonl.zst");
  write_bomb(bomb, sample_line("a") + "\n", '\0', kBombBytes);
  const Timed t = run_measured(dir, "export samples --in " + bomb + " --out " + dir.file("out.jsonl"));
  expect_refused(t.result, {bomb + ":2:", "longer than 64 MiB"}, dir.file("out.jsonl"));
  expect_bounded(t);
}

TEST(HostileZstdBomb, OneEndlessLineIsRefusedByTheEvaluation) {
  TempDir dir;
  const std::string bomb = dir.file("bomb.jsonl.zst");
  write_bomb(bomb, sample_line("a") + "\n", '\0', kBombBytes);
  test::write_file(dir.file("p.jsonl"), prediction_line("a") + "\n");
  const Timed t = run_measured(dir, "evaluate --samples " + bomb + " --predictions cv=" + dir.file("p.jsonl") +
                                        " --out " + dir.file("eval"));
  expect_refused(t.result, {bomb + ":2:", "longer than 64 MiB"}, dir.file("eval"));
  expect_bounded(t);
}

TEST(HostileZstdBomb, AGigabyteOfBlankLinesIsRefusedByTheExpansionLimit) {
  // Under ASan the 256 MiB of blank lines before the limit took 32 s to over
  // 120 s from run to run; the main build runs this case with its 20 s target.
  if (kSanitized) GTEST_SKIP() << "too slow under ASan; run by the main build";
  TempDir dir;
  const std::string bomb = dir.file("blank.jsonl.zst");
  write_bomb(bomb, sample_line("a") + "\n", '\n', kBombBytes);
  const Timed t = run_measured(dir, "export samples --in " + bomb + " --out " + dir.file("out.jsonl"));
  expect_refused(t.result, {bomb + ":", "expands more than 2000x", "decompression bomb"}, dir.file("out.jsonl"));
  expect_file_named_once(t.result.err, bomb);
  expect_bounded(t);

  test::write_file(dir.file("p.jsonl"), prediction_line("a") + "\n");
  const Timed e = run_measured(dir, "evaluate --samples " + bomb + " --predictions cv=" + dir.file("p.jsonl") +
                                        " --out " + dir.file("eval"));
  expect_refused(e.result, {bomb + ":", "expands more than 2000x"}, dir.file("eval"));
  expect_file_named_once(e.result.err, bomb);
  expect_bounded(e);
}

TEST(HostileZstdBomb, FeedStopsAtItsStepAndResumes) {
  // The decoder's own contract: at most a step (plus one zstd block) a call,
  // all of it in the end, nothing lost between calls.
  TempDir dir;
  const std::string path = dir.file("z.zst");
  constexpr std::size_t kBytes = 40u << 20;
  write_bomb(path, "", 'x', kBytes);
  const std::string compressed = test::read_file(path);
  ZstdReader reader;
  std::string out;
  std::size_t used = 0, total = 0, calls = 0;
  do {
    out.clear();
    used += reader.feed(std::string_view(compressed).substr(used), out, 1u << 20);
    EXPECT_LE(out.size(), (1u << 20) + (1u << 17) + 1);
    EXPECT_EQ(out.find_first_not_of('x'), std::string::npos);
    total += out.size();
    ++calls;
  } while (used < compressed.size() || reader.more_output());
  EXPECT_EQ(total, kBytes);
  EXPECT_TRUE(reader.at_frame_end());
  EXPECT_GE(calls, 40u);
}

}  // namespace
}  // namespace trajfuse::hostile
