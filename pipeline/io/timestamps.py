"""When a record started, as the readers and the scorer agree to read it."""

from __future__ import annotations

import datetime as _dt
from typing import Any


def wall_clock(value: Any) -> _dt.datetime | None:
    """An ISO 8601 start (``2019-12-18T10:41:07``) as local wall-clock time; None if there is none.

    An offset (``+02:00``, ``Z``) is dropped, not converted: catman writes local time without
    one, so an IFM start and a catman start compare only as the clocks on the wall read them.
    Anything that is not a string, or not ISO 8601, is None.
    """
    if not isinstance(value, str):
        return None
    try:
        return _dt.datetime.fromisoformat(value.strip()).replace(tzinfo=None)
    except ValueError:
        return None
