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
