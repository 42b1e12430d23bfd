"""The three feature criteria of thesis Section 4.3, as plain array functions.

1. Average absolute percentage difference against the baseline, Avg|Δ%|.
2. Correlation with the fault: Eq. 35 normalised cross-correlation for simulated sweeps;
   sign agreement of the feature change with the stiffness change for experimental
   comparisons (Section 4.3.3 2a, Appendix O Figure 115).
3. Sensitivity s = Δf / |Δk| (Eq. 36), feature units per % fault.

Stated rules (never a silent ``inf``)
-------------------------------------
Every function returns values together with a reason flag (the constants below;
``""`` means OK):

* baseline NaN/±inf → value NaN, flag ``nan_baseline``;
* ``|baseline| <= atol`` (default :data:`BASELINE_ATOL`) → Δ% NaN, flag ``zero_baseline``
  (a percentage of zero is undefined; the absolute change Δf is still usable, so Eq. 36
  sensitivity is still computed);
* a NaN/±inf feature value → NaN, flag ``nan_value``;
* ``Δk == 0`` in Eq. 36 → NaN, flag ``zero_fault``;
* Eq. 35 with fewer than 3 finite pairs → NaN ``too_few_points``; with a series of zero
  variance → NaN ``constant_series``;
* a sign-agreement change of exactly zero counts 0 (neither agreeing nor opposing),
  flag ``no_change``.

Averages (Avg|Δ%|, mean sensitivity, correlation percentage) are taken over the finite
entries only and return the number of entries used; no finite entry → NaN with the
flag of the most frequent reason.

Percent difference uses ``|baseline|`` in the denominator so that the sign of Δ% is the
sign of Δf whatever the sign of the baseline (orbit angles can be negative).
"""

from __future__ import annotations

from collections import Counter
from typing import NamedTuple

import numpy as np

OK = ""
NAN_BASELINE = "nan_baseline"
ZERO_BASELINE = "zero_baseline"
NAN_VALUE = "nan_value"
ZERO_FAULT = "zero_fault"
TOO_FEW_POINTS = "too_few_points"
CONSTANT_SERIES = "constant_series"
NO_CHANGE = "no_change"
TOO_FEW_REPETITIONS = "too_few_repetitions"
PEAK_MISALIGNED = "peak_misaligned"
EMPTY_BIN = "empty_bin"
NO_BASELINE = "no_baseline"

#: Default absolute tolerance below which a baseline counts as zero (feature units).
BASELINE_ATOL = 1e-12


class MetricResult(NamedTuple):
    """A scalar metric with the number of entries it used and a reason flag."""

    value: float
    n: int
    flag: str


def _as_float(a) -> np.ndarray:
    return np.asarray(a, dtype=float)


def _dominant(flags) -> str:
    bad = [f for f in np.ravel(flags) if f]
    return Counter(bad).most_common(1)[0][0] if bad else OK


def percent_difference(values, baseline, *, atol: float = BASELINE_ATOL):
    """Percentage difference of feature values against a baseline.

    Parameters
    ----------
    values : array_like
        Feature values (feature units).
    baseline : float or array_like
        Baseline value(s), broadcast against ``values`` (feature units).
    atol : float
        A baseline with ``|baseline| <= atol`` counts as zero (feature units).

    Returns
    -------
    pct : ndarray of float
        ``100 * (values - baseline) / |baseline|`` in %; NaN where a rule applies.
    flags : ndarray of str
        Reason per entry (module docstring); ``""`` where ``pct`` is valid.
    """
    v = _as_float(values)
    b = np.broadcast_to(_as_float(baseline), v.shape)
    flags = np.full(v.shape, OK, dtype=object)
    bad_b = ~np.isfinite(b)
    zero_b = np.isfinite(b) & (np.abs(b) <= atol)
    bad_v = ~np.isfinite(v)
    flags[bad_v] = NAN_VALUE
    flags[zero_b] = ZERO_BASELINE
    flags[bad_b] = NAN_BASELINE
    ok = ~(bad_b | zero_b | bad_v)
    pct = np.full(v.shape, np.nan)
    pct[ok] = 100.0 * (v[ok] - b[ok]) / np.abs(b[ok])
    return pct, flags


