"""Times trajfuse.candidates on 10,000 agents against the C++ benchmark
BM_CandidatesBatch10k (bench/bench_candidates.cpp) in the same run.

The histories follow the same recipe as the C++ benchmark (speeds 0-30 m/s,
accelerations +-4 m/s^2, yaw rates +-0.5 rad/s, 0.2 m noise, 8 points); the
EKF's cost does not depend on the values, only on their count. The Python
figure includes everything a caller pays: argument checks, the copy in, the
output arrays.

  PYTHONPATH=build-lib/python /usr/bin/python3 bench/bench_python_candidates.py \
      --cxx-bench build-lib/bench/bench_candidates
"""
import argparse
import json
import statistics
import subprocess
import time

import numpy as np

import trajfuse


def make_histories(n, seed=1):
    rng = np.random.default_rng(seed)
    theta = rng.uniform(0, 6.28, n)
    v = rng.uniform(0, 30, n)
    a = rng.uniform(-4, 4, n)
    omega = rng.uniform(-0.5, 0.5, n)
    p = rng.uniform(0, 100, (n, 2))
    out = np.empty((n, 8, 2))
    for i in range(8):
        out[:, i] = p + rng.normal(0, 0.2, (n, 2))
        p = p + np.stack([np.cos(theta), np.sin(theta)], axis=1) * (v * 0.5)[:, None]
        v = np.maximum(0.0, v + a * 0.5)
        theta = theta + omega * 0.5
    return out


def time_python(histories, repetitions):
    trajfuse.candidates(histories)  # warm-up: page in the module and the output allocations
    times = []
    for _ in range(repetitions):
        t0 = time.perf_counter()
        trajfuse.candidates(histories)
        times.append(time.perf_counter() - t0)
    return times


def time_cxx(binary, repetitions):
    r = subprocess.run([binary, "--benchmark_filter=BM_CandidatesBatch10k$", "--benchmark_format=json",
                        "--benchmark_repetitions=%d" % repetitions, "--benchmark_report_aggregates_only=true"],
                       capture_output=True, text=True, check=True)
    for b in json.loads(r.stdout)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            assert b["time_unit"] == "ms"
            return b["real_time"] / 1000.0
    raise RuntimeError("no median in the benchmark output")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--agents", type=int, default=10000)
    ap.add_argument("--repetitions", type=int, default=30)
    ap.add_argument("--cxx-bench", help="path to bench_candidates, to compare in the same run")
    args = ap.parse_args()
    histories = make_histories(args.agents)
    times = time_python(histories, args.repetitions)
    py_median = statistics.median(times)
    print("trajfuse.candidates, %d agents: median %.3f ms (min %.3f ms) over %d runs, %.3f us/agent"
          % (args.agents, py_median * 1e3, min(times) * 1e3, len(times), py_median / args.agents * 1e6))
    if args.cxx_bench:
        if args.agents != 10000:
            raise SystemExit("the C++ benchmark runs 10,000 agents: use --agents 10000")
        cxx = time_cxx(args.cxx_bench, 5)
        print("C++ BM_CandidatesBatch10k: median %.3f ms over 5 repetitions" % (cxx * 1e3))
        print("ratio Python / C++: %.2f (target <= 2)" % (py_median / cxx))


if __name__ == "__main__":
    main()
