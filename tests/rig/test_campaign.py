"""The campaign writer: files readable by pipeline.io, true labels of Table 5, saturation, determinism."""

import hashlib
from datetime import datetime

import numpy as np
import pytest
import yaml

from pipeline.config import compose
from pipeline.io.catman import read_catman
from pipeline.io.ifm import read_ifm
from pipeline.io.manifest import load_manifest
from pipeline.io.measurement import read_measurement
from pipeline.stages.campaign import run

TABLE5 = {1: ("all", 0.10), 2: ("none", 0.0), 3: ("F2R", 0.10), 4: ("all", 115 / 140 - 1), 5: ("none", 0.0),
          6: ("F2R", 115 / 140 - 1), 7: ("F2R", 115 / 140 - 1), 8: ("none", 0.0), 9: ("none", 0.0)}


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    out = tmp_path_factory.mktemp("campaign_small")
    manifest = run(compose(["campaign=small", f"campaign.out_dir={out}"]))
    return out, manifest


def test_small_campaign_writes_every_file_kind_and_loads(small):
    out, manifest = small
    man = load_manifest(manifest)
    assert not man.errors, [str(e) for e in man.errors]
    kinds = {(e.sensor_family, e.kind, e.format) for e in man.entries}
    assert {("ICP", "operational", "catman"), ("Dysinet", "operational", "catman"), ("IFM", "operational", "ifm"),
            ("ICP", "hammer", "catman"), ("Dysinet", "hammer", "catman")} <= kinds
    for e in man.entries:
        assert e.source == "rig"
        assert set(e.temperatures) == {"F1R", "F1L", "F2R", "F2L"}
        assert set(e.static_compression_m) == {"F1R", "F1L", "F2R", "F2L"}
        label, dk = TABLE5[e.config]
        assert e.fault_corner == label
        corners = ["F1R", "F1L", "F2R", "F2L"] if label == "all" else ([label] if label != "none" else [])
        for c in ("F1R", "F1L", "F2R", "F2L"):
            assert e.dk[c] == pytest.approx(dk if c in corners else 0.0, abs=1e-6)
        if e.format == "catman":
            cf = read_catman(e.path, expected_fs=e.fs)
            assert "SYNTHETIC" in " ".join(" ".join(ch.meta.values()) for ch in cf.channels)
            names = {c.short_name for c in cf.channels}
            assert {s.vendor for s in e.channels} <= names
            if e.sensor_family == "ICP":
                x = {s.vendor: s.sign for s in e.channels if s.channel.endswith("_x")}
                assert x and all(v == -1 for v in x.values())               # horizontals face -x
                if e.kind == "hammer":
                    assert "force" in {s.channel for s in e.channels} and "F1L_x" not in {s.channel for s in e.channels}
        else:
            f = read_ifm(e.path, expected_fs=e.fs)
            assert f.header.get("synthetic") == "true" and f.fs_nominal == 100000.0
    truth = yaml.safe_load((out / "campaign_truth.yaml").read_text())
    t = truth["tests"]["c2_cold_operational_r1"]
    assert t["ifm"]["true_clock_hz"] == 99974.0 and t["ifm"]["trigger_offset_s"] > 0


def test_small_campaign_ingests_without_refusal(small, tmp_path):
    from pipeline.io.ingest import ingest

    out, manifest = small
    rep = ingest(manifest, tmp_path / "meas", {"workers": 1})
    assert rep.ok, rep.refused
    fams = {(m["test_id"], m["sensor_family"]) for m in rep.measurements}
    assert ("c2_cold_operational_r1", "IFM") in fams and ("c3_cold_hammer_r1", "ICP") in fams
    ifm = [m for m in rep.measurements if m["sensor_family"] == "IFM"]
    for m in ifm:                                         # the trigger offset is found again (~26 ms + jitter)
        assert m["lag_samples"] is not None and abs(m["lag_samples"]) < 0.2 * 1200
    truth = yaml.safe_load((out / "campaign_truth.yaml").read_text())
    fs = 1200.0
    for m in ifm:                   # each segment's lag is the trigger offset, less the slips before it
        t = truth["tests"][m["test_id"]]["ifm"]
        lag0 = -round(t["trigger_offset_s"] * fs)                # the IFM leads: its events come earlier
        slips = [(a[0], round((a[2] - 1.0) * a[1] * fs)) for a in t["anomalies"] if a[0] < t["duration_s"]]
        assert slips and all(n > 0 for _, n in slips)
        for s in m["sync"]:
            segs = s["segments"]
            assert abs(segs[0]["lag_samples"] - lag0) <= 2, (m["test_id"], s["reference"], lag0, segs)
            assert any(g["t0"] > slips[0][0] for g in segs), segs  # a segment after the anomaly is synced too
            for g in segs[1:]:
                want = lag0 - sum(n for t_s, n in slips if t_s < g["t0"])
                assert abs(g["lag_samples"] - want) <= 2, (m["test_id"], s["reference"], want, segs)
            assert lag0 - sum(n for _, n in slips) - 2 <= s["lag_samples"] <= lag0 + 2, (s["lag_samples"], lag0)
        ifm_m = read_measurement(tmp_path / "meas" / m["file"])
        icp_m = read_measurement(tmp_path / "meas" / m["file"].replace("_IFM", "_ICP"))
        good = ~ifm_m.bad_mask("F2R_z")
        a, b = ifm_m.data["F2R_z"].to_numpy()[good], icp_m.data["F2R_z"].to_numpy()[good]
        assert np.corrcoef(a, b)[0, 1] > 0.95                    # synced: the same signal
        # both modules stamp the test's own start: the IFM one its trigger offset later (< 1 s)
        (t_icp,), t_ifm = icp_m.meta["recorded"], ifm_m.meta["recorded"]
        assert t_icp.startswith("2022-") and len(t_ifm) == 2
        assert all(0 <= (datetime.fromisoformat(t) - datetime.fromisoformat(t_icp)).total_seconds() < 1 for t in t_ifm)
    assert all(not m["saturated_channels"] for m in rep.measurements if m["sensor_family"] == "ICP")
    assert truth["configs"][3]["fault_corner"] == "F2R"


