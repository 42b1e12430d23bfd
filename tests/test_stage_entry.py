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
    for bad in ("nope", "__main__", "../cli", "simulate_dataset.py", "simulate_dataset"):
        with pytest.raises(ValueError, match=r"unknown stage .*the stages are: .*simulate-dataset.*train"):
            stage_module(bad)


def test_a_bad_stage_call_says_what_is_wrong_in_one_line(tmp_path):
    res = _stages("train", "-h")
    assert res.returncode == 0 and res.stdout.startswith("usage: python -m pipeline.stages STAGE")
    assert "stages: " in res.stdout and "simulate-dataset" in res.stdout
    assert _stages().returncode == 2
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


def test_the_cli_reads_params_through_the_same_entry(monkeypatch):
    import pipeline.stages.__main__ as entry

    calls = []
    monkeypatch.setattr(entry, "run_from_params", lambda *a: calls.append(a) or 0)
    assert cli.main(["features", "--params", "p.yaml", "--debug"]) == 0
    assert calls == [("pipeline.stages.features", "screenwatch features", ["--params", "p.yaml"], True)]


def test_each_repro_gets_a_new_name_and_an_exported_one_is_ignored_aloud():
    first, warning = cli.new_repro_id({})
    assert re.fullmatch(r"pipeline-\d{8}T\d{6}Z-[0-9a-f]{8}", first) and warning is None
    assert cli.new_repro_id({})[0] != first
    repro, warning = cli.new_repro_id({REPRO_ENV: " pipeline-old "})
    assert repro != "pipeline-old" and warning.startswith(f"ignoring {REPRO_ENV}='pipeline-old'")
    assert cli.new_repro_id({REPRO_ENV: "  "})[1] is None                 # blank counts as unset


@pytest.fixture
def project(tmp_path, monkeypatch):
    """A scratch DVC project on the real conf/, with a params.yaml whose every write shows."""
    (tmp_path / ".dvc").mkdir()
    (tmp_path / "conf").symlink_to(repo_root() / "conf")
    params = tmp_path / "params.yaml"
    params.write_text("untouched: true\n")
    monkeypatch.setenv("SCREENWATCH_ROOT", str(tmp_path))
    monkeypatch.setattr(subprocess, "call", lambda *a, **k: pytest.fail(f"dvc repro started: {a}"))
    return params


def test_pipeline_without_dvc_on_path_says_so(project, monkeypatch, capsys):
    monkeypatch.setenv("PATH", os.devnull)
    assert cli.main(["pipeline"]) == 2
    assert capsys.readouterr().err == "screenwatch pipeline: no `dvc` on PATH (it comes with `python -m pip install -e .`)\n"
    assert project.read_text() == "untouched: true\n"


@pytest.mark.parametrize("override, says", [
    ("model=nosuch", "In 'config': Could not find 'model/nosuch' (options: hgb, hgb_ref, mlp, svm)"),
    ("sim.nosuch=1", "Could not override 'sim.nosuch'."),
])
def test_pipeline_with_a_bad_override_says_so_in_one_line_and_writes_nothing(project, monkeypatch, capsys,
                                                                             override, says):
    monkeypatch.setattr("shutil.which", lambda name: f"/nonexistent/{name}")
    assert cli.main(["pipeline", override]) == 2
    assert capsys.readouterr().err == f"screenwatch pipeline: cannot compose params.yaml from {override}: {says}\n"
    assert project.read_text() == "untouched: true\n"
    with pytest.raises(Exception, match="nosuch"):                       # the traceback, on request
        cli.main(["pipeline", override, "--debug"])


def test_pipeline_composes_params_then_starts_dvc_with_a_new_repro_id(project, monkeypatch, capsys):
    started = {}
    monkeypatch.setattr("shutil.which", lambda name: f"/nonexistent/{name}")
    monkeypatch.setattr(subprocess, "call", lambda cmd, cwd, env: started.update(cmd=cmd, cwd=cwd, env=env) or 0)
    monkeypatch.setenv(REPRO_ENV, "pipeline-old")
    assert cli.main(["pipeline", "seed=7"]) == 0
    out, err = capsys.readouterr()
    assert started["cmd"] == ["/nonexistent/dvc", "repro"] and started["cwd"] == project.parent
    assert f"{REPRO_ENV}={started['env'][REPRO_ENV]}" in out.splitlines() and started["env"][REPRO_ENV] != "pipeline-old"
    assert "ignoring SCREENWATCH_REPRO_ID='pipeline-old'" in err
    assert "\nseed: 7\n" in project.read_text()


@pytest.mark.parametrize("argv, first", [
    (["pipeline", "-h"], "usage: screenwatch pipeline [--debug] [key=value ...]"),
    (["pipeline", "model=hgb", "--help"], "usage: screenwatch pipeline [--debug] [key=value ...]"),
    (["score", "a.parquet", "-h"], "usage: screenwatch score PATH..."),
])
def test_help_of_the_verbs_hydra_does_not_parse(project, monkeypatch, capsys, argv, first):
    monkeypatch.setattr(subprocess, "call", lambda *a, **k: pytest.fail("help must not start dvc"))
    assert cli.main(argv) == 0
    assert capsys.readouterr().out.startswith(first)
    assert project.read_text() == "untouched: true\n"                  # nothing composed


def test_after_double_dash_minus_h_is_a_file_to_score(project, capsys):
    out = project.parent / "scored"
    rc = cli.main(["score", "--model", str(project.parent / "no_model"), "--out", str(out), "--", "-h"])
    std = capsys.readouterr()
    assert not std.out.startswith("usage:")             # scored, not answered with the usage
    assert rc != 0 and "no_model" in std.err
