"""The extended fusion variant against its numpy re-implementation.

Synthetic agents (fusion_synthetic.py) get neighbours (a leader in the lane
ahead, a car in the next lane, one behind) and some stand still; a small
extended checkpoint is trained with `trajfuse train-fusion`, `trajfuse fuse`
runs it, and fusion_reference_extended.py recomputes every weight and fused
point from the samples alone (1e-9). Also: standing cars get exactly C_0, and
a checkpoint format this build does not know is refused with exit 2.
"""
import json
import math
import os
import random
import subprocess
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))
import fusion_reference as ref  # noqa: E402
import fusion_reference_extended as ext  # noqa: E402
import fusion_synthetic  # noqa: E402

CLI = os.environ.get("TRAJFUSE_CLI", "trajfuse")


def run(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True)


def neighbour(q, th, ahead, lateral, speed, accel, dh=0.0):
    """A car `ahead` m along heading th and `lateral` m left of q, 8 history points."""
    c, s = math.cos(th), math.sin(th)
    pts = []
    for i in range(8):
        back = 7 - i  # steps before now, constant acceleration
        t = back * 0.5
        d = ahead - (speed * t - 0.5 * accel * t * t)
        pts.append([q[0] + c * d - s * lateral, q[1] + s * d + c * lateral])
    return {"id": "n", "history": pts, "heading": th + dh, "speed": speed, "size": [5.0, 1.9]}


def lane(q, th, start, length, bend, lateral=0.0, reverse=False):
    """A centreline every 2 m from `start` to `start + length` m along th, turning `bend` rad/m."""
    pts, x, y, h = [], q[0], q[1], th
    c, s = math.cos(th), math.sin(th)
    x, y = x + c * start - s * lateral, y + s * start + c * lateral
    for _ in range(int(length / 2) + 1):
        pts.append([x, y])
        x, y, h = x + 2 * math.cos(h), y + 2 * math.sin(h), h + 2 * bend
    return {"lane": "l", "centerline": pts[::-1] if reverse else pts}


def augment(samples, rng):
    for i, s in enumerate(samples):
        h = s["history"]
        if i % 6 == 5:  # a standing car: every step far below 0.5 m/s
            p = h[-1]
            s["history"] = [[p[0] + rng.uniform(-0.02, 0.02), p[1] + rng.uniform(-0.02, 0.02)] for _ in h]
            s["future"] = [list(p) for _ in s["future"]]
            s["regime"] = "stationary"
            continue
        q = h[-1]
        th = math.atan2(h[-1][1] - h[-2][1], h[-1][0] - h[-2][0])
        nbs = []
        if rng.random() < 0.7:
            nbs.append(neighbour(q, th, rng.uniform(6, 45), rng.uniform(-1.0, 1.0), rng.uniform(0, 15),
                                 rng.uniform(-4, 2)))
        nbs.append(neighbour(q, th, rng.uniform(-10, 30), 3.5, rng.uniform(5, 15), 0.0))  # next lane
        nbs.append(neighbour(q, th, -rng.uniform(6, 20), 0.0, rng.uniform(5, 15), 0.0))   # behind
        if rng.random() < 0.3:
            nbs.append(neighbour(q, th, rng.uniform(6, 45), 0.2, 8.0, 0.0, dh=math.pi))   # oncoming
        s["neighbors"] = nbs
        lanes = [lane(q, th, -4.0, 54.0 if rng.random() < 0.5 else rng.uniform(8, 40), rng.uniform(-0.02, 0.02),
                      lateral=rng.uniform(-0.8, 0.8)),
                 lane(q, th, -4.0, 54.0, 0.0, lateral=3.5)]            # the next lane
        if rng.random() < 0.5:
            lanes.append(lane(q, th, -4.0, 54.0, 0.0, lateral=0.3, reverse=True))  # oncoming
        s["map"] = lanes if rng.random() < 0.8 else []
    return samples


