#!/usr/bin/python3
"""Why the fusion picks what it picks (issue 16, docs/fusion.md "Diagnosis").

Reads the samples (history, future, regime), the `trajfuse fuse` output
(weights, fused, baseline) and the EKF candidates that `trajfuse candidates`
computes from the same histories, and prints, per regime (method.md section 9):

- Table 4: share of samples whose oracle label k* (argmin ADE over C_0..C_5,
  lowest k on ties) is each candidate, against the mean fusion weight w_k;
- the four terms of the objective (method.md section 8, in the heading
  frame): SmoothL1 f, cross-entropy -log w_{k*}, retention 1 - w_0,
  guard max(0, f - b - margin), and each regime's share of the summed terms;
- weights binned by the representative acceleration a_rep and by speed;
- for standing cars, how far the weighted EKF candidates move the output.

Usage:
  tools/fusion_diagnosis.py --samples eval.jsonl --fused fused.jsonl \
      [--trajfuse build/apps/trajfuse] [--predictor-config configs/predictor.yaml] > diag.md

numpy only; every number is recomputed here from the files, independent of
the C++ evaluation code.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

NAMES = ["C0", "cv", "accel", "decel", "left", "right"]
REGIMES = ["cv", "accel", "decel", "left", "right", "stationary"]


def read_jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def candidates(cli, samples, predictor_config):
    with tempfile.TemporaryDirectory() as d:
        hin = os.path.join(d, "h.jsonl")
        hout = os.path.join(d, "c.jsonl")
        with open(hin, "w") as f:
            for s in samples:
                f.write(json.dumps({"id": s["id"], "history": s["history"]}) + "\n")
        cmd = [cli, "candidates", "--in", hin, "--out", hout]
        if predictor_config:
            cmd += ["--config", predictor_config]
        subprocess.run(cmd, check=True)
        return {c["id"]: c for c in read_jsonl(hout)}


def smooth_l1(d, beta=1.0):
    a = np.abs(d)
    return np.where(a < beta, 0.5 * d * d / beta, a - 0.5 * beta)


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        out.append("| " + " | ".join(r) + " |")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", required=True)
    ap.add_argument("--fused", required=True)
    ap.add_argument("--trajfuse", default="build/apps/trajfuse")
    ap.add_argument("--predictor-config", default="")
    ap.add_argument("--guard-margin", type=float, default=0.05)
    args = ap.parse_args()

    samples = read_jsonl(args.samples)
    fused = {r["id"]: r for r in read_jsonl(args.fused)}
    samples = [s for s in samples if s["id"] in fused and len(s.get("future", [])) == 6]
    cands = candidates(args.trajfuse, samples, args.predictor_config)

    n = len(samples)
    W = np.zeros((n, 6))
    ade = np.zeros((n, 6))
    ade_f = np.zeros(n)
    terms = np.zeros((n, 4))
    a_rep = np.zeros(n)
    speed = np.zeros(n)
    p_decel = np.zeros(n)
    move = np.zeros((n, 6))  # |C_k,6 - q_now|: how far each candidate ends from now
    regime = []
    for i, s in enumerate(samples):
        r = fused[s["id"]]
        c = cands[s["id"]]
        C = np.array([r["baseline"]] + c["candidates"])  # 6 x T x 2, world
        Y = np.array(s["future"])
        w = np.array(r["weights"])
        yf = np.array(r["fused"])
        W[i] = w
        ade[i] = np.linalg.norm(C - Y[None], axis=2).mean(axis=1)
        ade_f[i] = np.linalg.norm(yf - Y, axis=1).mean()
        k = int(np.argmin(ade[i]))  # numpy argmin: first (lowest k) on ties
        theta = c["state"][2]
        q = np.array(s["history"][-1])
        rot = np.array([[np.cos(theta), np.sin(theta)], [-np.sin(theta), np.cos(theta)]])
        loc = lambda p: (p - q) @ rot.T  # noqa: E731
        f = smooth_l1(loc(yf) - loc(Y)).mean()
        b = smooth_l1(loc(C[0]) - loc(Y)).mean()
        terms[i] = [f, -np.log(max(w[k], 1e-300)), 1 - w[0], max(0.0, f - b - args.guard_margin)]
        a_rep[i] = c["motion_summary"][1]
        speed[i] = c["motion_summary"][0]
        p_decel[i] = c["mode_probs"][2]
        move[i] = np.linalg.norm(C[:, -1, :] - q[None], axis=1)
        regime.append(s.get("regime", ""))
    regime = np.array(regime)
    kstar = np.argmin(ade, axis=1)

    print("## Table 4 per regime: oracle share k* vs mean weight w_k\n")
    rows = []
    for g in ["all"] + REGIMES:
        m = np.ones(n, bool) if g == "all" else regime == g
        if not m.any():
            continue
        share = [np.mean(kstar[m] == k) for k in range(6)]
        wk = W[m].mean(axis=0)
        cells = ["%.2f / %.2f" % (share[k], wk[k]) for k in range(6)]
        base, fu, orc = ade[m, 0].mean(), ade_f[m].mean(), ade[m].min(axis=1).mean()
        rows.append([g, str(m.sum())] + cells + ["%.3f" % base, "%.3f" % fu, "%.3f" % orc,
                                                  "%+.1f" % (100 * (1 - fu / base))])
    print(table(["regime", "n"] + ["%s share/w" % x for x in NAMES] +
                ["ADE C0", "ADE fused", "ADE oracle", "fused vs C0 %"], rows))

    print("\n## The four loss terms per regime (means; share of the summed term)\n")
    rows = []
    tot = terms.sum(axis=0)
    for g in REGIMES:
        m = regime == g
        if not m.any():
            continue
        mean = terms[m].mean(axis=0)
        share = terms[m].sum(axis=0) / np.where(tot > 0, tot, 1)
        rows.append([g, str(m.sum())] + ["%.4f (%.0f %%)" % (mean[j], 100 * share[j]) for j in range(4)])
    print(table(["regime", "n", "SmoothL1 f", "CE", "1 - w0", "guard"], rows))

    print("\n## Weights against a_rep (m/s^2)\n")
    edges = [-np.inf, -2.0, -1.0, -0.5, 0.5, 1.0, np.inf]
    rows = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (a_rep >= lo) & (a_rep < hi)
        if not m.any():
            continue
        wk = W[m].mean(axis=0)
        rows.append(["[%g, %g)" % (lo, hi), str(m.sum()), "%.2f" % np.mean(regime[m] == "decel"),
                     "%.2f" % np.mean(kstar[m] == 3)] + ["%.3f" % x for x in wk] +
                    ["%+.1f" % (100 * (1 - ade_f[m].mean() / ade[m, 0].mean()))])
    print(table(["a_rep", "n", "decel regime", "k*=decel", ] + ["w_" + x for x in NAMES] + ["fused vs C0 %"], rows))

    print("\n## Weights against speed (EKF x_hat.v, m/s)\n")
    edges = [0.0, 0.5, 2.0, 5.0, 10.0, 15.0, np.inf]
    rows = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (speed >= lo) & (speed < hi)
        if not m.any():
            continue
        wk = W[m].mean(axis=0)
        rows.append(["[%g, %g)" % (lo, hi), str(m.sum()), "%.2f" % np.mean(regime[m] == "stationary")] +
                    ["%.3f" % x for x in wk] +
                    ["%.3f" % ade[m, 0].mean(), "%.3f" % ade_f[m].mean()])
    print(table(["speed", "n", "stationary"] + ["w_" + x for x in NAMES] + ["ADE C0", "ADE fused"], rows))

    m = regime == "decel"
    if m.any():
        print("\n## Decel samples by the EKF's Decel probability\n")
        rows = []
        for lo, hi in [(0, 0.2), (0.2, 0.4), (0.4, 1.01)]:
            mm = m & (p_decel >= lo) & (p_decel < hi)
            if not mm.any():
                continue
            rows.append(["[%g, %g)" % (lo, hi), str(mm.sum()), "%.2f" % np.mean(kstar[mm] == 3),
                         "%.3f" % W[mm, 3].mean(), "%.3f" % ade[mm, 0].mean(), "%.3f" % ade[mm, 3].mean(),
                         "%.3f" % ade_f[mm].mean()])
        print(table(["pi_decel", "n", "k*=decel", "w_decel", "ADE C0", "ADE Decel", "ADE fused"], rows))

    m = regime == "stationary"
    if m.any():
        print("\n## Standing cars: where each candidate ends (m from q_now) and its weight\n")
        rows = [[NAMES[k], "%.3f" % move[m, k].mean(), "%.4f" % W[m, k].mean(),
                 "%.4f" % (W[m, k] * move[m, k]).mean()] for k in range(6)]
        print(table(["candidate", "mean |C_k,6 - q_now|", "mean w_k", "mean w_k |C_k,6 - q_now|"], rows))
        print("\nstationary: ADE C0 %.4f m, fused %.4f m" % (ade[m, 0].mean(), ade_f[m].mean()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
