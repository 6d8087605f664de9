"""`trajfuse run` with an `ablation:` section (docs/run.md "Ablation table"),
checked from a second language: a bad section or a bad variant file is exit 2
with one line naming file, line and key before anything runs, and a tiny study's
table cells (ablation/ablation.json, report.md, study_metrics.json) equal the
relative ADE improvement over C_0 recomputed here with numpy from the samples,
the baseline's predictions and the fused files, regime by regime."""
import json
import os
import subprocess

import numpy as np
import pytest

CLI = os.environ.get("TRAJFUSE_CLI", "trajfuse")
SRC = os.environ.get("TRAJFUSE_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CFG = os.path.join(SRC, "configs")
REGIMES = ["cv", "accel", "decel", "left", "right", "stationary"]


def tiny_study(noisy="[highway_noisy]", variants=None):
    """One family, three seeds of 10 s, one baseline epoch, two fusion epochs."""
    variants = variants or [("paper", CFG + "/fusion_paper.yaml"), ("extended", CFG + "/fusion.yaml")]
    lines = [
        "families: [highway]",
        "scenarios_dir: " + os.path.join(SRC, "scenarios"),
        "seeds: {train: [1], heldout: [2], eval: [3]}",
        "duration: 10",
        "jobs: 2",
        "baseline: {config: " + CFG + "/context_net.yaml, epochs: 1}",
        "fusion: {config: " + CFG + "/fusion.yaml, epochs: 2}",
        "evaluation: {config: " + CFG + "/eval.yaml}",
        "closed_loop: {enabled: false}",
        "ablation:",
        "  variants:",
    ]
    lines += ["    - {name: %s, config: %s}" % v for v in variants]
    lines.append("  noisy_families: " + noisy)
    return "\n".join(lines) + "\n"


def run(args):
    return subprocess.run([CLI] + args, capture_output=True, text=True)


def test_shipped_ablation_config_is_read():
    # A bad run config is refused before any output; a good one would start
    # simulating, so only the exit-2 paths run the command here.
    with open(os.path.join(CFG, "run_ablation.yaml")) as f:
        text = f.read()
    for name in ("fusion_paper.yaml", "fusion_gate.yaml", "fusion_g1_leader.yaml", "fusion_session10.yaml",
                 "fusion_no_modes.yaml", "fusion.yaml"):
        assert name in text
        assert os.path.exists(os.path.join(CFG, name))


def test_unknown_key_and_bad_variant_file_exit_2_naming_file_line_and_key(tmp_path):
    d = str(tmp_path)
    cfg = os.path.join(d, "r.yaml")
    out = os.path.join(d, "out")
    # Line 12 is the first variant (tiny_study's lines 1-11 come first).
    text = tiny_study().replace("{name: paper, config:", "{name: paper, confg:")
    with open(cfg, "w") as f:
        f.write(text)
    r = run(["run", "--config", cfg, "--out", out])
    assert r.returncode == 2, r.stderr
    assert r.stderr == "trajfuse run: error: %s:12: unknown key 'ablation.variants[0].confg'\n" % cfg
    assert not os.path.exists(out)

    with open(cfg, "w") as f:
        f.write(tiny_study().replace("  noisy_families:", "  noisy_familes:"))
    r = run(["run", "--config", cfg, "--out", out])
    assert r.returncode == 2
    assert r.stderr == "trajfuse run: error: %s:14: unknown key 'ablation.noisy_familes'\n" % cfg

    # A variant file with a misspelt key: its own file, line and key, then which variant of which run config.
    bad = os.path.join(d, "bad_fusion.yaml")
    with open(bad, "w") as f:
        f.write("variant: extended\nextended:\n  leader:\n    rnage: 50\n")
    with open(cfg, "w") as f:
        f.write(tiny_study(variants=[("paper", CFG + "/fusion_paper.yaml"), ("bad", bad)]))
    r = run(["run", "--config", cfg, "--out", out])
    assert r.returncode == 2
    assert r.stderr == ("trajfuse run: error: %s:4: unknown key 'extended.leader.rnage' "
                        "(ablation variant 'bad' of %s)\n" % (bad, cfg))
    assert not os.path.exists(out)

    # A noisy family without a scenario file: exit 2 before any simulation.
    with open(cfg, "w") as f:
        f.write(tiny_study(noisy="[highway_noisier]"))
    r = run(["run", "--config", cfg, "--out", out])
    assert r.returncode == 2
    assert "family 'highway_noisier': no scenario file" in r.stderr
    assert not os.path.exists(out)


def read_jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def expected_cells(samples_path, baseline_path, fused_path):
    """Per group: (count, 1 - sum fused ADE / sum C_0 ADE), from the raw files.
    C_0 is the baseline's most probable mode (method.md); the regime is the
    sample's own truth label."""
    samples = {s["id"]: s for s in read_jsonl(samples_path)}
    base = {b["id"]: b for b in read_jsonl(baseline_path)}
    ade_b, ade_f, reg = [], [], []
    for rec in read_jsonl(fused_path):
        s = samples[rec["id"]]
        fut = np.array(s["future"], dtype=float)
        b = base[rec["id"]]
        c0 = np.array(b["modes"][int(np.argmax(b["probs"]))], dtype=float)
        fused = np.array(rec["fused"], dtype=float)
        ade_b.append(np.linalg.norm(c0 - fut, axis=1).mean())
        ade_f.append(np.linalg.norm(fused - fut, axis=1).mean())
        reg.append(s["regime"])
    assert len(ade_f) == len(samples)
    ade_b, ade_f, reg = np.array(ade_b), np.array(ade_f), np.array(reg)
    cells = {}
    for g in ["all"] + REGIMES:
        m = np.ones(len(reg), bool) if g == "all" else reg == g
        cells[g] = (int(m.sum()), 1.0 - ade_f[m].sum() / ade_b[m].sum() if m.any() else None)
    return cells


def test_tiny_study_table_equals_numpy_from_the_fused_files(tmp_path):
    d = str(tmp_path)
    cfg = os.path.join(d, "r.yaml")
    out = os.path.join(d, "out")
    with open(cfg, "w") as f:
        f.write(tiny_study())
    r = run(["run", "--quiet", "--config", cfg, "--out", out])
    assert r.returncode == 0, r.stderr
    j = json.load(open(os.path.join(out, "ablation", "ablation.json")))
    assert j["format"] == "trajfuse.ablation/1"
    assert [t["data"] for t in j["tables"]] == ["clean", "noisy"]
    metrics = json.load(open(os.path.join(out, "study_metrics.json")))["metrics"]
    md = open(os.path.join(out, "report.md")).read()
    assert "## Ablation: fusion variants per regime" in md
    assert "ablation/" in json.load(open(os.path.join(out, "manifest.json")))["files"]
    files = {
        ("clean", "paper"): ("data/eval.jsonl", "predictions/baseline_eval.jsonl", "ablation/paper.fused_eval.jsonl"),
        # extended is the run's own fusion config: its fusion step's output is reused, not trained again.
        ("clean", "extended"): ("data/eval.jsonl", "predictions/baseline_eval.jsonl", "predictions/fused_eval.jsonl"),
        ("noisy", "paper"): ("ablation/eval_noisy.jsonl", "ablation/baseline_eval_noisy.jsonl",
                             "ablation/paper.fused_noisy.jsonl"),
        ("noisy", "extended"): ("ablation/eval_noisy.jsonl", "ablation/baseline_eval_noisy.jsonl",
                                "ablation/extended.fused_noisy.jsonl"),
    }
    assert not os.path.exists(os.path.join(out, "ablation", "extended.fusion.json"))
    checked = 0
    for table in j["tables"]:
        assert [row["variant"] for row in table["rows"]] == ["paper", "extended"]
        for row in table["rows"]:
            paths = [os.path.join(out, p) for p in files[(table["data"], row["variant"])]]
            exp = expected_cells(*paths)
            cells = []
            for g in ["all"] + REGIMES:
                cell = row["groups"][g]
                n, want = exp[g]
                assert cell["count"] == n, (table["data"], row["variant"], g)
                if want is None:
                    assert cell["estimate"] is None
                    cells.append("n/a")
                    continue
                assert cell["estimate"] == pytest.approx(want, abs=1e-9), (table["data"], row["variant"], g)
                assert cell["ci_low"] <= cell["ci_high"]
                key = "ablation.%s.%s.%s.ade_improvement" % (table["data"], row["variant"], g)
                assert metrics[key] == cell["estimate"]
                cells.append("%.2f [%.2f, %.2f]" % (100 * cell["estimate"], 100 * cell["ci_low"],
                                                    100 * cell["ci_high"]))
                checked += 1
            assert ("| %s | " % row["variant"]) + " | ".join(cells) + " |" in md
    assert checked >= 8  # at least "all" and one regime per variant and table
    # Resumable: a second run into the same folder does nothing.
    r = run(["run", "--config", cfg, "--out", out])
    assert r.returncode == 0 and "nothing to do" in r.stderr
