// The direct sample serialiser (predictor/sample_json.hpp) against the tree
// path it replaces: dump_json(sample_to_json(s)) is the independent
// reference, compared byte for byte on randomised samples with the values
// where number and string printing differ most (integral doubles, -0, the
// extremes of the exponent range, escapes, multi-byte UTF-8), and on the
// compact form's cut entries. A failure prints the first differing sample.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/sample_json.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

// Doubles whose printing is easy to get wrong; random ones fill the rest.
const double kEdges[] = {0.0,     -0.0,    1.0,      -1.0,     2.0,       100.0,   1e15,    1e16,   1e17,
                         1e21,    1e22,    1e300,    -1e300,   1e-300,    5e-324,  DBL_MIN, DBL_MAX, -DBL_MAX,
                         0.1,     0.5,     1.0 / 3,  2.0 / 3,  123456789012345678.0, 9007199254740993.0,
                         0.30000000000000004, 1e-7,  4.35,    1e-5,     -2.5e-10};

const char* const kStrings[] = {"",
                                "v12",
                                "scene/1/veh.7#3/1500",
                                "quote\"inside",
                                "back\\slash",
                                "tab\tnew\nline\rcr",
                                "ctrl\x01\x02\x1f end",
                                "del\x7f",
                                "caf\xc3\xa9",
                                "\xe6\x97\xa5\xe6\x9c\xac",
                                "emoji \xf0\x9f\x9a\x97",
                                "/slash/ and <html> & 'apos'"};

class SampleMaker {
 public:
  explicit SampleMaker(std::uint64_t seed) : rng_(seed) {}

  // `bounded`: values a reader accepts (|x| <= kMaxCoordinate, sizes and
  // speeds plausible), for the read-back test; otherwise any finite double.
  Sample make(bool bounded) {
    Sample s;
    s.id = text();
    s.source = text();
    s.scene = text();
    s.agent = text();
    s.t = value(bounded);
    s.dt = bounded ? 0.5 : value(false);
    s.history = pts(count(9), bounded);
    s.future = pts(count(7), bounded);
    s.heading = value(bounded);
    s.length = bounded ? 4.5 : value(false);
    s.width = bounded ? 1.8 : value(false);
    for (int n = count(6); n > 0; --n) {
      Neighbor nb;
      nb.id = text();
      nb.history = pts(count(9), bounded);
      nb.heading = value(bounded);
      nb.speed = bounded ? std::abs(value(true)) / 1e5 : value(false);
      nb.length = bounded ? 12.0 : value(false);
      nb.width = bounded ? 2.5 : value(false);
      s.neighbors.push_back(std::move(nb));
    }
    for (int m = count(5); m > 0; --m) s.map.push_back({text(), pts(count(12), bounded)});
    if (coin()) s.ego_future = pts(count(7), bounded);
    s.regime = coin() ? "cv" : text();
    return s;
  }

  double value(bool bounded) {
    double v;
    switch (std::uniform_int_distribution<int>(0, 3)(rng_)) {
      case 0:
        v = kEdges[std::uniform_int_distribution<std::size_t>(0, std::size(kEdges) - 1)(rng_)];
        break;
      case 1:  // integral values, printed without a fraction
        v = static_cast<double>(std::uniform_int_distribution<int>(-100000, 100000)(rng_));
        break;
      case 2:  // any bit pattern that is a finite double
        do {
          const std::uint64_t bits = rng_();
          std::memcpy(&v, &bits, sizeof v);
        } while (!std::isfinite(v));
        break;
      default:
        v = std::uniform_real_distribution<double>(-5000.0, 5000.0)(rng_);
    }
    if (bounded && !(std::abs(v) <= kMaxBounded)) v = std::fmod(v, kMaxBounded);
    return v;
  }

 private:
  static constexpr double kMaxBounded = 999.0;  // within every reader check (headings too)
  int count(int below) { return std::uniform_int_distribution<int>(0, below - 1)(rng_); }
  bool coin() { return rng_() % 2 == 0; }
  std::string text() {
    std::string s = kStrings[std::uniform_int_distribution<std::size_t>(0, std::size(kStrings) - 1)(rng_)];
    return coin() ? s : s + std::to_string(rng_() % 1000);
  }
  std::vector<Point2> pts(int n, bool bounded) {
    std::vector<Point2> out;
    for (int i = 0; i < n; ++i) out.emplace_back(value(bounded), value(bounded));
    return out;
  }
  std::mt19937_64 rng_;
};

std::string direct(const Sample& s) {
  std::string out;
  append_sample_json(out, s);
  return out;
}

TEST(SampleJson, EdgeDoublesPrintAsTheTreePath) {
  // Each edge value alone in every numeric field kind, so that a mismatch
  // names the value.
  for (const double v : kEdges) {
    Sample s;
    s.id = "x";
    s.t = v;
    s.heading = v;
    s.length = v;
    s.history = {Point2(v, -v)};
    s.neighbors.push_back({"n", {Point2(v, v)}, v, v, v, v});
    EXPECT_EQ(direct(s), dump_json(sample_to_json(s))) << "value " << format_double(v);
  }
}

TEST(SampleJson, RandomSamplesAreByteForByteTheTreePath) {
  SampleMaker maker(20261218);
  for (int i = 0; i < 3000; ++i) {
    const Sample s = maker.make(false);
    const std::string want = dump_json(sample_to_json(s));
    const std::string got = direct(s);
    ASSERT_EQ(got, want) << "sample " << i;
  }
}

