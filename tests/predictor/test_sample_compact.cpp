// The compact samples file (predictor/sample_compact.hpp): reading gives back
// exactly what was written (compared as the JSONL text, the strictest
// equality there is), damaged or cut-short files are input errors naming the
// file, and the plain forms keep reading as before.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <regex>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/lane_cut.hpp"
#include "predictor/sample_compact.hpp"
#include "predictor/sample_reader.hpp"
#include "predictor/zstd_stream.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

using test::read_file;
using test::TempDir;
using test::write_file;

// Two lanes of a made-up network: a bent one and a straight one.
const std::vector<Point2> kLaneA = {{0.0, 0.0}, {30.5, 1.25}, {61.0, 20.0}};
const std::vector<Point2> kLaneB = {{100.0, -3.0}, {100.0, 80.0}};

const std::vector<Point2>* shapes(const std::string& lane) {
  if (lane == "a_0") return &kLaneA;
  if (lane == "b_0") return &kLaneB;
  return nullptr;
}

// A sample with the cuts its map entries were made with (one per entry; an
// entry without a cut has a cut of another lane name, which the writer skips).
struct CutSample {
  Sample sample;
  std::vector<LaneCut> cuts;
};

void add_cut(CutSample& c, const std::string& lane, const std::vector<Point2>& shape, double from, double to) {
  c.sample.map.push_back({lane, cut_polyline(shape, arc_lengths(shape), from, to, 2.0)});
  c.cuts.push_back({lane, from, to, 2.0});
}

// Samples with every kind of map entry: cuts of known lanes, a cut of a lane
// the writer has no shape for, plain centrelines, and random doubles so that
// any rounding on the way shows.
std::vector<CutSample> make_samples(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1000.0, 1000.0), s(0.0, 40.0);
  std::vector<CutSample> out;
  for (int i = 0; i < n; ++i) {
    CutSample c;
    Sample& x = c.sample;
    x.id = "scene/1/v" + std::to_string(i % 7) + "/" + std::to_string(500 * i);
    x.source = "sumo";
    x.scene = i < n / 2 ? "scene/1" : "scene/2";
    x.agent = "v" + std::to_string(i % 7);
    x.t = 0.5 * i;
    for (int k = 0; k < 8; ++k) x.history.emplace_back(u(rng), u(rng));
    for (int k = 0; k < 6; ++k) x.future.emplace_back(u(rng), u(rng));
    x.heading = u(rng) / 1000.0;
    x.length = 4.5;
    x.width = 1.8;
    Neighbor nb;
    nb.id = "w";
    nb.history = {x.history[6], x.history[7]};
    nb.speed = s(rng);
    x.neighbors.push_back(nb);
    const double from = s(rng);
    add_cut(c, "a_0", kLaneA, from, std::min(from + 50.0, arc_lengths(kLaneA).back()));
    add_cut(c, "b_0", kLaneB, 0.0, s(rng) + 1.0);
    add_cut(c, "unknown_0", kLaneA, 1.0, 9.0);  // no shape: stays points
    x.map.push_back({"plain_0", {{u(rng), u(rng)}, {u(rng), u(rng)}}});
    c.cuts.push_back({"not_plain_0", 0.0, 1.0, 2.0});
    if (i % 3 == 0) x.ego_future = x.future;
    x.regime = "cv";
    out.push_back(std::move(c));
  }
  return out;
}

std::string jsonl_of(const std::vector<Sample>& samples) {
  std::string text;
  for (const auto& s : samples) text += dump_json(sample_to_json(s)) + "\n";
  return text;
}

std::string jsonl_of(const std::vector<CutSample>& samples) {
  std::string text;
  for (const auto& c : samples) text += dump_json(sample_to_json(c.sample)) + "\n";
  return text;
}

void write_compact(const std::string& path, const std::vector<CutSample>& samples) {
  AtomicFileWriter file(path);
  CompactSampleWriter w(file.stream(), shapes);
  for (const auto& c : samples) w.write(c.sample, c.cuts);
  w.finish();
  file.commit();
}

// The decompressed lines of a compact file, as stored.
std::vector<std::string> stored_lines(const std::string& path) {
  JsonlReader r(path);
  std::vector<std::string> lines;
  nlohmann::json j;
  while (r.next(j)) lines.push_back(j.dump());
  return lines;
}

TEST(CompactSamples, ReadingGivesBackTheWrittenSamplesByteForByte) {
  TempDir dir;
  const auto samples = make_samples(40, 1);
  write_compact(dir.file("s.jsonl.zst"), samples);
  EXPECT_EQ(jsonl_of(read_samples(dir.file("s.jsonl.zst"))), jsonl_of(samples));

  // What is stored: one header, each (scene, lane) shape once (2 scenes x
  // 2 known lanes), cuts for the known lanes, points for the rest.
  const auto lines = stored_lines(dir.file("s.jsonl.zst"));
  ASSERT_EQ(lines.size(), 1U + 4U + samples.size());
  EXPECT_NE(lines[0].find(kCompactSamplesFormat), std::string::npos);
  std::size_t shapes_seen = 0, cuts = 0;
  for (const auto& l : lines) {
    if (l.find("\"lane_shape\"") != std::string::npos) ++shapes_seen;
    for (std::size_t p = l.find("\"cut\""); p != std::string::npos; p = l.find("\"cut\"", p + 1)) ++cuts;
  }
  EXPECT_EQ(shapes_seen, 4U);
  EXPECT_EQ(cuts, 2 * samples.size());
}

