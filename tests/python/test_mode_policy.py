"""`trajfuse fuse --all-modes --mode-policy diverse` against numpy.

Synthetic agents (fusion_synthetic.py) get a four-mode baseline whose most
probable mode changes from sample to sample; a small checkpoint is trained,
`fuse --all-modes` writes every mode fused (policy `all`), and the `diverse`
output is recomputed here from the baseline modes and those fused modes alone
(docs/fusion.md "K-mode fusion": lower modes 0.75 b_k + 0.25 f_k, the unfused
top mode swapped in for the most redundant member). Also: the top-1 fields
are the same bytes under every policy, and bad policy arguments exit 2.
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
import fusion_synthetic as syn  # noqa: E402

CLI = os.environ.get("TRAJFUSE_CLI", "trajfuse")


def run(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True)


def read_jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f]


def four_modes(history, i):
    (x6, y6), (x7, y7) = history[-2], history[-1]
    dx, dy = x7 - x6, y7 - y6
    c, s = math.cos(0.3), math.sin(0.3)
    steps = range(1, syn.HORIZON + 1)
    modes = [[[x7 + f * dx * t, y7 + f * dy * t] for t in steps] for f in (1.0, 0.5, 1.4)]
    modes.append([[x7 + (c * dx - s * dy) * t, y7 + (s * dx + c * dy) * t] for t in steps])
    probs = [0.1, 0.2, 0.3, 0.4]
    r = i % 4  # the most probable mode moves through every slot
    return modes, probs[r:] + probs[:r]


def diverse_reference(base, fused, top):
    """base, fused: (K, T, 2); top: index of the most probable mode."""
    k = len(base)
    out = 0.75 * base + 0.25 * fused
    out[top] = fused[top]
    members = np.concatenate([out, base[top][None]], 0)
    d = np.linalg.norm(members[:, None] - members[None], axis=-1).mean(-1)
    d[np.arange(k + 1), np.arange(k + 1)] = np.inf
    nn = d.min(1)
    nn[top] = np.inf
    leaver = int(np.argmin(nn))
    if leaver != k:
        out[leaver] = base[top]
    return out, leaver != k


@pytest.fixture(scope="module")
def fused_files(tmp_path_factory):
    d = tmp_path_factory.mktemp("mode-policy")
    paths = syn.write_dataset(str(d), 300, 100, 3)
    samples, predictions = syn.make_set(random.Random(11), "ev", 80)
    for i, (s, p) in enumerate(zip(samples, predictions)):
        p["modes"], p["probs"] = four_modes(s["history"], i)
    paths["eval"] = str(d / "eval.jsonl")
    paths["eval_baseline"] = str(d / "eval_baseline.jsonl")
    syn.write_jsonl(paths["eval"], samples)
    syn.write_jsonl(paths["eval_baseline"], predictions)
    cfg = d / "fusion.yaml"
    cfg.write_text("network:\n  hidden: [16, 8]\ntraining:\n  epochs: 2\n  batch_size: 32\n")
    paths["model"] = str(d / "m.json")
    r = run("train-fusion", "--train", paths["train"], "--heldout", paths["heldout"], "--baseline",
            paths["baseline"], "--config", str(cfg), "--out", paths["model"], "--quiet")
    assert r.returncode == 0, r.stderr
    common = ["fuse", "--model", paths["model"], "--samples", paths["eval"], "--baseline",
              paths["eval_baseline"], "--quiet", "--all-modes"]
    for name, extra in (("default", []), ("all", ["--mode-policy", "all"]),
                        ("diverse", ["--mode-policy", "diverse"])):
        paths[name] = str(d / (name + ".jsonl"))
        r = run(*common, "--out", paths[name], *extra)
        assert r.returncode == 0, r.stderr
    paths["dir"] = d
    return paths, predictions


def test_diverse_matches_numpy_from_the_fused_modes(fused_files):
    paths, predictions = fused_files
    every = read_jsonl(paths["all"])
    diverse = read_jsonl(paths["diverse"])
    assert len(every) == len(diverse) == len(predictions) == 80
    kept = 0
    for a, v, p in zip(every, diverse, predictions):
        assert a["id"] == v["id"] == p["id"]
        top = int(np.argmax(p["probs"]))
        expect, keeps_top = diverse_reference(np.array(p["modes"]), np.array(a["modes"]), top)
        np.testing.assert_allclose(np.array(v["modes"]), expect, rtol=0, atol=1e-9)
        kept += keeps_top
        # The top-1 fields and the probabilities do not depend on the policy.
        for key in ("weights", "fused", "baseline", "probs"):
            assert v[key] == a[key], key
        assert v["modes"][top] == v["fused"]
    assert 0 < kept < 80, kept  # both branches of the rule are exercised


def test_policy_all_is_the_default_byte_for_byte(fused_files):
    paths, _ = fused_files
    with open(paths["default"], "rb") as a, open(paths["all"], "rb") as b:
        assert a.read() == b.read()


def test_evaluate_scores_the_diverse_modes(fused_files):
    paths, predictions = fused_files
    out = paths["dir"] / "ev"
    r = run("evaluate", "--samples", paths["eval"], "--baseline", paths["eval_baseline"],
            "--fused", paths["diverse"], "--out", str(out))
    assert r.returncode == 0, r.stderr
    # In process: the same modes as the file.
    r2 = run("evaluate", "--samples", paths["eval"], "--baseline", paths["eval_baseline"],
             "--model", paths["model"], "--all-modes", "--mode-policy", "diverse", "--out",
             str(paths["dir"] / "ev2"))
    assert r2.returncode == 0, r2.stderr
    m1 = json.loads((out / "metrics.json").read_text())["groups"]["all"]["multimodal"]["fused"]
    m2 = json.loads((paths["dir"] / "ev2" / "metrics.json").read_text())["groups"]["all"]["multimodal"]["fused"]
    # fuse batches the network, evaluate runs it per agent: equal up to rounding.
    for a, b in zip(m1["top_k"], m2["top_k"]):
        assert a["min_ade"] == pytest.approx(b["min_ade"], rel=0, abs=1e-9)
    # minADE_k of the written modes, recomputed: the k most probable modes' best ADE.
    truth = {s["id"]: np.array(s["future"]) for s in read_jsonl(paths["eval"])}
    probs = {p["id"]: p["probs"] for p in predictions}
    for entry in m1["top_k"]:
        k, errs = entry["k"], []
        for v in read_jsonl(paths["diverse"]):
            order = np.argsort(-np.array(probs[v["id"]]), kind="stable")[:k]
            modes = np.array(v["modes"])[order]
            errs.append(np.linalg.norm(modes - truth[v["id"]][None], axis=-1).mean(-1).min())
        assert entry["min_ade"] == pytest.approx(float(np.mean(errs)), rel=0, abs=1e-9)


@pytest.mark.parametrize("extra,needle", [
    (["--all-modes", "--mode-policy", "bogus"], "'bogus'"),
    (["--all-modes", "--mode-policy", "Diverse"], "'Diverse'"),
    (["--all-modes", "--mode-policy", ""], "''"),
    (["--mode-policy", "diverse"], "needs --all-modes"),
])
def test_bad_policy_arguments_exit_2_and_write_nothing(fused_files, extra, needle):
    paths, _ = fused_files
    out = paths["dir"] / "bad.jsonl"
    r = run("fuse", "--model", paths["model"], "--samples", paths["eval"], "--baseline",
            paths["eval_baseline"], "--out", str(out), *extra)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "--mode-policy" in r.stderr and needle in r.stderr, r.stderr
    assert not out.exists()