def synthetic_sets(d, seed):
    """Train/held-out synthetic agents with context (augment) and their baselines, written to d."""
    rng = random.Random(seed)
    train, p_train = fusion_synthetic.make_set(rng, "train", 300)
    held, p_held = fusion_synthetic.make_set(rng, "heldout", 60)
    train, held = augment(train, rng), augment(held, rng)
    # Baselines of the standing cars from their new histories.
    for recs, preds in ((train, p_train), (held, p_held)):
        for s, p in zip(recs, preds):
            p["modes"], p["probs"] = fusion_synthetic.baseline_modes(s["history"])
    paths = {k: str(d / (k + ".jsonl")) for k in ("train", "heldout", "baseline")}
    fusion_synthetic.write_jsonl(paths["train"], train)
    fusion_synthetic.write_jsonl(paths["heldout"], held)
    fusion_synthetic.write_jsonl(paths["baseline"], p_train + p_held)
    return paths


def train_and_fuse(d, paths, name, config_text):
    """train-fusion with config_text, then fuse the held-out set: (model, fused) paths."""
    config, model, fused = d / (name + ".yaml"), d / (name + ".json"), d / (name + "_fused.jsonl")
    config.write_text(config_text)
    r = run("train-fusion", "--train", paths["train"], "--heldout", paths["heldout"],
            "--baseline", paths["baseline"], "--config", str(config), "--out", str(model), "--quiet")
    assert r.returncode == 0, r.stderr
    r = run("fuse", "--model", str(model), "--samples", paths["heldout"], "--baseline",
            paths["baseline"], "--out", str(fused), "--quiet")
    assert r.returncode == 0, r.stderr
    return model, fused


def evaluate_heldout(d, paths, fused_path, tag):
    """`evaluate` of the held-out set with its fused file: (header, rows, fused records by id) of per_sample.csv."""
    out = d / ("eval_" + tag)
    held_ids = {s["id"] for s in read_jsonl(paths["heldout"])}
    held_base = d / ("baseline_heldout_" + tag + ".jsonl")
    fusion_synthetic.write_jsonl(str(held_base), [p for p in read_jsonl(paths["baseline"]) if p["id"] in held_ids])
    r = run("evaluate", "--samples", paths["heldout"], "--baseline", str(held_base),
            "--fused", str(fused_path), "--out", str(out))
    assert r.returncode == 0, r.stderr
    lines = open(out / "per_sample.csv").readlines()
    header = lines[0].strip().split(",")
    return header, [line.strip().split(",") for line in lines[1:]], {f["id"]: f for f in read_jsonl(str(fused_path))}


SMALL = "network:\n  hidden: [16, 8]\ntraining:\n  epochs: 3\n  batch_size: 32\n"


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    d = tmp_path_factory.mktemp("fusion-extended")
    paths = synthetic_sets(d, 11)
    model, fused = train_and_fuse(d, paths, "model",
                                  "variant: extended\nextended:\n  regime_balance: 0.5\n  map: {enabled: true}\n" + SMALL)
    return d, paths, model, fused


def read_jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def test_numpy_forward_pass_matches_trajfuse_fuse(trained):
    _, paths, model, fused_path = trained
    doc = ext.load_checkpoint(str(model))
    samples = {s["id"]: s for s in read_jsonl(paths["heldout"])}
    baselines = {p["id"]: p for p in read_jsonl(paths["baseline"])}
    worst_w = worst_p = 0.0
    leaders = lanes = ends = 0
    for rec in read_jsonl(str(fused_path)):
        s = samples[rec["id"]]
        c0 = ref.most_probable(baselines[rec["id"]])
        w, y = ext.fuse(doc, s, c0)
        worst_w = max(worst_w, np.max(np.abs(w - np.array(rec["weights"]))))
        worst_p = max(worst_p, np.max(np.abs(y - np.array(rec["fused"]))))
        _, _, x_hat = ext.paper_phi(doc, s["history"], c0)
        leaders += ext.leader_block(doc["config"]["fusion"]["extended"]["leader"], s, x_hat, 0.5)[0]
        m = ext.map_block(doc["config"]["fusion"]["extended"]["map"], s, x_hat)
        lanes += m[0]
        ends += m[1]
    assert worst_w < 1e-9, worst_w
    assert worst_p < 1e-9, worst_p
    assert 10 < leaders < 60  # the context blocks are exercised both ways
    assert 10 < lanes < 60 and 5 < ends < lanes


