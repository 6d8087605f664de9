"""tools/mode_oracle.py and tools/turn_oracle.py: the numbers on records worked
out by hand, and the error contract (one line naming what and where, exit 2)."""
import json
import os
import subprocess
import sys

import pytest

TOOLS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools")


def tool(name, *args):
    return subprocess.run([sys.executable, os.path.join(TOOLS, name), *args], capture_output=True, text=True)


def write(path, records):
    path.write_text("".join(json.dumps(r) + "\n" for r in records))
    return str(path)


def straight(offset):
    return [[float(t), offset] for t in range(1, 7)]


@pytest.fixture
def files(tmp_path):
    # The future runs along y = 0. Modes 1 m, 2 m and 0.5 m to the side: ADE
    # 1, 2 and 0.5; probabilities 0.5, 0.3, 0.2, so C_0 is the first, the best
    # of two is 1, of three 0.5, and the probability-weighted mean lies at
    # 0.5 + 0.6 + 0.1 = 1.2 m.
    samples = [{"id": "a", "regime": "decel", "future": straight(0.0)},
               {"id": "b", "regime": "cv", "future": straight(0.0)}]
    preds = [{"id": "a", "modes": [straight(1.0), straight(2.0), straight(0.5)], "probs": [0.5, 0.3, 0.2]},
             {"id": "b", "modes": [straight(0.25)], "probs": [1.0]}]
    return write(tmp_path / "s.jsonl", samples), write(tmp_path / "p.jsonl", preds), tmp_path


def test_mode_oracle_numbers(files):
    s, p, _ = files
    r = tool("mode_oracle.py", "--samples", s, "--baseline", p)
    assert r.returncode == 0, r.stderr
    rows = {line.split()[0]: [float(x) for x in line.split()[2:]] for line in r.stdout.splitlines()[1:]}
    assert rows["decel"] == pytest.approx([1.0, 1.0, 0.5, 0.5, 1.2])
    assert rows["cv"] == pytest.approx([0.25] * 5)
    assert rows["all"] == pytest.approx([0.625, 0.625, 0.375, 0.375, 0.725])


@pytest.mark.parametrize("case", ["folder", "missing", "broken"])
def test_mode_oracle_bad_input_is_one_line_and_exit_2(files, case):
    s, p, d = files
    if case == "folder":
        args, where = ["--samples", str(d), "--baseline", p], str(d)
    elif case == "missing":
        args, where = ["--samples", write(d / "s2.jsonl", [{"id": "zz", "future": straight(0)}]), "--baseline", p], \
            "s2.jsonl:1"
    else:
        (d / "bad.jsonl").write_text('{"id": "a", "modes": [[[0, 0]]], "probs": [1]}\n{oops\n')
        args, where = ["--samples", s, "--baseline", str(d / "bad.jsonl")], "bad.jsonl:2"
    r = tool("mode_oracle.py", *args)
    assert r.returncode == 2
    assert where in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert "Traceback" not in r.stderr


def test_turn_oracle_on_a_folder_is_one_line_and_exit_2(files):
    s, p, d = files
    r = tool("turn_oracle.py", "--samples", str(d), "--baseline", p, "--model", str(d / "none.json"))
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr, r.stderr
