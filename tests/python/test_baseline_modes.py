"""The baseline's other modes as candidates (docs/fusion.md "The baseline's
other modes") against numpy.

The synthetic agents of test_extended_variant.py get baselines of one to three
modes (constant speed, half speed, drifting left) with random probabilities,
ties included, the most probable not always first. A small format-5
checkpoint (follow, sharp turns and two of the baseline's modes) is trained
with `trajfuse train-fusion`; `trajfuse fuse` and `fuse --all-modes` run it,
and fusion_reference_extended.py recomputes every weight and fused point from
the samples and the baseline records alone (1e-9). `evaluate` names the
weights from the records' "candidates".
"""
import json
import os
import random
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))
import fusion_reference as ref  # noqa: E402
import fusion_reference_extended as ext  # noqa: E402
import fusion_synthetic  # noqa: E402
from test_extended_variant import SMALL, read_jsonl, run, synthetic_sets  # noqa: E402

CONFIG = ("variant: extended\nextended:\n  follow: {enabled: true}\n  sharp_turns: {enabled: true}\n"
          "  baseline_modes: {enabled: true, count: 2}\n" + SMALL)


def varied_modes(history, rng, i):
    (x6, y6), (x7, y7) = history[-2], history[-1]
    dx, dy = x7 - x6, y7 - y6
    horizon = fusion_synthetic.HORIZON
    cv = [[x7 + dx * t, y7 + dy * t] for t in range(1, horizon + 1)]
    slow = [[x7 + 0.5 * dx * t, y7 + 0.5 * dy * t] for t in range(1, horizon + 1)]
    drift = [[x7 + dx * t - 0.1 * dy * t * t, y7 + dy * t + 0.1 * dx * t * t] for t in range(1, horizon + 1)]
    modes = [cv, slow, drift][: 1 + i % 3]
    probs = [rng.uniform(0.05, 1.0) for _ in modes]
    if i % 5 == 0 and len(modes) == 3:
        probs[2] = probs[1]  # a tie: the earlier mode ranks first
    total = sum(probs)
    order = list(range(len(modes)))
    rng.shuffle(order)
    return [modes[k] for k in order], [probs[k] / total for k in order]


@pytest.fixture(scope="module")
def modes_model(tmp_path_factory):
    d = tmp_path_factory.mktemp("fusion-baseline-modes")
    paths = synthetic_sets(d, 37)
    rng = random.Random(5)
    samples = {s["id"]: s for s in read_jsonl(paths["train"]) + read_jsonl(paths["heldout"])}
    preds = read_jsonl(paths["baseline"])
    for i, p in enumerate(preds):
        p["modes"], p["probs"] = varied_modes(samples[p["id"]]["history"], rng, i)
    fusion_synthetic.write_jsonl(paths["baseline"], preds)
    config, model = d / "m.yaml", d / "m.json"
    config.write_text(CONFIG)
    r = run("train-fusion", "--train", paths["train"], "--heldout", paths["heldout"], "--baseline",
            paths["baseline"], "--config", str(config), "--out", str(model), "--quiet")
    assert r.returncode == 0, r.stderr
    fused = d / "fused.jsonl"
    r = run("fuse", "--model", str(model), "--samples", paths["heldout"], "--baseline", paths["baseline"],
            "--out", str(fused), "--all-modes", "--quiet")
    assert r.returncode == 0, r.stderr
    return d, paths, model, fused


def test_numpy_forward_pass_with_the_baseline_modes_matches_trajfuse_fuse(modes_model):
    _, paths, model, fused_path = modes_model
    doc = ext.load_checkpoint(str(model))
    assert doc["format"] == "trajfuse.fusion-checkpoint/5"
    names = doc["network"]["candidates"]
    assert names[-5:] == ["follow", "sharp_left", "sharp_right", "baseline_mode_2", "baseline_mode_3"]
    samples = {s["id"]: s for s in read_jsonl(paths["heldout"])}
    baselines = {p["id"]: p for p in read_jsonl(paths["baseline"])}
    worst_w = worst_p = worst_k = 0.0
    recs = read_jsonl(str(fused_path))
    counts = {1: 0, 2: 0, 3: 0}
    for rec in recs:
        s, p = samples[rec["id"]], baselines[rec["id"]]
        counts[len(p["modes"])] += 1
        assert rec["candidates"] == names
        w, y = ext.fuse(doc, s, ref.most_probable(p), p)
        assert len(rec["weights"]) == 11
        worst_w = max(worst_w, np.max(np.abs(w - np.array(rec["weights"]))))
        worst_p = max(worst_p, np.max(np.abs(y - np.array(rec["fused"]))))
        # K-mode: each mode fused as C_0 with the other modes as its alternatives.
        for k, mode in enumerate(p["modes"]):
            _, yk = ext.fuse(doc, s, mode, p)
            worst_k = max(worst_k, np.max(np.abs(yk - np.array(rec["modes"][k]))))
    assert worst_w < 1e-9, worst_w
    assert worst_p < 1e-9, worst_p
    assert worst_k < 1e-9, worst_k
    assert min(counts.values()) > 5  # one, two and three modes all exercised


