#!/usr/bin/env python3
"""ADE/FDE of the most probable mode, overall and for the ego's direct
followers (docs/baselines.md, "The ego future (issue #5)").

A direct follower is a target whose nearest vehicle ahead in its own
corridor (|lateral| <= 1.6 m in the target's frame, as context_net's leader
slot) is the ego. Usage:

  ego_ablation_score.py --samples eval.jsonl --ego ego PRED.jsonl [PRED.jsonl ...]

prints one JSON line per predictions file.
"""
import argparse
import json
import math
import sys


def frame(s):
    h = s["history"]
    heading = s["heading"]
    for i in range(len(h) - 1, 0, -1):
        dx, dy = h[i][0] - h[i - 1][0], h[i][1] - h[i - 1][1]
        if math.hypot(dx, dy) >= 0.10:
            heading = math.atan2(dy, dx)
            break
    return h[-1], math.cos(heading), math.sin(heading)


def local(f, p):
    (ox, oy), c, s = f
    dx, dy = p[0] - ox, p[1] - oy
    return c * dx + s * dy, -s * dx + c * dy


def is_ego(agent, ego):
    return agent == ego or agent.startswith(ego + "~")


def follows_ego(s, ego, half_width=1.6):
    f = frame(s)
    lead = None
    for nb in s.get("neighbors", []):
        if not nb["history"]:
            continue
        x, y = local(f, nb["history"][-1])
        if x > 0 and abs(y) <= half_width and (lead is None or x < lead[0]):
            lead = (x, nb["id"])
    return lead is not None and is_ego(lead[1], ego)


def errors(pred, fut):
    k = max(range(len(pred["probs"])), key=lambda i: (pred["probs"][i], -i))
    mode = pred["modes"][k]
    d = [math.hypot(a[0] - b[0], a[1] - b[1]) for a, b in zip(mode, fut)]
    return sum(d) / len(d), d[-1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", required=True)
    ap.add_argument("--ego", default="ego")
    ap.add_argument("predictions", nargs="+")
    a = ap.parse_args()
    samples = {}
    with open(a.samples) as fh:
        for line in fh:
            s = json.loads(line)
            samples[s["id"]] = (s["future"], follows_ego(s, a.ego))
    for path in a.predictions:
        acc = {"all": [0, 0.0, 0.0], "followers": [0, 0.0, 0.0], "others": [0, 0.0, 0.0]}
        seen = set()
        with open(path) as fh:
            for line in fh:
                p = json.loads(line)
                fut, fol = samples[p["id"]]
                ade, fde = errors(p, fut)
                seen.add(p["id"])
                for g in ("all", "followers" if fol else "others"):
                    acc[g][0] += 1
                    acc[g][1] += ade
                    acc[g][2] += fde
        if len(seen) != len(samples):
            sys.exit(f"{path}: {len(seen)} predictions for {len(samples)} samples")
        out = {"predictions": path}
        for g, (n, sa, sf) in acc.items():
            out[g] = {"n": n, "ade": sa / n if n else None, "fde": sf / n if n else None}
        print(json.dumps(out))


if __name__ == "__main__":
    main()
