"""Steady-state orbits: FFT double integration, polar orbit metrics, ellipse fit.

Thesis 3.9.3 and 3.9.4 ("Stationary" stream): the steady phase is integrated twice in
the frequency domain with the inverse FFT band-limited to 12-20 Hz, turned into polar
coordinates (Eq. 33-34), and the orbit length, width and angle read from the radius
extrema.  The ellipse fit of Eq. 6-8 (Duda-Mróz et al.) is the alternative.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import fft as sfft
from scipy import optimize, signal


def prev_fast_len(n: int) -> int:
    """Largest 5-smooth length ``<= n`` (fast for :mod:`scipy.fft`; < 1 % shorter)."""
    n = int(n)
    best, p2 = 1, 1
    while p2 <= n:
        p3 = p2
        while p3 <= n:
            p5 = p3
            while p5 <= n:
                best = max(best, p5)
                p5 *= 5
            p3 *= 3
        p2 *= 2
    return best


def fft_integrate(
    a: np.ndarray, fs: float, *, band: tuple[float, float] = (12.0, 20.0), order: int = 2, axis: int = 0
) -> np.ndarray:
    """Integrate ``order`` times by dividing the spectrum by ``(iω)^order``, band-limited.

    Parameters
    ----------
    a : ndarray, shape (n, ...) for ``axis=0``
        Signal (e.g. acceleration, m/s²); float32 input is transformed in single
        precision.  It is cut to the largest fast FFT length
        ``<= n`` from the end, so the output may be a few samples shorter.
    fs : float
        Sampling rate, Hz.
    band : (float, float)
        Hz; bins outside are zeroed (the thesis's "zoom" of the inverse FFT).
    order : int
        2 gives displacement from acceleration.
    axis : int
        Time axis.

    Returns
    -------
    ndarray
        Integrated signal (m for acceleration input), length ``prev_fast_len(n)``.
    """
    a = np.asarray(a)
    if a.dtype not in (np.float32, np.float64):
        a = a.astype(float)
    n = prev_fast_len(a.shape[axis])
    a = a[(slice(None),) * (axis % a.ndim) + (slice(0, n),)]
    A = sfft.rfft(a, axis=axis)
    f = sfft.rfftfreq(n, 1.0 / fs)
    keep = (f >= band[0]) & (f <= band[1]) & (f > 0)
    gain = np.zeros(f.size, dtype=A.dtype)  # complex64 for float32 input: half the work
    gain[keep] = 1.0 / (2j * np.pi * f[keep]) ** order
    shape = [1] * a.ndim
    shape[axis] = f.size
    return sfft.irfft(A * gain.reshape(shape), n=n, axis=axis)


def polar(x: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Radius (Eq. 33) and angle (Eq. 34, four-quadrant, rad) of an orbit."""
    return np.hypot(x, z), np.arctan2(z, x)


def _axis_angle_deg(theta: np.ndarray) -> float:
    """Mean direction of a line (not a vector) through the origin, deg in (-90, 90]."""
    # Doubling the angle makes θ and θ+180° (the two ends of the major axis) agree.
    c = np.mean(np.exp(2j * theta))
    ang = 0.5 * np.degrees(np.angle(c))
    return float(90.0 if ang <= -90.0 else ang)


@dataclass(frozen=True)
class Orbit:
    """Orbit size and direction.

    Attributes
    ----------
    length : float
        Major axis, end to end (input units; mm in features).
    width : float
        Minor axis, end to end.
    angle : float
        Direction of the major axis from +x towards +z, degrees in (-90, 90]; for an
        orbit leaning forward-up this is the thesis's acute orbit angle.
    """

    length: float
    width: float
    angle: float


def _vertex(y: np.ndarray, i: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Parabolic refinement of sampled extrema: vertex value and offset (samples).

    A thin orbit's radius changes fast near its minor axis, so the sampled minimum
    overstates the width by up to ``(a θ_step / 2)²`` in r²; r² is locally quadratic in
    time, which the parabola through the three samples captures.
    """
    i = i[(i > 0) & (i < y.size - 1)]
    y0, y1, y2 = (y[i - 1].astype(float), y[i].astype(float), y[i + 1].astype(float))
    den = y0 - 2 * y1 + y2
    safe = np.where(np.abs(den) > 0, den, 1.0)
    d = np.where(np.abs(den) > 0, 0.5 * (y0 - y2) / safe, 0.0)
    d = np.clip(d, -0.5, 0.5)
    return y1 - 0.25 * (y0 - y2) * d, d


def orbit_metrics(x: np.ndarray, z: np.ndarray, fs: float, f_op: float, *, peak_distance: float = 0.3) -> Orbit:
    """Orbit length, width and angle from the polar radius (thesis 3.9.3).

    Each revolution has two radius maxima (the two ends of the major axis) and two minima.
    The length is the mean sum of successive maxima, the width the mean sum of successive
    minima, and the angle the mean direction at the maxima.

    Parameters
    ----------
    x, z : ndarray, shape (n,)
        Horizontal and vertical displacement (any unit), centred on 0.
    fs : float
        Sampling rate, Hz.
    f_op : float
        Operating frequency, Hz (sets the minimum spacing of the extrema).
    peak_distance : float
        Minimum spacing of extrema as a fraction of one revolution (half a revolution
        separates true maxima).

    Returns
    -------
    Orbit
        NaN fields when fewer than two maxima or minima are found.
    """
    x = np.asarray(x)
    z = np.asarray(z)
    # r² has the same extrema as r (Eq. 33) and skips a sqrt over the whole record;
    # θ (Eq. 34) is only needed at the maxima.
    r2 = x * x + z * z
    dist = max(1, int(peak_distance * fs / f_op)) if f_op > 0 else 1
    imax, _ = signal.find_peaks(r2, distance=dist)
    imin, _ = signal.find_peaks(-r2, distance=dist)
    imax = imax[(imax > 0) & (imax < r2.size - 1)]
    imin = imin[(imin > 0) & (imin < r2.size - 1)]
    if imax.size < 2 or imin.size < 2:
        return Orbit(np.nan, np.nan, np.nan)
    vmax, dmax = _vertex(r2, imax)
    vmin, _ = _vertex(r2, imin)
    rmax, rmin = np.sqrt(np.maximum(vmax, 0.0)), np.sqrt(np.maximum(vmin, 0.0))
    # θ at the refined position of each maximum.
    i1 = np.clip(imax + np.sign(dmax).astype(int), 0, r2.size - 1)
    w = np.abs(dmax)
    xm = (1 - w) * x[imax].astype(float) + w * x[i1].astype(float)
    zm = (1 - w) * z[imax].astype(float) + w * z[i1].astype(float)
    th = np.arctan2(zm, xm)
    return Orbit(
        length=float(np.mean(rmax[1:] + rmax[:-1])),
        width=float(np.mean(rmin[1:] + rmin[:-1])),
        angle=_axis_angle_deg(th),
    )


@dataclass(frozen=True)
class Ellipse:
    """Ellipse of Eq. 6-7: centre ``(xc, zc)``, semi-axes ``a >= b``, tilt ``theta`` (deg)."""

    xc: float
    zc: float
    a: float
    b: float
    theta: float

    @property
    def orbit(self) -> Orbit:
        """The same three features as :func:`orbit_metrics` (axes end to end)."""
        return Orbit(length=2.0 * self.a, width=2.0 * self.b, angle=self.theta)

    def points(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Eq. 6-7 at parameters ``t`` (rad)."""
        th = np.radians(self.theta)
        x = self.xc + self.a * np.cos(th) * np.cos(t) - self.b * np.sin(th) * np.sin(t)
        z = self.zc + self.a * np.sin(th) * np.cos(t) + self.b * np.cos(th) * np.sin(t)
        return x, z


def _algebraic_ellipse(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Direct least-squares conic (Halír & Flusser 1998), coefficients [A, B, C, D, E, F]."""
    D1 = np.column_stack([x * x, x * y, y * y])
    D2 = np.column_stack([x, y, np.ones_like(x)])
    S1, S2, S3 = D1.T @ D1, D1.T @ D2, D2.T @ D2
    T = -np.linalg.solve(S3, S2.T)
    M = S1 + S2 @ T
    M = np.array([M[2] / 2.0, -M[1], M[0] / 2.0])
    _, vec = np.linalg.eig(M)
    vec = np.real(vec)
    cond = 4 * vec[0] * vec[2] - vec[1] ** 2
    a1 = vec[:, np.argmax(cond)]
    return np.concatenate([a1, T @ a1])


def _conic_to_ellipse(c: np.ndarray) -> Ellipse:
    A, B, C, D, E, F = c
    den = B * B - 4 * A * C
    xc = (2 * C * D - B * E) / den
    yc = (2 * A * E - B * D) / den
    num = 2 * (A * E * E + C * D * D - B * D * E + den * F)
    root = np.sqrt((A - C) ** 2 + B * B)
    a = -np.sqrt(abs(num * (A + C + root))) / den
    b = -np.sqrt(abs(num * (A + C - root))) / den
    th = 0.5 * np.arctan2(-B, C - A)
    a, b = abs(a), abs(b)
    if b > a:
        a, b, th = b, a, th + np.pi / 2
    return Ellipse(float(xc), float(yc), float(a), float(b), _fold(np.degrees(th)))


def _fold(deg: float) -> float:
    d = (deg + 90.0) % 180.0 - 90.0
    return float(90.0 if d <= -90.0 else d)


def _distances(p: np.ndarray, x: np.ndarray, y: np.ndarray, iters: int = 8) -> np.ndarray:
    """Signed shortest distance d of Eq. 8 from each point to the ellipse ``p``."""
    xc, yc, a, b, th = p
    c, s = np.cos(th), np.sin(th)
    u = c * (x - xc) + s * (y - yc)
    v = -s * (x - xc) + c * (y - yc)
    t = np.arctan2(a * v, b * u)
    # Newton on the stationarity condition of |(u, v) - (a cos t, b sin t)|².
    for _ in range(iters):
        st, ct = np.sin(t), np.cos(t)
        g = (a * a - b * b) * st * ct - u * a * st + v * b * ct
        dg = (a * a - b * b) * (ct * ct - st * st) - u * a * ct - v * b * st
        t = t - g / np.where(np.abs(dg) > 1e-30, dg, 1e-30)
    d = np.hypot(u - a * np.cos(t), v - b * np.sin(t))
    outside = (u / a) ** 2 + (v / b) ** 2 > 1.0
    return np.where(outside, d, -d)


def fit_ellipse(x: np.ndarray, z: np.ndarray, *, geometric: bool = True, max_points: int = 2000) -> Ellipse:
    """Fit the ellipse of Eq. 6-7 to an orbit, minimising the distances d of Eq. 8.

    An algebraic fit (Halír & Flusser) starts a geometric least-squares refinement over
    the centre, semi-axes and tilt, with each point's closest ellipse point found by
    Newton's method.

    Parameters
    ----------
    x, z : ndarray, shape (n,)
        Horizontal and vertical displacement.
    geometric : bool
        Refine the algebraic fit (Eq. 8); ``False`` returns the algebraic fit.
    max_points : int
        Points used, evenly subsampled, to bound the cost.

    Returns
    -------
    Ellipse
    """
    x = np.asarray(x, float)
    z = np.asarray(z, float)
    step = max(1, x.size // max_points)
    xs, zs = x[::step], z[::step]
    scale = float(np.std(np.concatenate([xs, zs]))) or 1.0
    xn, zn = xs / scale, zs / scale  # conditioning: solve on unit-scale data
    e = _conic_to_ellipse(_algebraic_ellipse(xn, zn))
    if geometric:
        p0 = np.array([e.xc, e.zc, e.a, max(e.b, 1e-6 * e.a), np.radians(e.theta)])
        # Bounded work: the algebraic start is close, a few dozen steps converge.
        sol = optimize.least_squares(_distances, p0, args=(xn, zn), method="trf", x_scale="jac", max_nfev=300)
        xc, zc, a, b, th = sol.x
        a, b = abs(a), abs(b)
        if b > a:
            a, b, th = b, a, th + np.pi / 2
        e = Ellipse(float(xc), float(zc), float(a), float(b), _fold(np.degrees(th)))
    return Ellipse(e.xc * scale, e.zc * scale, e.a * scale, e.b * scale, e.theta)
