"""Fit a screen preset to measured static compressions and rigid-body-mode frequencies.

The thesis hard-coded the CG position and inertias and tuned damping by hand.  Here a
:class:`~pipeline.dynamics.params.ScreenParams` is fitted by weighted least squares
(``scipy.optimize.least_squares``, bounded ``trf``) to a :class:`CalibrationTarget`:

- static compressions per corner (Table 6), residual ``(model - measured) / static_tol``
  (mm over the tape measure's 2 mm);
- rigid-body-mode (RBM) frequencies (Table 8), residual
  ``(f_model - f_measured) / f_measured / freq_sigma`` (relative);
- optional damping ratios, residual relative over ``damping_sigma``.

Two stiffness sets per corner
-----------------------------
An elastomer's static compression is set by its *static secant* stiffness ``F/d``, its
RBM frequencies by its *dynamic tangent* stiffness; for the Resatecs they differ by a
factor of ~3 in the catalogue (90 vs 266 N/mm) and more in Table 8.  The model carries,
per corner, ``kz_static`` (for the gravity compression) and the dynamic ``kz, kx`` (for
the modes, what :func:`~pipeline.dynamics.matrices.linear_model` uses), tied by one
*dynamic-to-static ratio* per isolator set::

    kz_static_i = kz_base_i / dyn_ratio0 * kz_static * kz_static.<group>...
    kz_i        = dyn_ratio * kz_static_i
    kx_i        = kx_base_i * (kz_i / kz_base_i) * kx * kx.<group>...   (preset kx/kz kept)
    kx_static_i = kx_i / dyn_ratio

so the corner-to-corner pattern the compressions reveal carries into the dynamics.  Coil
springs are linear: their ratio is 1 and is not fitted (leave ``dyn_ratio`` out of
``free``).  Damping keeps the preset's ``c/k`` (the thesis's "0.5 % of k per s") and is
scaled by ``zeta`` when a damping target is fitted.

Parameters (names in ``free``)
------------------------------
``kz_static``            common factor on the static vertical stiffness;
``kz_static.<group>``    factor on a group of corners: a corner (``F1R``), an end (``F1``,
                         ``F2``) or a side (``L``, ``R``);
``dyn_ratio``            dynamic/static stiffness ratio (absolute, starts at ``dyn_ratio0``);
``kx``, ``kx.<group>``   factors on the horizontal stiffness (over the preset's kx/kz);
``cg_along``             CG shift along the deck towards F2, m (``a -= s``, ``b += s``);
``cg_up``                CG shift upwards, m (``c += h``);
``Jy``, ``Jx``           factors on the pitch and roll inertias;
``zeta``                 factor on all dampers.

Mode pairing (by shape)
-----------------------
Each measured mode names the model DOF it is paired with (``z`` bounce, ``roll``,
``pitch``, ``x``), from its measured shape: thesis Section 4.2 gives the measured RBMs
as vertical bounce, then rolling, then pitching (Resatecs: RBM 3 is a lateral/yaw mode).
The model mode paired with DOF ``d`` is the one with the largest kinetic-energy fraction
in ``d`` (``Mode.energy``), one model mode per target (greedy, largest fraction first);
this is ``Mode.dof`` whenever the labels are unambiguous.  A mode whose DOF the 4-DOF
model lacks (``dof=None``: yaw, lateral) is reported as *not representable* and never
fitted.

Identifiability
---------------
From the weighted Jacobian ``J`` at the solution: standard errors
``sqrt(diag(s^2 (J^T J)^-1))`` with ``s^2 = max(1, SSR / (n - p))`` (the tolerances are the
a-priori sigmas; a misfit larger than they allow inflates the covariance); a parameter no
fitted target depends on (zero column) is held at its start and flagged; while the
bound-scaled ``J`` (residual change in sigmas over each parameter's bound range) has a
singular value below ``0.1`` (or ``1e-6`` of the largest), the parameter dominating that
direction is flagged "not identifiable (trades off with ...)", held at its start and the
fit repeated; a standard error over a quarter of the bound range is flagged "poorly
determined"; a parameter on a bound is flagged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Mapping, Sequence

import numpy as np
from scipy.optimize import least_squares

from pipeline.dynamics.kinematics import corner_positions
from pipeline.dynamics.matrices import linear_model
from pipeline.dynamics.modal import Mode, modal_analysis
from pipeline.dynamics.params import ScreenParams
from pipeline.dynamics.rigid6 import COMPOSITE, DOFS6, energy_in, modal_analysis6
from pipeline.names import CORNERS

GROUPS: dict[str, tuple[str, ...]] = {
    **{c: (c,) for c in CORNERS},
    "F1": ("F1R", "F1L"), "F2": ("F2R", "F2L"),
    "L": ("F1L", "F2L"), "R": ("F1R", "F2R"),
}

#: Default bounds of every parameter (factors unless stated).
DEFAULT_BOUNDS: dict[str, tuple[float, float]] = {
    "kz_static": (0.2, 5.0),
    "dyn_ratio": (0.5, 12.0),
    "kx": (0.2, 5.0),
    "cg_along": (-0.3, 0.3),      # m
    "cg_up": (-0.2, 0.2),         # m
    "Jy": (0.7, 1.3),
    "Jx": (0.7, 1.3),
    "zeta": (0.05, 20.0),
    "ky": (0.05, 50.0),           # 6-DOF twin: factor on the start's lateral stiffness
    "Jz": (0.5, 1.5),             # 6-DOF twin: factor on the start's yaw inertia
}
GROUP_BOUNDS = (0.5, 2.0)         # kz_static.<group>, kx.<group>


def _param_kind(name: str) -> str:
    base, _, group = name.partition(".")
    if base in ("kz_static", "kx") and group:
        if group not in GROUPS:
            raise ValueError(f"calibration parameter {name!r}: unknown corner group {group!r}; "
                             f"expected one of {sorted(GROUPS)}")
        return "group"
    if name not in DEFAULT_BOUNDS:
        raise ValueError(f"unknown calibration parameter {name!r}; expected one of "
                         f"{sorted(DEFAULT_BOUNDS)} or kz_static.<group> / kx.<group>")
    return "plain"


# --- targets and bounds -------------------------------------------------------------

@dataclass(frozen=True)
class ModeTarget:
    """One measured rigid-body mode.

    Attributes
    ----------
    label : str
        The measurement's name (``"RBM 1"``).
    freq_hz : float
        Measured natural frequency, Hz.
    dof : str or None
        Model DOF it is paired with by shape (``x``, ``z``, ``pitch``, ``roll``; for the
        6-DOF twin also ``y``, ``yaw`` or ``lateral`` = either of them); ``None``: the
        model has no such mode: reported, never fitted.
    damping_ratio : float or None
        Measured damping ratio, where known.
    fit : bool
        Whether the fit uses it (``False``: only reported, e.g. out of the model's reach).
    note : str
        Why it is paired so, or left out.
    """

    label: str
    freq_hz: float
    dof: str | None
    damping_ratio: float | None = None
    fit: bool = True
    note: str = ""

    def __post_init__(self) -> None:
        known = (*DOFS6, *COMPOSITE)
        if self.dof is not None and self.dof not in known:
            raise ValueError(f"mode target {self.label!r}: dof must be one of {known} or None, got {self.dof!r}")
        if not (np.isfinite(self.freq_hz) and self.freq_hz > 0):
            raise ValueError(f"mode target {self.label!r}: freq_hz must be positive, got {self.freq_hz!r}")

    @property
    def representable(self) -> bool:
        return self.dof is not None


@dataclass(frozen=True)
class CalibrationTarget:
    """What a preset is fitted to.

    Attributes
    ----------
    name : str
        E.g. ``config2_cold``.
    static_compression : mapping corner -> m
        Measured static compression per corner (positive = compressed); may be empty.
    modes : sequence of ModeTarget
    static_tol : float
        Compression tolerance, m (tape measure: 2 mm); the static residual's unit.
    freq_sigma : float
        Relative frequency uncertainty: the frequency residual's unit.
    freq_tol : float
        Relative frequency goal (5 %), for the pass/fail column of the report.
    damping_sigma : float
        Relative damping-ratio uncertainty.
    """

    name: str
    static_compression: Mapping[str, float] = field(default_factory=dict)
    modes: tuple[ModeTarget, ...] = ()
    static_tol: float = 0.002
    freq_sigma: float = 0.01
    freq_tol: float = 0.05
    damping_sigma: float = 0.2

    def __post_init__(self) -> None:
        object.__setattr__(self, "modes", tuple(self.modes))
        unknown = set(self.static_compression) - set(CORNERS)
        if unknown:
            raise ValueError(f"target {self.name!r}: static compression for unknown corner(s) {sorted(unknown)}")
        for c, v in self.static_compression.items():
            if not np.isfinite(v):
                raise ValueError(f"target {self.name!r}: static compression at {c} is not finite")
        for attr in ("static_tol", "freq_sigma", "freq_tol", "damping_sigma"):
            if not getattr(self, attr) > 0:
                raise ValueError(f"target {self.name!r}: {attr} must be positive")
        dofs = [m.dof for m in self.modes if m.dof is not None]
        if len(dofs) != len(set(dofs)):
            raise ValueError(f"target {self.name!r}: two measured modes paired with the same model DOF: {dofs}")


@dataclass(frozen=True)
class CalibrationBounds:
    """Bounds per parameter name; names not given use :data:`DEFAULT_BOUNDS`."""

    bounds: Mapping[str, tuple[float, float]] = field(default_factory=dict)

    def get(self, name: str) -> tuple[float, float]:
        if name in self.bounds:
            lo, hi = (float(v) for v in self.bounds[name])
        else:
            kind = _param_kind(name)
            lo, hi = GROUP_BOUNDS if kind == "group" else DEFAULT_BOUNDS[name]
        if not lo < hi:
            raise ValueError(f"calibration bounds for {name!r} must have lower < upper, got {(lo, hi)}")
        return lo, hi


# --- the parametrised model ---------------------------------------------------------

def initial_values(free: Sequence[str], dyn_ratio0: float = 1.0) -> dict[str, float]:
    """Start values: factors 1, shifts 0, ``dyn_ratio`` at ``dyn_ratio0``."""
    out = {}
    for n in free:
        _param_kind(n)
        out[n] = 0.0 if n in ("cg_along", "cg_up") else (float(dyn_ratio0) if n == "dyn_ratio" else 1.0)
    return out


def _group_factors(values: Mapping[str, float], base: str) -> np.ndarray:
    f = np.full(4, float(values.get(base, 1.0)))
    for name, v in values.items():
        b, _, g = name.partition(".")
        if b == base and g:
            for corner in GROUPS[g]:
                f[CORNERS.index(corner)] *= v
    return f


@dataclass(frozen=True)
class Lateral:
    """What the 6-DOF twin adds to a 4-DOF parameter set: lateral stiffness and yaw inertia.

    Attributes
    ----------
    ky_over_kx : float or sequence of 4
        Lateral over horizontal (x) shear stiffness per corner at the start (1 for an
        axisymmetric coil spring or rubber buffer; large for a Resatec).
    Jz : float
        Yaw inertia at the start, kg m².
    """

    ky_over_kx: float | Sequence[float] = 1.0
    Jz: float = 1960.0


@dataclass(frozen=True)
class Twin:
    """A calibrated parameter set: the dynamic screen and the static stiffness per corner.

    With ``ky`` and ``Jz`` set it is the 6-DOF twin (lateral bounce and yaw added, the
    rig's model); without, the 4-DOF training model.
    """

    screen: ScreenParams          # dynamic: what the linear model, modal analysis, simulations use
    kz_static: np.ndarray         # N/m per corner
    kx_static: np.ndarray
    dyn_ratio: float
    cg_shift: tuple[float, float]  # (along towards F2, up), m, already applied to a, b, c
    ky: np.ndarray | None = None  # N/m per corner, dynamic (6-DOF twin only)
    Jz: float | None = None       # kg m²

    @property
    def six_dof(self) -> bool:
        return self.ky is not None

    @property
    def static_screen(self) -> ScreenParams:
        iso = replace(self.screen.isolators, kz=self.kz_static, kx=self.kx_static)
        return replace(self.screen, isolators=iso)

    def static_compression(self) -> dict[str, float]:
        """Gravity compression per corner with the static (secant) stiffness, m."""
        return linear_model(self.static_screen).static_deflection

    @property
    def cy(self) -> np.ndarray | None:
        """Lateral damping per corner, N s/m: the shear's c/k kept (6-DOF twin only)."""
        iso = self.screen.isolators
        return None if self.ky is None else iso.cx * self.ky / iso.kx

    def modes(self) -> list[Mode]:
        if not self.six_dof:
            return modal_analysis(self.screen)
        p, iso = self.screen, self.screen.isolators
        return modal_analysis6(p.mass, p.Jy, p.Jx, self.Jz, corner_positions(p),
                               (iso.kx, self.ky, iso.kz), (iso.cx, self.cy, iso.cz))


def apply_parameters(base: ScreenParams, values: Mapping[str, float], dyn_ratio0: float = 1.0,
                     lateral: Lateral | None = None) -> Twin:
    """The twin for parameter ``values`` (module docstring); missing names keep the base.

    ``lateral`` makes it the 6-DOF twin: ``ky = ky_over_kx * kx_nominal * ky-factor`` (the
    nominal kx: before the ``kx`` factors) and ``Jz = Jz * Jz-factor``.
    """
    for n in values:
        _param_kind(n)
    iso = base.isolators
    ratio = float(values.get("dyn_ratio", dyn_ratio0))
    ks = iso.kz / dyn_ratio0 * _group_factors(values, "kz_static")
    kz = ratio * ks
    kx_nominal = iso.kx * (kz / iso.kz)
    kx = kx_nominal * _group_factors(values, "kx")
    zf = float(values.get("zeta", 1.0))
    new_iso = replace(iso, kz=kz, kx=kx, cz=iso.cz * (kz / iso.kz) * zf, cx=iso.cx * (kx / iso.kx) * zf)
    s, h = float(values.get("cg_along", 0.0)), float(values.get("cg_up", 0.0))
    screen = replace(base, a=base.a - s, b=base.b + s, c=base.c + h,
                     Jy=base.Jy * float(values.get("Jy", 1.0)), Jx=base.Jx * float(values.get("Jx", 1.0)),
                     isolators=new_iso)
    ky = Jz = None
    if lateral is not None:
        # On the nominal kx, so that freeing kx does not drag ky along.
        ky = np.broadcast_to(np.asarray(lateral.ky_over_kx, float), (4,)) * kx_nominal * float(values.get("ky", 1.0))
        Jz = float(lateral.Jz) * float(values.get("Jz", 1.0))
    elif "ky" in values or "Jz" in values:
        raise ValueError("calibration parameters ky and Jz belong to the 6-DOF twin: give `lateral`")
    # The rig's shear laws are linear with one stiffness, so the 6-DOF twin's static shear
    # is its dynamic kx; the 4-DOF presets keep the elastomer's static/dynamic split.
    kx_static = kx if lateral is not None else kx / ratio
    return Twin(screen=screen, kz_static=ks, kx_static=kx_static, dyn_ratio=ratio, cg_shift=(s, h), ky=ky, Jz=Jz)


def pair_modes(modes: Sequence[Mode], dofs: Sequence[str]) -> dict[str, Mode]:
    """Model mode paired with each DOF: largest energy fraction in it, one mode per DOF."""
    pairs: dict[str, Mode] = {}
    taken: set[int] = set()
    cand = sorted(((energy_in(m, d), i, d) for d in set(dofs) for i, m in enumerate(modes)), reverse=True)
    for e, i, d in cand:
        if d in pairs or i in taken:
            continue
        pairs[d] = modes[i]
        taken.add(i)
    return pairs


# --- residuals and result -----------------------------------------------------------

@dataclass(frozen=True)
class TargetResidual:
    """The residual of one target after the fit.

    ``kind``: ``static`` (``gap`` in mm), ``freq`` (``gap`` in %), ``damping`` (``gap`` in %).
    ``weighted``: gap over its sigma; ``within``: inside the goal tolerance (None: no model value).
    """

    kind: str
    label: str            # corner for static, mode label for freq/damping
    measured: float
    model: float | None
    gap: float | None
    weighted: float | None
    fitted: bool
    within: bool | None
    paired_dof: str | None = None
    note: str = ""

    def as_dict(self) -> dict:
        return {k: getattr(self, k) for k in ("kind", "label", "measured", "model", "gap", "weighted",
                                              "fitted", "within", "paired_dof", "note")}


def evaluate(twin: Twin, target: CalibrationTarget) -> list[TargetResidual]:
    """Every target's residual for a twin (fitted or not)."""
    out: list[TargetResidual] = []
    if target.static_compression:
        d = twin.static_compression()
        tol_mm = target.static_tol * 1e3
        for c in CORNERS:
            if c not in target.static_compression:
                continue
            meas, mod = 1e3 * target.static_compression[c], 1e3 * d[c]
            gap = mod - meas
            # Table 6 is read to 1 mm: the goal is judged on the gap rounded to 0.1 mm.
            out.append(TargetResidual("static", c, meas, mod, gap, gap / tol_mm, True, round(abs(gap), 1) <= tol_mm))
    dofs = [m.dof for m in target.modes if m.dof is not None]
    pairs = pair_modes(twin.modes(), dofs) if dofs else {}
    for mt in target.modes:
        if mt.dof is None:
            out.append(TargetResidual("freq", mt.label, mt.freq_hz, None, None, None, False, None, None,
                                      mt.note or "not representable in the 4-DOF model"))
            continue
        m = pairs[mt.dof]
        rel = (m.freq_hz - mt.freq_hz) / mt.freq_hz
        out.append(TargetResidual("freq", mt.label, mt.freq_hz, m.freq_hz, 100 * rel, rel / target.freq_sigma,
                                  mt.fit, abs(rel) <= target.freq_tol + 1e-12, mt.dof, mt.note))
        if mt.damping_ratio is not None:
            reld = (m.damping_ratio - mt.damping_ratio) / mt.damping_ratio
            out.append(TargetResidual("damping", mt.label, mt.damping_ratio, m.damping_ratio, 100 * reld,
                                      reld / target.damping_sigma, mt.fit, None, mt.dof, mt.note))
    return out


def _weighted_vector(twin: Twin, target: CalibrationTarget) -> np.ndarray:
    return np.array([r.weighted for r in evaluate(twin, target) if r.fitted and r.weighted is not None])


@dataclass(frozen=True)
class ParameterEstimate:
    name: str
    value: float
    initial: float
    std_err: float
    lower: float
    upper: float
    flags: tuple[str, ...] = ()

    @property
    def identified(self) -> bool:
        return not self.flags

    def as_dict(self) -> dict:
        se = self.std_err if math.isfinite(self.std_err) else None
        return {"name": self.name, "value": self.value, "initial": self.initial, "std_err": se,
                "bounds": [self.lower, self.upper], "flags": list(self.flags)}


@dataclass(frozen=True)
class CalibrationResult:
    target: CalibrationTarget
    twin: Twin
    parameters: dict[str, ParameterEstimate]
    residuals: list[TargetResidual]
    singular_values: np.ndarray
    null_directions: list[dict[str, float]]
    cost: float
    success: bool
    message: str
    nfev: int

    @property
    def values(self) -> dict[str, float]:
        return {n: p.value for n, p in self.parameters.items()}

    @property
    def non_identifiable(self) -> dict[str, tuple[str, ...]]:
        """Parameters the data cannot pin, with the reasons."""
        return {n: p.flags for n, p in self.parameters.items() if p.flags}

    def residual(self, kind: str, label: str) -> TargetResidual:
        for r in self.residuals:
            if r.kind == kind and r.label == label:
                return r
        raise KeyError(f"no {kind} target {label!r} in {self.target.name!r}")

    @property
    def goal_met(self) -> bool:
        """Every fitted target within its goal tolerance."""
        return all(r.within for r in self.residuals if r.fitted and r.within is not None)

    def as_dict(self) -> dict:
        return {"target": self.target.name, "success": self.success, "message": self.message,
                "cost": self.cost, "nfev": self.nfev, "goal_met": self.goal_met,
                "parameters": {n: p.as_dict() for n, p in self.parameters.items()},
                "residuals": [r.as_dict() for r in self.residuals],
                "singular_values": [float(v) for v in self.singular_values],
                "null_directions": self.null_directions}


def calibrate(base: ScreenParams, target: CalibrationTarget, bounds: CalibrationBounds | None = None,
              free: Sequence[str] = ("kz_static", "cg_along", "Jy", "Jx"), *, dyn_ratio0: float = 1.0,
              start: Mapping[str, float] | None = None, null_tol: float = 1e-6,
              null_abs: float = 0.1, lateral: Lateral | None = None) -> CalibrationResult:
    """Least-squares fit of the ``free`` parameters of ``base`` to ``target``.

    Parameters
    ----------
    base : ScreenParams
        Nominal screen with the isolator preset (its ``kz, kx`` the dynamic values).
    target : CalibrationTarget
    bounds : CalibrationBounds, optional
    free : sequence of str
        Parameter names (module docstring).
    dyn_ratio0 : float
        Preset's dynamic/static stiffness ratio: ``kz_static = kz / dyn_ratio0`` at the start.
    start : mapping, optional
        Start values overriding :func:`initial_values`; entries for parameters not in
        ``free`` are held at the given value (a refit that moves only some parameters).
    lateral : Lateral, optional
        Fit the 6-DOF twin (free ``ky``, ``Jz`` allowed) instead of the 4-DOF model.
    null_tol, null_abs : float
        A direction of the bound-scaled weighted Jacobian (residual change, in sigmas, over
        each parameter's full bound range) with a singular value below ``null_tol`` times
        the largest or below ``null_abs`` counts as not identified.

    Returns
    -------
    CalibrationResult
        Fitted values with standard errors and flags, every target's residual.
    """
    bounds = bounds or CalibrationBounds()
    free = list(dict.fromkeys(free))
    if not free:
        raise ValueError("calibrate: no free parameters")
    x0d = initial_values(free, dyn_ratio0)
    x0d.update({k: float(v) for k, v in (start or {}).items() if k in x0d})
    held = {k: float(v) for k, v in (start or {}).items() if k not in x0d}
    lo = np.array([bounds.get(n)[0] for n in free])
    hi = np.array([bounds.get(n)[1] for n in free])
    x0 = np.clip(np.array([x0d[n] for n in free]), lo, hi)
    if not any(m.fit and m.representable for m in target.modes) and not target.static_compression:
        raise ValueError(f"target {target.name!r}: nothing to fit (no static compressions, no fitted modes)")

    def fun(x, names):
        vals = {**held, **dict(zip(free, x0))}
        vals.update(zip(names, x))
        return _weighted_vector(apply_parameters(base, vals, dyn_ratio0, lateral), target)

    def jac_fd(x, names):
        f0 = fun(x, names)
        J = np.zeros((f0.size, len(x)))
        for j in range(len(x)):
            h = 1e-6 * max(1.0, abs(x[j]))
            xp = x.copy()
            xp[j] = x[j] + h if x[j] + h <= hi_of(names)[j] else x[j] - h
            J[:, j] = (fun(xp, names) - f0) / (xp[j] - x[j])
        return J

    def hi_of(names):
        return np.array([hi[free.index(n)] for n in names])

    # Parameters no fitted target depends on are left at their start.
    J0 = jac_fd(x0, free)
    dead = [n for j, n in enumerate(free) if not np.any(np.abs(J0[:, j]) > 1e-9)]
    live = [n for n in free if n not in dead]
    flags: dict[str, list[str]] = {n: ["no fitted target depends on it: held at its start"] for n in dead}
    width = hi - lo
    null_dirs: list[dict[str, float]] = []
    xl = np.array([x0[free.index(n)] for n in live])
    success, message, nfev = True, "nothing to fit", 0
    sv = np.zeros(0)
    J = np.zeros((0, 0))
    # Fit; while the bound-scaled Jacobian has a (near-)null direction, hold the parameter
    # that dominates it at its start value, flag it, and fit again.
    while live:
        idx = [free.index(n) for n in live]
        xs = np.clip(np.array([x0[i] for i in idx]), lo[idx], hi[idx])
        res = least_squares(fun, xs, args=(live,), bounds=(lo[idx], hi[idx]), method="trf", x_scale="jac",
                            xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=2000)
        xl, success, message = res.x, bool(res.success), str(res.message)
        nfev += int(res.nfev)
        J = jac_fd(xl, live)
        Js = J * width[idx]                      # residual change (sigmas) over each full bound range
        _, sv, Vt = np.linalg.svd(Js, full_matrices=True)
        sv_full = np.concatenate([sv, np.zeros(max(0, len(live) - sv.size))])
        k = len(live) - 1
        if sv_full[k] >= max(null_abs, null_tol * sv_full[0]):
            break
        v = Vt[k]
        mix = {live[j]: float(v[j]) for j in np.argsort(-np.abs(v)) if abs(v[j]) > 0.1}
        null_dirs.append(mix)
        worst = live[int(np.argmax(np.abs(v)))]
        others = [m for m in mix if m != worst]
        flags.setdefault(worst, []).append(
            "not identifiable" + (f" (trades off with {', '.join(others)})" if others else "")
            + f": the data move the residuals by {sv_full[k]:.2g} sigma over its bound range; held at its start")
        live = [n for n in live if n != worst]
        xl = np.array([x0[free.index(n)] for n in live])
    values = dict(zip(free, x0))
    values.update(zip(live, xl))
    twin = apply_parameters(base, {**held, **values}, dyn_ratio0, lateral)
    resid = evaluate(twin, target)
    rv = _weighted_vector(twin, target)
    ssr = float(rv @ rv)
    n, p = rv.size, len(live)
    s2 = max(1.0, ssr / (n - p)) if n > p else 1.0
    se = {n_: math.inf for n_ in free}
    if live:
        try:
            cov = s2 * np.linalg.inv(J.T @ J)
            for j, n_ in enumerate(live):
                se[n_] = float(math.sqrt(max(cov[j, j], 0.0)))
        except np.linalg.LinAlgError:
            pass
    params: dict[str, ParameterEstimate] = {}
    for j, n_ in enumerate(free):
        v = float(values[n_])
        fl = list(flags.get(n_, []))
        wj = hi[j] - lo[j]
        if n_ in live and (v - lo[j] <= 1e-6 * wj or hi[j] - v <= 1e-6 * wj):
            fl.append(f"at its {'lower' if v - lo[j] <= 1e-6 * wj else 'upper'} bound: "
                      "the data push beyond the stated range")
        if n_ in live and math.isfinite(se[n_]) and se[n_] > 0.25 * wj:
            fl.append(f"poorly determined: std err {se[n_]:.3g} is over a quarter of the bound range")
        params[n_] = ParameterEstimate(n_, v, float(x0[j]), se[n_], float(lo[j]), float(hi[j]), tuple(fl))
    return CalibrationResult(target=target, twin=twin, parameters=params, residuals=resid,
                             singular_values=np.asarray(sv), null_directions=null_dirs, cost=0.5 * ssr,
                             success=success, message=message, nfev=nfev)


# --- reach checks and diagnostics ----------------------------------------------------

def roll_bounce_ratio_limit(base: ScreenParams, bounds: CalibrationBounds | None = None,
                            dyn_ratio0: float = 1.0) -> float:
    """Largest ``f_roll / f_bounce`` the 4-DOF model reaches with ``Jx`` at its lower bound.

    In the 4-DOF model the roll mode is restrained by the vertical stiffness alone
    (``k_roll = sum kz (w/2)^2``; there is no lateral DOF), so the ratio is about
    ``sqrt(m (w/2)^2 / Jx)`` whatever the stiffness.  A measured roll above this
    (times ``1 + freq_tol``) is out of the model's reach: fitting it would only drag the
    stiffness away from the bounce target.
    """
    bounds = bounds or CalibrationBounds()
    tw = apply_parameters(base, {"Jx": bounds.get("Jx")[0]}, dyn_ratio0)
    pairs = pair_modes(tw.modes(), ["z", "roll"])
    return pairs["roll"].freq_hz / pairs["z"].freq_hz


def lateral_roll_frequencies(p: ScreenParams, ky: np.ndarray | float | None = None) -> tuple[float, float]:
    """Diagnostic: the two (y, roll) modes if the model had a lateral DOF, Hz.

    Corners at lateral ``+-w/2`` and height ``-c`` under the CG; lateral stiffness ``ky``
    per corner (default: the corner's ``kx``).  The measured "roll" RBM of a screen on
    shear-stiff isolators is the upper, roll-dominated one of these two.
    """
    ky = np.broadcast_to(p.isolators.kx if ky is None else np.asarray(ky, float), (4,))
    kz = p.isolators.kz
    c, half = p.c, p.w / 2
    K = np.array([[ky.sum(), ky.sum() * c], [ky.sum() * c, ky.sum() * c * c + kz.sum() * half ** 2]])
    M = np.diag([p.mass, p.Jx])
    ev = np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)
    f = np.sqrt(ev) / (2 * np.pi)
    return float(f[0]), float(f[1])


def predict_with_changes(twin: Twin, changes: Mapping[str, Mapping[str, float]]) -> Twin:
    """The twin with per-corner isolator changes (factors on ``kz``, ``kx``; static alike).

    ``changes``: ``{corner or "all": {"kz": f, "kx": f, "kind": str}}``, e.g. an old Resatec
    (+10 %) or a Ø19 spring at F2R (``kz: 115/140, kx: 80/90``).
    """
    fz, fx = np.ones(4), np.ones(4)
    kinds = list(twin.screen.isolators.kind)
    for key, ch in changes.items():
        corners = CORNERS if key == "all" else GROUPS.get(key)
        if corners is None:
            raise ValueError(f"isolator change for unknown corner {key!r}")
        for c in corners:
            i = CORNERS.index(c)
            fz[i] *= float(ch.get("kz", 1.0))
            fx[i] *= float(ch.get("kx", ch.get("kz", 1.0)))
            if "kind" in ch:
                kinds[i] = str(ch["kind"])
    iso = twin.screen.isolators
    new = replace(iso, kz=iso.kz * fz, kx=iso.kx * fx, cz=iso.cz * fz, cx=iso.cx * fx, kind=tuple(kinds))
    return replace(twin, screen=replace(twin.screen, isolators=new),
                   kz_static=twin.kz_static * fz, kx_static=twin.kx_static * fx,
                   ky=None if twin.ky is None else twin.ky * fx)
