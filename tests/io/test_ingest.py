import json

import numpy as np
import pandas as pd
import pytest
import yaml

from pipeline.io.errors import InputError
from pipeline.io.ifm import IfmAnomaly
from pipeline.io.ingest import ingest
from pipeline.io.manifest import load_manifest
from pipeline.io.measurement import read_measurement

from .synth import ICP_MAP, write_test


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    folder = tmp_path_factory.mktemp("test1")
    man = write_test(folder, T=16.0, ifm_lag_s=0.3, anomalies=(IfmAnomaly(7.0, 0.4, warp=1.05, gain=2.0),))
    rep = ingest(man, folder / "out")
    return folder, rep


def test_campaign_ingests(campaign):
    folder, rep = campaign
    assert rep.ok, rep.refused
    names = sorted(m["file"] for m in rep.measurements)
    assert names == ["c5_cold_operational_r1_ICP.parquet", "c5_cold_operational_r1_IFM.parquet"]
    idx = pd.read_csv(folder / "out" / "index.csv")
    assert len(idx) == 2 and set(idx.sensor_family) == {"ICP", "IFM"}
    js = json.loads((folder / "out" / "ingest_report.json").read_text())
    assert js["ok"] and js["n_files"] == 3
    assert (folder / "out" / "ingest_report.md").read_text().startswith("# Ingest report")


def test_sync_lag_and_anomaly_mask(campaign):
    folder, rep = campaign
    ifm = read_measurement(folder / "out" / "c5_cold_operational_r1_IFM.parquet")
    icp = read_measurement(folder / "out" / "c5_cold_operational_r1_ICP.parquet")
    for s in ifm.meta["sync"]:
        segs = [g["lag_samples"] for g in s["segments"]]
        assert segs[0] == -360  # trigger 0.3 s late at 1200 Hz: IFM leads
        assert segs[-1] == -384  # 0.4 s at warp 1.05 slips 20 ms = 24 samples
        (a, b), = s["anomalies"]
        assert 6.7 < a < 7.0 and 7.4 < b < 7.7  # detected on the IFM clock
    masked = ifm.quality["masked"]["F2R_z"]
    assert any(6.9 < a < 7.3 and 7.7 < b < 8.1 for a, b in masked)  # on the HBM time base
    good = ~ifm.bad_mask("F2R_z")
    for ch in ("F2R_z", "F1L_x"):
        a, b = ifm.data[ch].to_numpy(), icp.data[ch].to_numpy()
        assert np.corrcoef(a[good], b[good])[0, 1] > 0.99  # synced, same units and directions


def test_meta_and_rpm(campaign):
    folder, _ = campaign
    icp = read_measurement(folder / "out" / "c5_cold_operational_r1_ICP.parquet")
    m = icp.meta
    assert m["config"] == 5 and m["condition"] == "cold" and m["kind"] == "operational" and m["sensor_family"] == "ICP"
    assert m["static_compression_m"]["F2R"] == pytest.approx(0.040)
    assert m["temperatures"]["F2L"] == pytest.approx(12.7)
    assert m["fault_corner"] == "none" and m["dk_F2R"] == 0
    # the start the vendor headers give (the writers' default), for scoring's reference-age check
    # (one per vendor file, beside meta["files"]; a list, so it stays out of the feature table)
    assert m["recorded"] == ["2021-03-01T10:00:00"] and len(m["files"]) == 1
    ifm = read_measurement(folder / "out" / "c5_cold_operational_r1_IFM.parquet").meta
    assert ifm["recorded"] == ["2021-03-01T10:00:00"] * 2 and len(ifm["files"]) == 2
    assert icp.fs == 1200 and list(icp.data.columns)[:2] == ["F1R_z", "F1R_x"]
    assert m["rpm_op"] == pytest.approx(960, rel=0.01)  # rpm copied from the synced IFM pulses
    assert set(m["rpm_from"]) == {"rpm_L", "rpm_R"}
    st = m["phases"]["steady"]
    assert st[0] == pytest.approx(5.0, abs=0.3) and st[1] == pytest.approx(10.0, abs=0.3)