def test_config_6_icp_saturates_and_config_7_does_not(tmp_path):
    run(compose(["campaign=small", f"campaign.out_dir={tmp_path}", "campaign.configs_to_write=[6,7]", "campaign.ifm.configs=[]",
                 "campaign.hammer.duration_s=2", "campaign.hammer.impacts=1"]))
    truth = yaml.safe_load((tmp_path / "campaign_truth.yaml").read_text())
    assert len(truth["tests"]["c6_cold_operational_r1"]["icp_saturated"]) >= 4
    assert truth["tests"]["c7_cold_operational_r1"]["icp_saturated"] == []
    x6 = read_catman(tmp_path / "c6" / "cold_r1_icp.txt").data[:, 1:9]
    x7 = read_catman(tmp_path / "c7" / "cold_r1_icp.txt").data[:, 1:9]
    assert np.abs(x6).max() >= 49.9 and np.abs(x7).max() < 20.0
    from pipeline.io.conditioning import detect_saturation
    assert detect_saturation(x6[:, 4] * 9.80665, 1200.0) and not detect_saturation(x7[:, 4] * 9.80665, 1200.0)


def _digest(folder):
    return {p.relative_to(folder).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def test_same_config_and_seed_give_identical_files(tmp_path):
    tiny = ["campaign=small", "campaign.configs_to_write=[5]", "campaign.ifm.configs=[5]", "campaign.ifm.duration_s=1",
            "campaign.drive.t_steady=0.5", "campaign.drive.max_duration=16", "campaign.hammer.duration_s=1",
            "campaign.hammer.impacts=1"]
    run(compose([*tiny, f"campaign.out_dir={tmp_path / 'a'}"]))
    run(compose([*tiny, f"campaign.out_dir={tmp_path / 'b'}"]))
    a, b = _digest(tmp_path / "a"), _digest(tmp_path / "b")
    assert a == b and len(a) >= 6
    # another seed scatters the repetition (drive and stiffness)
    from pipeline.config import to_dict
    from pipeline.dynamics.config import screen_from_cfg
    from pipeline.rig.campaign import Campaign

    def first(seed):
        c = to_dict(compose([*tiny, f"campaign.seed={seed}"]))
        return Campaign(c["campaign"], screen_from_cfg(c), c["exciter"]).plan()[0]

    p0, p0b, p1 = first(0), first(0), first(1)
    assert p0.drive == p0b.drive and p0.twin.laws == p0b.twin.laws
    assert p0.drive.t_down != p1.drive.t_down and p0.twin.laws[0].kz != p1.twin.laws[0].kz


T_STEADY = 20.0   # s of steady running: a third of the test card's, enough to lift and drift


def test_the_healthy_rubber_rig_does_not_pump_its_yaw_in_the_run_down(tmp_path):
    """Config 9 (healthy rubber) lifts off in the start and the stop.  While a lifted corner
    switched its shear springs off, each landing re-engaged them from the unloaded position
    after a sideways drift and put 0.5 k u^2 into the screen: the run-down's yaw
    (x right - x left at the feed end; 20 s, Welch 8 s blocks) grew a peak in 1.4-2.4 Hz of
    0.07 (m/s^2)^2/Hz after the test card's 60 s of steady running, 0.15 after the 20 s
    run here.  With the shear kept it reads 1e-4 there (no peak): the yaw mode is not
    pumped, as in the linear model."""
    from scipy import signal

    from pipeline.names import RBM_SIGNALS

    run(compose([f"campaign.out_dir={tmp_path}", "campaign.configs_to_write=[9]", "campaign.conditions=[cold]",
                 "campaign.repetitions=1", "campaign.ifm.configs=[]", "campaign.hammer.duration_s=1",
                 "campaign.hammer.impacts=1", "campaign.workers=1",
                 f"campaign.drive.t_steady={T_STEADY}"]))
    e = next(e for e in load_manifest(tmp_path / "manifest.yaml").entries
             if e.kind == "operational" and e.sensor_family == "ICP")
    cf = read_catman(e.path, expected_fs=e.fs)
    col = {s.channel: s for s in e.channels}
    pair = RBM_SIGNALS["yaw_F1"]                          # the feature recipe's yaw signal at the feed end
    assert {col[c].unit for c in pair} == {"g"}
    plus, minus = (col[c].sign * cf.data[:, cf.index(col[c].vendor)] * 9.80665 for c in pair)
    yaw = plus - minus
    d = compose([]).campaign.drive
    t0 = d.t_pre + d.t_up + T_STEADY                      # the weights' run-down starts here
    stop = yaw[int(t0 * e.fs):int((t0 + 20.0) * e.fs)]
    f, p = signal.welch(stop, e.fs, nperseg=int(8 * e.fs))
    band = (f > 1.4) & (f < 2.4)
    assert p[band].max() < 0.01, (f[band][p[band].argmax()], p[band].max())
