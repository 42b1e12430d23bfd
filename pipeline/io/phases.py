"""Cut a start-run-stop record into its phases from the speed channel (thesis 3.9.4)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.names import MIN_PSD_RPM


@dataclass(frozen=True)
class PhaseSpans:
    """Sample index spans ``[i0, i1)`` of each phase; ``None`` when a phase is absent."""

    start: tuple[int, int] | None
    steady: tuple[int, int] | None
    stop: tuple[int, int] | None
    rpm_op: float

    def as_dict(self) -> dict[str, tuple[int, int] | None]:
        return {"start": self.start, "steady": self.steady, "stop": self.stop}


def segment_phases(rpm: np.ndarray, *, min_rpm: float = MIN_PSD_RPM, steady_tol: float = 0.03) -> PhaseSpans:
    """Split a record into start, steady and stop from its speed.

    Parameters
    ----------
    rpm : ndarray, shape (n,)
        Motor speed in rpm, one value per sample.
    min_rpm : float
        Spans below this speed are left out of every phase (the weights 'see-saw' there).
    steady_tol : float
        Relative band around the operating speed counted as steady.

    Returns
    -------
    PhaseSpans
        ``start`` runs from the first sample at ``min_rpm`` up to the first sample within
        ``steady_tol`` of the operating speed, ``steady`` from there to the last such
        sample, ``stop`` from there down to the last sample at ``min_rpm``.
    """
    rpm = np.asarray(rpm, dtype=float)
    if rpm.ndim != 1:
        raise ValueError(f"rpm must be 1-D, got shape {rpm.shape}")
    finite = np.where(np.isfinite(rpm), rpm, 0.0)
    above = np.flatnonzero(finite >= min_rpm)
    if above.size == 0:
        return PhaseSpans(None, None, None, float(np.nanmax(finite, initial=0.0)))
    rpm_op = float(np.percentile(finite[above], 90))
    near = np.flatnonzero(finite >= (1.0 - steady_tol) * rpm_op)
    first, last = int(above[0]), int(above[-1]) + 1
    s0, s1 = int(near[0]), int(near[-1]) + 1

    def span(i0: int, i1: int) -> tuple[int, int] | None:
        return (i0, i1) if i1 > i0 else None

    return PhaseSpans(span(first, s0), span(s0, s1), span(s1, last), rpm_op)
