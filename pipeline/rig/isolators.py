"""Nonlinear isolator force laws of the virtual rig (thesis 3.2.2, Figures 47-50, 63).

Every law gives the vertical force of one corner as a function of its compression ``d``
(m, positive = compressed, measured from the unloaded length) and compression rate, and
the horizontal (x) and lateral (y) shear forces.  All functions work on arrays of any
shape, so the twin evaluates the four corners of a whole batch of tests in one call.

- ``coil``: linear spring, compression-only: a corner that lifts above the unloaded
  length carries no vertical force and no vertical damping; its shear springs stay
  engaged (below).  ``d0`` is the
  seating of the closed-ground ends (Figure 50): no force over the first ``d0``.
- ``rubber``: progressive, ``k(d) = k0 (1 + (d / d_ref)^2)``, so
  ``F = k0 (d + d^3 / (3 d_ref^2))``; compression-only like the coil.
- ``resatec``: preloaded torsional mount.  The catalogue (Appendix B) gives ~90 N/mm
  *static* (secant, 60 mm) but 266 N/mm *dynamic*: here the force is
  ``k_t s softplus((d - d0) / s)``: almost no force until ``d0`` (the torsion arms
  taking up their preload), then a tangent stiffness ``k_t`` (the dynamic value) at the
  operating compression, and a secant ``F / d`` of about a third of it.  Old Resatecs
  (Section 3.2.2.1, Figure 48) have a larger ``d0`` and a larger ``k_t``: softer at
  small compressions, stiffer at the operating point.

Shear (x, y) stiffness is linear.  A coil or rubber corner keeps it while lifted: switched
off in flight and back on at landing, measured from the unloaded position after the screen
has drifted sideways, it put 0.5 k u^2 into the screen at every landing (the training
engine's defect, ``pipeline.dynamics.contact``; here it pumped the run-down's yaw).  The
Resatec's shear fades smoothly as its arms unload (``contact``); its lateral stiffness is
very high (Section 4.2: its yaw/lateral RBM sits at ~19 Hz).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any, Mapping

import numpy as np
import scipy.optimize

LAWS = ("coil", "rubber", "resatec", "linear")
_LAW_CODE = {name: i for i, name in enumerate(LAWS)}


@dataclass(frozen=True)
class IsolatorLaw:
    """Force law of all the isolators of one corner (parameters SI: N/m, N s/m, m).

    Attributes
    ----------
    law : {"coil", "rubber", "resatec", "linear"}
        ``linear``: ``F = kz d`` in tension too (the 4-DOF model's spring), for validation.
    kz : float
        Vertical stiffness: coil/linear: the constant; rubber: the *tangent at d_op*;
        resatec: the tangent once the preload is taken up (the asymptote; the tangent at
        the operating point is ``kz * sigmoid((d - d0) / s)``, see :func:`at_operating_point`).
    kx, ky : float
        Shear stiffness along x (feed direction) and y (lateral).
    cz, cx, cy : float
        Viscous damping.
    d_ref : float
        Rubber: progressivity length, m.
    d_op : float
        Rubber: compression at which ``kz`` is the tangent stiffness, m.
    d0, s : float
        Resatec: preload length and smoothing length, m; coil: seating length (``s`` unused).
    name : str
        Isolator preset name (e.g. ``resatec_old``), for headers and the manifest.
    """

    law: str
    kz: float
    kx: float
    ky: float
    cz: float
    cx: float
    cy: float
    d_ref: float = 0.03
    d_op: float = 0.013
    d0: float | None = None       # default: 40 mm for a Resatec, 0 (no seating) for a coil
    s: float = 0.005
    name: str = "custom"

    def __post_init__(self) -> None:
        if self.d0 is None:
            object.__setattr__(self, "d0", 0.040 if self.law == "resatec" else 0.0)
        if self.law not in LAWS:
            raise ValueError(f"isolator law {self.law!r} unknown; expected one of {LAWS}")
        for k in ("kz", "kx", "ky"):
            v = getattr(self, k)
            if not np.isfinite(v) or v < 0:
                raise ValueError(f"isolator {self.name!r}: {k} must be >= 0 N/m, got {v!r}")

    @property
    def k0(self) -> float:
        """Rubber: stiffness at zero compression, from the tangent ``kz`` at ``d_op``."""
        return self.kz / (1.0 + (self.d_op / self.d_ref) ** 2) if self.law == "rubber" else self.kz

    def scaled(self, stiffness: float = 1.0, damping: float = 1.0) -> "IsolatorLaw":
        """All stiffnesses times ``stiffness`` and dampings times ``damping`` (temperature, scatter)."""
        return replace(self, kz=self.kz * stiffness, kx=self.kx * stiffness, ky=self.ky * stiffness,
                       cz=self.cz * damping, cx=self.cx * damping, cy=self.cy * damping)

    def linearised(self, d: float) -> "IsolatorLaw":
        """The ``linear`` law with the tangent stiffness of this law at compression ``d``."""
        return replace(self, law="linear", kz=float(vertical_tangent(self, np.array(d))))

    def as_dict(self) -> dict[str, Any]:
        return {k: getattr(self, k) for k in ("name", "law", "kz", "kx", "ky", "cz", "cx", "cy", "d_ref", "d_op", "d0", "s")}


def _softplus(x: np.ndarray) -> np.ndarray:
    return np.logaddexp(0.0, x)


def _sigmoid(x: np.ndarray) -> np.ndarray:
    return 0.5 * (1.0 + np.tanh(0.5 * x))


def _resatec_force(kz: np.ndarray, s: np.ndarray, x: np.ndarray) -> np.ndarray:
    """A Resatec's vertical force, N, at ``x = (d - d0) / s``: ``kz s softplus(x)``."""
    return kz * s * _softplus(x)


def _resatec_grip(x: np.ndarray) -> np.ndarray:
    """Fraction of a Resatec's shear stiffness and vertical damping engaged at ``x = (d - d0) / s``:
    all of it while the arms are loaded, fading out ~4 smoothing lengths short of the preload."""
    return _sigmoid(x + 4.0)


def vertical_force(law: IsolatorLaw, d: np.ndarray) -> np.ndarray:
    """Static vertical force (N, pushing the screen up) at compression ``d`` (m)."""
    d = np.asarray(d, dtype=float)
    if law.law == "linear":
        return law.kz * d
    if law.law == "coil":
        return law.kz * np.maximum(d - law.d0, 0.0)
    if law.law == "rubber":
        dp = np.maximum(d, 0.0)
        return law.k0 * (dp + dp**3 / (3.0 * law.d_ref**2))
    return _resatec_force(law.kz, law.s, (d - law.d0) / law.s)


def vertical_tangent(law: IsolatorLaw, d: np.ndarray) -> np.ndarray:
    """dF/dd, N/m."""
    d = np.asarray(d, dtype=float)
    if law.law == "linear":
        return np.full_like(d, law.kz)
    if law.law == "coil":
        return np.where(d > law.d0, law.kz, 0.0)
    if law.law == "rubber":
        return np.where(d > 0, law.k0 * (1.0 + (d / law.d_ref) ** 2), 0.0)
    return law.kz * _sigmoid((d - law.d0) / law.s)


def contact(law: IsolatorLaw, d: np.ndarray) -> np.ndarray:
    """Fraction of the shear stiffness and damping active at compression ``d``: 1 but for a
    Resatec, whose shear fades as its arms unload."""
    d = np.asarray(d, dtype=float)
    if law.law != "resatec":
        return np.ones_like(d)
    return _resatec_grip((d - law.d0) / law.s)


def static_compression(law: IsolatorLaw, load: float, tol: float = 1e-10) -> float:
    """Compression (m) at which the law carries ``load`` (N), by bisection."""
    if load <= 0:
        return 0.0
    lo, hi = (-1.0 if law.law == "linear" else 0.0), 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if vertical_force(law, np.array(mid)) < load:
            lo = mid
        else:
            hi = mid
        if hi - lo < tol:
            break
    return 0.5 * (lo + hi)


@dataclass
class LawArrays:
    """Parameters of many corner laws stacked for the vectorised twin, each shape (B, 4)."""

    code: np.ndarray
    kz: np.ndarray
    k0: np.ndarray
    kx: np.ndarray
    ky: np.ndarray
    cz: np.ndarray
    cx: np.ndarray
    cy: np.ndarray
    beta: np.ndarray      # rubber 1 / (3 d_ref^2)
    d0: np.ndarray
    s: np.ndarray
    masks: dict[str, np.ndarray] = field(default_factory=dict)
    has: dict[str, bool] = field(default_factory=dict)

    @classmethod
    def stack(cls, laws: list[list[IsolatorLaw]]) -> "LawArrays":
        def arr(f):
            return np.array([[f(l) for l in row] for row in laws], dtype=float)

        code = np.array([[_LAW_CODE[l.law] for l in row] for row in laws])
        out = cls(code=code, kz=arr(lambda l: l.kz), k0=arr(lambda l: l.k0), kx=arr(lambda l: l.kx),
                  ky=arr(lambda l: l.ky), cz=arr(lambda l: l.cz), cx=arr(lambda l: l.cx), cy=arr(lambda l: l.cy),
                  beta=arr(lambda l: 1.0 / (3.0 * l.d_ref**2) if l.law == "rubber" else 0.0),
                  d0=arr(lambda l: l.d0 if l.law in ("resatec", "coil") else 0.0),
                  s=arr(lambda l: l.s if l.law == "resatec" else 1.0))
        out.masks = {name: code == i for name, i in _LAW_CODE.items()}
        out.has = {name: bool(v.any()) for name, v in out.masks.items()}
        return out

    def forces(self, d: np.ndarray, dd: np.ndarray, ux: np.ndarray, uy: np.ndarray,
               vx: np.ndarray, vy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Corner forces on the screen, each (B, 4): (Fx, Fy, Fz).

        ``d``/``dd``: compression and its rate; ``ux, uy`` / ``vx, vy``: shear
        displacement and velocity of the corner from the unloaded position.
        """
        has = self.has
        if not (has["resatec"] or has["linear"]):          # coil and rubber only: the fast path
            dp = np.maximum(d - self.d0, 0.0)               # d0: a coil's seating, 0 for rubber
            on = np.greater(dp, 0.0).astype(float)
            grip = 1.0
            fz = self.k0 * dp * (1.0 + self.beta * dp * dp)
        elif has["resatec"] and not (has["coil"] or has["rubber"] or has["linear"]):
            x = (d - self.d0) / self.s
            fz = _resatec_force(self.kz, self.s, x)
            on = _resatec_grip(x)
            grip = on
        else:
            m = self.masks
            dp = np.maximum(d - np.where(m["coil"], self.d0, 0.0), 0.0)
            fz = self.k0 * (dp + self.beta * dp * dp * dp)
            on = (dp > 0).astype(float)
            grip = np.ones_like(on)
            if has["resatec"]:
                x = (d - self.d0) / self.s
                fz = np.where(m["resatec"], _resatec_force(self.kz, self.s, x), fz)
                on = np.where(m["resatec"], _resatec_grip(x), on)
                grip = np.where(m["resatec"], on, 1.0)
            if has["linear"]:
                fz = np.where(m["linear"], self.kz * d, fz)
                on = np.where(m["linear"], 1.0, on)
        # the vertical damper acts only in contact; the shear grip is kept (see the module docstring)
        fz += on * self.cz * dd
        fx = -grip * (self.kx * ux + self.cx * vx)
        fy = -grip * (self.ky * uy + self.cy * vy)
        return fx, fy, fz


def at_operating_point(law: IsolatorLaw, load: float, compression: float) -> IsolatorLaw:
    """The law reshaped so that it carries ``load`` (N) at ``compression`` (m) with the
    tangent stiffness ``law.kz`` there: a calibration's static secant and dynamic tangent.

    - resatec: solves ``softplus(x) / sigmoid(x) = load / (kz s)`` for the operating point
      ``x = (d - d0) / s``, then the asymptotic stiffness is ``kz / sigmoid(x)`` and
      ``d0 = d - x s`` (``s`` is shrunk when the load is too small for that shape);
    - rubber: ``d_op = d`` and ``d_ref`` from the tangent/secant ratio
      ``r = (1 + u) / (1 + u / 3)``, ``u = (d / d_ref)^2`` (a ratio of 3 or more is clipped:
      the cubic law cannot reach it);
    - coil: the seating ``d0 = d - load / kz`` (>= 0) of the closed-ground ends.
    """
    if not (load > 0 and compression > 0):
        raise ValueError(f"isolator {law.name!r}: operating point needs a positive load and compression, "
                         f"got {load!r} N at {compression!r} m")
    if law.law == "resatec":
        s = min(law.s, 0.5 * load / law.kz)             # keeps load / (kz s) >= 2
        q = load / (law.kz * s)
        x = scipy.optimize.brentq(lambda v: _softplus(v) / _sigmoid(v) - q, -15.0, q + 15.0, xtol=1e-12)
        return replace(law, kz=float(law.kz / _sigmoid(x)), d0=float(compression - x * s), s=float(s))
    if law.law == "rubber":
        r = float(np.clip(law.kz * compression / load, 1.0 + 1e-9, 2.9))
        u = 3.0 * (r - 1.0) / (3.0 - r)
        return replace(law, d_op=float(compression), d_ref=float(compression / np.sqrt(u)),
                       kz=float(load / compression * r))
    if law.law == "coil":
        return replace(law, d0=float(max(compression - load / law.kz, 0.0)))
    return law


def law_from_cfg(name: str, spec: Mapping[str, Any], preset: Mapping[str, Any]) -> IsolatorLaw:
    """An :class:`IsolatorLaw` from a ``campaign.isolator_types`` entry and its ``conf/isolator`` preset.

    ``spec`` keys override the preset's ``kz, kx, cz, cx``; ``ky, cy`` default to ``kx, cx``;
    lengths are given in mm (``d_ref_mm``, ``d_op_mm``, ``d0_mm``, ``s_mm``).
    """
    n = float(preset.get("n_per_corner", 1) or 1)
    get = lambda k: float(spec.get(k, preset.get(k)))  # noqa: E731
    kz, kx = get("kz") * (n if "kz" not in spec else 1), get("kx") * (n if "kx" not in spec else 1)
    cz, cx = get("cz"), get("cx")
    return IsolatorLaw(
        law=str(spec.get("law", preset.get("kind", "linear"))), kz=kz, kx=kx,
        ky=float(spec.get("ky", kx)), cz=cz, cx=cx, cy=float(spec.get("cy", cx)),
        d_ref=float(spec.get("d_ref_mm", 30.0)) / 1000, d_op=float(spec.get("d_op_mm", 13.0)) / 1000,
        d0=None if "d0_mm" not in spec else float(spec["d0_mm"]) / 1000, s=float(spec.get("s_mm", 5.0)) / 1000,
        name=name)
