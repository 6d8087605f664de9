#!/usr/bin/python3
"""How much sharper turn candidates could give (docs/fusion.md "The sharp-turn candidates").

For the samples of the given regimes (default left and right), the oracle ADE
(best candidate per sample, an upper bound on any fusion) over C_0 alone, over
C_0..C_5 (the paper's set) and over C_0..C_5 plus the two sharp-turn
candidates at each (yaw_rate, accel) asked for. The EKF candidates and the
sharp turns come from the numpy reference of tests/python (no C++ code).

Usage:
  tools/turn_oracle.py --samples RUN/data/heldout.jsonl \
      --baseline RUN/predictions/baseline_train_heldout.jsonl --model RUN/models/fusion.json \
      [--turn 0.35,0 --turn 0.35,-1 ...] [--regime left --regime right]

--model only supplies the predictor config (config.predictor of any fusion
checkpoint). Prints one line per regime: its sample count and each oracle ADE.
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "python"))
import fusion_reference as ref  # noqa: E402
import fusion_reference_extended as ext  # noqa: E402
from tool_io import ToolInputError, field, read_jsonl, run_tool  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", required=True)
    ap.add_argument("--baseline", required=True)
    ap.add_argument("--model", required=True)
    ap.add_argument("--turn", action="append", default=None, help="yaw_rate,accel (repeatable)")
    ap.add_argument("--regime", action="append", default=None)
    a = ap.parse_args()
    turns = [tuple(float(x) for x in t.split(",")) for t in (a.turn or ["0.35,0", "0.35,-1", "0.30,-0.5", "0.45,-1"])]
    regimes = a.regime or ["left", "right"]
    try:
        with open(a.model) as f:
            pcfg = json.load(f)["config"]["predictor"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise ToolInputError("%s: not a fusion checkpoint with config.predictor (%s)" % (a.model, e))
    pred = ref.Predictor(pcfg)
    samples = {}
    for n, s in read_jsonl(a.samples):
        where = "%s:%d" % (a.samples, n)
        if field(s, "regime", where) in regimes:
            field(s, "future", where)
            field(s, "history", where)
            samples[field(s, "id", where)] = s
    baselines = {}
    for n, p in read_jsonl(a.baseline):
        where = "%s:%d" % (a.baseline, n)
        if field(p, "id", where) in samples:
            field(p, "modes", where)
            baselines[p["id"]] = np.array(ref.most_probable(p), dtype=float)
    missing = [i for i in samples if i not in baselines]
    if missing:
        raise ToolInputError("%s: no baseline prediction for sample '%s'" % (a.baseline, missing[0]))
    keys = ["C_0", "C_0..C_5"] + ["+ sharp %g rad/s, %g m/s^2" % t for t in turns]
    oracle = {r: {k: [] for k in keys} for r in regimes}
    for i, s in samples.items():
        future = np.array(s["future"], dtype=float)
        x_hat, cands, _, summary = pred.candidates(s["history"])
        ade = [float(np.mean(np.linalg.norm(np.array(c) - future, axis=1))) for c in [baselines[i]] + cands]
        o = oracle[s["regime"]]
        o["C_0"].append(ade[0])
        o["C_0..C_5"].append(min(ade))
        for key, (yaw_rate, accel) in zip(keys[2:], turns):
            pair = ext.sharp_turn_trajectories({"yaw_rate": yaw_rate, "accel": accel}, pcfg, x_hat, summary[2])
            o[key].append(min(ade + [float(np.mean(np.linalg.norm(c - future, axis=1))) for c in pair]))
    for r in regimes:
        n = len(oracle[r]["C_0"])
        print("%s n %d: " % (r, n) + "; ".join("%s %.3f m" % (k, np.mean(v) if v else float("nan"))
                                               for k, v in oracle[r].items()))


if __name__ == "__main__":
    run_tool("turn_oracle", main)
