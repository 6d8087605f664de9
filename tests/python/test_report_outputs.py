"""trajfuse evaluate outputs, checked from a second language: every SVG parses
as XML with the expected number of data series, report.html has no external
resources, and per_sample.csv column means equal metrics.json (numpy)."""
import csv
import json
import math
import os
import subprocess
import xml.etree.ElementTree as ET

import numpy as np

CLI = os.environ.get("TRAJFUSE_CLI", "trajfuse")
SVG = "{http://www.w3.org/2000/svg}"


def still_history():
    return [[0.0, 0.0]] * 8


def write_fixture(d):
    """Six samples, one per regime shape, all with still histories (the EKF
    candidates are then exact and the inputs stay valid whatever they are)."""
    futures = {
        "s_cv": [[float(t), 0.0] for t in range(1, 7)],
        "s_acc": [[0.75 * (0.5 * t) ** 2, 0.0] for t in range(1, 7)],
        "s_left": [[float(t), 0.3 * t * t] for t in range(1, 7)],
        "s_right": [[float(t), -0.3 * t * t] for t in range(1, 7)],
        "s_stop": [[0.0, 0.0]] * 6,
        "s_stop2": [[0.1, 0.0]] * 6,
    }
    with open(os.path.join(d, "s.jsonl"), "w") as s, open(os.path.join(d, "b.jsonl"), "w") as b, \
            open(os.path.join(d, "f.jsonl"), "w") as f:
        for i, (sid, fut) in enumerate(futures.items()):
            s.write(json.dumps({"id": sid, "history": still_history(), "future": fut,
                                "neighbors": [{"id": "x", "history": [[1, 1]]}], "map": []}) + "\n")
            m0 = [[x, y + 1.0 + 0.1 * i] for x, y in fut]
            m1 = [[x + 0.5, y] for x, y in fut]
            b.write(json.dumps({"id": sid, "modes": [m0, m1], "probs": [0.6, 0.4]}) + "\n")
            fused = [[x, y + 0.5] for x, y in fut]
            f.write(json.dumps({"id": sid, "weights": [0.5, 0.1, 0.1, 0.1, 0.1, 0.1],
                                "fused": fused, "baseline": m0}) + "\n")


def run(tmp_path):
    d = str(tmp_path)
    write_fixture(d)
    out = os.path.join(d, "out")
    r = subprocess.run([CLI, "evaluate", "--samples", d + "/s.jsonl", "--baseline", d + "/b.jsonl",
                        "--fused", d + "/f.jsonl", "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return out


def series(path):
    root = ET.parse(path).getroot()
    assert root.tag == SVG + "svg"
    return [g.get("data-name") for g in root.iter(SVG + "g") if g.get("class") == "series"]


def test_every_svg_parses_and_has_its_series(tmp_path):
    out = run(tmp_path)
    figs = os.path.join(out, "figures")
    assert len(series(os.path.join(figs, "mode_probabilities.svg"))) == 3
    assert series(os.path.join(figs, "regime_ade.svg")) == ["baseline (C_0)", "fused"]
    assert len(series(os.path.join(figs, "ade_cdf.svg"))) == 2
    examples = [f for f in os.listdir(figs) if f.startswith("example_")]
    assert examples, "no qualitative examples"
    for name in examples:
        s = series(os.path.join(figs, name))
        # five faint EKF candidates, history, baseline, fused, truth
        assert len(s) == 9, (name, s)
        assert s[-1] == "truth"


def test_html_needs_no_network(tmp_path):
    out = run(tmp_path)
    html = open(os.path.join(out, "report.html"), encoding="utf-8").read()
    for banned in ("<script", "<link", "<img", "src=", "href=", "url(", "@import"):
        assert banned not in html, banned
    assert html.count("<svg") == len(os.listdir(os.path.join(out, "figures")))


def test_per_sample_csv_means_equal_metrics_json(tmp_path):
    out = run(tmp_path)
    with open(os.path.join(out, "per_sample.csv"), newline="") as fh:
        rows = list(csv.DictReader(fh))
    metrics = json.load(open(os.path.join(out, "metrics.json")))
    assert metrics["format"] == "trajfuse.metrics/1"
    assert metrics["samples"] == len(rows) == 6
    cols = [c for c in rows[0] if c not in ("id", "regime")]
    for name, group in metrics["groups"].items():
        members = [r for r in rows if name == "all" or r["regime"] == name]
        assert group["count"] == len(members), name
        for c in cols:
            want = group["column_means"][c]
            if not members:
                assert want is None
                continue
            got = float(np.mean([float(r[c]) for r in members]))
            assert math.isclose(got, want, rel_tol=1e-12, abs_tol=1e-12), (name, c, got, want)
    # Independent recomputation of one metric from the raw inputs: fused ADE is 0.5 m by construction.
    assert math.isclose(metrics["groups"]["all"]["table1"]["fused"]["ade"], 0.5, abs_tol=1e-12)
