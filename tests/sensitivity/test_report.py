"""Report files exist and parse; MLflow logging against a temporary sqlite store."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest
import yaml

from pipeline.sensitivity.report import DVC_METRICS, DVC_PLOTS, layout_table, log_to_mlflow, write_reports
from pipeline.sensitivity.study import run_study

from conftest import full_tables

CONF = Path(__file__).resolve().parents[2] / "conf" / "sensitivity" / "default.yaml"


@pytest.fixture(scope="module")
def results():
    sim, camp, train = full_tables()
    cfg = yaml.safe_load(CONF.read_text())
    cfg["model_ranking"]["n_repeats"] = 2
    return run_study(cfg, sim_table=sim, campaign_table=camp, training_table=train)


@pytest.fixture(scope="module")
def out_dir(results, tmp_path_factory):
    out = tmp_path_factory.mktemp("sens")
    write_reports(results, out)
    return out


def test_config_keys():
    cfg = yaml.safe_load(CONF.read_text())
    for k in ("baseline_atol", "peak_align_tol", "min_repetitions", "stats", "comparisons", "ranking",
              "model_ranking", "report"):
        assert k in cfg
    assert [(c["faulty"], c["baseline"], c["dk"]) for c in cfg["comparisons"]] == [
        (1, 2, 0.10), (3, 2, 0.10), (4, 5, -0.22), (7, 5, -0.22)]


def test_expected_files_exist_and_parse(out_dir):
    names = {p.name for p in out_dir.iterdir()}
    expected = {"metrics.json", "report.md", "ranking.csv", "bin_ranking.csv", "model_ranking.csv",
                "feature_selection.csv", "issues.csv", "sim_features.csv", "sim_bins.csv", "campaign_bins.csv",
                "coldhot_bins.csv", "sim_orbit_resatec_new.csv", "sim_psd_z_resatec_new.csv",
                "sim_psd_x_coil_d20.csv", "campaign_orbit_ICP.csv", "campaign_psd_z_ICP.csv",
                "campaign_psd_z_IFM.csv", "coldhot_orbit_ICP.csv", "coldhot_psd_start_ICP.csv",
                "coldhot_psd_stop_IFM.csv", "box_sim_start.png", "box_sim_stop.png",
                "box_campaign_ICP_start.png", "box_campaign_IFM_stop.png", "sim_vs_campaign.png"}
    assert expected <= names, expected - names
    assert set(DVC_METRICS) | set(DVC_PLOTS) <= names
    assert not [n for n in names if n.endswith(".tmp")]          # atomic writes leave no temp files
    for n in names:
        if n.endswith(".csv"):
            pd.read_csv(out_dir / n)
        if n.endswith(".png"):
            assert (out_dir / n).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    m = json.loads((out_dir / "metrics.json").read_text())       # strict JSON: no NaN
    assert m["ranking"]["n_bins_nonempty"] == 23 and m["simulation"]["n_features"] == 376
    md = (out_dir / "report.md").read_text()
    assert "layout of Table 9" in md and "layout of Table 11" in md and "layout of Table 14" in md
    assert "![" in md and "Feature ranking" in md


def test_table_layouts(out_dir):
    t9 = pd.read_csv(out_dir / "sim_orbit_resatec_new.csv")
    assert list(t9.columns) == ["phase", "metric", "fault", "Angles", "Width", "Length"]
    assert list(t9["metric"].unique()) == ["Avg|Δ%|", "% corr.", "Δfeat./% fault"]
    assert list(t9["fault"][:2]) == ["all", "F2R"]
    t11 = pd.read_csv(out_dir / "campaign_psd_z_ICP.csv")
    assert len(t11) == 2 * 3 * 2 * 2          # phases × metrics × conditions × faults (Table 11)
    assert "Calculated pitching motion: Mag." in t11.columns and "Calculated rolling motion: RMS_PSD" in t11.columns
    t_x = pd.read_csv(out_dir / "campaign_psd_x_ICP.csv")
    assert "Calculated yawing motion: Freq." in t_x.columns
    t14 = pd.read_csv(out_dir / "coldhot_psd_start_ICP.csv")
    assert set(t14["metric"]) == {"Avg|Δ%|"} and "all" in set(t14["config"].astype(str))
    # hot is 3 % below cold everywhere → pooled cold-to-hot Avg|Δ%| ≈ 3 %
    pooled = t14[t14["config"].astype(str) == "all"]
    assert pooled["Sensor vibration measurement: Freq."].iloc[0] == pytest.approx(3.0, abs=0.5)


def test_layout_table_missing_cells_are_nan(results):
    cells = results.simulation.cells
    cells = cells[cells["preset"] == "resatec_new"]
    t = layout_table(cells, phases=["start"], direction="x", row_keys=["fault"])
    assert t.shape[0] == 3 * 2
    yaw = [c for c in t.columns if c.startswith("Calculated yawing motion")]
    sensor = [c for c in t.columns if c.startswith("Sensor vibration measurement")]
    assert yaw and sensor and t[yaw + sensor].notna().all().all()
    # take the yaw cells away: their columns stay, as NaN, and the sensor's are untouched
    holed = layout_table(cells[cells["motion"] != "yaw"], phases=["start"], direction="x", row_keys=["fault"])
    assert list(holed.columns) == list(t.columns)
    assert holed[yaw].isna().all().all()
    pd.testing.assert_frame_equal(holed[sensor], t[sensor])


def test_log_to_mlflow(out_dir, tmp_path):
    import mlflow

    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    mlflow.set_tracking_uri(uri)
    try:
        exp = mlflow.create_experiment("sensitivity-test", artifact_location=(tmp_path / "art").as_uri())
        with mlflow.start_run(experiment_id=exp) as run:
            logged = log_to_mlflow(out_dir)
        assert "ranking.top_score" in logged
        client = mlflow.tracking.MlflowClient(uri)
        data = client.get_run(run.info.run_id).data
        assert data.metrics["ranking.n_bins_nonempty"] == 23
        arts = {a.path for a in client.list_artifacts(run.info.run_id, "sensitivity")}
        assert "sensitivity/metrics.json" in arts and "sensitivity/report.md" in arts
        # explicit run id, no active run
        run2 = client.create_run(exp)
        log_to_mlflow(out_dir, run2.info.run_id, artifact_path="s2")
        assert client.get_run(run2.info.run_id).data.metrics["ranking.n_bins_nonempty"] == 23
    finally:
        mlflow.set_tracking_uri(None)
