"""The canonical measurement's reader: a round trip, and metadata it refuses with the file named."""

import json

import numpy as np
import pandas as pd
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
])
def test_bad_metadata_is_refused_naming_the_file(tmp_path, raw, message):
    path = _with_meta(_written(tmp_path), raw)
    with pytest.raises(ValueError, match=message) as err:
        read_measurement(path)
    assert str(path) in str(err.value)