def test_bad_files_refused_batch_goes_on(tmp_path):
    man = write_test(tmp_path, T=6.0, ifm=False)
    doc = yaml.safe_load(man.read_text())
    (tmp_path / "empty.txt").write_text("")
    good = (tmp_path / "icp.txt").read_text()
    (tmp_path / "semicolon.txt").write_text(good.replace("\t", ";"))
    lines = good.split("\n")
    (tmp_path / "trunc.txt").write_text("\n".join(lines[:60]))
    base = doc["files"][0]
    doc["files"] += [
        {**base, "file": "empty.txt", "repetition": 2},
        {**base, "file": "missing.txt", "repetition": 3},
        {**base, "file": "semicolon.txt", "repetition": 4},
        {**base, "file": "trunc.txt", "repetition": 5},
        {**base, "file": "copy.txt", "repetition": 6, "fs": 2400},
        {**base, "file": "icp.txt", "repetition": 7},
    ]
    (tmp_path / "copy.txt").write_text(good)
    man.write_text(yaml.safe_dump(doc))
    rep = ingest(man, tmp_path / "out")
    assert not rep.ok
    assert [m["repetition"] for m in rep.measurements] == [1]
    probs = {r["path"].split("/")[-1]: r for r in rep.refused if not r["path"].endswith("manifest.yaml")}
    man_rows = [r for r in rep.refused if r["path"].endswith("manifest.yaml")]
    assert "empty file" in probs["empty.txt"]["problem"]
    assert any("'missing.txt' does not exist" in r["problem"] and r["line"] > 1 for r in man_rows)
    assert any("already listed" in r["problem"] for r in man_rows)
    assert "contradicts the manifest's 2400 Hz" in probs["copy.txt"]["problem"]
    assert "separated" in probs["semicolon.txt"]["problem"] and probs["semicolon.txt"]["line"] == 9
    assert "truncated" in probs["trunc.txt"]["problem"]
    assert len(rep.refused) == 6
    assert len([f for f in rep.files if f["status"] == "refused"]) == 6


def test_missing_channel_and_unit_mismatch(tmp_path):
    man = write_test(tmp_path, T=4.0, ifm=False)
    doc = yaml.safe_load(man.read_text())
    doc["channel_maps"]["ICP"]["ICP F9 z"] = {"channel": "force", "unit": "N"}
    man.write_text(yaml.safe_dump(doc))
    rep = ingest(man, tmp_path / "o1")
    assert "'ICP F9 z' (-> force) missing" in rep.refused[0]["problem"] and rep.refused[0]["line"] == 9
    doc["channel_maps"]["ICP"].pop("ICP F9 z")
    doc["channel_maps"]["ICP"]["ICP F1R z"]["unit"] = "m/s^2"
    man.write_text(yaml.safe_dump(doc))
    rep = ingest(man, tmp_path / "o2")
    assert "is in 'g' but the manifest says 'm/s^2'" in rep.refused[0]["problem"]


def test_saturation_flagged(tmp_path):
    man = write_test(tmp_path, T=8.0, ifm=False, clip=True)
    rep = ingest(man, tmp_path / "out")
    m = read_measurement(tmp_path / "out" / "c5_cold_operational_r1_ICP.parquet")
    assert "F2R_z" in m.quality["saturated"] and rep.measurements[0]["saturated_channels"] == ["F2R_z"]
    assert "F1R_z" not in m.quality["saturated"]


def test_csv_manifest(tmp_path):
    write_test(tmp_path, T=4.0, ifm=False)
    (tmp_path / "channel_maps.yaml").write_text(yaml.safe_dump({"ICP": ICP_MAP}))
    (tmp_path / "m.csv").write_text(
        "file,format,kind,config,condition,repetition,sensor_family,fs,channel_map,temp_F1R,comp_F2R_mm,fault_corner,dk_F2R\n"
        "icp.txt,catman,hammer,9,hot,1,ICP,1200,ICP,27.9,17,F2R,-0.2\n"
        "nope.txt,catman,operational,9,hot,2,ICP,1200,ICP,,,,\n"
        "icp.txt,catman,operational,9,warm,3,ICP,1200,ICP,,,,\n"
    )
    man = load_manifest(tmp_path / "m.csv")
    assert len(man.entries) == 1 and [e.line for e in man.errors] == [3, 4]
    e = man.entries[0]
    assert e.kind == "hammer" and e.static_compression_m == {"F2R": 0.017} and e.dk == {"F2R": -0.2} and e.fault_corner == "F2R"
    rep = ingest(tmp_path / "m.csv", tmp_path / "out")
    assert not rep.ok and len(rep.measurements) == 1
    assert read_measurement(tmp_path / "out" / "c9_hot_hammer_r1_ICP.parquet").meta["kind"] == "hammer"


def test_manifest_unreadable(tmp_path):
    with pytest.raises(InputError, match="manifest does not exist"):
        ingest(tmp_path / "none.yaml", tmp_path / "out")
    (tmp_path / "bad.yaml").write_text("files: [a: b: c")
    with pytest.raises(InputError, match="not valid YAML"):
        load_manifest(tmp_path / "bad.yaml")


