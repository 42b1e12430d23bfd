"""A real sweep: features in the same pass, a real Dask LocalCluster, byte-identical reruns."""

import pandas as pd
import pytest

from pipeline.config import compose, to_dict
from pipeline.executors import map_chunks
from pipeline.scenarios import sample_runs
from pipeline.scenarios.realise import SimContext, run_chunk
from pipeline.presets import load_presets

SHORT = ["envelope.t_stat=1", "envelope.t_up=3", "envelope.t_down=8", "envelope.duration=24"]


@pytest.fixture(scope="module")
def sweep():
    cfg = to_dict(compose(SHORT))
    sc = dict(cfg["scenarios"], n_runs=6, repeats=2)
    specs = sample_runs(sc)
    ctx = SimContext(base={k: cfg[k] for k in ("screen", "exciter", "envelope", "sim")},
                     presets=load_presets(sc["presets"]), scenarios=sc, features=cfg["features"])
    chunks = [specs[:3], specs[3:]]
    return chunks, ctx


def _table(results):
    return pd.DataFrame([r for chunk in results for r in chunk])


def test_sweep_rows_have_labels_and_features(sweep):
    chunks, ctx = sweep
    t = _table(map_chunks(run_chunk, chunks, {"kind": "local", "n_workers": 1}, args=(ctx,), progress=False))
    assert (t["error"] == "").all()
    assert len(t) == 6 and t["group"].nunique() == 3
    assert "stop.F2R_z.psd_rms" in t and "steady.F2R.orbit_length" in t
    assert t["stop.F2R_z.psd_rms"].notna().all()
    # Orbit length is the stroke at F2R, a few mm at 80-100 % weight setting.
    assert t["steady.F2R.orbit_length"].between(4, 16).all()


def test_dask_local_cluster_equals_local(sweep):
    chunks, ctx = sweep
    local = _table(map_chunks(run_chunk, chunks, {"kind": "local", "n_workers": 1}, args=(ctx,), progress=False))
    dask = _table(map_chunks(run_chunk, chunks, {"kind": "dask", "address": None, "n_workers": 2}, args=(ctx,),
                             progress=False))
    pd.testing.assert_frame_equal(local, dask)


def test_stage_is_byte_identical_on_rerun(tmp_path, monkeypatch):
    monkeypatch.setenv("MLFLOW_TRACKING_URI", f"sqlite:///{tmp_path}/mlflow.db")
    from pipeline.stages import simulate_dataset

    over = SHORT + ["scenarios=smoke", "scenarios.n_runs=4", "scenarios.holdout.n_runs=2",
                    "scenarios.sensitivity.dk=[-0.1,0.1]", "scenarios.sensitivity.sweeps=[F2R]",
                    "scenarios.waveform_sample=1", "executor.n_workers=2"]
    digests = []
    for i in range(2):
        out = tmp_path / f"sim{i}"
        simulate_dataset.run(compose(over + [f"paths.sim={out}"]))
        digests.append({p.name: p.read_bytes() for p in [out / "runs.parquet", out / "features.parquet"]})
        waves = sorted(p.name for p in (out / "waveforms").glob("*.parquet"))
        assert len(waves) == 3 + 1        # the sensitivity grid plus the sampled training run
    assert digests[0] == digests[1]
    runs = pd.read_parquet(tmp_path / "sim0" / "runs.parquet")
    assert {"seed", "config_hash", "fault_corner", "dk_F2R", "mass_change", "iso_temp_c", "noise_rms"} <= set(runs)
    assert set(runs["dataset"]) == {"sensitivity", "training", "holdout"}
