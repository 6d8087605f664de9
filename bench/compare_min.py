#!/usr/bin/python3
"""Compare Google Benchmark binaries on a noisy machine: run them in turn,
ROUNDS times, and keep each benchmark's minimum CPU time (the run least
disturbed by the host). Prints one row per benchmark, one column per binary.

Usage: bench/compare_min.py [--filter REGEX] [--rounds N] [--per N] BINARY...
  --per N divides the times (e.g. 256 for per-agent times of a /256 row).
"""
import argparse
import collections
import csv
import io
import subprocess


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--filter", default=".")
    ap.add_argument("--rounds", type=int, default=6)
    ap.add_argument("--per", type=float, default=1.0)
    ap.add_argument("binaries", nargs="+")
    a = ap.parse_args()
    best = collections.defaultdict(lambda: float("inf"))
    unit = {}
    for _ in range(a.rounds):
        for b in a.binaries:
            out = subprocess.run([b, "--benchmark_filter=" + a.filter, "--benchmark_format=csv"],
                                 capture_output=True, text=True, check=True).stdout
            rows = [line for line in out.splitlines() if line.startswith("name,") or line.startswith('"')]
            for row in csv.DictReader(io.StringIO("\n".join(rows))):
                best[(b, row["name"])] = min(best[(b, row["name"])], float(row["cpu_time"]))
                unit[row["name"]] = row["time_unit"]
    for name in sorted({n for _, n in best}):
        cells = ["%s %.3g %s" % (b, best[(b, name)] / a.per, unit[name]) for b in a.binaries]
        print("%-36s %s" % (name, "   ".join(cells)))


if __name__ == "__main__":
    main()
