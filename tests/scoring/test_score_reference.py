"""Scoring with a locator read against the screen's commissioning record (``--reference``)."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from pipeline.features.config import FeatureConfig
from pipeline.features.extract import extract_features
from pipeline.io.measurement import read_measurement, write_measurement
from pipeline.learn.persist import save_estimator
from pipeline.names import FAULT_CLASSES
from pipeline.reference.locator import make_hgb_ref
from pipeline.reference.pairing import attach, record
from pipeline.scoring import ScoreConfig, load_locator, score_paths
from pipeline.stages import score as stage
from tests.scoring.helpers import corrupt, measurement


@pytest.fixture(scope="module")
def ref_bundle(tmp_path_factory, table):
    """A reference locator fitted on the toy table, each row beside a healthy test's features."""
    feats = [c for c in table.columns if "." in c]
    healthy = table[table["fault_corner"] == "none"]
    paired = attach(table, healthy.iloc[np.arange(len(table)) % len(healthy)].reset_index(drop=True), feats)
    cols = [c for c in paired.columns if "." in c]
    est = make_hgb_ref(physics=None, contrasts=False, max_iter=20, min_samples_leaf=2).fit(paired[cols], paired["fault_corner"])
    folder = tmp_path_factory.mktemp("models") / "ref"
    folder.mkdir()
    save_estimator(est, folder / "model.joblib")
    meta = {"features": cols, "feature_config": FeatureConfig().to_dict(), "classes": list(FAULT_CLASSES),
            "inputs": ["input.iso_temp_c"]}
    (folder / "meta.json").write_text(json.dumps(meta))
    return folder


@pytest.fixture(scope="module")
def commissioning(tmp_path_factory):
    d = tmp_path_factory.mktemp("commissioning")
    return [write_measurement(measurement(seed=40 + k, factor=1.0), d / f"new{k}.parquet") for k in range(3)]


def test_each_test_is_read_against_the_median_of_the_commissioning_tests(batch, ref_bundle, commissioning, tmp_path):
    loc = load_locator(ref_bundle)
    res = score_paths([batch["good1"], batch["good2"]], loc, ScoreConfig(reference=tuple(map(str, commissioning))))
    assert res.table["status"].tolist() == ["ok", "ok"] and res.reference == [str(p) for p in commissioning]
    assert res.table["reference_age_days"].isna().all()  # an undated record: the column, unknown
    test_feats = [c for c in loc.features if not c.startswith("ref.")]

    def values(path, iso):
        v = extract_features(read_measurement(path)).values
        return {c: v.get(c, np.nan) for c in test_feats} | {"input.iso_temp_c": iso}

    rec = record(pd.DataFrame([values(p, 12.0 + 40 + k) for k, p in enumerate(commissioning)]), test_feats)
    for i, (name, iso) in enumerate((("good1", 13.0), ("good2", 14.0))):
        X = attach(pd.DataFrame([values(batch[name], iso)]), rec, test_feats)[loc.features]
        expected = loc.estimator.predict_proba(X)[0]
        got = res.table.loc[i, [f"p_{c}" for c in loc.estimator.classes_]].to_numpy(float)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)


def test_the_report_names_the_record(batch, ref_bundle, commissioning, tmp_path):
    cfg = stage.parse_score_args([str(batch["good1"]), "--model", str(ref_bundle), "--out", str(tmp_path / "o"),
                                  *sum((["--reference", str(p)] for p in commissioning), []), "score.plots=false"])
    from pipeline.config import compose

    s = stage.run(compose(cfg))
    assert s["reference"] == [str(p) for p in commissioning]
    md = (tmp_path / "o" / "report.md").read_text()
    assert "Read against the commissioning record of 3 test(s)" in md and "new0.parquet" in md


def test_a_reference_model_without_a_record_or_with_a_bad_one_is_refused(batch, ref_bundle, tmp_path):
    loc = load_locator(ref_bundle)
    with pytest.raises(ValueError, match="give its commissioning tests with --reference PATH"):
        score_paths([batch["good1"]], loc, ScoreConfig())
    bad = corrupt(tmp_path / "bad.parquet")
    with pytest.raises(ValueError, match=r"commissioning reference not usable: .*bad\.parquet: error"):
        score_paths([batch["good1"]], loc, ScoreConfig(reference=(str(bad),)))
    with pytest.raises(ValueError, match=r"commissioning reference not usable: .*saturated\.parquet: unscorable"):
        score_paths([batch["good1"]], loc, ScoreConfig(reference=(str(batch["saturated"]),)))


def test_a_plain_model_warns_that_it_ignores_the_reference(batch, bundle, commissioning):
    with pytest.warns(UserWarning, match="reads tests alone: score.reference ignored"):
        res = score_paths([batch["good1"]], load_locator(bundle), ScoreConfig(reference=(str(commissioning[0]),)))
    assert res.table["status"].tolist() == ["ok"] and res.reference == []


def test_reference_options_become_one_list(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "c1.parquet").write_bytes(b"")
    ov = stage.parse_score_args(["t.parquet", "--reference", "c1.parquet", "-r=/x/c2.parquet"])
    assert f"score.reference=['{tmp_path}/c1.parquet','/x/c2.parquet']" in ov
    assert ScoreConfig.from_dict({"reference": "a.parquet"}).reference == ("a.parquet",)


