from datetime import datetime
from pathlib import Path

import numpy as np
import pytest

from pipeline.io.catman import read_catman, write_catman
from pipeline.io.errors import InputError

# Two real catmanEasy 4.1 exports (MIT, provenance in SOURCE.txt), kept beside the tests so a clone needs nothing else.
REAL = Path(__file__).parent / "data" / "catman_ascii"
C00 = REAL / "cycle00_2019_12_18_16_15_36_Job1_001_002_001_001.txt"
C01 = REAL / "cycle01_2019_12_18_16_15_36_Job1_001_002_001_001_001.txt"


def test_real_cycle00():
    cf = read_catman(C00)
    assert cf.header["CHANNELS"] == "14" and cf.header["MAXLINES"] == "2776"
    assert cf.n_samples == 2775  # MAXLINES is one more than the rows
    assert cf.first_data_line == 39 and cf.separator == "\t" and cf.decimal == "."
    assert cf.names[0] == "Time  1 - default sample rate CH=1"
    assert cf.names[-1] == "Defl_m CH=20" and cf.channels[-1].unit == ""  # the empty last unit
    assert [c.unit for c in cf.channels[:4]] == ["s", "bar", "kN", "kN"]
    assert cf.channels[2].short_name == "Force_south"
    assert cf.channels[2].meta["sensor"] == "Sensor: ETH120kN_4 (4)"
    assert cf.channels[2].dt_s == pytest.approx(0.5)
    assert cf.fs == pytest.approx(2.0)
    assert cf.column("Pressure")[0] == pytest.approx(2.980)
    assert cf.column("Defl_m CH=20")[-1] == pytest.approx(-0.1775)
    assert cf.time[-1] == pytest.approx(1387.5)
    assert cf.gaps == [(927, 443.5, 444.5)]  # one dropped sample in the real export
    assert cf.recorded == datetime(2019, 12, 18, 18, 10)  # header lines 3-4: 18.12.2019, 18:10


def test_real_cycle01():
    cf = read_catman(C01)
    assert cf.n_samples == 1808
    assert cf.column("TR_south")[-1] == pytest.approx(240.03)
    assert cf.column("LVDT__sw")[0] == pytest.approx(-0.3225)
    assert cf.time[-1] == pytest.approx(903.5)
    assert cf.gaps == []


def test_real_layout_is_what_the_writer_writes(tmp_path):
    p = write_catman(tmp_path / "w.txt", {"A": np.arange(5.0), "B": -np.arange(5.0)}, 2.0, {"A": "kN", "B": ""})
    ours = p.read_text().split("\n")
    real = open(C00).read().split("\n")
    assert ours[0] == real[0] and ours[5] == real[5]
    assert len(ours[6]) == len(real[6])  # padded MAXLINES
    assert ours[6].startswith("MAXLINES: 6")  # rows + 1, like the real export
    assert ours[37] == ""  # blank line before samples
    assert ours[38].endswith("\t")  # trailing separator
    for k in range(10, 37):  # same number of metadata rows, same order of keys
        assert ours[k].count("\t") == 2


