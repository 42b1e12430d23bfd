import numpy as np
import pytest

from pipeline.io.errors import InputError
from pipeline.io.ifm import IfmAnomaly, read_ifm, warped_times, write_ifm


def _write(tmp_path, T=0.2, **kw):
    fs = 20000.0
    t = np.arange(int(T * fs)) / fs
    ch = {"VSA F1R z": 0.5 * np.sin(2 * np.pi * 16 * t), "VSA F2R z": 0.1 * t}
    return write_ifm(tmp_path / "i.csv", ch, fs, pulses={"IGW L": np.arange(0.01, T, 1 / 16)}, duration_s=T - 0.01, **kw), ch, fs


def test_round_trip_counts_and_clock(tmp_path):
    p, ch, fs = _write(tmp_path)
    f = read_ifm(p, expected_fs=100000)
    assert f.fs_nominal == 100000 and f.names == ["VSA F1R z", "VSA F2R z", "IGW L"]
    assert f.units == ["g", "g", "V"]
    n = int(0.19 * 99974) + 1
    assert f.n_samples == n
    # the k-th sample is at k / 99974 s of rig time, quantised to 16 bits of +-25 g
    tk = np.arange(n) / 99974.0
    np.testing.assert_allclose(f.column("VSA F1R z"), 0.5 * np.sin(2 * np.pi * 16 * tk), atol=50 / 2**16)
    assert set(np.unique(f.column("IGW L")).round(3)) <= {0.0, 2.5}


@pytest.mark.parametrize("sep,dec", [(";", ","), ("\t", "."), (",", ".")])
def test_round_trip_floats(tmp_path, sep, dec):
    p, ch, fs = _write(tmp_path, counts=False, separator=sep, decimal=dec, time_column="time_s")
    f = read_ifm(p)
    assert f.fs_nominal == pytest.approx(100000, rel=1e-6)
    tk = np.arange(f.n_samples) / 99974.0
    np.testing.assert_allclose(f.column("VSA F2R z"), 0.1 * tk, atol=1e-6)


def test_anomaly_warps_time():
    a = IfmAnomaly(1.0, 0.5, warp=1.2, gain=2.0)
    tau = warped_times(300000, 100000.0, [a])
    assert tau[50000] == pytest.approx(0.5)
    assert tau[200000] == pytest.approx(2.0 + a.slip_s)
    assert a.slip_s == pytest.approx(0.1)


def _expect(p, match, line=None, **kw):
    with pytest.raises(InputError, match=match) as e:
        read_ifm(p, **kw)
    assert str(p) in str(e.value)
    if line is not None:
        assert e.value.line == line, str(e.value)


def _rewrite(p, fn):
    ls = p.read_text().split("\n")
    ls = fn(ls)
    p.write_text("\n".join(ls))


