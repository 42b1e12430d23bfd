"""The canonical measurement's reader: a round trip, and metadata it refuses with the file named."""

import json

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from pipeline.io.measurement import META_KEY, Measurement, read_measurement, write_measurement


def _written(tmp_path):
    m = Measurement(pd.DataFrame({"F1R_z": np.arange(8.0)}), fs=100.0, meta={"config": 2})
    m.flag("masked", "F1R_z", 0.01, 0.02)
    return write_measurement(m, tmp_path / "m.parquet")


def _with_meta(path, raw: bytes):
    table = pq.read_table(path)
    table = table.replace_schema_metadata({**table.schema.metadata, META_KEY: raw})
    pq.write_table(table, path)
    return path


def test_round_trip_keeps_data_rate_and_flags(tmp_path):
    m = read_measurement(_written(tmp_path))
    assert m.fs == 100.0 and m.meta["config"] == 2 and m.quality["masked"] == {"F1R_z": [[0.01, 0.02]]}
    np.testing.assert_array_equal(m.data["F1R_z"], np.arange(8.0))


@pytest.mark.parametrize("raw, message", [
    (b'{"fs": 100.0, "quality": null}', "metadata 'quality' must map 'saturated' and 'masked'"),
    (b'{"fs": 100.0, "quality": {"masked": []}}', "metadata 'quality' must map 'saturated' and 'masked'"),
    (b'[1, 2]', "screenwatch metadata must be a JSON object, got list"),
    (b'{"fs": 100.0,', "screenwatch metadata is not valid JSON"),
    (json.dumps({"config": 2}).encode(), "has no sampling rate 'fs'"),
    (b'{"fs": "1200 Hz"}', r"metadata 'fs' = '1200 Hz' is not a positive sampling rate in Hz \(a bare number\)"),
    (b'{"fs": -5}', "metadata 'fs' = -5 is not a positive"),
    (b'{"fs": 1' + b'0' * 400 + b'}', "metadata 'fs' = 10+ is not a positive sampling rate"),
    (b'{"fs": true}', "metadata 'fs' = True is not a positive"),
    (b'{"fs": 100.0, "format_version": true}', "'format_version' = True; this screenwatch reads version 1"),
    (b'{"fs": 100.0, "quality": {"masked": {"F1R_z": [[0, 1' + b'0' * 400 + b']]}}}', "'quality.masked.F1R_z' must be a list"),
    (b'{"fs": 100.0, "format_version": 99}', "'format_version' = 99; this screenwatch reads version 1"),
    (b'{"fs": 100.0, "quality": {"masked": {"F1R_z": [0.1, 0.2]}}}',
     r"'quality.masked.F1R_z' must be a list of \[t0, t1\] spans in s with t0 <= t1, got \[0.1, 0.2\]"),
    (b'{"fs": 100.0, "quality": {"saturated": {"F1R_z": [[0.3, 0.2]]}}}', "'quality.saturated.F1R_z' must be a list"),
    (b'{"fs": 100.0, "quality": {"saturated": {"F1R_z": [["0", "1"]]}}}', "'quality.saturated.F1R_z' must be a list"),
])
def test_bad_metadata_is_refused_naming_the_file(tmp_path, raw, message):
    path = _with_meta(_written(tmp_path), raw)
    with pytest.raises(ValueError, match=message) as err:
        read_measurement(path)
    assert str(path) in str(err.value)


def test_a_table_with_no_rows_or_a_text_channel_is_refused(tmp_path):
    empty = write_measurement(Measurement(pd.DataFrame({"F1R_z": np.zeros(0)}), fs=100.0), tmp_path / "e.parquet")
    with pytest.raises(ValueError, match=r"e.parquet: measurement holds no samples \(0 rows\)"):
        read_measurement(empty)
    path = _written(tmp_path)
    table = pq.read_table(path)
    pq.write_table(table.append_column("note", pa.array(["x"] * 8)), path)
    with pytest.raises(ValueError, match=r"m.parquet: channel column 'note' \(string\) is not numeric"):
        read_measurement(path)
