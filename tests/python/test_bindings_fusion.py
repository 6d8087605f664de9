"""trajfuse.FusionModel and trajfuse.Predictor against `trajfuse fuse` and
`trajfuse predict` on the same files, to 1e-12.

Small models are trained through the CLI on synthetic samples
(fusion_synthetic.py) in a few seconds: fusion [16, 8] for 2 epochs,
context_net for 2 epochs.
"""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))
import fusion_synthetic  # noqa: E402

import trajfuse  # noqa: E402

CLI = os.environ.get("TRAJFUSE_CLI", "trajfuse")
TOL = 1e-12


def cli(*args):
    r = subprocess.run([CLI, *args], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


def read_jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f]


def write_jsonl(path, records):
    with open(path, "w") as f:
        for r in records:
            f.write(json.dumps(r) + "\n")


def add_neighbours(samples):
    """A lead car 12 m ahead in the target's own lane and direction for every third
    sample, so context_net sees context (its interaction slots take vehicles heading
    the target's way: the leader, the follower, ahead-left, ahead-right)."""
    for i, s in enumerate(samples):
        if i % 3 == 0:
            (x0, y0), (x1, y1) = s["history"][-2], s["history"][-1]
            norm = math.hypot(x1 - x0, y1 - y0)
            dx, dy = ((x1 - x0) / norm, (y1 - y0) / norm) if norm > 0.1 else (1.0, 0.0)
            hist = [[x + 12.0 * dx, y + 12.0 * dy] for x, y in s["history"]]
            s["neighbors"] = [{"id": "lead", "history": hist, "heading": math.atan2(dy, dx),
                               "speed": norm / 0.5, "size": [4.5, 1.8]}]
    return samples


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    d = tmp_path_factory.mktemp("bindings-fusion")
    paths = fusion_synthetic.write_dataset(str(d), 200, 60, seed=5)
    heldout = add_neighbours(read_jsonl(paths["heldout"]))
    write_jsonl(paths["heldout"], heldout)
    (d / "fusion.yaml").write_text("network:\n  hidden: [16, 8]\ntraining:\n  epochs: 2\n  batch_size: 32\n")
    fusion = str(d / "fusion.json")
    cli("train-fusion", "--train", paths["train"], "--heldout", paths["heldout"], "--baseline",
        paths["baseline"], "--config", str(d / "fusion.yaml"), "--out", fusion, "--quiet")
    context_net = str(d / "context_net.json")
    cli("train-baseline", "--train", paths["train"], "--heldout", paths["heldout"], "--out", context_net,
        "--epochs", "2", "--quiet")
    return {"dir": d, "paths": paths, "heldout": heldout, "fusion": fusion, "context_net": context_net}


def histories_of(samples):
    return np.array([s["history"] for s in samples], dtype=np.float64)


def most_probable(prediction):
    return prediction["modes"][int(np.argmax(prediction["probs"]))]  # argmax: first on ties, as C_0


def test_fuse_equals_the_cli(data):
    out = str(data["dir"] / "fused.jsonl")
    cli("fuse", "--model", data["fusion"], "--samples", data["paths"]["heldout"], "--baseline",
        data["paths"]["baseline"], "--out", out, "--quiet")
    expected = read_jsonl(out)
    by_id = {p["id"]: p for p in read_jsonl(data["paths"]["baseline"])}
    baseline = np.array([most_probable(by_id[s["id"]]) for s in data["heldout"]])
    model = trajfuse.FusionModel.load(data["fusion"])
    weights, fused = model.fuse(histories_of(data["heldout"]), baseline)
    assert weights.shape == (60, 6) and fused.shape == (60, 6, 2)
    assert weights.dtype == np.float64 and fused.dtype == np.float64
    for i, rec in enumerate(expected):
        np.testing.assert_allclose(weights[i], rec["weights"], rtol=0, atol=TOL)
        np.testing.assert_allclose(fused[i], rec["fused"], rtol=0, atol=TOL)
        np.testing.assert_allclose(baseline[i], rec["baseline"], rtol=0, atol=TOL)
    assert (model.history, model.horizon) == (8, 6)


def test_fuse_rejects_bad_arguments(data):
    model = trajfuse.FusionModel.load(data["fusion"])
    h, b = histories_of(data["heldout"][:4]), np.zeros((4, 6, 2))
    with pytest.raises(ValueError, match="expected 8"):
        model.fuse(h[:, 1:], b)
    with pytest.raises(ValueError, match="baseline has 5 points per agent, expected 6"):
        model.fuse(h, b[:, :5])
    with pytest.raises(ValueError, match="4 agents but baseline has 3"):
        model.fuse(h, b[:3])
    b[2, 1, 0] = np.nan
    with pytest.raises(ValueError, match=r"baseline\[2, 1\] is not finite"):
        model.fuse(h, b)
    with pytest.raises(ValueError, match="dtype float32"):
        model.fuse(h.astype(np.float32), np.zeros((4, 6, 2)))


