"""The follow candidate (docs/fusion.md "The follow candidate") against numpy.

The synthetic agents of test_extended_variant.py (leaders ahead in the lane,
braking or not, cars in the next lane, oncoming cars, standing cars) train a
small format-3 checkpoint with `trajfuse train-fusion`; `trajfuse fuse` runs
it and fusion_reference_extended.py recomputes the seven weights and the fused
points from the samples alone, the IDM rollout included (1e-9).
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
def follow_model(tmp_path_factory):
    d = tmp_path_factory.mktemp("fusion-follow")
    paths = synthetic_sets(d, 23)
    model, fused = train_and_fuse(d, paths, "model", "variant: extended\nextended:\n"
                                  "  follow: {enabled: true, time_headway: 1.0, substeps: 4}\n" + SMALL)
    return d, paths, model, fused


def test_numpy_forward_pass_with_the_follow_candidate_matches_trajfuse_fuse(follow_model):
    _, paths, model, fused_path = follow_model
    doc = ext.load_checkpoint(str(model))
    assert doc["format"] == "trajfuse.fusion-checkpoint/3"
    assert doc["network"]["candidates"][-1] == "follow"
    assert doc["features"]["layout"][-1] == {"block": "follow_minus_baseline", "offset": 110, "size": 12}
    follow_cfg = doc["config"]["fusion"]["extended"]["follow"]
    assert follow_cfg["time_headway"] == 1.0 and follow_cfg["substeps"] == 4
    samples = {s["id"]: s for s in read_jsonl(paths["heldout"])}
    baselines = {p["id"]: p for p in read_jsonl(paths["baseline"])}
    worst_w = worst_p = 0.0
    braking = 0
    for rec in read_jsonl(str(fused_path)):
        s = samples[rec["id"]]
        c0 = ref.most_probable(baselines[rec["id"]])
        w, y = ext.fuse(doc, s, c0)
        assert len(rec["weights"]) == 7
        worst_w = max(worst_w, np.max(np.abs(w - np.array(rec["weights"]))))
        worst_p = max(worst_p, np.max(np.abs(y - np.array(rec["fused"]))))
        _, world, x_hat = ext.paper_phi(doc, s["history"], c0)
        f = ext.follow_trajectory(follow_cfg, doc["config"]["fusion"]["extended"]["leader"], s, x_hat,
                                  world[1], 0.5, len(c0))
        braking += int(np.linalg.norm(f[-1] - world[1][-1]) > 1.0)
    assert worst_w < 1e-9, worst_w
    assert worst_p < 1e-9, worst_p
    assert 5 < braking < 55  # the candidate departs from CV for some agents, not all


def test_standing_cars_get_exactly_the_baseline_among_seven(follow_model):
    _, paths, _, fused_path = follow_model
    samples = {s["id"]: s for s in read_jsonl(paths["heldout"])}
    standing = [r for r in read_jsonl(str(fused_path)) if samples[r["id"]]["regime"] == "stationary"]
    assert len(standing) == 10
    for r in standing:
        assert r["weights"] == [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        assert r["fused"] == r["baseline"]


def test_evaluate_reads_seven_weights_and_reports_the_follow_weight(follow_model):
    d, paths, _, fused_path = follow_model
    header, rows, fused = evaluate_heldout(d, paths, fused_path, "follow")
    assert "w_follow" in header
    col = header.index("w_follow")
    ids = header.index("id")
    for row in rows:
        assert abs(float(row[col]) - fused[row[ids]]["weights"][6]) < 1e-12


def test_a_format_three_file_that_turns_the_follow_candidate_off_is_refused(follow_model):
    d, paths, model, _ = follow_model
    text = open(str(model)).read()
    at = text.rfind(ref.CHECKSUM_KEY)
    body = text[:at].replace('"follow":{"enabled":true', '"follow":{"enabled":false', 1)
    bad = d / "off.json"
    bad.write_text(body + ',"checksum":"fnv1a64:' + ref.fnv1a64_hex(body.encode()) + '"}\n')
    r = run("fuse", "--model", str(bad), "--samples", paths["heldout"], "--baseline", paths["baseline"],
            "--out", str(d / "x.jsonl"), "--quiet")
    assert r.returncode == 2
    assert "extended.follow.enabled" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not os.path.exists(d / "x.jsonl")


def test_a_fused_file_mixing_six_and_seven_weights_is_refused(follow_model):
    d, paths, _, fused_path = follow_model
    held_ids = {s["id"] for s in read_jsonl(paths["heldout"])}
    held_base = d / "baseline_mixed.jsonl"
    fusion_synthetic.write_jsonl(str(held_base), [p for p in read_jsonl(paths["baseline"]) if p["id"] in held_ids])
    recs = read_jsonl(str(fused_path))
    recs[3]["weights"] = recs[3]["weights"][:6]
    recs[3]["weights"][0] += 1.0 - sum(recs[3]["weights"])  # still sums to 1
    mixed = d / "mixed.jsonl"
    fusion_synthetic.write_jsonl(str(mixed), recs)
    out = d / "eval_mixed"
    r = run("evaluate", "--samples", paths["heldout"], "--baseline", str(held_base), "--fused", str(mixed),
            "--out", str(out))
    assert r.returncode == 2
    assert "mixed.jsonl:4" in r.stderr and "weights" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not os.path.exists(out)