def test_a_missing_mode_is_a_copy_of_the_baseline(modes_model):
    _, paths, model, _ = modes_model
    doc = ext.load_checkpoint(str(model))
    s = read_jsonl(paths["heldout"])[0]
    c0 = np.array(s["history"][-1]) + np.arange(1, 7)[:, None] * np.array([1.0, 0.0])
    single = {"modes": [c0.tolist()], "probs": [1.0]}
    p0, alts, probs = ext.baseline_alternatives(2, single, c0)
    assert p0 == 1.0 and probs == [0.0, 0.0]
    assert all(np.array_equal(a, c0) for a in alts)


def heldout_baseline(d, paths):
    """The baseline records of the held-out samples alone (evaluate's --baseline)."""
    held_ids = {s["id"] for s in read_jsonl(paths["heldout"])}
    base = d / "baseline_heldout.jsonl"
    fusion_synthetic.write_jsonl(str(base), [p for p in read_jsonl(paths["baseline"]) if p["id"] in held_ids])
    return base


def test_evaluate_names_the_weights_from_the_records(modes_model):
    d, paths, _, fused_path = modes_model
    base = heldout_baseline(d, paths)
    out = d / "eval"
    r = run("evaluate", "--samples", paths["heldout"], "--baseline", str(base), "--fused", str(fused_path),
            "--out", str(out))
    assert r.returncode == 0, r.stderr
    lines = open(out / "per_sample.csv").readlines()
    header = lines[0].strip().split(",")
    fused = {f["id"]: f for f in read_jsonl(str(fused_path))}
    ids = header.index("id")
    for name, k in (("w_follow", 6), ("w_sharp_right", 8), ("w_baseline_mode_2", 9), ("w_baseline_mode_3", 10)):
        col = header.index(name)
        for row in lines[1:]:
            row = row.strip().split(",")
            assert abs(float(row[col]) - fused[row[ids]]["weights"][k]) < 1e-12


def test_eleven_weights_without_their_names_are_refused(modes_model):
    d, paths, _, fused_path = modes_model
    recs = read_jsonl(str(fused_path))
    for r in recs:
        del r["candidates"]
    bad = d / "unnamed.jsonl"
    fusion_synthetic.write_jsonl(str(bad), recs)
    out = d / "eval_unnamed"
    r = run("evaluate", "--samples", paths["heldout"], "--baseline", str(heldout_baseline(d, paths)),
            "--fused", str(bad),
            "--out", str(out))
    assert r.returncode == 2
    assert "unnamed.jsonl:1" in r.stderr and "candidates" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not os.path.exists(out)


def test_a_build_without_format_5_is_what_an_older_checkpoint_sees(modes_model):
    d, _, model, _ = modes_model
    doc = json.loads(open(model).read())
    assert doc["config"]["fusion"]["extended"]["baseline_modes"] == {"enabled": True, "count": 2}
    # The key in a format-4 file is refused with exit 2 naming it.
    text = open(model).read().replace("fusion-checkpoint/5", "fusion-checkpoint/4")
    body = text[: text.rfind(ext.CHECKSUM_KEY)]
    four = d / "four.json"
    four.write_text(body + ext.CHECKSUM_KEY + "fnv1a64:" + ref.fnv1a64_hex(body.encode()) + '"}\n')
    r = run("fuse", "--model", str(four), "--samples", str(d / "heldout.jsonl"), "--baseline",
            str(d / "baseline.jsonl"), "--out", str(d / "four_fused.jsonl"))
    assert r.returncode == 2
    assert "extended.baseline_modes.enabled" in r.stderr
    assert not os.path.exists(d / "four_fused.jsonl")
