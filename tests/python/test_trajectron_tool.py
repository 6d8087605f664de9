"""tools/trajectron_predictions.py on hand-built structures shaped like
Trajectron++'s prediction output ({timestep: {node: samples}}); expected
records written out by hand."""
import json
import os
import pickle
import subprocess
import sys

import numpy as np
import pytest

SOURCE = os.environ.get("TRAJFUSE_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(SOURCE, "tools", "trajectron_predictions.py")
sys.path.insert(0, os.path.join(SOURCE, "tools"))
import trajectron_predictions as tp  # noqa: E402

TOKEN_A = "0123456789abcdef0123456789abcdef"
TOKEN_B = "fedcba9876543210fedcba9876543210"


class NodeType:
    def __init__(self, name):
        self.name = name


class Node:
    """What Trajectron++'s Node looks like to the tool: .id and .type.name."""
    def __init__(self, node_type, node_id):
        self.type = NodeType(node_type)
        self.id = node_id


def track(x0, y0, dx, steps=6):
    return np.array([[x0 + dx * (k + 1), y0] for k in range(steps)])


def run_tool(args):
    return subprocess.run([sys.executable, TOOL] + args, capture_output=True, text=True)


def test_predict_output_shape_becomes_one_record_per_vehicle_node():
    # predict() returns [1, S, T, 2] per node; 2 samples, 6 steps.
    samples = np.stack([track(0, 0, 1.0), track(0, 0, 2.0)])[np.newaxis]
    preds = {7: {Node("VEHICLE", TOKEN_A): samples,
                 Node("PEDESTRIAN", TOKEN_B): samples,
                 Node("VEHICLE", "ego"): samples}}
    records = tp.convert(preds, "61", offset=(100.0, 200.0))
    assert len(records) == 1
    r = records[0]
    assert r["id"] == "scene-0061/%s/3500" % TOKEN_A
    assert r["probs"] == [0.5, 0.5]
    # first mode: x = 100 + 1, 2, ..., 6; y = 200
    assert r["modes"][0] == [[101.0, 200.0], [102.0, 200.0], [103.0, 200.0],
                             [104.0, 200.0], [105.0, 200.0], [106.0, 200.0]]
    assert r["modes"][1][5] == [112.0, 200.0]


@pytest.mark.parametrize("shape_maker", [
    lambda t: t[np.newaxis, np.newaxis],      # [1, 1, T, 2]
    lambda t: t[np.newaxis][:, np.newaxis],   # [S=1, 1, T, 2]
    lambda t: t[np.newaxis],                  # [S, T, 2]
    lambda t: t,                              # [T, 2]
])
def test_common_shapes_are_accepted(shape_maker):
    records = tp.convert({0: {"VEHICLE/" + TOKEN_A: shape_maker(track(5, 5, 0.5))}}, "scene-0103")
    assert records[0]["id"] == "scene-0103/%s/0" % TOKEN_A
    assert records[0]["modes"] == [[[5.5, 5.0], [6.0, 5.0], [6.5, 5.0], [7.0, 5.0], [7.5, 5.0], [8.0, 5.0]]]
    assert records[0]["probs"] == [1.0]


def test_longer_horizons_are_cut_and_shorter_ones_rejected():
    long = track(0, 0, 1.0, steps=12)
    assert len(tp.convert({1: {TOKEN_A: long}}, "scene-0001")[0]["modes"][0]) == 6
    with pytest.raises(tp.InputError):
        tp.convert({1: {TOKEN_A: track(0, 0, 1.0, steps=4)}}, "scene-0001")


def test_cli_reads_a_multi_scene_pickle_with_offsets(tmp_path):
    preds = {"61": {8: {"VEHICLE/" + TOKEN_B: track(0, 0, 1.0)[np.newaxis, np.newaxis]},
                    7: {"VEHICLE/" + TOKEN_A: track(0, 0, 1.0)[np.newaxis, np.newaxis]}},
             "scene-0103": {2: {TOKEN_A: track(1, 1, 1.0)}}}
    (tmp_path / "p.pkl").write_bytes(pickle.dumps(preds))
    (tmp_path / "off.json").write_text(json.dumps({"61": [10.0, 20.0]}))
    r = run_tool(["--predictions", str(tmp_path / "p.pkl"), "--offsets", str(tmp_path / "off.json"),
                  "--out", str(tmp_path / "out.jsonl")])
    assert r.returncode == 0, r.stderr
    lines = [json.loads(l) for l in (tmp_path / "out.jsonl").read_text().splitlines()]
    # sorted by scene, time, node
    assert [l["id"] for l in lines] == ["scene-0061/%s/3500" % TOKEN_A, "scene-0061/%s/4000" % TOKEN_B,
                                        "scene-0103/%s/1000" % TOKEN_A]
    assert lines[0]["modes"][0][0] == [11.0, 20.0]
    assert lines[2]["modes"][0][0] == [2.0, 1.0]


def test_cli_single_scene_json_needs_scene(tmp_path):
    (tmp_path / "p.json").write_text(json.dumps({"3": {TOKEN_A: track(0, 0, 1.0).tolist()}}))
    r = run_tool(["--predictions", str(tmp_path / "p.json"), "--out", str(tmp_path / "o.jsonl")])
    assert r.returncode == 2
    assert "--scene" in r.stderr
    r = run_tool(["--predictions", str(tmp_path / "p.json"), "--scene", "scene-0916", "--offset", "1", "2",
                  "--out", str(tmp_path / "o.jsonl")])
    assert r.returncode == 0, r.stderr
    line = json.loads((tmp_path / "o.jsonl").read_text())
    assert line["id"] == "scene-0916/%s/1500" % TOKEN_A
    assert line["modes"][0][0] == [2.0, 2.0]


def test_non_finite_prediction_is_an_error_naming_the_node(tmp_path):
    bad = track(0, 0, 1.0)
    bad[2, 0] = np.nan
    (tmp_path / "p.pkl").write_bytes(pickle.dumps({4: {TOKEN_A: bad}}))
    r = run_tool(["--predictions", str(tmp_path / "p.pkl"), "--scene", "61", "--out", str(tmp_path / "o.jsonl")])
    assert r.returncode == 2
    assert TOKEN_A in r.stderr and "timestep 4" in r.stderr
    assert not (tmp_path / "o.jsonl").exists()
