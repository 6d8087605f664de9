#!/usr/bin/python3
"""K-mode fusion mode policies scored by minADE_5 (docs/fusion.md "Mode policies").

Reads the samples (future, regime), the baseline's K modes and probabilities,
the EKF candidates (`trajfuse candidates`) and, per fusion seed, a
`trajfuse fuse --all-modes` file (every mode fused, policy `all`), and prints
per policy and seed the relative minADE_5 improvement over the baseline's own
modes with a 1000-resample bootstrap 95 % interval, overall and per regime.
numpy only; the policies are re-implemented here, independent of the C++.

Usage (held-out of a default run RUN, fusion seeds 0..2):
  for s in 0 1 2; do trajfuse fuse --model RUN/transfer/context_net.fusion-seed-$s.json \\
      --samples RUN/data/heldout.jsonl --baseline RUN/predictions/baseline_train_heldout.jsonl \\
      --out HO_$s.jsonl --all-modes; done
  trajfuse candidates --in RUN/data/heldout.jsonl --out CAND.jsonl --config configs/predictor.yaml
  tools/kmode_policies.py --samples RUN/data/heldout.jsonl \\
      --baseline RUN/predictions/baseline_train_heldout.jsonl --candidates CAND.jsonl HO_0.jsonl HO_1.jsonl HO_2.jsonl
"""
import argparse
import json

import numpy as np

REGIMES = ["cv", "accel", "decel", "left", "right", "stationary"]


def load(samples, baseline, candidates, fused_files):
    ids, truth, regime = [], [], []
    with open(samples) as f:
        for line in f:
            d = json.loads(line)
            ids.append(d["id"]); truth.append(d["future"]); regime.append(d.get("regime", ""))
    index = {s: i for i, s in enumerate(ids)}
    n = len(ids)
    base, probs, seen = None, None, np.zeros(n, bool)
    with open(baseline) as f:  # may cover more samples (train + held-out): filter by id
        for line in f:
            d = json.loads(line)
            i = index.get(d["id"])
            if i is None:
                continue
            m = np.array(d["modes"])
            if base is None:
                base, probs = np.zeros((n,) + m.shape), np.zeros((n, m.shape[0]))
            base[i], probs[i], seen[i] = m, d["probs"], True
    assert seen.all(), "baseline lacks samples"
    cand = np.zeros((n, 5) + base.shape[2:])
    with open(candidates) as f:
        for k, line in enumerate(f):
            d = json.loads(line); assert d["id"] == ids[k]; cand[k] = d["candidates"]
    fused, weights = [], []
    for path in fused_files:
        fm, w = np.zeros_like(base), np.zeros((n, 6))
        with open(path) as f:
            for k, line in enumerate(f):
                d = json.loads(line); assert d["id"] == ids[k]; fm[k] = d["modes"]; w[k] = d["weights"]
        fused.append(fm); weights.append(w)
    return np.array(truth), np.array(regime), base, probs, cand, fused, weights


def swap_in_top(base, sets, top, ar, lam=1.0, pw=0.0, metric="ade", always=False, probs=None):
    """b_top joins the set; the most redundant member other than the fused top leaves."""
    k = base.shape[1]
    x = np.concatenate([sets, base[ar, top][:, None]], 1)
    if metric == "end":
        d = np.linalg.norm(x[:, :, None, -1] - x[:, None, :, -1], axis=-1)
    else:
        d = np.linalg.norm(x[:, :, None] - x[:, None], axis=-1).mean(-1)
    d[:, np.arange(k + 1), np.arange(k + 1)] = np.inf
    nn = d.min(2)
    nn[:, k] *= lam
    if pw:
        nn = nn * np.concatenate([probs, probs[ar, top][:, None]], 1) ** pw
    nn[ar, top] = np.inf
    if always:
        nn[:, k] = np.inf
    drop = nn.argmin(1)
    out, keep = sets.copy(), drop != k
    out[ar[keep], drop[keep]] = base[ar[keep], top[keep]]
    return out


def policies(base, probs, cand, fused, w):
    n = len(base); ar = np.arange(n)
    top = probs.argmax(1)
    p2 = probs.copy(); p2[ar, top] = np.inf
    low = p2.argmin(1)
    ends = base[:, :, -1]
    spread = np.linalg.norm(ends[:, :, None] - ends[:, None], axis=-1).sum((1, 2)) / (base.shape[1] * (base.shape[1] - 1))
    move = np.linalg.norm(fused - base, axis=-1)[:, :, -1]
    P = {"all": fused}
    T = base.copy(); T[ar, top] = fused[ar, top]; P["top"] = T
    for a in (0.5, 0.75):
        X = a * base + (1 - a) * fused; X[ar, top] = fused[ar, top]; P["blend%g" % a] = X
    for fr in (0.1, 0.25):
        X = np.where((move < fr * spread[:, None])[..., None, None], fused, base); X[ar, top] = fused[ar, top]
        P["gate%g" % fr] = X
    best = w[:, 1:].argmax(1)
    for name, src, repl in (("top+C0", T, base[ar, top]), ("top+wcand", T, cand[ar, best]),
                            ("top+decel", T, cand[ar, 2]), ("all+C0", fused, base[ar, top])):
        X = src.copy(); X[ar, low] = repl; P[name] = X
    P["top+C0red"] = swap_in_top(base, T, top, ar)
    P["gate0.1+C0red"] = swap_in_top(base, P["gate0.1"], top, ar)
    P["diverse"] = swap_in_top(base, P["blend0.75"], top, ar)
    P["diverse-end"] = swap_in_top(base, P["blend0.75"], top, ar, metric="end")
    P["blend0.75+C0keep"] = swap_in_top(base, P["blend0.75"], top, ar, always=True)
    P["diverse-lam0.5"] = swap_in_top(base, P["blend0.75"], top, ar, lam=0.5)
    P["diverse-lam2"] = swap_in_top(base, P["blend0.75"], top, ar, lam=2.0)
    P["diverse-p0.5"] = swap_in_top(base, P["blend0.75"], top, ar, pw=0.5, probs=probs)
    return P


def relative(b, f, resamples=1000):
    g = np.random.default_rng(0)
    rs = [1 - f[i].mean() / b[i].mean() for i in (g.integers(0, len(b), len(b)) for _ in range(resamples))]
    lo, hi = np.percentile(rs, [2.5, 97.5])
    return 100 * (1 - f.mean() / b.mean()), 100 * lo, 100 * hi


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--samples", required=True)
    ap.add_argument("--baseline", required=True)
    ap.add_argument("--candidates", required=True)
    ap.add_argument("fused", nargs="+", help="fuse --all-modes files, one per fusion seed")
    a = ap.parse_args()
    truth, regime, base, probs, cand, fused, weights = load(a.samples, a.baseline, a.candidates, a.fused)
    minade = lambda m: np.linalg.norm(m - truth[:, None], axis=-1).mean(-1).min(1)  # noqa: E731
    b = minade(base)
    print("| seed | policy | all | " + " | ".join(REGIMES) + " |")
    print("|---" * (3 + len(REGIMES)) + "|")
    for s, (fm, w) in enumerate(zip(fused, weights)):
        for name, modes in policies(base, probs, cand, fm, w).items():
            f = minade(modes)
            cells = [relative(b, f)] + [relative(b[regime == r], f[regime == r]) for r in REGIMES]
            print("| %d | %s | " % (s, name) + " | ".join("%+.2f [%+.2f, %+.2f]" % c for c in cells) + " |", flush=True)


if __name__ == "__main__":
    main()
