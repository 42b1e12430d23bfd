"""Screen parameters: rigid body, geometry and isolators, in SI units.

The geometry follows the thesis's Figure 23 / Table 21 definitions:

- ``a``: distance along the deck from the CG to the F2 (discharge) isolator line, m;
- ``b``: the same to F1 (feed), m;
- ``c``: perpendicular distance from the CG down to the line through the isolators, m;
- ``w``: lateral distance between left and right isolators, m;
- ``beta_deg``: screen (deck) angle, positive with the discharge end lower.

Model axes (see :mod:`pipeline.names`): x horizontal towards discharge, y lateral to the
left, z up.  Generalised coordinates ``q = (x, z, theta, phi)``: CG bounce in x and z,
pitch about +y and roll about +x, both right-handed.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Mapping

import numpy as np

from pipeline.names import CORNERS

DOFS: tuple[str, ...] = ("x", "z", "pitch", "roll")


def _per_corner(value, name: str) -> np.ndarray:
    arr = np.broadcast_to(np.asarray(value, dtype=float), (len(CORNERS),)).copy()
    return arr


@dataclass(frozen=True)
class Isolators:
    """Stiffness and damping of the four corners, each in the order of ``CORNERS``.

    Parameters
    ----------
    kz, kx : array_like, shape (4,) or scalar
        Vertical and horizontal stiffness per corner, N/m (all isolators of a corner together).
    cz, cx : array_like, shape (4,) or scalar
        Vertical and horizontal viscous damping per corner, N·s/m.
    kind : tuple of str, shape (4,)
        Isolator type per corner (``resatec``, ``coil`` or ``rubber``), for reporting and
        for the temperature proxies (coil springs do not soften when hot).
    ky, cy : array_like, shape (4,) or scalar, optional
        Lateral (y) shear stiffness and damping per corner, N/m and N·s/m; only the 6-DOF
        model uses them.  Default: ``kx`` and ``cx`` (an isotropic shear pad).
    dyn_ratio : array_like, shape (4,) or scalar, optional
        Dynamic over static (secant) vertical stiffness per corner, ``kz / kz_static``: how
        far below ``kz`` the gravity compression is carried.  The linear model ignores it;
        the softplus Resatec law (:mod:`pipeline.dynamics.contact`) needs it to place its
        operating point.  Default NaN: unknown.  Scaling the stiffness keeps it.
    """

    kz: np.ndarray
    kx: np.ndarray
    cz: np.ndarray
    cx: np.ndarray
    kind: tuple[str, ...] = ("unknown",) * 4
    name: str = "custom"
    ky: np.ndarray | None = None
    cy: np.ndarray | None = None
    dyn_ratio: np.ndarray | float = np.nan

    def __post_init__(self) -> None:
        for attr, default in (("ky", "kx"), ("cy", "cx")):
            if getattr(self, attr) is None:
                object.__setattr__(self, attr, getattr(self, default))
        for attr in ("kz", "kx", "cz", "cx", "ky", "cy", "dyn_ratio"):
            object.__setattr__(self, attr, _per_corner(getattr(self, attr), attr))
        if len(self.kind) != 4:
            object.__setattr__(self, "kind", tuple(self.kind) * 4 if len(self.kind) == 1 else self.kind)

    def validate(self) -> None:
        for attr in ("kz", "kx", "ky"):
            v = getattr(self, attr)
            if not np.all(np.isfinite(v)) or np.any(v <= 0):
                bad = [c for c, x in zip(CORNERS, v) if not (np.isfinite(x) and x > 0)]
                raise ValueError(f"isolator stiffness {attr} must be positive and finite; bad at {bad}: {v.tolist()}")
        for attr in ("cz", "cx", "cy"):
            v = getattr(self, attr)
            if not np.all(np.isfinite(v)) or np.any(v < 0):
                raise ValueError(f"isolator damping {attr} must be non-negative and finite, got {v.tolist()}")

    def scaled(self, kz: Mapping[str, float] | np.ndarray | float = 1.0,
               kx: Mapping[str, float] | np.ndarray | float | None = None,
               c: Mapping[str, float] | np.ndarray | float = 1.0) -> "Isolators":
        """A copy with stiffness (and damping) multiplied per corner.

        ``kz`` and ``kx`` are factors (1.0 = unchanged), scalars or per-corner; ``kx``
        defaults to ``kz`` and also scales the lateral shear ``ky``.  Damping is multiplied by ``c``.
        """
        def factors(v):
            if isinstance(v, Mapping):
                return np.array([float(v.get(cn, 1.0)) for cn in CORNERS])
            return _per_corner(v, "factor")

        fz = factors(kz)
        fx = fz if kx is None else factors(kx)
        fc = factors(c)
        return replace(self, kz=self.kz * fz, kx=self.kx * fx, ky=self.ky * fx,
                       cz=self.cz * fc, cx=self.cx * fc, cy=self.cy * fc)


@dataclass(frozen=True)
class ScreenParams:
    """Rigid-body screen with four isolated corners.

    Parameters
    ----------
    mass : float
        Screen mass, kg.
    Jy, Jx : float
        Mass moments of inertia about the CG for pitch (y) and roll (x), kg·m².
    a, b, c, w : float
        Geometry in m (module docstring).
    beta_deg : float
        Screen angle, degrees.
    isolators : Isolators
        Corner stiffness and damping.
    zeta : float
        Damping scale applied to every damper (the thesis's 'zeta').
    g : float
        Gravitational acceleration, m/s².
    cg_shift : (float, float)
        Shift of the CG along the deck (towards F2, m) and upwards (m) relative to the
        nominal geometry: material build-up moves the CG without moving the isolators.
    Jz : float, optional
        Yaw moment of inertia about the CG, kg·m²; only the 6-DOF model needs it.
    """

    mass: float
    Jy: float
    Jx: float
    a: float
    b: float
    c: float
    w: float
    isolators: Isolators
    beta_deg: float = 0.0
    zeta: float = 1.0
    g: float = 9.81
    cg_shift: tuple[float, float] = (0.0, 0.0)
    name: str = "custom"
    Jz: float | None = None

    def validate(self) -> "ScreenParams":
        """Refuse parameters that make no physical sense; return ``self``."""
        for attr in ("mass", "Jy", "Jx") + (("Jz",) if self.Jz is not None else ()):
            v = getattr(self, attr)
            if not np.isfinite(v) or v <= 0:
                raise ValueError(f"screen {self.name!r}: {attr} must be positive, got {v!r}")
        for attr in ("a", "b", "w"):
            v = getattr(self, attr)
            if not np.isfinite(v) or v <= 0:
                raise ValueError(f"screen {self.name!r}: geometry {attr} must be positive (m), got {v!r}")
        if not np.isfinite(self.c):
            raise ValueError(f"screen {self.name!r}: geometry c must be finite, got {self.c!r}")
        if not (-60.0 < self.beta_deg < 60.0):
            raise ValueError(f"screen {self.name!r}: screen angle beta_deg={self.beta_deg} outside (-60, 60) degrees")
        if not np.isfinite(self.zeta) or self.zeta < 0:
            raise ValueError(f"screen {self.name!r}: zeta must be non-negative, got {self.zeta!r}")
        self.isolators.validate()
        return self

    @property
    def mass_matrix(self) -> np.ndarray:
        """Diagonal mass matrix for ``q = (x, z, theta, phi)``, shape (4, 4)."""
        return np.diag([self.mass, self.mass, self.Jy, self.Jx])

    @property
    def mass_matrix6(self) -> np.ndarray:
        """Diagonal mass matrix for ``q = (x, y, z, theta, phi, psi)``, shape (6, 6)."""
        if self.Jz is None:
            raise ValueError(f"screen {self.name!r}: the 6-DOF model needs the yaw inertia Jz (kg·m²)")
        return np.diag([self.mass, self.mass, self.mass, self.Jy, self.Jx, self.Jz])

    def with_mass_change(self, fraction: float, cg_shift: tuple[float, float] = (0.0, 0.0)) -> "ScreenParams":
        """Material build-up or liner wear: mass and inertias scaled by ``1 + fraction``."""
        if fraction <= -1.0:
            raise ValueError(f"mass change {fraction:+.2%} would leave no mass (must be > -100 %)")
        f = 1.0 + fraction
        return replace(self, mass=self.mass * f, Jy=self.Jy * f, Jx=self.Jx * f,
                       Jz=None if self.Jz is None else self.Jz * f,
                       cg_shift=(self.cg_shift[0] + cg_shift[0], self.cg_shift[1] + cg_shift[1]))

    def with_isolators(self, isolators: Isolators) -> "ScreenParams":
        return replace(self, isolators=isolators)