def test_a_hammer_record_among_the_references_is_skipped_not_fatal(batch, ref_bundle, commissioning, tmp_path):
    hammer = write_measurement(measurement(seed=60, kind="hammer"), tmp_path / "hammer.parquet")
    loc = load_locator(ref_bundle)
    res = score_paths([batch["good1"]], loc, ScoreConfig(reference=(str(commissioning[0]), str(hammer))))
    assert res.table["status"].tolist() == ["ok"] and res.reference == [str(commissioning[0])]
    with pytest.raises(ValueError, match=r"none of the 1 file\(s\) is an operational test .*hammer"):
        score_paths([batch["good1"]], loc, ScoreConfig(reference=(str(hammer),)))


def test_tests_of_other_sensors_than_the_record_are_warned_about(ref_bundle, tmp_path):
    test = write_measurement(measurement(seed=61, sensor_family="ICP"), tmp_path / "icp.parquet")
    ref = write_measurement(measurement(seed=62, sensor_family="Dysinet"), tmp_path / "dysinet.parquet")
    with pytest.warns(UserWarning, match=r"sensor family \['ICP'\] read against a record of \['Dysinet'\]"):
        res = score_paths([test], load_locator(ref_bundle), ScoreConfig(reference=(str(ref),)))
    assert res.table["status"].tolist() == ["ok"]


def test_a_test_long_after_or_before_its_record_is_flagged(ref_bundle, tmp_path):
    # Dates as ingest stores them from the vendor headers; the record's is its latest test's.
    d = tmp_path / "dated"
    d.mkdir()
    comm = [write_measurement(measurement(seed=40 + k, recorded=[f"2022-05-3{k}T08:00:00", None]), d / f"c{k}.parquet")
            for k in range(2)]  # record: 2022-05-30 08:00 to 2022-05-31 08:00
    tests = {"soon": ["2022-06-30T08:05:00", "2022-06-30T08:00:00"], "late": ["2023-06-01T20:00:00"],
             "early": ["2022-05-20T08:00:00"], "undated": [None]}  # as ingest writes them: one per vendor file
    paths = [write_measurement(measurement(seed=1, recorded=v), d / f"{k}.parquet")
             for k, v in tests.items()]
    res = score_paths(paths, load_locator(ref_bundle), ScoreConfig(reference=tuple(map(str, comm)), plots=False))
    t = res.table.set_index(res.table["file"].map(lambda f: f.rsplit("/", 1)[-1].removesuffix(".parquet")))
    assert (t["status"] == "ok").all()
    assert t.loc["soon", "reference_age_days"] == 30.0 and "reference record" not in t.loc["soon", "quality_flags"]
    assert t.loc["late", "reference_age_days"] == 366.5
    assert "reference record 366 days older than this test (> score.reference_max_age_days = 365)" in t.loc["late", "quality_flags"]
    assert t.loc["early", "reference_age_days"] == -11.0
    assert "test recorded 10 days before its reference record" in t.loc["early", "quality_flags"]  # its first test
    assert np.isnan(t.loc["undated", "reference_age_days"]) and t.loc["undated", "quality_flags"] == ""
    # dates are compared as times, not as text: an offset is dropped (local wall-clock time, as the
    # readers keep it), an unreadable one is ignored, and a test inside a commissioning window that
    # spans days is not "before" it
    comm2 = [write_measurement(measurement(seed=40 + k, recorded=[v]), d / f"w{k}.parquet")
             for k, v in enumerate(["2022-05-20T08:00:00", "2022-05-30T08:00:00+02:00", "unknown"])]
    odd = {"inside": ["2022-05-25T08:00:00"], "offset": ["2023-06-01T20:00:00+02:00", "garbled"]}
    odd_paths = [write_measurement(measurement(seed=1, recorded=v), d / f"{k}.parquet") for k, v in odd.items()]
    res2 = score_paths(odd_paths, load_locator(ref_bundle), ScoreConfig(reference=tuple(map(str, comm2)), plots=False))
    assert res2.table["reference_age_days"].tolist() == [-5.0, 367.5]
    assert res2.table.loc[0, "quality_flags"] == ""
    assert "reference record 368 days older" in res2.table.loc[1, "quality_flags"]
    # a shorter limit is the site's call
    res = score_paths(paths[:1], load_locator(ref_bundle),
                      ScoreConfig(reference=tuple(map(str, comm)), plots=False, reference_max_age_days=20))
    assert "older than this test (> score.reference_max_age_days = 20)" in res.table.loc[0, "quality_flags"]


def test_the_age_limit_must_be_positive():
    for bad in ("a year", True):
        with pytest.raises(ValueError, match=f"score.reference_max_age_days must be a positive number of days, got {bad!r}"):
            ScoreConfig.from_dict({"reference_max_age_days": bad})
    for bad in ("a year", True, None):
        with pytest.raises(ValueError, match=f"score.reference_max_age_days must be a positive number of days, got {bad!r}"):
            ScoreConfig(reference_max_age_days=bad)
    with pytest.raises(ValueError, match="score.reference_max_age_days must be a positive number of days, got 0"):
        ScoreConfig(reference_max_age_days=0)