TEST(SampleJson, AppendsWithoutTouchingWhatTheBufferHeld) {
  SampleMaker maker(7);
  const Sample a = maker.make(false), b = maker.make(false);
  std::string buffer = "prefix";
  append_sample_json(buffer, a);
  append_sample_json(buffer, b);
  EXPECT_EQ(buffer, "prefix" + dump_json(sample_to_json(a)) + dump_json(sample_to_json(b)));
}

TEST(SampleJson, CutEntriesAreTheCompactWritersTreeForm) {
  // The reference builds the compact line as the writer did before
  // (sample_to_json, then map[i] replaced by {"lane", "cut"}).
  SampleMaker maker(99);
  for (int i = 0; i < 500; ++i) {
    Sample s = maker.make(false);
    std::vector<LaneCut> cuts;
    for (const auto& lane : s.map) cuts.push_back({lane.lane, maker.value(false), maker.value(false), maker.value(false)});
    std::vector<const LaneCut*> which(s.map.size(), nullptr);
    nlohmann::ordered_json tree = sample_to_json(s);
    for (std::size_t k = 0; k < s.map.size(); ++k) {
      if ((i + k) % 2 == 0) continue;
      which[k] = &cuts[k];
      tree["map"][k] = nlohmann::ordered_json{{"lane", s.map[k].lane}, {"cut", {cuts[k].from, cuts[k].to, cuts[k].spacing}}};
    }
    std::string got;
    append_sample_json(got, s, which);
    ASSERT_EQ(got, dump_json(tree)) << "sample " << i;
  }
}

TEST(SampleJson, NonFiniteNumbersAreRefusedAsByTheTreePath) {
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()}) {
    Sample s;
    s.id = "x";
    s.neighbors.push_back({"n", {Point2(1.0, bad)}, 0.0, 0.0, 1.0, 1.0});
    EXPECT_THROW(dump_json(sample_to_json(s)), InputError);
    EXPECT_THROW(direct(s), InputError);
  }
}

TEST(SampleJson, InvalidUtf8IsRefusedAsByTheTreePath) {
  Sample s;
  s.id = "bad\xff";
  EXPECT_THROW(dump_json(sample_to_json(s)), nlohmann::json::type_error);
  EXPECT_THROW(direct(s), nlohmann::json::type_error);
}

void expect_same_points(const std::vector<Point2>& a, const std::vector<Point2>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    // == rather than bits: -0 is written "-0", which JSON reads as integer 0.
    EXPECT_EQ(a[i].x(), b[i].x());
    EXPECT_EQ(a[i].y(), b[i].y());
  }
}

TEST(SampleJson, WrittenFilesReadBackEqual) {
  test::TempDir dir;
  SampleMaker maker(3);
  std::vector<Sample> samples;
  for (int i = 0; i < 300; ++i) {
    Sample s = maker.make(true);
    s.id = "s" + std::to_string(i) + s.id;  // unique, as the reader demands
    s.history.resize(8, Point2(1.0, 2.0));  // one shape per file
    s.future.resize(6, Point2(3.0, 4.0));
    samples.push_back(std::move(s));
  }
  write_samples(dir.file("s.jsonl"), samples);
  std::string tree_text;
  for (const auto& s : samples) tree_text += dump_json(sample_to_json(s)) + "\n";
  EXPECT_EQ(test::read_file(dir.file("s.jsonl")), tree_text);

  const auto back = read_samples(dir.file("s.jsonl"));
  ASSERT_EQ(back.size(), samples.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    const Sample &a = back[i], &b = samples[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.source, b.source);
    EXPECT_EQ(a.scene, b.scene);
    EXPECT_EQ(a.agent, b.agent);
    EXPECT_EQ(a.t, b.t);
    EXPECT_EQ(a.heading, b.heading);
    expect_same_points(a.history, b.history);
    expect_same_points(a.future, b.future);
    ASSERT_EQ(a.neighbors.size(), b.neighbors.size());
    for (std::size_t k = 0; k < a.neighbors.size(); ++k) {
      EXPECT_EQ(a.neighbors[k].id, b.neighbors[k].id);
      expect_same_points(a.neighbors[k].history, b.neighbors[k].history);
      EXPECT_EQ(a.neighbors[k].speed, b.neighbors[k].speed);
    }
    ASSERT_EQ(a.map.size(), b.map.size());
    for (std::size_t k = 0; k < a.map.size(); ++k) {
      EXPECT_EQ(a.map[k].lane, b.map[k].lane);
      expect_same_points(a.map[k].points, b.map[k].points);
    }
    ASSERT_EQ(a.ego_future.has_value(), b.ego_future.has_value());
    if (a.ego_future) expect_same_points(*a.ego_future, *b.ego_future);
    EXPECT_EQ(a.regime, b.regime);
  }
}

TEST(SampleJson, SampleLineEndsInOneNewline) {
  SampleMaker maker(5);
  const Sample s = maker.make(false);
  std::ostringstream out;
  std::string buffer = "stale text from the last sample";
  write_sample_line(out, s, buffer);
  EXPECT_EQ(out.str(), dump_json(sample_to_json(s)) + "\n");
}

}  // namespace
}  // namespace trajfuse