TEST(CompactSamples, ACutThatDoesNotReproduceItsPointsIsStoredAsPoints) {
  TempDir dir;
  auto samples = make_samples(2, 2);
  samples[0].sample.map[0].points[1].x() += 1e-12;  // no longer what the cut gives
  write_compact(dir.file("s.zst"), samples);
  EXPECT_EQ(jsonl_of(read_samples(dir.file("s.zst"))), jsonl_of(samples));
  std::string first;
  for (const auto& l : stored_lines(dir.file("s.zst"))) {
    if (l.find(samples[0].sample.id) != std::string::npos) first = l;
  }
  ASSERT_FALSE(first.empty());
  // nlohmann's dump orders keys: a cut entry reads {"cut":[...],"lane":"a_0"}.
  EXPECT_FALSE(std::regex_search(first, std::regex(R"("cut":\[[^\]]*\],"lane":"a_0")"))) << first;
  EXPECT_TRUE(std::regex_search(first, std::regex(R"("cut":\[[^\]]*\],"lane":"b_0")"))) << first;
}

TEST(CompactSamples, ConcatenatedFilesReadAsBothInOrder) {
  TempDir dir;
  const auto a = make_samples(10, 3);
  auto b = make_samples(12, 4);
  for (auto& c : b) c.sample.id = "b/" + c.sample.id;  // a samples file's ids are unique (docs/validation.md)
  write_compact(dir.file("a.zst"), a);
  write_compact(dir.file("b.zst"), b);
  write_file(dir.file("ab.zst"), read_file(dir.file("a.zst")) + read_file(dir.file("b.zst")));
  EXPECT_EQ(jsonl_of(read_samples(dir.file("ab.zst"))), jsonl_of(a) + jsonl_of(b));
}

TEST(CompactSamples, PlainJsonlAndZstdCompressedJsonlStillRead) {
  TempDir dir;
  const std::string text = jsonl_of(make_samples(20, 5));
  write_file(dir.file("s.jsonl"), text);
  EXPECT_EQ(jsonl_of(read_samples(dir.file("s.jsonl"))), text);
  {
    std::ofstream out(dir.file("s.jsonl.zst"), std::ios::binary);
    ZstdWriter z(out, 3, 20);
    z.write(text);
    z.finish();
  }
  EXPECT_TRUE(has_zstd_magic(read_file(dir.file("s.jsonl.zst"))));
  EXPECT_EQ(jsonl_of(read_samples(dir.file("s.jsonl.zst"))), text);
}

// The message must name the file; the type must be InputError (exit 2).
// `where` is the file, or "file:line" when the line is known.
void expect_input_error_naming(const std::string& path, const std::string& what, const std::string& where = "") {
  try {
    read_samples(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(where.empty() ? path : where, 0), 0U) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(CompactSamples, TruncatedOrDamagedFilesAreInputErrorsNamingTheFile) {
  TempDir dir;
  write_compact(dir.file("s.zst"), make_samples(60, 6));
  const std::string bytes = read_file(dir.file("s.zst"));
  ASSERT_GT(bytes.size(), 200U);

  write_file(dir.file("cut.zst"), bytes.substr(0, bytes.size() - 7));
  expect_input_error_naming(dir.file("cut.zst"), "truncated");

  // A changed byte: the frame checksum, the block decoder or the JSON
  // parser of a damaged line catches it, whichever comes first.
  std::string damaged = bytes;
  damaged[damaged.size() / 2] = static_cast<char>(damaged[damaged.size() / 2] ^ 0x5A);
  write_file(dir.file("bad.zst"), damaged);
  expect_input_error_naming(dir.file("bad.zst"), "");

  // The 4-byte magic alone: a frame that never started.
  write_file(dir.file("magic.zst"), bytes.substr(0, 4));
  expect_input_error_naming(dir.file("magic.zst"), "");
}

TEST(CompactSamples, UnknownLaneOrFormatIsAnInputErrorNamingTheLine) {
  TempDir dir;
  const std::string header = std::string("{\"format\":\"") + kCompactSamplesFormat + "\"}\n";
  const std::string sample =
      "{\"id\":\"x\",\"scene\":\"s\",\"history\":[[0,0],[1,0]],\"map\":[{\"lane\":\"q\",\"cut\":[0,4,2]}]}\n";
  write_file(dir.file("lane.jsonl"), header + sample);
  expect_input_error_naming(dir.file("lane.jsonl"), "lane 'q'", dir.file("lane.jsonl") + ":2");
  write_file(dir.file("fmt.jsonl"), "{\"format\":\"trajfuse.samples-compact/9\"}\n" + sample);
  expect_input_error_naming(dir.file("fmt.jsonl"), "samples-compact/9", dir.file("fmt.jsonl") + ":1");
  // A cut that would ask for 1e12 points.
  write_file(dir.file("big.jsonl"),
             header + "{\"lane_shape\":{\"scene\":\"s\",\"lane\":\"q\",\"points\":[[0,0],[1,0]]}}\n" +
                 "{\"id\":\"x\",\"scene\":\"s\",\"history\":[[0,0],[1,0]],\"map\":[{\"lane\":\"q\",\"cut\":[0,1e6,1e-6]}]}\n");
  expect_input_error_naming(dir.file("big.jsonl"), "map.cut", dir.file("big.jsonl") + ":3");
}

TEST(CompactSamples, SkipCompactRecordKnowsHeaderAndLaneLinesOnly) {
  EXPECT_TRUE(skip_compact_record(std::string("{\"format\":\"") + kCompactSamplesFormat + "\",\"samples\":\"x\"}"));
  EXPECT_TRUE(skip_compact_record("{\"lane_shape\":{\"lane\":\"a\"}}"));
  EXPECT_FALSE(skip_compact_record("{\"id\":\"x\",\"history\":[]}"));
  EXPECT_THROW(skip_compact_record("{\"format\":\"trajfuse.samples-compact/0\"}"), InputError);
}

}  // namespace
}  // namespace trajfuse