@pytest.mark.parametrize("sep,dec,eol", [("\t", ".", "\n"), (";", ",", "\r\n"), ("\t", ",", "\n"), (",", ".", "\n")])
def test_round_trip(tmp_path, sep, dec, eol):
    rng = np.random.default_rng(1)
    ch = {"ICP F1R z": rng.standard_normal(1200), "Hammer": rng.standard_normal(1200) * 100}
    p = write_catman(tmp_path / "r.txt", ch, 1200.0, {"ICP F1R z": "m/s²", "Hammer": "N"}, separator=sep, decimal=dec, line_end=eol, digits=9)
    cf = read_catman(p, expected_fs=1200)
    assert cf.separator == sep and cf.decimal == dec
    assert cf.n_samples == 1200 and cf.fs == pytest.approx(1200)
    np.testing.assert_allclose(cf.column("ICP F1R z"), ch["ICP F1R z"], rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(cf.column("Hammer"), ch["Hammer"], rtol=1e-7)
    assert cf.channels[1].unit == "m/s^2"


def _valid(tmp_path, n=50, **kw):
    return write_catman(tmp_path / "v.txt", {"a": np.sin(np.arange(n)), "b": np.cos(np.arange(n))}, 1200.0, {"a": "g", "b": "g"}, **kw)


def _lines(p):
    return p.read_text().split("\n")


def _expect(p, match, line=None, **kw):
    with pytest.raises(InputError, match=match) as e:
        read_catman(p, **kw)
    assert str(p) in str(e.value)
    if line is not None:
        assert e.value.line == line, str(e.value)
    return e.value


def test_empty_file(tmp_path):
    p = tmp_path / "e.txt"
    p.write_text("")
    _expect(p, "empty file")


def test_missing_file(tmp_path):
    _expect(tmp_path / "nope.txt", "does not exist")


def test_truncated_mid_row(tmp_path):
    p = _valid(tmp_path)
    text = p.read_text()
    p.write_text(text[: len(text) - 12])
    _expect(p, "expected 3", line=38 + 50)


def test_truncated_at_row_boundary(tmp_path):
    p = _valid(tmp_path)
    ls = _lines(p)
    p.write_text("\n".join(ls[:38 + 30]) + "\n")
    _expect(p, "truncated: header says MAXLINES 51")


def test_wrong_delimiter(tmp_path):
    p = _valid(tmp_path)
    ls = _lines(p)
    ls[38:] = [ln.replace("\t", ";") for ln in ls[38:]]
    p.write_text("\n".join(ls))
    _expect(p, "looks ';'-separated", line=39)


def test_decimal_comma_contradicts_manifest(tmp_path):
    p = _valid(tmp_path, decimal=",")
    _expect(p, "decimal comma", line=40, decimal=".")  # row 39 is all integers
    assert read_catman(p).decimal == ","  # accepted when not contradicted


def test_non_monotonic_and_duplicated_time(tmp_path):
    p = _valid(tmp_path)
    ls = _lines(p)
    ls[45], ls[46] = ls[46], ls[45]
    p.write_text("\n".join(ls))
    _expect(p, "goes backwards", line=47)
    p = _valid(tmp_path)
    ls = _lines(p)
    ls[46] = ls[45]
    p.write_text("\n".join(ls))
    _expect(p, "duplicated time", line=47)


def test_nan_and_empty_value(tmp_path):
    p = _valid(tmp_path)
    ls = _lines(p)
    cells = ls[50].split("\t")
    cells[1] = "nan"
    ls[50] = "\t".join(cells)
    p.write_text("\n".join(ls))
    _expect(p, "not a finite number in channel 'a CH=2'", line=51)
    cells[1] = ""
    ls[50] = "\t".join(cells)
    p.write_text("\n".join(ls))
    _expect(p, "empty value", line=51)


def test_rate_contradicts_manifest(tmp_path):
    p = _valid(tmp_path)
    _expect(p, "sampling rate 1200 Hz contradicts the manifest's 2400 Hz", expected_fs=2400)


def test_channel_count_contradicts_header(tmp_path):
    p = _valid(tmp_path)
    ls = _lines(p)
    ls[4] = "CHANNELS: 4"
    p.write_text("\n".join(ls))
    _expect(p, "CHANNELS: 4", line=9)


def test_irregular_step_refused_but_dropped_sample_kept(tmp_path):
    p = _valid(tmp_path)
    ls = _lines(p)
    del ls[45]
    p.write_text("\n".join(ls))
    cf = read_catman(p)
    assert len(cf.gaps) == 1 and cf.gaps[0][0] == 46
    cells = ls[48].split("\t")
    cells[0] = str(float(cells[0]) + 0.0004)
    ls[48] = "\t".join(cells)
    p.write_text("\n".join(ls))
    _expect(p, "irregular sampling", line=49)


def test_extra_header_lines_and_no_signature(tmp_path):
    text = "Time\tacc\n s\tg\nsome comment\textra\n\n0\t1.5\n0.5\t2.5\n1.0\t3.5\n"
    p = tmp_path / "x.txt"
    p.write_text(text)
    cf = read_catman(p)
    assert cf.n_samples == 3 and cf.fs == pytest.approx(2.0)
    assert cf.column("acc").tolist() == [1.5, 2.5, 3.5]


def test_a_sensor_exported_twice_is_ambiguous_not_guessed(tmp_path):
    # Two columns "ICP F1R z CH=2" and "ICP F1R z CH=3": the full names differ, the
    # manifest's short name fits both, and taking the first would be a silent guess.
    p = write_catman(tmp_path / "d.txt", {"ICP F1R z": np.zeros(10), "ICP F1L z": np.ones(10)}, 1200.0)
    ls = _lines(p)
    ls[8] = ls[8].replace("ICP F1L z CH=3", "ICP F1R z CH=3")
    p.write_text("\n".join(ls))
    cf = read_catman(p)
    assert cf.column("ICP F1R z CH=3")[0] == 1.0  # the full name still picks one
    with pytest.raises(InputError, match=r"channel 'ICP F1R z' fits 2 columns \('ICP F1R z CH=2', 'ICP F1R z CH=3'\); "
                                         r"name it in full") as e:
        cf.index("ICP F1R z")
    assert e.value.line == 9 and str(p) in str(e.value)
    with pytest.raises(KeyError):
        cf.index("ICP F1L z")


@pytest.mark.parametrize("date, time, expected", [
    ("30.05.2022", "08:06", datetime(2022, 5, 30, 8, 6)),
    ("30.05.22", "08:06:30", datetime(2022, 5, 30, 8, 6, 30)),
    ("31.02.2022", "08:06", None),  # no such day: no date, not a refusal
])
def test_the_header_start_is_read_when_it_is_a_real_date(tmp_path, date, time, expected):
    p = write_catman(tmp_path / "h.txt", {"a": np.zeros(5)}, 2.0, header_extra={"date": date, "time": time})
    assert read_catman(p).recorded == expected


def test_a_record_mostly_lost_to_gaps_is_refused(tmp_path):
    p = _valid(tmp_path)  # 50 rows at 1200 Hz from line 39; one dropped row stays a kept gap (above)
    ls = _lines(p)
    del ls[38 + 5: 38 + 45]  # rows 5..44 gone: 40 missing, 10 present
    p.write_text("\n".join(ls))
    _expect(p, r"40 samples missing in gaps against 10 present: most of the record is missing "
               r"\(first gap: 0.00333333 s -> 0.0375 s\)", line=44)
