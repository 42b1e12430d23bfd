"""Batch scoring: one row per input, statuses and reasons, outputs, exit status."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
import yaml

from pipeline.config import compose
from pipeline.io.catman import write_catman
from pipeline.learn.persist import save_estimator
from pipeline.names import CORNERS, FAULT_CLASSES
from pipeline.scoring import ModelNotFound, ScoreConfig, load_locator, score_paths, write_outputs
from pipeline.stages import score as stage
from tests.scoring.helpers import fit_locator, measurement

P_COLS = [f"p_{c}" for c in FAULT_CLASSES]


def _cfg(overrides):
    """The composed config, as ``screenwatch score`` composes it."""
    return compose(overrides)


def _ov(inputs, model, out, *extra):
    return stage.parse_score_args([*map(str, inputs), "--model", str(model), "--out", str(out), *extra])


def test_batch_rows_statuses_outputs_and_exit(batch, bundle, tmp_path):
    missing = tmp_path / "not_there.parquet"
    inputs = [*batch.values(), missing]
    cfg = _cfg(_ov(inputs, bundle, tmp_path / "out"))
    with pytest.raises(SystemExit) as exc:
        stage.run(cfg)
    assert exc.value.code == 1
    out = tmp_path / "out"
    t = pd.read_csv(out / "predictions.csv", keep_default_na=False, na_values=[""])
    assert len(t) == len(inputs)
    assert t["file"].tolist() == [str(p) for p in inputs]
    st = dict(zip([f.split("/")[-1] for f in t["file"]], t["status"]))
    assert st == {"good1.parquet": "ok", "good2.parquet": "ok", "corrupt.parquet": "error",
                  "saturated.parquet": "unscorable", "norpm.parquet": "unscorable",
                  "fs1000.parquet": "unscorable", "not_there.parquet": "error"}
    why = dict(zip([f.split("/")[-1] for f in t["file"]], t["reason"].fillna("")))
    assert "corrupt.parquet: not a readable Parquet file" in why["corrupt.parquet"]
    assert "lost to bad data" in why["saturated.parquet"] and "saturated" in why["saturated.parquet"]
    assert "no speed channel" in why["norpm.parquet"]
    assert "1000 Hz" in why["fs1000.parquet"] and "1200 Hz" in why["fs1000.parquet"]
    assert "does not exist" in why["not_there.parquet"]
    ok = t[t["status"] == "ok"]
    np.testing.assert_allclose(ok[P_COLS].sum(axis=1), 1.0, atol=1e-9)
    assert ok["reason"].isna().all()
    assert set(ok["predicted_corner"]) <= set(FAULT_CLASSES)
    assert (ok["p_predicted"] >= ok["p_second"]).all() and (ok["predicted_corner"] != ok["second_corner"]).all()
    for c in CORNERS:
        assert set(ok[f"state_{c}"]) <= {"softer", "healthy", "stiffer"}
        assert np.isfinite(ok[f"dk_est_{c}"]).all()
    # known answers: the toy's classes are its modes shifted by 0.90 (none) ... 1.10 (all, every
    # corner at Δk -0.2); good1's modes sit at 0.90 and good2's at 1.10
    by = ok.set_index(ok["file"].str.rsplit("/", n=1).str[-1])
    assert by.at["good1.parquet", "predicted_corner"] == "none" and by.at["good1.parquet", "p_predicted"] > 0.8
    assert by.at["good2.parquet", "predicted_corner"] == "all" and by.at["good2.parquet", "p_predicted"] > 0.8
    assert {by.at["good1.parquet", f"state_{c}"] for c in CORNERS} == {"healthy"}
    assert {by.at["good2.parquet", f"state_{c}"] for c in CORNERS} == {"softer"}
    assert all(-0.25 < by.at["good2.parquet", f"dk_est_{c}"] < -0.1 for c in CORNERS)
    assert all(abs(by.at["good1.parquet", f"dk_est_{c}"]) < 0.05 for c in CORNERS)
    sat = t[t["file"].str.endswith("saturated.parquet")].iloc[0]
    assert "F1R_z" in sat["saturated_channels"] and sat["n_quality_nan"] > 0.5 * sat["n_features"]
    assert t.loc[t["status"] != "ok", P_COLS].isna().all().all()
    # outputs
    assert len(pd.read_parquet(out / "predictions.parquet")) == len(inputs)
    md = (out / "report.md").read_text()
    assert "ok 2, unscorable 3, error 2" in md and md.count("![") == len(list((out / "plots").glob("*.png")))
    assert (out / "report.html").read_text().count("<img") == md.count("![")
    for png in ok["plot_png"]:
        assert (out / png).stat().st_size > 5000
    assert (out / t.loc[t["file"].str.endswith("saturated.parquet"), "plot_png"].iloc[0]).exists()
    s = json.loads((out / "summary.json").read_text())
    assert s["n_failed"] == 5 and s["ok"] == 2


def test_good_batch_returns_summary(batch, bundle, tmp_path):
    cfg = _cfg(_ov([batch["good1"], batch["good2"]], bundle, tmp_path / "o", "--plots", "1"))
    s = stage.run(cfg)
    assert s["n_failed"] == 0 and s["ok"] == 2
    assert len(list((tmp_path / "o" / "plots").glob("*.png"))) == 1  # plots: first N files


def test_unscorable_does_not_fail_when_told(batch, bundle, tmp_path):
    cfg = _cfg(_ov([batch["good1"], batch["norpm"]], bundle, tmp_path / "o", "score.fail_on_unscorable=false",
                   "score.plots=false"))
    assert stage.run(cfg)["n_failed"] == 0
    with pytest.raises(ValueError, match="nothing to score"):
        stage.run(_cfg([f"score.model={bundle}"]))


def test_nan_fraction_threshold(batch, bundle):
    loc = load_locator(bundle)
    # 7 of 8 channels saturated: unscorable at 0.5, scorable when the bar is at 100 %.
    strict = score_paths([batch["saturated"]], loc, ScoreConfig(plots=False))
    lax = score_paths([batch["saturated"]], loc, ScoreConfig(plots=False, max_nan_fraction=1.0))
    assert strict.table["status"].tolist() == ["unscorable"] and lax.table["status"].tolist() == ["ok"]
    # counting every NaN (missing peaks too) is stricter than counting bad data only
    allnan = score_paths([batch["good1"]], loc, ScoreConfig(plots=False, nan_count="all", max_nan_fraction=0.1))
    row = allnan.table.iloc[0]
    share = round(100 * row["n_nan_features"] / row["n_features"])
    assert row["status"] == "unscorable" and row["reason"].startswith(
        f"{row['n_nan_features']} of {row['n_features']} model features NaN ({share} % > 10 %)")


def test_inputs_from_metadata_reach_the_model(bundle, batch):
    loc = load_locator(bundle)
    assert loc.inputs == ["input.iso_temp_c"] and "input.iso_temp_c" in loc.features
    from pipeline.scoring.locator import input_values

    m = measurement(seed=3)
    assert input_values(m.meta, loc.inputs) == {"input.iso_temp_c": pytest.approx(15.0)}
    assert np.isnan(input_values({}, ["input.iso_temp_c", "input.other"])["input.other"])


def test_manifest_of_vendor_files(bundle, tmp_path):
    from tests.io.synth import ICP_MAP

    G = 9.80665
    m = measurement(seed=7, duration=25.0)
    ch = {}
    for c in CORNERS:
        ch[f"ICP {c} z"] = m.data[f"{c}_z"].to_numpy() / G
        ch[f"ICP {c} x"] = -m.data[f"{c}_x"].to_numpy() / G  # the ICP horizontals face -x
    ch["RPM L"] = m.data["rpm_L"].to_numpy()
    units = {k: "g" for k in ch} | {"RPM L": "rpm"}
    write_catman(tmp_path / "icp.txt", ch, 1200.0, units)
    cmap = {**ICP_MAP, "RPM L": {"channel": "rpm_L", "unit": "rpm"}}
    row = dict(file="icp.txt", format="catman", kind="operational", config=5, condition="cold", repetition=1,
               sensor_family="ICP", fs=1200, channel_map="ICP", temperatures={c: 20.0 for c in CORNERS})
    doc = {"defaults": {"source": "rig", "screen": "test_screen"}, "channel_maps": {"ICP": cmap},
           "files": [row, {**row, "file": "gone.txt", "repetition": 2}]}
    man = tmp_path / "manifest.yaml"
    man.write_text(yaml.safe_dump(doc))
    res = score_paths([man], load_locator(bundle), ScoreConfig(plots=False), ingest_cfg={"workers": 1})
    t = res.table
    assert t["status"].tolist() == ["ok", "error"], t[["file", "status", "reason"]]
    assert t["file"][0].endswith("icp.txt") and t["test_id"][0] == "c5_cold_operational_r1"
    assert "'gone.txt' does not exist" in t["reason"][1] and "manifest.yaml" in t["reason"][1]
    np.testing.assert_allclose(t.loc[0, P_COLS].sum(), 1.0)


def test_a_folder_scores_its_measurements_and_the_manifest_beside_them(bundle, batch, tmp_path):
    """A folder holding canonical measurements and a manifest of vendor files: both are scored,
    neither is left out unsaid."""
    import shutil

    folder = tmp_path / "mixed"
    folder.mkdir()
    shutil.copy(batch["good1"], folder / "good1.parquet")
    doc = {"defaults": {"source": "rig", "screen": "test_screen"},
           "files": [{"file": "gone.txt", "format": "catman", "kind": "operational", "config": 5,
                      "condition": "cold", "repetition": 1, "fs": 1200, "sensor_family": "ICP"}]}   # no channel_map
    (folder / "manifest.yaml").write_text(yaml.safe_dump(doc))
    t = score_paths([folder], load_locator(bundle), ScoreConfig(plots=False), ingest_cfg={"workers": 1}).table
    assert t["status"].tolist() == ["ok", "error"], t[["file", "status", "reason"]]
    assert t["file"][0].endswith("good1.parquet")
    assert t["reason"][1] == f"{folder / 'manifest.yaml'}:5: missing 'channel_map' (a name under channel_maps, or an inline mapping)"


def test_an_ingest_folder_scores_what_its_index_lists_and_names_the_rest(bundle, batch, tmp_path):
    """A measurement the last ingest into a folder did not write is an earlier run's: reported as
    skipped with the reason, not scored as if current."""
    import shutil

    folder = tmp_path / "ingested"
    folder.mkdir()
    for name in ("good1", "good2"):
        shutil.copy(batch[name], folder / f"{name}.parquet")
    pd.DataFrame({"file": ["good1.parquet"]}).to_parquet(folder / "index.parquet")
    t = score_paths([folder], load_locator(bundle), ScoreConfig(plots=False)).table
    assert t["status"].tolist() == ["ok", "skipped"]
    assert t["reason"][1] == (f"not in {folder / 'index.parquet'}: left by an earlier ingest into this folder, "
                              "not one of the last ingest's measurements")


def test_a_report_format_not_asked_for_is_not_left_from_an_earlier_batch(batch, bundle, tmp_path):
    res = score_paths([batch["good1"]], load_locator(bundle), ScoreConfig(plots=False))
    write_outputs(res, tmp_path, ScoreConfig(plots=False))
    assert (tmp_path / "report.html").is_file() and (tmp_path / "report.md").is_file()
    write_outputs(res, tmp_path, ScoreConfig(plots=False, report=("md",)))
    assert not (tmp_path / "report.html").exists() and (tmp_path / "report.md").is_file()


def test_unreadable_bundle_files_are_named(bundle, tmp_path):
    import shutil

    for name, text, message in (
            ("model.joblib", b"garbage" * 10, r"model.joblib: not a readable joblib model file"),
            ("corner_state.joblib", b"\x80\x04garbage", r"corner_state.joblib: not a readable joblib model file"),
            ("meta.json", b"[1, 2]", r"meta.json: expected a JSON object, got list")):
        copy = tmp_path / name.split(".")[0]
        shutil.copytree(bundle, copy)
        (copy / name).write_bytes(text)
        with pytest.raises(ModelNotFound, match=message):
            load_locator(copy)
    (copy / "meta.json").write_text(json.dumps({"features": "a,b"}))
    (copy / "features.json").unlink(missing_ok=True)
    est = load_locator(bundle).estimator
    save_estimator({"estimator": est, "features": "s.a,s.b"}, copy / "model.joblib")
    with pytest.raises(ModelNotFound, match=r"input columns must be a list of names, got 's.a,s.b'"):
        load_locator(copy)


def test_model_references(bundle, table, tmp_path):
    with pytest.raises(ModelNotFound, match="nope"):
        load_locator(tmp_path / "nope")
    with pytest.raises(ModelNotFound, match="model folder has no model.joblib"):
        (tmp_path / "empty").mkdir()
        load_locator(tmp_path / "empty")
    # a bare name under models_dir, and a dict-like payload in model.joblib
    est, feats = fit_locator(table)
    save_estimator({"estimator": est, "features": feats}, tmp_path / "m" / "dictlike" / "model.joblib")
    loc = load_locator("dictlike", models_dir=tmp_path / "m")
    assert loc.features == feats and loc.corner_state is None and loc.feature_config is None
    assert loc.inputs == ["input.iso_temp_c"]
    # a plain joblib file: features from feature_names_in_
    save_estimator(est, tmp_path / "plain.joblib")
    assert load_locator(tmp_path / "plain.joblib").features == feats


def test_write_outputs_twice_keeps_only_current_plots(batch, bundle, tmp_path):
    loc = load_locator(bundle)
    write_outputs(score_paths([batch["good1"], batch["good2"]], loc), tmp_path)
    assert len(list((tmp_path / "plots").glob("*.png"))) == 2
    write_outputs(score_paths([batch["good2"]], loc), tmp_path)
    assert [p.name for p in (tmp_path / "plots").glob("*.png")] == ["001_good2.png"]


def test_parse_score_args(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "a b.parquet").write_bytes(b"")
    ov = stage.parse_score_args(["a b.parquet", "/x/it's.parquet", "-m", "models:/isolator-locator/latest",
                                 "--out=rep", "score.workers=2"])
    assert ov[0] == f"score.inputs=['{tmp_path}/a b.parquet','/x/it\\'s.parquet']"
    assert "score.model='models:/isolator-locator/latest'" in ov and "score.out_dir='rep'" in ov
    assert "score.workers=2" in ov
    cfg = _cfg(ov)
    assert list(cfg.score.inputs) == [f"{tmp_path}/a b.parquet", "/x/it's.parquet"]
    assert cfg.score.model == "models:/isolator-locator/latest" and cfg.score.out_dir == "rep"
    assert stage.parse_score_args(["--", "--odd.parquet"]) == ["score.inputs=['--odd.parquet']"]
    assert stage.parse_score_args(["score.inputs=[a.parquet]"]) == ["score.inputs=[a.parquet]"]
    with pytest.raises(ValueError, match="unknown option"):
        stage.parse_score_args(["a.parquet", "--modle", "x"])
    with pytest.raises(ValueError, match="needs a value"):
        stage.parse_score_args(["a.parquet", "--model"])


def test_parallel_workers_match_serial(batch, bundle):
    loc = load_locator(bundle)
    files = [batch["good1"], batch["corrupt"], batch["good2"], batch["saturated"]]
    a = score_paths(files, loc, ScoreConfig(plots=False, workers=1)).table
    b = score_paths(files, loc, ScoreConfig(plots=False, workers=2)).table
    pd.testing.assert_frame_equal(a, b)


def test_a_plot_that_fails_costs_its_png_not_the_batch(batch, bundle, tmp_path):
    loc = load_locator(bundle)
    res = score_paths([batch["good1"], batch["good2"]], loc)
    res.plots[0]["psd"] = {"start": "not a spectrum"}      # row 0's picture cannot be drawn
    write_outputs(res, tmp_path)
    t = pd.read_csv(tmp_path / "predictions.csv", keep_default_na=False)
    assert t["status"].tolist() == ["ok", "ok"] and t["predicted_corner"].ne("").all()
    assert t.loc[0, "plot_error"].startswith("TypeError") and t.loc[0, "plot_png"] == ""
    assert t.loc[1, "plot_error"] == "" and (tmp_path / t.loc[1, "plot_png"]).stat().st_size > 5000
    assert json.loads((tmp_path / "summary.json").read_text())["n_plot_errors"] == 1


def test_an_all_nan_speed_still_gets_its_plot(batch, bundle, tmp_path):
    from pipeline.io.measurement import read_measurement, write_measurement
    from pipeline.names import RPM_CHANNELS

    m = read_measurement(batch["good1"])
    for c in RPM_CHANNELS:
        if c in m.data:
            m.data[c] = np.nan
    path = write_measurement(m, tmp_path / "rpm_nan.parquet")
    res = score_paths([path], load_locator(bundle))
    write_outputs(res, tmp_path / "out")
    t = pd.read_csv(tmp_path / "out" / "predictions.csv", keep_default_na=False)
    assert t.loc[0, "plot_error"] == "" and (tmp_path / "out" / t.loc[0, "plot_png"]).exists()


def test_an_ingest_output_folder_scores_its_measurements_not_its_index(batch, bundle, tmp_path):
    import shutil

    folder = tmp_path / "measurements"
    folder.mkdir()
    shutil.copy(batch["good1"], folder / "c5_cold_operational_r1_ICP.parquet")
    pd.DataFrame({"file": ["c5_cold_operational_r1_ICP.parquet", "broken.parquet"]}).to_parquet(folder / "index.parquet")
    shutil.copy(batch["corrupt"], folder / "broken.parquet")           # a bad measurement still gets its row
    t = score_paths([folder], load_locator(bundle), ScoreConfig(plots=False)).table
    assert [f.split("/")[-1] for f in t["file"]] == ["broken.parquet", "c5_cold_operational_r1_ICP.parquet"]
    assert t["status"].tolist() == ["error", "ok"]


@pytest.mark.parametrize("key, value, message", [
    ("plots", "abc", "score.plots must be true, false or a number of files, got 'abc'"),
    ("workers", "x", r"score.workers must be a whole number of processes \(0: one per CPU\), got 'x'"),
    ("workers", -3, r"score.workers must be a whole number of processes \(0: one per CPU\), got -3"),
    ("max_nan_fraction", "half", r"score.max_nan_fraction must be a fraction in \[0, 1\], got 'half'"),
])
def test_a_bad_score_setting_is_named(key, value, message):
    with pytest.raises(ValueError, match=message):
        ScoreConfig.from_dict({key: value})
    assert ScoreConfig.from_dict({"plots": "3", "workers": "2"}).n_plots == 3


def test_non_finite_samples_are_flagged_on_their_row(batch, bundle, tmp_path):
    from pipeline.io.measurement import read_measurement, write_measurement

    m = read_measurement(batch["good1"])
    m.data.loc[1000:1049, "F1R_z"] = np.nan
    m.data.loc[2000:2009, "F2R_z"] = np.inf
    path = write_measurement(m, tmp_path / "holes.parquet")
    t = score_paths([path, batch["good2"]], load_locator(bundle), ScoreConfig(plots=False)).table
    assert "non-finite samples: F1R_z (50), F2R_z (10)" in t.loc[0, "quality_flags"]
    assert "non-finite" not in t.loc[1, "quality_flags"]


def test_scored_probabilities_are_the_models_on_the_extracted_features(batch, bundle):
    """What scoring reports is the estimator's predict_proba on the recipe's features and the
    test card's inputs, computed here without the scoring code (good1/2: isolator 13/14 degC)."""
    from pipeline.features.extract import extract_features
    from pipeline.io.measurement import read_measurement

    loc = load_locator(bundle)
    res = score_paths([batch["good1"], batch["good2"]], loc, ScoreConfig())
    for i, (name, iso_temp) in enumerate((("good1", 13.0), ("good2", 14.0))):
        values = extract_features(read_measurement(batch[name])).values
        row = {c: values.get(c, np.nan) for c in loc.features} | {"input.iso_temp_c": iso_temp}
        expected = loc.estimator.predict_proba(pd.DataFrame([row], columns=loc.features))[0]
        got = res.table.loc[i, [f"p_{c}" for c in loc.estimator.classes_]].to_numpy(float)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)