def test_unknown_ifm_clock_is_estimated_from_the_speed_pulses(tmp_path):
    # The IFM modules really tick at 99 974 Hz; the config wrongly assumes the nominal 100 kHz.
    from pipeline.io.config import IngestConfig
    from pipeline.io.conditioning import clock_from_pulses

    e = np.arange(0.0, 30.0, 1 / 16.0)
    assert clock_from_pulses(e * 99974 / 100000, e, 100000.0) == pytest.approx(99974.0, rel=1e-9)
    assert clock_from_pulses(e[:5], e[:5], 100000.0) is None          # too few intervals to say
    man = write_test(tmp_path, T=16.0, ifm_lag_s=0.3, anomalies=(), icp_pulses=True)
    cfg = IngestConfig.from_dict({"ifm": {"true_clock_hz": 100000.0, "estimate_clock": True}})
    rep = ingest(man, tmp_path / "out", cfg)
    assert rep.ok, rep.refused
    ifm = read_measurement(tmp_path / "out" / "c5_cold_operational_r1_IFM.parquet")
    icp = read_measurement(tmp_path / "out" / "c5_cold_operational_r1_ICP.parquet")
    # HBM edges at 1200 Hz are timed to ~0.4 ms, so ~150 steady revolutions pin the clock to
    # ~60 ppm (a 60 s campaign run: ~10 ppm); the assumed 100 kHz is 260 ppm off.
    assert abs(ifm.meta["clock_hz"] - 99974.0) < 0.3 * (100000.0 - 99974.0)
    assert "IGW" in ifm.meta["clock_estimated_from"] or "rpm_L" in ifm.meta["clock_estimated_from"]
    good = ~ifm.bad_mask("F2R_z")
    a, b = ifm.data["F2R_z"].to_numpy(), icp.data["F2R_z"].to_numpy()
    assert np.corrcoef(a[good], b[good])[0, 1] > 0.99


def test_weight_setting_from_the_test_card(tmp_path):
    write_test(tmp_path, T=4.0, ifm=False)
    (tmp_path / "channel_maps.yaml").write_text(yaml.safe_dump({"ICP": ICP_MAP}))
    (tmp_path / "m.csv").write_text(
        "file,format,kind,config,condition,repetition,sensor_family,fs,channel_map,weight_setting\n"
        "icp.txt,catman,operational,9,hot,1,ICP,1200,ICP,0.9\n"
        "icp.txt,catman,operational,9,hot,2,ICP,1200,ICP,90\n"
        "icp.txt,catman,operational,9,hot,3,ICP,1200,ICP,heavy\n"
    )
    man = load_manifest(tmp_path / "m.csv")
    assert [e.weight_setting for e in man.entries] == [0.9]
    assert [e.line for e in man.errors] == [3, 4]
    assert "90 looks like a percentage: write 0.9" in str(man.errors[0])
    assert "weight_setting = 'heavy' is not a number" in str(man.errors[1])
    ingest(tmp_path / "m.csv", tmp_path / "out")
    assert read_measurement(tmp_path / "out" / "c9_hot_operational_r1_ICP.parquet").meta["weight_setting"] == 0.9


def test_a_second_file_under_one_test_key_is_refused_and_the_first_kept(tmp_path):
    man = write_test(tmp_path, T=4.0, ifm=False)
    doc = yaml.safe_load(man.read_text())
    (tmp_path / "dup.txt").write_text((tmp_path / "icp.txt").read_text())
    doc["files"].append({**doc["files"][0], "file": "dup.txt"})     # same config, condition, repetition, family
    man.write_text(yaml.safe_dump(doc))
    rep = ingest(man, tmp_path / "out")
    assert [m["vendor_files"] for m in rep.measurements] == ["icp.txt"]
    assert [r["path"].split("/")[-1] for r in rep.refused] == ["dup.txt"]
    assert "already come from icp.txt" in rep.refused[0]["problem"]
    assert {f["file"]: f["status"] for f in rep.files} == {"icp.txt": "read", "dup.txt": "refused"}
    assert "Files read: 1, refused: 1, measurements written: 1" in (tmp_path / "out" / "ingest_report.md").read_text()


