"""The sharp-turn candidates (docs/fusion.md "The sharp-turn candidates") against numpy.

The synthetic agents of test_extended_variant.py train a small format-4
checkpoint (the follow candidate and the two sharp turns, braking through
them) with `trajfuse train-fusion`; `trajfuse fuse` runs it and
fusion_reference_extended.py recomputes the nine weights and the fused points
from the samples alone (1e-9); `evaluate` reports the two new weights.
"""
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))
import fusion_reference as ref  # noqa: E402
import fusion_reference_extended as ext  # noqa: E402
import fusion_synthetic  # noqa: E402
from test_extended_variant import (SMALL, evaluate_heldout, read_jsonl, run, synthetic_sets,  # noqa: E402
                                   train_and_fuse)


@pytest.fixture(scope="module")
def sharp_model(tmp_path_factory):
    d = tmp_path_factory.mktemp("fusion-sharp")
    paths = synthetic_sets(d, 29)
    model, fused = train_and_fuse(d, paths, "model", "variant: extended\nextended:\n"
                                  "  follow: {enabled: true}\n"
                                  "  sharp_turns: {enabled: true, yaw_rate: 0.3, accel: -0.5}\n" + SMALL)
    return d, paths, model, fused


def test_numpy_forward_pass_with_the_sharp_turns_matches_trajfuse_fuse(sharp_model):
    _, paths, model, fused_path = sharp_model
    doc = ext.load_checkpoint(str(model))
    assert doc["format"] == "trajfuse.fusion-checkpoint/4"
    assert doc["network"]["candidates"][-3:] == ["follow", "sharp_left", "sharp_right"]
    assert doc["features"]["layout"][-1] == {"block": "sharp_right_minus_baseline", "offset": 134, "size": 12}
    samples = {s["id"]: s for s in read_jsonl(paths["heldout"])}
    baselines = {p["id"]: p for p in read_jsonl(paths["baseline"])}
    worst_w = worst_p = 0.0
    sharper = 0
    recs = read_jsonl(str(fused_path))
    for rec in recs:
        s = samples[rec["id"]]
        c0 = ref.most_probable(baselines[rec["id"]])
        w, y = ext.fuse(doc, s, c0)
        assert len(rec["weights"]) == 9
        worst_w = max(worst_w, np.max(np.abs(w - np.array(rec["weights"]))))
        worst_p = max(worst_p, np.max(np.abs(y - np.array(rec["fused"]))))
        # Where the history turns less than the floor, the sharp left ends
        # left of the paper's Left.
        phi, world, x_hat = ext.paper_phi(doc, s["history"], c0)
        left, _ = ext.sharp_turn_trajectories(doc["config"]["fusion"]["extended"]["sharp_turns"],
                                              doc["config"]["predictor"], x_hat, phi[-3])
        sharper += int(phi[-3] < 0.3 and x_hat[3] > 2.0 and
                       np.cross(world[4][-1] - world[4][0], left[-1] - world[4][0]) > 0)
    assert worst_w < 1e-9, worst_w
    assert worst_p < 1e-9, worst_p
    assert sharper > len(recs) // 3


def test_standing_cars_get_exactly_the_baseline_among_nine(sharp_model):
    _, paths, _, fused_path = sharp_model
    samples = {s["id"]: s for s in read_jsonl(paths["heldout"])}
    standing = [r for r in read_jsonl(str(fused_path)) if samples[r["id"]]["regime"] == "stationary"]
    assert len(standing) > 0
    for r in standing:
        assert r["weights"] == [1.0] + [0.0] * 8
        assert r["fused"] == r["baseline"]


def test_evaluate_reports_the_sharp_turn_weights(sharp_model):
    d, paths, _, fused_path = sharp_model
    header, rows, fused = evaluate_heldout(d, paths, fused_path, "sharp")
    ids = header.index("id")
    for name, k in (("w_follow", 6), ("w_sharp_left", 7), ("w_sharp_right", 8)):
        col = header.index(name)
        for row in rows:
            assert abs(float(row[col]) - fused[row[ids]]["weights"][k]) < 1e-12


def test_ten_or_seventeen_weights_are_refused_naming_the_line(sharp_model):
    d, paths, _, fused_path = sharp_model
    held_ids = {s["id"] for s in read_jsonl(paths["heldout"])}
    base = d / "baseline_heldout_ten.jsonl"
    fusion_synthetic.write_jsonl(str(base), [p for p in read_jsonl(paths["baseline"]) if p["id"] in held_ids])
    # Ten among nine: one model per file. Seventeen: more than any model has.
    for extra, tag in ((1, "ten"), (8, "seventeen")):
        recs = read_jsonl(str(fused_path))
        recs[2]["weights"] = recs[2]["weights"] + [0.0] * extra
        bad = d / (tag + ".jsonl")
        fusion_synthetic.write_jsonl(str(bad), recs)
        out = d / ("eval_" + tag)
        r = run("evaluate", "--samples", paths["heldout"], "--baseline", str(base), "--fused", str(bad),
                "--out", str(out))
        assert r.returncode == 2
        assert tag + ".jsonl:3" in r.stderr and "weights" in r.stderr, r.stderr
        assert len(r.stderr.strip().splitlines()) == 1
        assert not os.path.exists(out)
