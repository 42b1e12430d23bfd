"""The DVC stages' entry (``python -m pipeline.stages``) and ``screenwatch pipeline``'s own checks."""

import os
import re
import subprocess
import sys

import pytest

from pipeline import cli
from pipeline.names import REPRO_ENV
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


def test_each_repro_gets_a_new_name_and_an_exported_one_is_ignored_aloud():
    first, warning = cli.new_repro_id({})
    assert re.fullmatch(r"pipeline-\d{8}T\d{6}Z-[0-9a-f]{8}", first) and warning is None
    assert cli.new_repro_id({})[0] != first
    repro, warning = cli.new_repro_id({REPRO_ENV: " pipeline-old "})
    assert repro != "pipeline-old" and warning.startswith(f"ignoring {REPRO_ENV}='pipeline-old'")
    assert cli.new_repro_id({REPRO_ENV: "  "})[1] is None                 # blank counts as unset


def test_pipeline_without_dvc_on_path_says_so(monkeypatch, capsys):
    params = (repo_root() / "params.yaml").read_bytes()
    monkeypatch.setenv("PATH", os.devnull)
    assert cli.main(["pipeline"]) == 2
    assert "no `dvc` on PATH" in capsys.readouterr().err
    assert (repo_root() / "params.yaml").read_bytes() == params


def test_pipeline_with_a_bad_override_leaves_params_yaml_alone(capsys):
    params = (repo_root() / "params.yaml").read_bytes()
    assert cli.main(["pipeline", "model=nosuch"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("screenwatch pipeline: cannot compose params.yaml from model=nosuch:") and "nosuch" in err
    assert (repo_root() / "params.yaml").read_bytes() == params
