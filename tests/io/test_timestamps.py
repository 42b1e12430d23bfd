"""The one rule for reading a record's start: ISO 8601, offsets dropped to the wall clock."""

import datetime as dt

import pytest

from pipeline.io.timestamps import wall_clock


@pytest.mark.parametrize("text, expected", [
    ("2019-12-18T10:41:07", dt.datetime(2019, 12, 18, 10, 41, 7)),
    ("2019-12-18T10:41:07+02:00", dt.datetime(2019, 12, 18, 10, 41, 7)),    # not converted to UTC (08:41)
    ("2019-12-18T10:41:07Z", dt.datetime(2019, 12, 18, 10, 41, 7)),
    ("  2019-12-18 10:41  ", dt.datetime(2019, 12, 18, 10, 41)),
    ("2019-12-18", dt.datetime(2019, 12, 18)),
])
def test_an_iso_start_reads_as_the_wall_clock_showed_it(text, expected):
    got = wall_clock(text)
    assert got == expected and got.tzinfo is None


@pytest.mark.parametrize("value", [None, "", "18.12.2019 10:41", "2019-13-01T00:00", 20191218, True])
def test_anything_else_is_no_start(value):
    assert wall_clock(value) is None
