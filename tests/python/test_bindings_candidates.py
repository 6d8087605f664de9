"""trajfuse.candidates and trajfuse.PredictorConfig against `trajfuse candidates`.

The CLI is the independent reference: the same histories go through
`trajfuse candidates` (JSON in, 17-digit JSON out) and through the module;
every number must agree to 1e-12. Needs PYTHONPATH to hold the built module
(ctest's python_bindings sets it) and TRAJFUSE_CLI.
"""
import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import trajfuse

CLI = os.environ.get("TRAJFUSE_CLI", "trajfuse")
TOL = 1e-12


def varied_histories(n, seed, length=8):
    """Cruising, braking, accelerating, turning, parked and noisy agents."""
    rng = np.random.default_rng(seed)
    out = np.empty((n, length, 2))
    for i in range(n):
        theta, v = rng.uniform(-np.pi, np.pi), rng.uniform(0.0, 30.0) * (i % 7 != 0)
        a, omega = rng.uniform(-4.0, 4.0), rng.uniform(-0.5, 0.5)
        p = rng.uniform(-100.0, 100.0, 2)
        for t in range(length):
            out[i, t] = p + rng.normal(0.0, 0.2, 2) * (i % 3 == 0)
            p = p + np.array([np.cos(theta), np.sin(theta)]) * v * 0.5
            v, theta = max(0.0, v + a * 0.5), theta + omega * 0.5
    return out


