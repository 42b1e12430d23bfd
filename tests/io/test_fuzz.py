"""Readers may refuse any input, but only with InputError, and never hang."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pipeline.io.catman import read_catman, write_catman
from pipeline.io.errors import InputError
from pipeline.io.ifm import read_ifm, write_ifm
from pipeline.io.manifest import load_manifest

_rng = np.random.default_rng(0)
_CATMAN = None
_IFM = None


def _valid_files(tmp):
    global _CATMAN, _IFM
    if _CATMAN is None:
        c = write_catman(tmp / "c.txt", {"a": _rng.standard_normal(40), "b": _rng.standard_normal(40)}, 1200.0, {"a": "g", "b": "N"})
        _CATMAN = c.read_bytes()
        t = np.arange(2000) / 20000.0
        i = write_ifm(tmp / "i.csv", {"x": np.sin(60 * t)}, 20000.0, pulses={"p": np.arange(0.001, 0.1, 0.01)}, duration_s=0.0004)
        _IFM = i.read_bytes()
    return _CATMAN, _IFM


MANIFEST = b"""channel_maps:
  M: {a: {channel: F1R_z, unit: g}}
files:
  - {file: c.txt, format: catman, config: 1, condition: cold, repetition: 1, sensor_family: ICP, fs: 1200, channel_map: M}
"""

mutation = st.tuples(st.integers(0, 10**6), st.sampled_from(["cut", "flip", "insert", "delete", "dup_line"]), st.binary(min_size=1, max_size=8))


def _mutate(data: bytes, muts) -> bytes:
    b = bytearray(data)
    for pos, kind, junk in muts:
        if not b:
            break
        p = pos % len(b)
        if kind == "cut":
            b = b[:p]
        elif kind == "flip":
            b[p] = junk[0]
        elif kind == "insert":
            b[p:p] = junk
        elif kind == "delete":
            del b[p : p + len(junk)]
        else:
            lines = bytes(b).split(b"\n")
            k = p % len(lines)
            lines.insert(k, lines[k])
            b = bytearray(b"\n".join(lines))
    return bytes(b)


SETTINGS = settings(max_examples=60, deadline=3000, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


def _only_input_error(fn, path):
    try:
        fn(path)
    except InputError as e:
        assert str(e).startswith(str(path)) and "\n" not in str(e)


@SETTINGS
@given(data=st.binary(max_size=2000))
def test_random_bytes(tmp_path, data):
    for name, fn in (("r.txt", read_catman), ("r.csv", read_ifm), ("r.yaml", load_manifest), ("r2.csv", load_manifest)):
        p = tmp_path / name
        p.write_bytes(data)
        _only_input_error(fn, p)


@SETTINGS
@given(muts=st.lists(mutation, min_size=1, max_size=4))
def test_mutated_catman(tmp_path, muts):
    c, _ = _valid_files(tmp_path)
    p = tmp_path / "m.txt"
    p.write_bytes(_mutate(c, muts))
    _only_input_error(lambda q: read_catman(q, expected_fs=1200), p)


@SETTINGS
@given(muts=st.lists(mutation, min_size=1, max_size=4))
def test_mutated_ifm(tmp_path, muts):
    _, i = _valid_files(tmp_path)
    p = tmp_path / "m.csv"
    p.write_bytes(_mutate(i, muts))
    _only_input_error(lambda q: read_ifm(q, expected_fs=100000), p)


@SETTINGS
@given(muts=st.lists(mutation, min_size=1, max_size=3))
def test_mutated_manifest(tmp_path, muts):
    c, _ = _valid_files(tmp_path)
    (tmp_path / "c.txt").write_bytes(c)
    p = tmp_path / "man.yaml"
    p.write_bytes(_mutate(MANIFEST, muts))
    _only_input_error(load_manifest, p)


def test_valid_files_still_read(tmp_path):
    c, i = _valid_files(tmp_path)
    (tmp_path / "c.txt").write_bytes(c)
    (tmp_path / "i.csv").write_bytes(i)
    assert read_catman(tmp_path / "c.txt").n_samples == 40
    assert read_ifm(tmp_path / "i.csv").n_samples == 40      # int(0.0004 s x 99 974 Hz) + 1, as written
    (tmp_path / "man.yaml").write_bytes(MANIFEST)
    assert len(load_manifest(tmp_path / "man.yaml").entries) == 1