def test_reports_beside_the_measurements_rerun_byte_for_byte_and_an_empty_run_leaves_no_index(tmp_path):
    man = write_test(tmp_path, T=4.0, ifm=False)
    out = tmp_path / "out"
    written = {}
    for attempt in range(2):
        rep = ingest(man, out)
        assert rep.seconds > 0 and "seconds" in rep.to_dict()       # the caller still gets the timing
        written[attempt] = {p.name: p.read_bytes() for p in sorted(out.iterdir())}
    assert written[0] == written[1]
    assert "index.parquet" in written[0]
    doc = yaml.safe_load(man.read_text())
    (tmp_path / "empty.txt").write_text("")
    doc["files"] = [{**doc["files"][0], "file": "empty.txt"}]
    man.write_text(yaml.safe_dump(doc))
    rep = ingest(man, out)
    assert not rep.measurements and not (out / "index.parquet").exists()


@pytest.mark.parametrize("key, value, message", [
    ("target_fs", 0, "ingest.target_fs must be a positive sampling rate in Hz, got 0"),
    ("target_fs", -1200, "ingest.target_fs must be a positive sampling rate in Hz, got -1200"),
    ("workers", -3, r"ingest.workers must be a whole number of processes \(0: one per CPU\), got -3"),
    ("fs_tolerance", 2, r"ingest.fs_tolerance must be a fraction in \[0, 1\), got 2"),
    ("speed", {"pulses_per_rev": 0}, "ingest.speed.pulses_per_rev must be a whole number of pulses >= 1, got 0"),
    ("speed", {"edge": "down"}, "ingest.speed.edge must be 'rising' or 'falling', got 'down'"),
    ("lowpass", {"order": -3}, "ingest.lowpass.order must be a whole Butterworth order >= 1, got -3"),
    ("lowpass", {"cutoff_hz": 9e5}, r"ingest.lowpass.cutoff_hz must be a cut-off in \(0, 600\] Hz, half of ingest.target_fs"),
    ("ifm", {"true_clock_hz": -5}, "ingest.ifm.true_clock_hz must be a positive clock rate in Hz, got -5"),
])
def test_a_bad_ingest_setting_is_named_once_not_blamed_on_every_file(key, value, message):
    from pipeline.io.config import IngestConfig

    with pytest.raises(ValueError, match=message):
        IngestConfig.from_dict({key: value})
    assert IngestConfig.from_dict({"target_fs": 2400, "workers": 2}).target_fs == 2400


def test_unit_slips_in_a_manifest_row_are_refused_by_line(tmp_path):
    """Kelvin for °C, metres for mm, a percentage for a fraction, a name for no isolator: each row
    is refused naming its line and key, and the good row still loads."""
    write_test(tmp_path, T=4.0, ifm=False)
    (tmp_path / "channel_maps.yaml").write_text(yaml.safe_dump({"ICP": ICP_MAP}))
    row = "icp.txt,catman,operational,9,hot,{r},ICP,1200,ICP"
    (tmp_path / "m.yaml").write_text(yaml.safe_dump({"channel_maps": {"ICP": ICP_MAP}, "files": [
        {**dict(zip(["file", "format", "kind", "config", "condition", "repetition", "sensor_family", "fs", "channel_map"],
                    row.format(r=r).split(","))), **extra}
        for r, extra in enumerate([
            {"temperatures": {"F1R": 31.0}, "static_compression_mm": {"F1R": 13.0}, "dk": {"F2R": 0.1},
             "isolators": {"F2R": "resatec_old"}},
            {"temperatures": {"F1R": 304.2}},
            {"motor_temperatures": {"L": "hot"}},
            {"static_compression_mm": {"F2R": 0.014}},
            {"static_compression_m": {"F2R": 14.0}},
            {"dk": {"F2R": 10}},
            {"isolators": {"F2R": "banana"}},
        ], start=1)]}))
    man = load_manifest(tmp_path / "m.yaml")
    assert [e.repetition for e in man.entries] == [1]
    assert man.entries[0].static_compression_m == {"F1R": 0.013}
    lines = [e.line for e in man.errors]
    assert all(str(e).startswith(f"{tmp_path / 'm.yaml'}:{e.line}: ") for e in man.errors)
    assert lines == sorted(lines) and len(set(lines)) == 6 and lines[0] > man.entries[0].line
    got = [str(e).split(": ", 1)[1] for e in man.errors]
    assert got == [
        "temperatures[F1R] = 304.2 °C is outside -40 to 90 °C (kelvin?)",
        "motor_temperatures[L] = 'hot' is not a number",
        "static_compression_mm[F2R] = 0.014 mm is outside 0.5 to 300 mm (metres?)",
        "static_compression_m[F2R] = 14 m is outside 0.0005 to 0.3 m (millimetres?)",
        "dk[F2R] = 10 is not a relative stiffness change in (-1, 3] (a percentage? -0.2 is 20 % softer)",
        "isolators[F2R] = 'banana' is no isolator of a known kind (resatec, coil, rubber, e.g. coil_d20, resatec_old)",
    ], got