def test_bad_inputs(tmp_path):
    p, _, _ = _write(tmp_path)
    hdr = 9  # list index of the first sample row (8 comment lines + column names): line hdr + 1
    assert read_ifm(p).first_data_line == hdr + 1
    (tmp_path / "e.csv").write_text("")
    _expect(tmp_path / "e.csv", "empty file")
    _expect(tmp_path / "none.csv", "does not exist")
    text = p.read_text()
    half = text[: len(text) // 2]
    p.write_text(half)
    # the cut falls inside a sample row: that row, the file's last line, is short
    _expect(p, "expected 4 ';'-separated values, found 2", line=half.count("\n") + 1)
    p, _, _ = _write(tmp_path)
    _rewrite(p, lambda ls: ls[:-200] + [""])
    _expect(p, "truncated: header says")
    p, _, _ = _write(tmp_path)
    _rewrite(p, lambda ls: ls[: hdr + 5] + [ls[hdr + 4]] + ls[hdr + 6 :])
    _expect(p, "duplicated sample", line=hdr + 6)
    p, _, _ = _write(tmp_path)
    _rewrite(p, lambda ls: ls[: hdr + 5] + [ls[hdr + 6], ls[hdr + 5]] + ls[hdr + 7 :])
    _expect(p, "goes backwards", line=hdr + 7)
    p, _, _ = _write(tmp_path)
    _rewrite(p, lambda ls: ls[: hdr + 7] + [ls[hdr + 7].rsplit(";", 1)[0] + ";nan"] + ls[hdr + 8 :])
    _expect(p, "non-finite", line=hdr + 8)
    p, _, _ = _write(tmp_path)
    _rewrite(p, lambda ls: ls[: hdr + 7] + [ls[hdr + 7].replace(";", ",")] + ls[hdr + 8 :])
    _expect(p, "expected 4 ';'-separated values, found 1", line=hdr + 8)
    p, _, _ = _write(tmp_path)
    _expect(p, "contradicts the manifest's 50000 Hz", expected_fs=50000)
    p, _, _ = _write(tmp_path, counts=False, decimal=",", time_column="time_s")
    _expect(p, "decimal comma", decimal=".")


def test_samples_dropped_mid_record_are_gaps_not_truncation(tmp_path):
    # A module that drops rows inside the record still covers the declared span: the
    # rows are a gap (kept, masked downstream), as catman's MAXLINES counts them.
    p, _, _ = _write(tmp_path)
    hdr = 9
    n = read_ifm(p).n_samples
    _rewrite(p, lambda ls: ls[: hdr + 100] + ls[hdr + 200 :])
    f = read_ifm(p)
    assert f.n_samples == n - 100
    assert f.gaps == [(hdr + 101, 99, 200)]  # the line after the jump (sample 200), samples either side
    # a short tail on top is still truncation, and the message counts both
    _rewrite(p, lambda ls: ls[:-51] + [""])
    _expect(p, f"truncated: header says {n} samples but the file holds {n - 150} and 100 missing in gaps")


def test_rows_missing_throughout_or_most_of_a_record_are_refused(tmp_path):
    hdr = 9  # list index of sample 0 (line 10)
    p, _, _ = _write(tmp_path)
    n = read_ifm(p).n_samples
    # every other row gone after sample 1: thousands of gaps, no dropout; the first jump is 1 -> 3, at line 12
    _rewrite(p, lambda ls: ls[: hdr + 1] + ls[hdr + 1 : hdr + n : 2] + [""])
    _expect(p, r"\d+ gaps in the sample column: rows are missing throughout", line=hdr + 3)
    # samples 0..k-1 and n-k..n-1 kept, no header count to compare with: most of the record missing.
    # Without the '# samples:' line, sample 0 is at line 9, and sample n-k follows sample k-1 at line 9 + k.
    k = n // 20
    p, _, _ = _write(tmp_path)
    _rewrite(p, lambda ls: [x for x in ls[:hdr] if not x.startswith("# samples:")] + ls[hdr : hdr + k]
             + ls[hdr + n - k : hdr + n] + [""])
    _expect(p, f"{n - 2 * k} samples missing in gaps against {2 * k} present: most of the record is missing "
               f"\\(first gap: sample {k - 1} -> {n - k}\\)", line=hdr + k)
    # a corrupt sample index in the last row: rows and gaps span more than the header's count
    p, _, _ = _write(tmp_path)
    last = hdr + n - 1
    _rewrite(p, lambda ls: ls[:last] + [str(n + 50) + ls[last][ls[last].index(";"):]] + ls[last + 1 :])
    _expect(p, f"header says {n} samples but the rows and gaps span {n + 51} \\(a corrupt sample index\\?\\)",
            line=last + 1)


def test_rows_missing_at_the_start_are_named_as_such(tmp_path):
    hdr = 9
    p, _, _ = _write(tmp_path)
    n = read_ifm(p).n_samples
    _rewrite(p, lambda ls: ls[:hdr] + ls[hdr + 100 :])
    _expect(p, f"header says {n} samples but the file holds {n - 100}, and its sample index starts at 100, not 0: "
               "the first rows are missing", line=hdr + 1)
