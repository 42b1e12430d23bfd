"""Temperature proxies: hot elastomers soften, hot motors coast down longer."""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np


def alpha_from_frequency_drop(ratios_hot_over_cold: Sequence[float], delta_t: float) -> float:
    """Stiffness temperature coefficient (1/°C) reproducing measured RBM frequency drops.

    A rigid-body frequency scales with the square root of the isolator stiffness, so a
    hot/cold frequency ratio ``r`` over ``delta_t`` °C means ``k_hot / k_cold = r^2`` and
    ``alpha = (1 - mean(r^2)) / delta_t`` for ``k(T) = k_ref (1 - alpha (T - T_ref))``.
    """
    r = np.asarray(ratios_hot_over_cold, dtype=float)
    if delta_t <= 0:
        raise ValueError(f"delta_t must be positive, got {delta_t}")
    return float((1.0 - np.mean(r**2)) / delta_t)


def stiffness_factor(kind: str, temp_c: float, alpha_per_c: Mapping[str, float], reference_c: float) -> float:
    """``1 - alpha_kind (T - T_ref)``; isolator kinds without a coefficient do not change."""
    alpha = float(alpha_per_c.get(kind, 0.0))
    f = 1.0 - alpha * (temp_c - reference_c)
    if f <= 0.1:
        raise ValueError(f"{kind} isolator at {temp_c} °C would keep only {f:.0%} of its stiffness")
    return f