def avg_abs_pct_diff(values, baseline, *, atol: float = BASELINE_ATOL) -> MetricResult:
    """Average absolute percentage difference Avg|Δ%| (Section 4.3, criterion 1).

    Parameters
    ----------
    values : array_like
        Feature values at the fault points (feature units); the baseline point itself
        should not be included (it would add a 0 %).
    baseline : float or array_like
        Baseline value(s) (feature units).
    atol : float
        Zero-baseline tolerance (feature units).

    Returns
    -------
    MetricResult
        ``value`` = mean of ``|Δ%|`` over the valid entries, in %; ``n`` valid entries;
        ``flag`` = dominant reason when no entry is valid.
    """
    pct, flags = percent_difference(values, baseline, atol=atol)
    return mean_abs(pct, flags)


def mean_abs(values, flags=None) -> MetricResult:
    """Mean of ``|values|`` over finite entries, with the stated NaN rule."""
    v = _as_float(values).ravel()
    ok = np.isfinite(v)
    if not ok.any():
        flag = _dominant(flags) if flags is not None else NAN_VALUE
        return MetricResult(float("nan"), 0, flag or NAN_VALUE)
    return MetricResult(float(np.mean(np.abs(v[ok]))), int(ok.sum()), OK)


def normalised_xcorr(x, y) -> MetricResult:
    """Normalised cross-correlation γ_xy of thesis Eq. 35 (zero lag).

    ``γ = Σ(x-x̄)(y-ȳ) / sqrt(Σ(x-x̄)² Σ(y-ȳ)²)``, in [-1, 1] (dimensionless).

    Parameters
    ----------
    x : array_like
        Feature change at each sweep point, Δf or Δ% (any positive scaling gives the
        same γ).
    y : array_like
        Stiffness change at each sweep point (fraction or %).

    Returns
    -------
    MetricResult
        ``value`` = γ; NaN with ``too_few_points`` (fewer than 3 finite pairs) or
        ``constant_series`` (zero variance in x or y).
    """
    x = _as_float(x).ravel()
    y = _as_float(y).ravel()
    if x.shape != y.shape:
        raise ValueError(f"normalised_xcorr: x has {x.size} points, y has {y.size}")
    ok = np.isfinite(x) & np.isfinite(y)
    n = int(ok.sum())
    if n < 3:
        return MetricResult(float("nan"), n, TOO_FEW_POINTS)
    dx = x[ok] - x[ok].mean()
    dy = y[ok] - y[ok].mean()
    sxx, syy = float(dx @ dx), float(dy @ dy)
    scale_x = max(float(np.max(np.abs(x[ok]))), 1e-300)
    scale_y = max(float(np.max(np.abs(y[ok]))), 1e-300)
    # zero variance relative to the series' own magnitude (round-off safe)
    if sxx <= (1e-12 * scale_x) ** 2 * n or syy <= (1e-12 * scale_y) ** 2 * n:
        return MetricResult(float("nan"), n, CONSTANT_SERIES)
    g = float(dx @ dy) / np.sqrt(sxx * syy)
    return MetricResult(float(np.clip(g, -1.0, 1.0)), n, OK)


def sensitivity_ratio(delta_f, delta_k_pct):
    """Sensitivity s = Δf / |Δk| of thesis Eq. 36, per point.

    Parameters
    ----------
    delta_f : array_like
        Feature change from the baseline (feature units).
    delta_k_pct : array_like
        Stiffness change in **percent** (e.g. ``-25 … 25``), broadcast against
        ``delta_f``.

    Returns
    -------
    s : ndarray of float
        Signed sensitivity in feature units per % fault; NaN where a rule applies.
    flags : ndarray of str
        ``zero_fault`` where Δk = 0, ``nan_value`` where Δf or Δk is not finite.
    """
    f = _as_float(delta_f)
    k = np.broadcast_to(_as_float(delta_k_pct), f.shape)
    flags = np.full(f.shape, OK, dtype=object)
    bad = ~np.isfinite(f) | ~np.isfinite(k)
    zero = np.isfinite(k) & (k == 0)
    flags[bad] = NAN_VALUE
    flags[zero & ~bad] = ZERO_FAULT
    ok = ~(bad | zero)
    s = np.full(f.shape, np.nan)
    s[ok] = f[ok] / np.abs(k[ok])
    return s, flags


