"""trajfuse live's ego warnings, checked from a second language on a real
SUMO run: on highway (seed 1, 20 s) a car of the middle lane cuts in 4 m
from an ego, so warnings must fire; every row of warnings.csv, and no other,
is what this file computes from the run's own predictions.jsonl.zst and the
tracks of `trajfuse simulate` with the same scenario and seed (the same
traffic: tests/closedloop/test_live_cli.cpp), with the geometry of
docs/evaluation.md "Collision warnings" written out again here: boxes
inflated by the margin, heading along each predicted step (the previous one
below min_heading_step), the separating-axis test, warn when
dt x first conflict step <= warn_ttc, pairs within the radius."""
import csv
import json
import math
import os
import subprocess
import tempfile

import pytest

CLI = os.environ.get("TRAJFUSE_CLI", "trajfuse")
SOURCE = os.environ.get("TRAJFUSE_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
RUN = ["--scenario", os.path.join(SOURCE, "scenarios", "highway.yaml"), "--seed", "1", "--warmup", "30",
       "--duration", "20"]
# configs/closed_loop.yaml's warnings section (the built-in defaults, WarningConfig).
MARGIN, WARN_TTC, RADIUS, MIN_STEP, OTHER_LENGTH, OTHER_WIDTH = 0.3, 3.0, 50.0, 0.10, 4.5, 1.8
DT = 0.5


def cli(*args):
    r = subprocess.run([CLI, *args], capture_output=True, text=True)
    if r.returncode == 3 and "without SUMO" in r.stderr:
        pytest.skip("trajfuse built without SUMO")
    assert r.returncode == 0, r.stderr
    return r


def predictions(folder):
    text = subprocess.run(["zstdcat", os.path.join(folder, "predictions.jsonl.zst")], capture_output=True,
                          text=True, check=True).stdout.splitlines()
    assert json.loads(text[0])["format"] == "trajfuse.live_predictions/1"
    return [json.loads(line) for line in text[1:]]


def overlap(a, b):
    """Separating-axis test of two boxes (centre, unit axis, half length, half width); touching overlaps."""
    (ca, ua, la, wa), (cb, ub, lb, wb) = a, b
    d = (cb[0] - ca[0], cb[1] - ca[1])
    va, vb = (-ua[1], ua[0]), (-ub[1], ub[0])
    dot = lambda p, q: p[0] * q[0] + p[1] * q[1]
    for n in (ua, va, ub, vb):
        pa = la * abs(dot(ua, n)) + wa * abs(dot(va, n))
        pb = lb * abs(dot(ub, n)) + wb * abs(dot(vb, n))
        if abs(dot(d, n)) > pa + pb:
            return False
    return True


def boxes(now, heading, steps, length, width):
    """The footprint at each predicted step: along that step's displacement,
    the previous direction while it moves less than MIN_STEP."""
    axis = (math.cos(heading), math.sin(heading))
    prev, out = now, []
    for p in steps:
        dx, dy = p[0] - prev[0], p[1] - prev[1]
        n = math.hypot(dx, dy)
        if n >= MIN_STEP and n > 0:
            axis = (dx / n, dy / n)
        out.append((tuple(p), axis, length / 2 + MARGIN, width / 2 + MARGIN))
        prev = p
    return out


def expected_warnings(preds, points, egos):
    by_t = {}
    for p in preds:
        by_t.setdefault(p["t"], []).append(p)
    rows = []
    for t in sorted(by_t):
        tick = by_t[t]
        paths = []
        for p in tick:
            q = points[(p["id"], round(t * 1000))]
            now = (float(q["x"]), float(q["y"]))
            length = float(q["length"]) if float(q["length"]) > 0 else OTHER_LENGTH
            width = float(q["width"]) if float(q["width"]) > 0 else OTHER_WIDTH
            paths.append((now, boxes(now, float(q["heading"]), p["future"], length, width)))
        ids = [p["id"] for p in tick]
        for ego in egos:
            if ego not in ids:
                continue
            e = ids.index(ego)
            for j, other in enumerate(ids):
                if j == e:
                    continue
                d = math.dist(paths[e][0], paths[j][0])
                if d > RADIUS:
                    continue
                step = next((k + 1 for k, (a, b) in enumerate(zip(paths[e][1], paths[j][1])) if overlap(a, b)), 0)
                if step > 0 and DT * step <= WARN_TTC + 1e-9:
                    rows.append((t, ego, other, step, d))
    return rows


def test_live_warnings_are_the_geometry_of_its_own_predictions():
    with tempfile.TemporaryDirectory() as d:
        cache = ["--cache-dir", os.path.join(d, "cache"), "--quiet"]
        # Every vehicle of the first 100 predictions is an ego (radius 1,000 m: all predicted).
        cli("live", *RUN, "--predictor", "cv", "--out", os.path.join(d, "all"), *cache)
        egos = []
        for p in predictions(os.path.join(d, "all"))[:100]:
            if p["id"] not in egos:
                egos.append(p["id"])
        live = os.path.join(d, "live")
        cli("live", *RUN, "--predictor", "cv", "--egos", ",".join(egos), "--radius", "1000", "--out", live, *cache)
        cli("simulate", *RUN, "--out", os.path.join(d, "sim"), *cache)

        points = {}
        with open(os.path.join(d, "sim", "tracks.csv")) as f:
            for r in csv.DictReader(f):
                points[(r["agent"].split("~")[0], round(float(r["t"]) * 1000))] = r
        preds = predictions(live)
        assert len(preds) > 1000
        expected = expected_warnings(preds, points, egos)
        with open(os.path.join(live, "warnings.csv")) as f:
            got = [(float(r["t"]), r["ego"], r["other"], int(r["predicted_step"]), float(r["distance"]))
                   for r in csv.DictReader(f)]
        assert len(expected) >= 1, "no warning fired: the scenario no longer has its cut-in"
        assert [g[:4] for g in got] == [e[:4] for e in expected]
        for g, e in zip(got, expected):
            assert g[4] == pytest.approx(e[4], abs=1e-9)
        summary = json.load(open(os.path.join(live, "summary.json")))
        assert summary["warnings"] == len(got)
