// Evaluation cost (issue 6 target: 100,000 samples in <= 10 s including
// parsing). Two uses:
//   bench_eval --write-fixture DIR N   writes samples.jsonl, baseline.jsonl,
//                                      fused.jsonl for a timed `trajfuse evaluate`
//   bench_eval [benchmark flags]       in-process parse and score benchmarks
// The samples are realistic in size: 6 neighbours with 8-point histories and
// 6 lane centrelines of 20 points each, which evaluation must skip.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "eval/evaluation.hpp"
#include "eval/evaluation_input.hpp"
#include "predictor/json_io.hpp"

namespace {

using trajfuse::Point2;

struct Fixture {
  std::string samples, baseline, fused;
};

void append_point(std::string& s, const Point2& p) {
  s += "[" + trajfuse::format_double(p.x()) + "," + trajfuse::format_double(p.y()) + "]";
}

void append_points(std::string& s, const std::vector<Point2>& pts) {
  s += "[";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i) s += ",";
    append_point(s, pts[i]);
  }
  s += "]";
}

// Unicycle motion under constant (a, omega) from (p, theta, v), n points after p.
std::vector<Point2> roll(Point2 p, double& theta, double& v, double a, double omega, int n) {
  std::vector<Point2> out;
  for (int i = 0; i < n; ++i) {
    p += Point2(std::cos(theta), std::sin(theta)) * v * 0.5;
    v = std::max(0.0, v + a * 0.5);
    theta += omega * 0.5;
    out.push_back(p);
  }
  return out;
}

Fixture make_fixture(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.05);
  Fixture f;
  for (int i = 0; i < n; ++i) {
    const std::string id = "bench/" + std::to_string(i);
    double theta = u(rng) * 6.28, v = u(rng) < 0.05 ? 0.0 : 2.0 + u(rng) * 18.0;
    const double a = (u(rng) * 2 - 1) * 2.0, omega = (u(rng) * 2 - 1) * 0.3;
    Point2 start(u(rng) * 2000.0, u(rng) * 2000.0);
    std::vector<Point2> history = {start};
    auto rest = roll(start, theta, v, a, omega, 7);
    history.insert(history.end(), rest.begin(), rest.end());
    for (auto& p : history) p += Point2(noise(rng), noise(rng));
    const double theta_now = theta, v_now = v;
    const double a2 = a + (u(rng) * 2 - 1) * 1.5, omega2 = omega + (u(rng) * 2 - 1) * 0.2;
    const auto future = roll(history.back(), theta, v, a2, omega2, 6);

    std::string s = "{\"id\":\"" + id + "\",\"source\":\"sumo\",\"scene\":\"bench\",\"agent\":\"" +
                    std::to_string(i) + "\",\"t\":" + std::to_string(i) + ",\"dt\":0.5,\"history\":";
    append_points(s, history);
    s += ",\"future\":";
    append_points(s, future);
    s += ",\"heading\":" + trajfuse::format_double(theta_now) + ",\"size\":[4.5,1.9],\"neighbors\":[";
    for (int k = 0; k < 6; ++k) {
      if (k) s += ",";
      double th = u(rng) * 6.28, vv = u(rng) * 15.0;
      const Point2 p0 = history.back() + Point2(u(rng) * 80 - 40, u(rng) * 80 - 40);
      std::vector<Point2> nh = {p0};
      auto r = roll(p0, th, vv, 0.0, 0.0, 7);
      nh.insert(nh.end(), r.begin(), r.end());
      s += "{\"id\":\"n" + std::to_string(k) + "\",\"history\":";
      append_points(s, nh);
      s += ",\"heading\":" + trajfuse::format_double(th) + ",\"speed\":" + trajfuse::format_double(vv) +
           ",\"size\":[4.5,1.9]}";
    }
    s += "],\"map\":[";
    for (int k = 0; k < 6; ++k) {
      if (k) s += ",";
      std::vector<Point2> lane;
      for (int j = 0; j < 20; ++j) lane.push_back(history.front() + Point2(5.0 * j, 3.5 * k - 10));
      s += "{\"lane\":\"e" + std::to_string(i % 97) + "_" + std::to_string(k) + "\",\"centerline\":";
      append_points(s, lane);
      s += "}";
    }
    s += "],\"ego_future\":null,\"regime\":\"\"}\n";
    f.samples += s;

    // Baseline: 5 modes around the constant-velocity extrapolation.
    std::string b = "{\"id\":\"" + id + "\",\"modes\":[";
    std::vector<double> probs(5);
    double psum = 0;
    std::vector<std::vector<Point2>> modes;
    for (int m = 0; m < 5; ++m) {
      double th = theta_now, vv = v_now;
      modes.push_back(roll(history.back(), th, vv, (m - 2) * 0.8, (m - 2) * 0.05, 6));
      if (m) b += ",";
      append_points(b, modes.back());
      probs[m] = 0.2 + u(rng);
      psum += probs[m];
    }
    b += "],\"probs\":[";
    int best = 0;
    for (int m = 0; m < 5; ++m) {
      probs[m] /= psum;
      if (probs[m] > probs[best]) best = m;
      b += (m ? "," : "") + trajfuse::format_double(probs[m]);
    }
    b += "]}\n";
    f.baseline += b;

    // Fused: softmax weights; the trajectory moves part of the way to the truth.
    std::vector<double> w(6);
    double wsum = 0;
    for (auto& x : w) wsum += (x = std::exp(u(rng) * 2));
    std::string fr = "{\"id\":\"" + id + "\",\"weights\":[";
    for (int k = 0; k < 6; ++k) fr += (k ? "," : "") + trajfuse::format_double(w[k] / wsum);
    std::vector<Point2> fused;
    const double share = u(rng) * 0.6;
    for (int t = 0; t < 6; ++t) fused.push_back((1 - share) * modes[best][t] + share * future[t]);
    fr += "],\"fused\":";
    append_points(fr, fused);
    fr += ",\"baseline\":";
    append_points(fr, modes[best]);
    fr += "}\n";
    f.fused += fr;
  }
  return f;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string bench_dir() {
  static const std::string dir = [] {
    auto d = std::filesystem::temp_directory_path() / "trajfuse-bench-eval";
    std::filesystem::create_directories(d);
    const Fixture f = make_fixture(10000, 7);
    write_file((d / "samples.jsonl").string(), f.samples);
    write_file((d / "baseline.jsonl").string(), f.baseline);
    write_file((d / "fused.jsonl").string(), f.fused);
    return d.string();
  }();
  return dir;
}

