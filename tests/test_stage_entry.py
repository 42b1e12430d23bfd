"""The DVC stages' entry (``python -m pipeline.stages``)."""

import subprocess
import sys

import pytest

from pipeline.paths import repo_root
from pipeline.stages.__main__ import stage_module


def _stages(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "pipeline.stages", *args], capture_output=True, text=True,
                          cwd=cwd or repo_root(), timeout=120)


def test_stage_names_map_to_their_modules():
    assert stage_module("simulate-dataset") == "pipeline.stages.simulate_dataset"
    assert stage_module("train") == "pipeline.stages.train"
    for bad in ("nope", "__main__", "../cli", "simulate_dataset.py"):
        with pytest.raises(ValueError, match=r"unknown stage .*the stages are: .*simulate-dataset.*train"):
            stage_module(bad)


def test_a_bad_stage_call_says_what_is_wrong_in_one_line(tmp_path):
    res = _stages("nope", "--params", "params.yaml")
    assert res.returncode == 2 and "pipeline.stages: unknown stage 'nope'" in res.stderr
    res = _stages("features", "--params")
    assert res.returncode == 2 and res.stderr.strip() == "stage features: --params needs a file"
    missing = tmp_path / "params.yaml"
    res = _stages("features", "--params", str(missing))
    assert res.returncode == 1
    assert res.stderr.count("\n") == 1 and "stage features: error:" in res.stderr and str(missing) in res.stderr
    assert "Traceback" not in res.stderr
    res = _stages("features", "--params", str(missing), "--debug")        # the traceback, on request
    assert res.returncode == 1 and "Traceback" in res.stderr


def test_the_cli_reads_params_through_the_same_entry(tmp_path):
    missing = tmp_path / "params.yaml"
    res = subprocess.run([sys.executable, "-m", "pipeline.cli", "features", "--params", str(missing)],
                         capture_output=True, text=True, cwd=repo_root(), timeout=120)
    assert res.returncode == 1 and res.stderr.startswith("screenwatch features: error:") and str(missing) in res.stderr
