"""Synthetic samples and baseline predictions for the fusion tests.

Each agent drives a unicycle with a constant acceleration and yaw rate drawn
from one of five regimes (cruise, accelerate, brake, turn left, turn right);
the future keeps the same controls, so the best candidate is predictable from
the history. The baseline is a constant-velocity extrapolation of the last
history step (two modes, the CV one most probable). Run as a script to write
files: fusion_synthetic.py OUT_DIR [N_TRAIN N_HELDOUT SEED].
"""
import json
import math
import os
import random
import sys

DT = 0.5
HISTORY = 8
HORIZON = 6

REGIMES = {
    "cv": (0.0, 0.0),
    "accel": (2.0, 0.0),
    "decel": (-3.0, 0.0),
    "left": (0.0, 0.25),
    "right": (0.0, -0.25),
}


def drive(rng, regime):
    a, omega = REGIMES[regime]
    a += rng.uniform(-0.3, 0.3)
    omega += rng.uniform(-0.03, 0.03)
    v = rng.uniform(6.0, 14.0)
    theta = rng.uniform(-math.pi, math.pi)
    x, y = rng.uniform(-100, 100), rng.uniform(-100, 100)
    points = [(x, y)]
    for _ in range(HISTORY + HORIZON - 1):
        v_mid = max(v + a * DT / 2, 0.0)
        th_mid = theta + omega * DT / 2
        x += v_mid * math.cos(th_mid) * DT
        y += v_mid * math.sin(th_mid) * DT
        theta += omega * DT
        v = max(v + a * DT, 0.0)
        points.append((x, y))
    noisy = [(px + rng.gauss(0, 0.03), py + rng.gauss(0, 0.03)) for px, py in points]
    return noisy[:HISTORY], points[HISTORY:]


def baseline_modes(history):
    (x6, y6), (x7, y7) = history[-2], history[-1]
    dx, dy = x7 - x6, y7 - y6
    cv = [[x7 + dx * t, y7 + dy * t] for t in range(1, HORIZON + 1)]
    slow = [[x7 + 0.5 * dx * t, y7 + 0.5 * dy * t] for t in range(1, HORIZON + 1)]
    return [cv, slow], [0.7, 0.3]


def make_set(rng, prefix, n):
    samples, predictions = [], []
    names = sorted(REGIMES)
    for i in range(n):
        regime = names[i % len(names)]
        history, future = drive(rng, regime)
        sid = "%s-%05d" % (prefix, i)
        samples.append({"id": sid, "source": "synthetic", "scene": prefix, "agent": str(i),
                        "t": 0.0, "dt": DT, "history": [list(p) for p in history],
                        "future": [list(p) for p in future], "heading": 0.0,
                        "size": [4.5, 1.8], "neighbors": [], "map": [],
                        "ego_future": None, "regime": regime})
        modes, probs = baseline_modes(history)
        predictions.append({"id": sid, "modes": modes, "probs": probs})
    return samples, predictions


def write_jsonl(path, records):
    with open(path, "w") as f:
        for r in records:
            f.write(json.dumps(r) + "\n")


def write_dataset(out_dir, n_train, n_heldout, seed):
    rng = random.Random(seed)
    train, p_train = make_set(rng, "train", n_train)
    heldout, p_heldout = make_set(rng, "heldout", n_heldout)
    paths = {k: os.path.join(out_dir, k + ".jsonl") for k in ("train", "heldout", "baseline")}
    write_jsonl(paths["train"], train)
    write_jsonl(paths["heldout"], heldout)
    write_jsonl(paths["baseline"], p_train + p_heldout)
    return paths


if __name__ == "__main__":
    args = sys.argv[1:]
    n_train = int(args[1]) if len(args) > 1 else 2000
    n_heldout = int(args[2]) if len(args) > 2 else 500
    seed = int(args[3]) if len(args) > 3 else 1
    print(write_dataset(args[0], n_train, n_heldout, seed))