void BM_ReadSamples10k(benchmark::State& state) {
  const std::string path = bench_dir() + "/samples.jsonl";
  const auto bytes = std::filesystem::file_size(path);
  for (auto _ : state) {
    auto set = trajfuse::read_eval_samples(path);
    benchmark::DoNotOptimize(set.records.data());
  }
  state.SetItemsProcessed(state.iterations() * 10000);
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(bytes));
}
BENCHMARK(BM_ReadSamples10k)->Unit(benchmark::kMillisecond);

void BM_EvaluateFusion10k(benchmark::State& state) {
  const std::string d = bench_dir();
  const auto samples = trajfuse::read_eval_samples(d + "/samples.jsonl");
  const auto baseline = trajfuse::read_prediction_set("baseline", d + "/baseline.jsonl");
  const auto fused = trajfuse::read_fused_set(d + "/fused.jsonl");
  const trajfuse::PredictorConfig pc;
  const trajfuse::EvalConfig ec;
  for (auto _ : state) {
    auto ev = trajfuse::evaluate_fusion(samples, baseline, fused, pc, ec);
    benchmark::DoNotOptimize(ev.groups.data());
  }
  state.SetItemsProcessed(state.iterations() * 10000);
}
BENCHMARK(BM_EvaluateFusion10k)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::strcmp(argv[1], "--write-fixture") == 0) {
    const std::filesystem::path dir = argv[2];
    std::filesystem::create_directories(dir);
    const Fixture f = make_fixture(std::stoi(argv[3]), 7);
    write_file((dir / "samples.jsonl").string(), f.samples);
    write_file((dir / "baseline.jsonl").string(), f.baseline);
    write_file((dir / "fused.jsonl").string(), f.fused);
    std::printf("wrote %s/{samples,baseline,fused}.jsonl\n", dir.string().c_str());
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