def cli_candidates(tmp_path, histories, config_yaml=None):
    src, dst = tmp_path / "h.jsonl", tmp_path / "c.jsonl"
    with open(src, "w") as f:
        for i, h in enumerate(histories):
            f.write(json.dumps({"id": "a%d" % i, "history": h.tolist()}) + "\n")
    args = [CLI, "candidates", "--in", str(src), "--out", str(dst)]
    if config_yaml is not None:
        (tmp_path / "p.yaml").write_text(config_yaml)
        args += ["--config", str(tmp_path / "p.yaml")]
    r = subprocess.run(args, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return [json.loads(line) for line in dst.read_text().splitlines()]


def assert_same_as_cli(out, records):
    assert len(records) == out["states"].shape[0]
    for i, rec in enumerate(records):
        np.testing.assert_allclose(out["states"][i], rec["state"], rtol=0, atol=TOL)
        np.testing.assert_allclose(out["covariances"][i].ravel(), rec["covariance"], rtol=0, atol=TOL)
        np.testing.assert_allclose(out["candidates"][i], rec["candidates"], rtol=0, atol=TOL)
        np.testing.assert_allclose(out["mode_probs"][i], rec["mode_probs"], rtol=0, atol=TOL)
        np.testing.assert_allclose(out["motion_summaries"][i], rec["motion_summary"], rtol=0, atol=TOL)
        assert rec["modes"] == list(trajfuse.MODES)


def test_candidates_equal_the_cli_on_varied_histories(tmp_path):
    histories = varied_histories(300, seed=3)
    assert_same_as_cli(trajfuse.candidates(histories), cli_candidates(tmp_path, histories))


def test_config_dict_equals_the_cli_with_the_same_yaml(tmp_path):
    config = {"sample": {"horizon": 9}, "modes": {"accel_min": 2.5, "left_min": 0.3},
              "scores": {"a_thr": 0.7}}
    histories = varied_histories(60, seed=4)
    out = trajfuse.candidates(histories, config=config)
    assert out["candidates"].shape == (60, 5, 9, 2)
    # JSON is YAML: the CLI reads the very same text.
    assert_same_as_cli(out, cli_candidates(tmp_path, histories, json.dumps(config)))
    # and the config object gives the same arrays as the dict
    same = trajfuse.candidates(histories, config=trajfuse.PredictorConfig.from_dict(config))
    np.testing.assert_array_equal(same["candidates"], out["candidates"])


def test_config_loads_from_yaml_file_and_round_trips_as_dict(tmp_path):
    source = os.environ.get("TRAJFUSE_SOURCE_DIR", ".")
    from_file = trajfuse.PredictorConfig.load(os.path.join(source, "configs", "predictor.yaml"))
    assert from_file.to_dict() == trajfuse.PredictorConfig().to_dict()
    (tmp_path / "c.yaml").write_text("sample:\n  horizon: 4\n")
    loaded = trajfuse.PredictorConfig.load(str(tmp_path / "c.yaml"))
    assert (loaded.horizon, loaded.history, loaded.dt) == (4, 8, 0.5)
    assert trajfuse.PredictorConfig.from_dict(loaded.to_dict()).to_dict() == loaded.to_dict()
    assert trajfuse.PredictorConfig.from_yaml("sample:\n  dt: 0.25\n").dt == 0.25


def test_shapes_and_dtypes():
    out = trajfuse.candidates(varied_histories(7, seed=5))
    expected = {"states": (7, 4), "covariances": (7, 4, 4), "candidates": (7, 5, 6, 2),
                "mode_probs": (7, 5), "motion_summaries": (7, 5)}
    assert {k: v.shape for k, v in out.items()} == expected
    for v in out.values():
        assert v.dtype == np.float64 and v.flags.c_contiguous
    np.testing.assert_allclose(out["mode_probs"].sum(axis=1), 1.0, atol=1e-12)
    empty = trajfuse.candidates(np.zeros((0, 8, 2)))
    assert empty["candidates"].shape == (0, 5, 6, 2)


def test_straight_cruise_matches_hand_computed_candidates():
    # 5 m per 0.5 s along +x: x_hat = (35, 0, 0, 10) and CV moves 5 m a step.
    h = np.array([[[5.0 * i, 0.0] for i in range(8)]])
    out = trajfuse.candidates(h)
    np.testing.assert_allclose(out["states"][0], [35, 0, 0, 10], atol=1e-12)
    np.testing.assert_allclose(out["candidates"][0, 0, :, 0], 35 + 5 * np.arange(1, 7), atol=1e-12)


def test_non_contiguous_and_offset_views_give_the_same_numbers():
    base = varied_histories(20, seed=6)
    wide = np.zeros((20, 8, 3))
    wide[:, :, 1:] = base
    view = wide[:, :, 1:]  # strided, data pointer offset by 8 bytes
    assert not view.flags.c_contiguous
    np.testing.assert_array_equal(trajfuse.candidates(view)["candidates"],
                                  trajfuse.candidates(base)["candidates"])


def test_shorter_histories_are_supported_down_to_three_points():
    out = trajfuse.candidates(varied_histories(4, seed=8, length=3))
    assert out["candidates"].shape == (4, 5, 6, 2)


@pytest.mark.parametrize("bad, message", [
    (np.zeros((4, 8)), "shape (N, L, 2)"),
    (np.zeros((4, 8, 3)), "shape (N, L, 2), got (4, 8, 3)"),
    (np.zeros((4, 2, 2)), "need 3 to 32"),
    (np.zeros((4, 33, 2)), "need 3 to 32"),
    (np.zeros((4, 8, 2), dtype=np.float32), "dtype float32"),
    (np.zeros((4, 8, 2), dtype=np.int64), "dtype int64"),
    (np.zeros((4, 8, 2)).tolist(), "got list"),
    ("histories", "got str"),
])
def test_bad_histories_raise_value_error(bad, message):
    with pytest.raises(ValueError) as e:
        trajfuse.candidates(bad)
    assert message in str(e.value)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_points_name_the_agent_and_point(value):
    h = varied_histories(5, seed=9)
    h[3, 6, 1] = value
    with pytest.raises(ValueError, match=r"histories\[3, 6\] is not finite"):
        trajfuse.candidates(h)


def test_bad_configs_raise_value_error_naming_the_key(tmp_path):
    h = varied_histories(2, seed=10)
    with pytest.raises(ValueError, match="horizn"):
        trajfuse.candidates(h, config={"sample": {"horizn": 4}})
    with pytest.raises(ValueError, match="not plain JSON"):
        trajfuse.candidates(h, config={"sample": {"horizon": object()}})
    with pytest.raises(ValueError, match="config must be"):
        trajfuse.candidates(h, config=42)
    with pytest.raises(ValueError, match="missing.yaml"):
        trajfuse.PredictorConfig.load(str(tmp_path / "missing.yaml"))


def test_the_gil_is_released_while_candidates_run():
    # Another Python thread must make progress in the middle of a long call.
    histories = varied_histories(500, seed=11)
    histories = np.tile(histories, (100, 1, 1))  # 50k agents, ~0.1-0.5 s
    window = {}
    stamps = []

    def worker():
        window["enter"] = time.perf_counter()
        trajfuse.candidates(histories)
        window["exit"] = time.perf_counter()

    t = threading.Thread(target=worker)
    t.start()
    while t.is_alive():
        stamps.append(time.perf_counter())
        time.sleep(0.001)  # gives up the GIL; getting it back needs the worker to have released it
    t.join()
    lo, hi = window["enter"], window["exit"]
    middle = [s for s in stamps if lo + 0.25 * (hi - lo) < s < hi - 0.25 * (hi - lo)]
    assert hi - lo > 0.02, "call too short to tell"
    assert middle, "no Python code ran in the middle of trajfuse.candidates: GIL held"