def test_a_rerun_removes_the_measurements_it_no_longer_writes(tmp_path):
    """The test that is now refused must not stay in the folder as the last run's file."""
    man = write_test(tmp_path, T=4.0, ifm=False)
    out = tmp_path / "out"
    first = ingest(man, out)
    name = first.measurements[0]["file"]
    assert (out / name).is_file()
    (out / "mine.txt").write_text("not ingest's")          # a file the index never listed stays
    (tmp_path / "icp.txt").write_text("")                  # the same test, now unreadable
    rep = ingest(man, out)
    assert not rep.measurements and rep.removed == [name] and not (out / name).exists()
    assert (out / "mine.txt").is_file()
    assert f"Removed, as the last run's and not written again: {name}" in (out / "ingest_report.md").read_text()
    assert json.loads((out / "ingest_report.json").read_text())["removed"] == [name]


def test_an_ifm_file_that_cannot_be_synchronised_is_refused_not_placed_at_a_guess(tmp_path):
    """A wrong clock_hz stretches the IFM stream past matching the HBM one: refused with the peak and
    the likely cause, while the HBM measurement of the same test is still written."""
    man = write_test(tmp_path, T=16.0)
    doc = yaml.safe_load(man.read_text())
    ifm_rows = [r for r in doc["files"] if r["format"] == "ifm"]
    for r in ifm_rows:
        r["clock_hz"] = 50000
    man.write_text(yaml.safe_dump(doc))
    rep = ingest(man, tmp_path / "out")
    assert [m["sensor_family"] for m in rep.measurements] == ["ICP"]
    assert sorted(r["path"].split("/")[-1] for r in rep.refused) == sorted(r["file"] for r in ifm_rows)
    for r in rep.refused:
        assert r["problem"].startswith("cannot be synchronised with icp.txt: the streams correlate at most 0.")
        assert r["problem"].endswith("under ingest.sync.min_peak 0.5 (a wrong clock_hz, or another test's file?)")
    assert {f["file"]: f["status"] for f in rep.files} == {"icp.txt": "read", **{r["file"]: "refused" for r in ifm_rows}}


def test_a_folder_named_as_a_file_is_called_a_folder(tmp_path):
    man = write_test(tmp_path, T=4.0, ifm=False)
    doc = yaml.safe_load(man.read_text())
    (tmp_path / "c5").mkdir()
    doc["files"].append({**doc["files"][0], "file": "c5", "repetition": 2})
    man.write_text(yaml.safe_dump(doc))
    (err,) = load_manifest(man).errors
    assert f"file 'c5' is a folder, not a vendor file (looked for {tmp_path / 'c5'})" in str(err)


def test_an_ifm_gap_past_the_hbm_record_leaves_a_readable_measurement(tmp_path):
    # The IFM module records 1.5 s past the HBM export and drops 20 ms of rows in that tail.
    # The IFM stream is cut to the HBM length; its gap mask must be cut too, or the written
    # measurement holds a span [t0 > duration, duration] that read_measurement refuses.
    from pipeline.io.ifm import write_ifm

    from .synth import CORNERS, physical

    T = 10.0
    man = write_test(tmp_path, T=T, ifm_lag_s=0.3, anomalies=())
    _, acc, edges = physical(T, 12000.0)
    for mod, d, pick in (("VSE_Z", "z", "IGW L"), ("VSE_X", "x", "IGW R")):
        p = tmp_path / f"ifm_{d}.csv"
        write_ifm(p, {f"VSA {c} {d}": acc[f"{c}_{d}"] for c in CORNERS}, 12000.0, pulses={pick: edges},
                  t_start=0.3, duration_s=T + 1.2, module=mod)
        lines = p.read_text().split("\n")
        head = [x for x in lines if x.startswith("#") and not x.startswith("# samples:")]
        names, rows = lines[len(head) + 1], [x for x in lines[len(head) + 2:] if x]
        k0 = int((T + 0.6) * 100000)  # IFM time T + 0.6 s is HBM time T + 0.9 s: past the HBM end
        p.write_text("\n".join(head + [names] + rows[:k0] + rows[k0 + 2000:]) + "\n")
    rep = ingest(man, tmp_path / "out", {"workers": 1})
    assert rep.ok, rep.refused
    m = read_measurement(tmp_path / "out" / "c5_cold_operational_r1_IFM.parquet")
    spans = [s for v in m.quality["masked"].values() for s in v]
    assert all(0.0 <= a < b <= m.duration for a, b in spans), spans
