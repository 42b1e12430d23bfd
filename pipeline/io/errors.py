"""The one exception readers raise for bad input.

Every reader in :mod:`pipeline.io` turns whatever is wrong with a vendor file or a
manifest into an :class:`InputError` that names the file, the line (when one is to
blame) and the problem, so a batch can record the refusal and go on.
"""

from __future__ import annotations

import os
from pathlib import Path


class InputError(ValueError):
    """Bad input: a file that cannot be turned into a canonical measurement.

    Parameters
    ----------
    path : str or path-like
        The file at fault.
    problem : str
        What is wrong, in one line.
    line : int, optional
        1-based line number in ``path`` where the problem was seen.

    Examples
    --------
    >>> str(InputError("raw/a.txt", "time column goes backwards", line=42))
    'raw/a.txt:42: time column goes backwards'
    """

    def __init__(self, path: str | os.PathLike, problem: str, line: int | None = None) -> None:
        self.path = Path(path)
        self.problem = " ".join(str(problem).split())  # one line, whatever the caller passed
        self.line = None if line is None else int(line)
        super().__init__(str(self))

    def __str__(self) -> str:
        where = f"{self.path}:{self.line}" if self.line is not None else f"{self.path}"
        return f"{where}: {self.problem}"

    def __reduce__(self):  # picklable across process pools
        return (InputError, (str(self.path), self.problem, self.line))

    def as_dict(self) -> dict:
        """``{"path", "line", "problem"}`` for reports."""
        return {"path": str(self.path), "line": self.line, "problem": self.problem}


#: More gaps than this in one file is rows dropped throughout, not a dropout to mask.
MAX_GAPS = 1000


def refuse_lost_record(path: str | os.PathLike, n_gaps: int, missing: int, present: int, line: int,
                       first_gap: str, column: str) -> None:
    """The readers' shared rule for rows lost in gaps: a dropout of a few rows is kept (and
    masked downstream); rows missing throughout, or most of a record, are no record.

    Parameters
    ----------
    n_gaps, missing, present : int
        Gaps in the file, samples missing in them, and sample rows present.
    line : int
        1-based line of the first gap.
    first_gap : str
        The first gap in the file's own terms (``"sample 99 -> 200"``, ``"0.25 s -> 0.5 s"``).
    column : str
        The column the gaps are read from (``"sample"``, ``"time"``).

    Raises
    ------
    InputError
        Above :data:`MAX_GAPS` gaps, or with more samples missing than present.
    """
    if n_gaps > MAX_GAPS:
        raise InputError(path, f"{n_gaps} gaps in the {column} column: rows are missing throughout "
                         "(a DAQ overrun?), not in a dropout", line=line)
    if missing > present:
        raise InputError(path, f"{missing} samples missing in gaps against {present} present: most of the record "
                         f"is missing (first gap: {first_gap})", line=line)