def test_bad_checkpoints_raise_value_error(data, tmp_path):
    with pytest.raises(ValueError, match="nothing.json"):
        trajfuse.FusionModel.load(str(tmp_path / "nothing.json"))
    text = open(data["fusion"]).read()
    cut = tmp_path / "cut.json"
    cut.write_text(text[: len(text) // 2])
    with pytest.raises(ValueError, match="cut.json"):
        trajfuse.FusionModel.load(str(cut))


def test_a_model_of_the_baseline_modes_is_refused_not_answered_single_mode(data, tmp_path):
    (tmp_path / "modes.yaml").write_text("variant: extended\nextended:\n  baseline_modes: {enabled: true, count: 1}\n"
                                         "network:\n  hidden: [8]\ntraining:\n  epochs: 1\n")
    model_path = str(tmp_path / "modes.json")
    paths = data["paths"]
    cli("train-fusion", "--train", paths["train"], "--heldout", paths["heldout"], "--baseline", paths["baseline"],
        "--config", str(tmp_path / "modes.yaml"), "--out", model_path, "--quiet")
    model = trajfuse.FusionModel.load(model_path)
    h = histories_of(data["heldout"][:3])
    with pytest.raises(ValueError, match="baseline's other modes"):
        model.fuse(h, np.zeros((3, 6, 2)))


def predict_cli(data, name, *extra):
    out = str(data["dir"] / (name + ".jsonl"))
    cli("predict", "--predictor", name, "--samples", data["paths"]["heldout"], "--out", out, *extra)
    return read_jsonl(out)


def context_of(samples):
    return [{k: v for k, v in s.items() if k != "history"} for s in samples]


def test_context_net_predict_equals_the_cli(data):
    # All held-out samples share scene and t: the CLI predicts them as one tick, as here.
    expected = predict_cli(data, "context_net", "--checkpoint", data["context_net"])
    net = trajfuse.Predictor("context_net", data["context_net"])
    modes, probs = net.predict(histories_of(data["heldout"]), context=context_of(data["heldout"]))
    assert modes.shape == (60, 5, 6, 2) and probs.shape == (60, 5)
    for i, rec in enumerate(expected):
        np.testing.assert_allclose(modes[i], rec["modes"], rtol=0, atol=TOL)
        np.testing.assert_allclose(probs[i], rec["probs"], rtol=0, atol=TOL)
    # The neighbours reach the network: without context the agents that have one differ.
    bare, _ = net.predict(histories_of(data["heldout"]))
    assert np.abs(bare[0] - modes[0]).max() > 1e-9
    np.testing.assert_array_equal(bare[1], modes[1])  # sample 1 has no neighbour


def test_cv_predict_equals_the_cli_without_context(data):
    expected = predict_cli(data, "cv")
    modes, probs = trajfuse.Predictor("cv").predict(histories_of(data["heldout"]))
    assert modes.shape == (60, 1, 6, 2)
    for i, rec in enumerate(expected):
        np.testing.assert_allclose(modes[i], rec["modes"], rtol=0, atol=TOL)
        np.testing.assert_allclose(probs[i], rec["probs"], rtol=0, atol=TOL)
    assert trajfuse.Predictor("cv").predict(histories_of(data["heldout"]), horizon=3)[0].shape == (60, 1, 3, 2)


def test_predictor_errors_are_python_exceptions(data):
    h = histories_of(data["heldout"][:2])
    with pytest.raises(ValueError, match="context_net"):  # the message lists the known names
        trajfuse.Predictor("no_such_predictor")
    with pytest.raises(ValueError, match="list of 2 dicts"):
        trajfuse.Predictor("cv").predict(h, context=[{}])
    with pytest.raises(ValueError, match="supplies it"):
        trajfuse.Predictor("cv").predict(h, context=[{"history": []}, {}])
    with pytest.raises(ValueError, match=r"context\[1\].*neighbors"):
        trajfuse.Predictor("cv").predict(h, context=[{}, {"neighbors": 3}])
    with pytest.raises(ValueError, match="horizon"):
        trajfuse.Predictor("cv").predict(h, horizon=0)
    # A predictor process that dies at once is a runtime failure, not bad input.
    with pytest.raises(RuntimeError):
        trajfuse.Predictor("external", command="exit 0").predict(h)
    assert set(trajfuse.Predictor.names()) >= {"cv", "context_net", "file", "external"}


def test_eval_loop_example_reports_the_clis_ades(data):
    # examples/python_eval_loop.py with the file baseline must score what `trajfuse fuse` scores.
    out = str(data["dir"] / "fused-example.jsonl")
    summary = cli("fuse", "--model", data["fusion"], "--samples", data["paths"]["heldout"], "--baseline",
                  data["paths"]["baseline"], "--out", out).stdout
    example = os.path.join(os.environ.get("TRAJFUSE_SOURCE_DIR", "."), "examples", "python_eval_loop.py")
    r = subprocess.run([sys.executable, example, "--samples", data["paths"]["heldout"], "--fusion-model",
                        data["fusion"], "--baseline", "file", "--predictions", data["paths"]["baseline"]],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rows = {line.split()[0]: line.split() for line in r.stdout.splitlines()}
    assert rows["baseline"][2] == "60" and rows["fused"][2] == "60"
    assert "baseline ADE %s m, fused ADE %s m" % (rows["baseline"][4], rows["fused"][4]) in summary
