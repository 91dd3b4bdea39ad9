"""The scripts in examples/ run, print what they say and draw their figures (small sizes here)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def needs(module):
    # CI installs the examples' plotting and table packages and must not skip them.
    if os.environ.get("CATCHSIM_REQUIRE_PYTHON_EXTRAS") == "1":
        __import__(module)
    else:
        pytest.importorskip(module)


def run(script, *args):
    out = subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)], capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, out.stderr
    return out.stdout


def png(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10000
    return data


def test_table1(tmp_path):
    needs("matplotlib")
    text = run("table1.py", "--throws", 300, "--out", tmp_path)
    lines = text.splitlines()
    assert lines[0].split()[:2] == ["planner", "success"]
    assert lines[1].startswith("ds(0.05,0.05,0.05)") and lines[2].startswith("sqp")
    for line in lines[1:3]:
        assert 90.0 <= float(line.split()[1].rstrip("%")) <= 100.0
    png(tmp_path / "python_table1.png")


def test_trial_plot(tmp_path):
    needs("matplotlib")
    text = run("trial_plot.py", "--index", 3, "--out", tmp_path)
    assert text.startswith("trial 3 (sqp, lab profile): ")
    png(tmp_path / "python_trial.png")


def test_sweep_dataframe(tmp_path):
    needs("matplotlib")
    needs("pandas")
    text = run("sweep_dataframe.py", "--throws", 6, "--points", 2, "--out", tmp_path)
    rows = [line.split() for line in text.splitlines()[1:] if line.split() and line.split()[0][0].isdigit()]
    assert [(r[0], r[1]) for r in rows] == [("0.0", "ds"), ("0.0", "sqp"), ("0.4", "ds"), ("0.4", "sqp")]
    assert all(r[2] == "6" for r in rows)
    png(tmp_path / "python_sweep.png")


def test_python_planner(tmp_path):
    text = run("python_planner.py", "--throws", 4, "--out", tmp_path / "c")
    rows = [line.split() for line in text.splitlines()]
    assert [r[0] for r in rows] == ["py_best_of_two", "ds", "sqp"]
    assert all(r[1] == "4" for r in rows)