def mean_sensitivity(delta_f, delta_k_pct) -> tuple[MetricResult, MetricResult]:
    """Feature-level sensitivities from per-point changes.

    Returns
    -------
    abs_mean : MetricResult
        Mean of ``|Δf| / |Δk|`` (feature units per % fault) — the thesis's reported
        "Δfeat./% fault" (absolute values, Section 4.3.3 3a).
    signed_mean : MetricResult
        Mean of ``Δf / Δk`` (feature units per % fault): the signed slope; for a feature
        linear in Δk it equals the slope exactly.
    """
    s, flags = sensitivity_ratio(delta_f, delta_k_pct)
    k = np.broadcast_to(_as_float(delta_k_pct), s.shape)
    signed = s * np.sign(k)
    a = mean_abs(s, flags)
    ok = np.isfinite(signed)
    if not ok.any():
        sm = MetricResult(float("nan"), 0, a.flag)
    else:
        sm = MetricResult(float(np.mean(signed[ok])), int(ok.sum()), OK)
    return a, sm


def sign_agreement(delta_f, delta_k):
    """Sign agreement of feature changes with the stiffness change (Appendix O).

    Parameters
    ----------
    delta_f : array_like
        Change of each statistic (min, mean, median, max over the repetitions) of the
        feature between faulty and baseline configuration (feature units or %).
    delta_k : float or array_like
        Estimated stiffness change (sign is what matters), broadcast.

    Returns
    -------
    agree : ndarray of float
        +1 where signs agree (positive correlation), −1 where they oppose, 0 for an exact
        zero change (flag ``no_change``), NaN for a non-finite change (``nan_value``) or
        Δk = 0 (``zero_fault``).
    flags : ndarray of str
    """
    f = _as_float(delta_f)
    k = np.broadcast_to(_as_float(delta_k), f.shape)
    flags = np.full(f.shape, OK, dtype=object)
    out = np.sign(f) * np.sign(k)
    bad = ~np.isfinite(f) | ~np.isfinite(k)
    zero_k = np.isfinite(k) & (k == 0)
    no_change = np.isfinite(f) & (f == 0) & ~zero_k
    out = np.where(bad | zero_k, np.nan, out)
    flags[no_change] = NO_CHANGE
    flags[zero_k] = ZERO_FAULT
    flags[bad] = NAN_VALUE
    return out.astype(float), flags


def correlation_percentage(agree, flags=None) -> MetricResult:
    """Mean of sign-agreement values ×100, in % (−100 … 100); NaN entries skipped."""
    a = _as_float(agree).ravel()
    ok = np.isfinite(a)
    if not ok.any():
        flag = _dominant(flags) if flags is not None else NAN_VALUE
        return MetricResult(float("nan"), 0, flag or NAN_VALUE)
    return MetricResult(float(100.0 * a[ok].mean()), int(ok.sum()), OK)


def repetition_stats(values, stats=("min", "mean", "median", "max"), *, min_repetitions: int = 1):
    """Statistics of a feature over the repetitions of one configuration (Figure 115).

    Parameters
    ----------
    values : array_like
        The feature value of each repetition (feature units); NaN = missing repetition.
    stats : sequence of str
        Any of ``min, mean, median, max``.
    min_repetitions : int
        Fewer finite repetitions than this → all statistics NaN.

    Returns
    -------
    out : ndarray of float, one per statistic
    n : int
        Number of finite repetitions used.
    flag : str
        ``too_few_repetitions`` when ``n < min_repetitions`` (or ``n == 0``), else ``""``.
    """
    v = _as_float(values).ravel()
    v = v[np.isfinite(v)]
    n = int(v.size)
    if n == 0 or n < min_repetitions:
        return np.full(len(stats), np.nan), n, TOO_FEW_REPETITIONS
    fns = {"min": np.min, "mean": np.mean, "median": np.median, "max": np.max}
    try:
        return np.array([float(fns[s](v)) for s in stats]), n, OK
    except KeyError as e:
        raise ValueError(f"unknown statistic {e.args[0]!r}; expected min, mean, median, max") from None
