"""A second language runs the fusion forward pass (docs/checkpoint.md).

Trains a small checkpoint with `trajfuse train-fusion`, runs `trajfuse fuse`,
and recomputes every sample's weights and fused trajectory in numpy from the
history alone (fusion_reference.py), matching to 1e-9.
"""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))
import fusion_reference as ref  # noqa: E402
import fusion_synthetic  # noqa: E402

CLI = os.environ.get("TRAJFUSE_CLI", "trajfuse")


def run(*args):
    r = subprocess.run([CLI, *args], capture_output=True, text=True)
    return r


@pytest.fixture(scope="module", params=["heading", "translate"])
def trained(tmp_path_factory, request):
    d = tmp_path_factory.mktemp("fusion-" + request.param)
    paths = fusion_synthetic.write_dataset(str(d), 250, 50, seed=7)
    config = d / "fusion.yaml"
    config.write_text("features:\n  frame: %s\nnetwork:\n  hidden: [16, 8]\n"
                      "training:\n  epochs: 3\n  batch_size: 32\n" % request.param)
    model = d / "model.json"
    r = run("train-fusion", "--train", paths["train"], "--heldout", paths["heldout"],
            "--baseline", paths["baseline"], "--config", str(config), "--out", str(model), "--quiet")
    assert r.returncode == 0, r.stderr
    fused = d / "fused.jsonl"
    r = run("fuse", "--model", str(model), "--samples", paths["heldout"], "--baseline",
            paths["baseline"], "--out", str(fused), "--quiet")
    assert r.returncode == 0, r.stderr
    return paths, model, fused


def read_jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def test_numpy_forward_pass_matches_trajfuse_fuse(trained):
    paths, model, fused_path = trained
    doc = ref.load_checkpoint(str(model))
    samples = {s["id"]: s for s in read_jsonl(paths["heldout"])}
    baselines = {p["id"]: p for p in read_jsonl(paths["baseline"])}
    fused = read_jsonl(str(fused_path))
    assert len(fused) == len(samples)
    worst_w, worst_p = 0.0, 0.0
    for rec in fused:
        c0 = ref.most_probable(baselines[rec["id"]])
        w, y = ref.fuse(doc, samples[rec["id"]]["history"], c0)
        worst_w = max(worst_w, np.max(np.abs(w - np.array(rec["weights"]))))
        worst_p = max(worst_p, np.max(np.abs(y - np.array(rec["fused"]))))
        assert np.allclose(np.array(rec["baseline"]), np.array(c0), atol=0, rtol=0)
    assert worst_w < 1e-9, worst_w
    assert worst_p < 1e-9, worst_p


def test_weights_are_not_trivial(trained):
    # A forward pass that ignored the network would give uniform weights; make
    # sure the comparison above is about a network that actually discriminates.
    _, _, fused_path = trained
    weights = np.array([r["weights"] for r in read_jsonl(str(fused_path))])
    assert weights.std(axis=0).max() > 0.01


def test_checkpoint_layout_is_as_documented(trained):
    _, model, _ = trained
    doc = ref.load_checkpoint(str(model))
    blocks = doc["features"]["layout"]
    assert [b["size"] for b in blocks] == [12] * 7 + [5, 5, 5]
    assert [b["offset"] for b in blocks] == [0, 12, 24, 36, 48, 60, 72, 84, 89, 94]
    sizes = [doc["features"]["length"]] + [layer["out"] for layer in doc["network"]["layers"]]
    assert sizes == [99, 16, 8, 6]
    t = doc["training"]
    assert 1 <= t["best_epoch"] <= t["epochs"] == len(t["history"]) == 3


def test_edited_checkpoint_fails_checksum_and_exit_code_2(trained, tmp_path):
    paths, model, _ = trained
    text = model.read_text()
    edited = text.replace('"heldout_ade":', '"heldout_ade":1', 1)
    assert edited != text
    bad = tmp_path / "bad.json"
    bad.write_text(edited)
    with pytest.raises(ValueError):
        ref.load_checkpoint(str(bad))
    r = run("fuse", "--model", str(bad), "--samples", paths["heldout"], "--baseline",
            paths["baseline"], "--out", str(tmp_path / "out.jsonl"))
    assert r.returncode == 2
    assert "checksum" in r.stderr
