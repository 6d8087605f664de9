#!/usr/bin/python3
"""What a baseline's own modes hold (docs/fusion.md "The baseline's other modes").

Per regime (the samples' `regime`), the mean ADE of the baseline's most
probable mode (C_0), of the best of its 2, 3 and all modes ranked by
probability (an oracle: an upper bound on choosing among them), and of the
probability-weighted mean of its modes (no learning at all).

Usage:
  tools/mode_oracle.py --samples SAMPLES.jsonl --baseline PREDICTIONS.jsonl

Every sample needs a prediction with the same id and a future as long as its
modes. Bad input: one line naming the file and line, exit 2.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tool_io import ToolInputError, field, read_jsonl, run_tool  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", required=True)
    ap.add_argument("--baseline", required=True)
    a = ap.parse_args()
    preds = {}
    for n, p in read_jsonl(a.baseline):
        where = "%s:%d" % (a.baseline, n)
        modes = np.array(field(p, "modes", where), dtype=float)
        probs = np.array(p.get("probs", [1.0] * len(modes)), dtype=float)
        if modes.ndim != 3 or modes.shape[2] != 2 or probs.shape != (len(modes),):
            raise ToolInputError("%s: 'modes' must be [K][T][2] with one probability per mode" % where)
        preds[field(p, "id", where)] = (modes, probs)
    rows = {}
    for n, s in read_jsonl(a.samples):
        where = "%s:%d" % (a.samples, n)
        sid = field(s, "id", where)
        if sid not in preds:
            raise ToolInputError("%s: no baseline prediction for sample '%s' in %s" % (where, sid, a.baseline))
        modes, probs = preds[sid]
        future = np.array(field(s, "future", where), dtype=float)
        if future.shape != modes.shape[1:]:
            raise ToolInputError("%s: the future has %d points, the prediction's modes %d"
                                 % (where, len(future), modes.shape[1]))
        order = np.argsort(-probs, kind="stable")  # C_0 first, ties by mode order
        ade = np.linalg.norm(modes[order] - future, axis=-1).mean(axis=-1)
        mean = np.linalg.norm(np.einsum("k,ktd->td", probs, modes) - future, axis=-1).mean()
        r = [ade[0], ade[:2].min(), ade[:3].min(), ade.min(), mean]
        rows.setdefault("all", []).append(r)
        rows.setdefault(s.get("regime", ""), []).append(r)
    if not rows:
        raise ToolInputError("%s: no samples" % a.samples)
    print("%-12s %7s %8s %8s %8s %8s %10s" % ("regime", "samples", "C_0", "best_2", "best_3", "best_all",
                                              "prob_mean"))
    for regime in ["all"] + sorted(k for k in rows if k != "all"):
        m = np.array(rows[regime]).mean(axis=0)
        print("%-12s %7d %8.3f %8.3f %8.3f %8.3f %10.3f" % (regime or "(none)", len(rows[regime]), *m))


if __name__ == "__main__":
    run_tool("mode_oracle", main)
