// A JSONL input of one endless line (issue 17 item 3): both JSONL readers
// (predictor/json_io.hpp for predict, fuse, train-*, candidates; the
// evaluation's block reader) stop at kMaxJsonlLineBytes with exit 2 naming
// file and line, instead of holding gigabytes. The line is streamed through a
// pipe, so the test writes nothing to disk; `head -c` bounds it at 3 GB, far
// more than the memory the test would let a reader take.
#include <sys/stat.h>

#include <chrono>
#include <sstream>

#include "predictor/json_io.hpp"
#include "tests/hostile/hostile_support.hpp"

namespace trajfuse::hostile {
namespace {

using test::TempDir;

// 3 GB of 'a' without a newline, after one good sample line.
std::string endless_line_command(const std::string& first_line) {
  return "{ printf '%s\\n' '" + first_line + "'; tr '\\0' a < /dev/zero | head -c 3000000000; }";
}

TEST(HostileLineLimit, AnEndlessLineOnStdinIsRefusedAtTheLimit) {
  TempDir dir;
  const auto start = std::chrono::steady_clock::now();
  const auto r = test::run_command(endless_line_command(sample_line("a")) + " | timeout 20 " + test::cli_path() +
                                   " predict --predictor cv --samples - --out " + dir.file("p.jsonl"));
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  expect_refused(r, {"<stdin>:2:", "longer than 64 MiB"}, dir.file("p.jsonl"));
  EXPECT_LT(secs, 20.0);
}

TEST(HostileLineLimit, AnEndlessLineInAPipedFileIsRefusedByTheEvaluation) {
  TempDir dir;
  const std::string fifo = dir.file("samples.jsonl");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  test::write_file(dir.file("p.jsonl"), prediction_line("a") + "\n");
  // The writer is bounded too: if the reader never opened the FIFO it would wait forever.
  const std::string writer = "timeout 30 sh -c \"" + std::string("tr '\\\\0' a < /dev/zero | head -c 3000000000") +
                             " > " + fifo + "\" &";
  const auto r = test::run_command(writer + " timeout 20 " + test::cli_path() + " evaluate --samples " + fifo +
                                   " --predictions cv=" + dir.file("p.jsonl") + " --out " + dir.file("eval"));
  expect_refused(r, {fifo + ":1:", "longer than 64 MiB"}, dir.file("eval"));
}

TEST(HostileLineLimit, ALongLineWithinTheLimitReadsWhole) {
  // A line of a few pieces of the reader (64 KiB each) comes back byte for byte.
  std::string text;
  for (int i = 0; i < 200000; ++i) text += static_cast<char>('a' + i % 26);
  std::istringstream in("first\n" + text + "\n\nlast-without-newline");
  std::string line;
  ASSERT_TRUE(read_bounded_line(in, line));
  EXPECT_EQ(line, "first");
  ASSERT_TRUE(read_bounded_line(in, line));
  EXPECT_EQ(line, text);
  ASSERT_TRUE(read_bounded_line(in, line));
  EXPECT_EQ(line, "");
  ASSERT_TRUE(read_bounded_line(in, line));
  EXPECT_EQ(line, "last-without-newline");
  EXPECT_FALSE(read_bounded_line(in, line));

  // Exactly a piece (65535 bytes) then a newline: the boundary case of istream::getline.
  const std::string piece(65535, 'x');
  std::istringstream edge(piece + "\n" + piece);
  ASSERT_TRUE(read_bounded_line(edge, line));
  EXPECT_EQ(line, piece);
  ASSERT_TRUE(read_bounded_line(edge, line));
  EXPECT_EQ(line, piece);
  EXPECT_FALSE(read_bounded_line(edge, line));
}

}  // namespace
}  // namespace trajfuse::hostile