def test_standing_cars_get_exactly_the_baseline(trained):
    _, paths, _, fused_path = trained
    samples = {s["id"]: s for s in read_jsonl(paths["heldout"])}
    standing = [r for r in read_jsonl(str(fused_path)) if samples[r["id"]]["regime"] == "stationary"]
    assert len(standing) == 10
    for r in standing:
        assert r["weights"] == [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        assert r["fused"] == r["baseline"]


def test_layout_and_format(trained):
    _, _, model, _ = trained
    doc = ext.load_checkpoint(str(model))
    assert doc["format"] == "trajfuse.fusion-checkpoint/2"
    assert doc["config"]["fusion"]["variant"] == "extended"
    blocks = doc["features"]["layout"]
    assert [b["block"] for b in blocks][-2:] == ["leader_context", "map_context"]
    assert [b["size"] for b in blocks] == [12] * 7 + [5, 5, 5, 7, 4]
    assert [b["offset"] for b in blocks][-2:] == [99, 106]
    assert doc["features"]["length"] == 110


def test_train_on_gated_changes_training_not_the_forward_pass(trained):
    # extended.standstill_gate.train_on_gated (docs/fusion.md "Robustness"):
    # the checkpoint records it, the standing cars still get exactly C_0 and
    # the numpy forward pass (which ignores the key) still matches `fuse`.
    d, paths, model, _ = trained
    tog, fused = train_and_fuse(d, paths, "model_tog",
                                "variant: extended\nextended:\n  regime_balance: 0.5\n  map: {enabled: true}\n"
                                "  standstill_gate: {train_on_gated: true}\n" + SMALL)
    doc = ext.load_checkpoint(str(tog))
    assert doc["config"]["fusion"]["extended"]["standstill_gate"]["train_on_gated"] is True
    assert "train_on_gated" not in json.dumps(ext.load_checkpoint(str(model))["config"])
    # The standing cars were trained on, so the networks differ.
    assert doc["network"] != ext.load_checkpoint(str(model))["network"]
    samples = {s["id"]: s for s in read_jsonl(paths["heldout"])}
    baselines = {p["id"]: p for p in read_jsonl(paths["baseline"])}
    standing = 0
    for rec in read_jsonl(str(fused)):
        s = samples[rec["id"]]
        w, y = ext.fuse(doc, s, ref.most_probable(baselines[rec["id"]]))
        assert np.max(np.abs(w - np.array(rec["weights"]))) < 1e-9
        assert np.max(np.abs(y - np.array(rec["fused"]))) < 1e-9
        if s["regime"] == "stationary":
            standing += 1
            assert rec["weights"] == [1.0, 0.0, 0.0, 0.0, 0.0, 0.0] and rec["fused"] == rec["baseline"]
    assert standing == 10


def test_unknown_format_is_refused_with_exit_2(trained):
    d, paths, model, _ = trained
    text = open(str(model)).read().replace("trajfuse.fusion-checkpoint/2", "trajfuse.fusion-checkpoint/9", 1)
    at = text.rfind(ref.CHECKSUM_KEY)
    body = text[:at]
    sealed = body + ',"checksum":"fnv1a64:' + ref.fnv1a64_hex(body.encode()) + '"}\n'
    future = d / "future.json"
    future.write_text(sealed)
    r = run("fuse", "--model", str(future), "--samples", paths["heldout"], "--baseline", paths["baseline"],
            "--out", str(d / "x.jsonl"), "--quiet")
    assert r.returncode == 2
    assert "trajfuse.fusion-checkpoint/9" in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_unknown_variant_is_a_config_error_naming_the_key(trained):
    d, paths, _, _ = trained
    config = d / "bad.yaml"
    config.write_text("variant: sparse\n")
    r = run("train-fusion", "--train", paths["train"], "--heldout", paths["heldout"],
            "--baseline", paths["baseline"], "--config", str(config), "--out", str(d / "bad.json"), "--quiet")
    assert r.returncode == 2
    assert "variant" in r.stderr and "bad.yaml" in r.stderr
    config.write_text("variant: extended\nextended:\n  leader:\n    rnage: 3\n")
    r = run("train-fusion", "--train", paths["train"], "--heldout", paths["heldout"],
            "--baseline", paths["baseline"], "--config", str(config), "--out", str(d / "bad.json"), "--quiet")
    assert r.returncode == 2
    assert "extended.leader.rnage" in r.stderr
