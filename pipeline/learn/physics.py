"""Take the known nuisances out of a feature vector with rigid-body physics.

The simulated hold-out is harder than training on purpose: heavier build-up (+15 ... 25 %
mass against 0 ... 15 %) and hotter isolators (40 ... 55 °C against 10 ... 40 °C).  Both
shift every rigid-body frequency the way a uniformly softer isolator set does, so a
classifier that learnt the raw frequencies calls a heavy, hot, healthy screen ``all``.
Neither the trees nor the kernels extrapolate; the physics does:

- A rigid-body frequency goes as ``sqrt(k / m)``.  Hot elastomers keep the fraction
  ``tau(T) = 1 - alpha (T - T_ref)`` of their stiffness (the scenario temperature model,
  :mod:`pipeline.scenarios.temperature`), a build-up multiplies mass and inertias by
  ``1 + mu``.  So ``log f - 1/2 log tau + 1/2 log(1 + mu)`` depends on the isolators alone.
- Far above the rigid-body modes the steady orbit is mass-controlled: its size goes as
  ``weight_setting / (1 + mu)``.  That is what estimates ``mu`` at test time, from the four
  corners' steady orbits and the weight setting the test card records.  The orbit still
  carries a little stiffness ((f_n / f_run)^2 ~ 10 %) and CG, so the map from orbits to
  ``log(1 + mu)`` is a least-squares line per isolator type, fitted on the training runs'
  known mass change (:meth:`PhysicsNormaliser.fit`'s ``mass_change``) and inverted as a
  calibration curve so that it does not shrink a heavier screen towards the training mean.
- A peak's width goes on as ``log(width / f)``, free of scale.  In a run-down PSD the
  width is set by the sweep through the resonance and the frequency resolution as much as
  by the damping ratio; taking out ``zeta ~ sqrt(tau / (1 + mu))`` as well was tried and
  made the simulated hold-out worse (macro-F1 0.68 against 0.72), so it is not done.
- The corner shares (``share.*``) are ratios already; an orbit inclination is an axis
  (mod 180°), so it goes on as ``cos 2a, sin 2a`` (``phys.<name>_cos2`` / ``_sin2``).
- Absolute peak heights and band RMS are left out: they scale with the coast-down rate,
  which the motors' temperature moves outside the training range too.

Written by hand because no library normalises vibration features by a screen's
nuisance physics; the line fit is scikit-learn's.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd
from sklearn.linear_model import LinearRegression
from sklearn.utils.validation import check_is_fitted

from pipeline.features.dictionary import SHAPE_PREFIX
from pipeline.learn.frames import FrameTransformer
from pipeline.names import CORNERS, ISOLATOR_KINDS
from pipeline.scenarios.temperature import stiffness_factor

MASS_COLUMN = "phys.log_mass_ratio"
TEMP_COLUMN = "input.iso_temp_c"
WEIGHT_COLUMN = "input.weight_setting"
TYPE_COLUMNS = tuple(f"input.type_{k}" for k in ISOLATOR_KINDS)
ORBIT_COLUMNS = tuple(f"steady.{c}.orbit_{q}" for c in CORNERS for q in ("length", "width", "angle"))

#: Kept as they are: ratios, free of mass, temperature and weight scale.
_KEEP_PREFIXES = ("share.", "input.type_")


def _kept_as_is(column: str) -> bool:
    """Ratios pass unchanged: corner shares, the isolator type, FDD deflection shapes."""
    return column.startswith(_KEEP_PREFIXES) or column.rsplit(".", 1)[-1].startswith(SHAPE_PREFIX)


def _axial(angle_deg: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``cos 2a, sin 2a`` of an inclination: an orbit at +89° and one at -89° lie 2° apart,
    not 178°, and a line or a kernel must see them so."""
    a = np.deg2rad(angle_deg)
    return np.cos(2.0 * a), np.sin(2.0 * a)


def isolator_kind_rows(X: pd.DataFrame) -> np.ndarray:
    """The isolator type of each row from its ``input.type_*`` one-hot columns, shape (n,);
    ``""`` where none is set (unknown type)."""
    absent = [c for c in TYPE_COLUMNS if c not in X.columns]
    if absent:
        raise ValueError(f"the isolator type columns {absent} are absent from the feature table "
                         "(pipeline.learn.inputs)")
    onehot = np.nan_to_num(X.loc[:, list(TYPE_COLUMNS)].to_numpy(dtype=float), nan=0.0)
    kinds = np.asarray(ISOLATOR_KINDS, dtype=object)[onehot.argmax(axis=1)]
    return np.where(onehot.max(axis=1) > 0.5, kinds, "")


def stiffness_fraction(kind: np.ndarray, temp_c: np.ndarray, alpha_per_c: Mapping[str, float],
                       reference_c: float) -> np.ndarray:
    """``tau = 1 - alpha_kind (T - T_ref)`` per row (the scenarios' own
    :func:`~pipeline.scenarios.temperature.stiffness_factor`); unknown kind or temperature -> 1.

    Parameters
    ----------
    kind : ndarray of str, shape (n,)
        Isolator type per row (``""`` when unknown).
    temp_c : ndarray of float, shape (n,)
        Isolator temperature, °C (NaN when unknown).
    alpha_per_c : mapping of str to float
        Stiffness loss per °C of each type (1/°C).
    reference_c : float
        Temperature at which ``tau = 1``, °C.

    Returns
    -------
    ndarray of float, shape (n,)
    """
    temp = np.asarray(temp_c, dtype=float)
    tau = np.ones(len(temp))
    for i, (k, t) in enumerate(zip(kind, temp)):
        if np.isfinite(t):
            try:
                tau[i] = stiffness_factor(str(k), float(t), alpha_per_c, reference_c)
            except ValueError as exc:   # the simulator's own model, so the sim and this agree
                raise ValueError(f"row {i}: {exc}; check the temperature units (°C)") from None
    return tau


class PhysicsNormaliser(FrameTransformer):
    """Feature table -> the same features with mass, temperature and weight taken out.

    Parameters
    ----------
    alpha_per_c : mapping of str to float, optional
        Isolator stiffness loss per °C by type; default rubber 0.0069, Resatec 0.0037,
        coil 0 (``conf/scenarios`` ``temperature.alpha_per_c``).
    reference_c : float, default 12.0
        Temperature of the calibrated (cold) isolators, °C.
    estimate_mass : bool, default True
        Estimate ``log(1 + mu)`` from the steady orbits (needs ``mass_change`` in
        :meth:`fit`); ``False`` takes out the temperature only.

    Attributes
    ----------
    feature_names_in_ : ndarray of str
        Columns seen in :meth:`fit`.
    feature_names_out_ : list of str
        Columns :meth:`transform` returns: normalised ``*.freq``, ``*.width`` and
        ``*.orbit_length`` under their own names, the kept ratios (corner shares, FDD
        deflection shapes ``*.shape_<channel>``), the isolator type
        and ``phys.log_mass_ratio``.  Temperatures and the weight setting are used up
        by the normalisation and not passed on: beyond the training range they would
        only invite extrapolation.
    mass_models_ : dict of str to (LinearRegression, float, float)
        Per isolator type seen in training: the orbit -> ``log(1 + mu)`` line, and the
        offset and slope of its output against the truth, by which it is inverted.

    Notes
    -----
    Transformed values: a frequency becomes ``log f - log(tau)/2 + m/2`` (``m`` the
    estimated ``log(1 + mu)``), a width ``log(width / f)``, an orbit length
    ``log(L / w) + m``, an orbit inclination ``cos 2a`` and ``sin 2a``.
    """

    def __init__(self, alpha_per_c: Mapping[str, float] | None = None, reference_c: float = 12.0,
                 estimate_mass: bool = True):
        self.alpha_per_c = alpha_per_c
        self.reference_c = reference_c
        self.estimate_mass = estimate_mass

    # ------------------------------------------------------------------ helpers
    def _alpha(self) -> dict[str, float]:
        if self.alpha_per_c is None:
            return {"rubber": 0.0069, "resatec": 0.0037, "coil": 0.0}
        return {str(k): float(v) for k, v in dict(self.alpha_per_c).items()}

    def _require(self, X: pd.DataFrame) -> None:
        need = [TEMP_COLUMN, WEIGHT_COLUMN, *TYPE_COLUMNS]
        if self.estimate_mass:
            need += list(ORBIT_COLUMNS)
        absent = [c for c in need if c not in X.columns]
        if absent:
            raise ValueError(f"the physics normaliser needs columns {absent}, absent from the feature table "
                             "(input.* come from the test card: pipeline.learn.inputs; orbits from the "
                             "steady phase)")

    def _orbit_design(self, X: pd.DataFrame, log_tau: np.ndarray) -> np.ndarray:
        w = X[WEIGHT_COLUMN].to_numpy(dtype=float)
        if np.any(w <= 0):
            raise ValueError(f"{WEIGHT_COLUMN} must be a positive fraction of full eccentric moment; "
                             f"got {w[w <= 0][:3]}")
        cols = []
        for c in CORNERS:
            cols.append(np.log(X[f"steady.{c}.orbit_length"].to_numpy(dtype=float) / w))
            cols.append(np.log(X[f"steady.{c}.orbit_width"].to_numpy(dtype=float) / w))
            cols.extend(_axial(X[f"steady.{c}.orbit_angle"].to_numpy(dtype=float)))
        cols.append(log_tau)
        return np.column_stack(cols)

    def _log_tau(self, X: pd.DataFrame, kind: np.ndarray) -> np.ndarray:
        return np.log(stiffness_fraction(kind, X[TEMP_COLUMN].to_numpy(dtype=float), self._alpha(),
                                         self.reference_c))

    # ------------------------------------------------------------------ API
    def fit(self, X, y=None, mass_change=None):
        """Learn the orbit -> mass line per isolator type.

        Parameters
        ----------
        X : pandas.DataFrame, shape (n_samples, n_features)
            Feature table (``pipeline.learn.features.feature_columns``).
        y : ignored
        mass_change : array-like of shape (n_samples,), optional
            Known relative mass change ``mu`` of each training run (the simulator's
            ``mass_change``).  Required when ``estimate_mass``.

        Returns
        -------
        self
        """
        X = self._frame(X)
        self._require(X)
        self.feature_names_in_ = np.asarray([str(c) for c in X.columns], dtype=object)
        self.n_features_in_ = len(self.feature_names_in_)
        self.mass_models_ = {}
        if self.estimate_mass:
            if mass_change is None:
                raise ValueError("estimate_mass=True needs the training runs' mass_change in fit "
                                 "(or set estimate_mass=False)")
            mu = np.asarray(mass_change, dtype=float)
            if mu.shape != (len(X),):
                raise ValueError(f"mass_change has shape {mu.shape}, expected ({len(X)},)")
            kind = isolator_kind_rows(X)
            D = self._orbit_design(X, self._log_tau(X, kind))
            target = np.log1p(mu)
            for k in ISOLATOR_KINDS:
                rows = (kind == k) & np.isfinite(D).all(axis=1) & np.isfinite(target)
                if rows.sum() >= D.shape[1] + 2:
                    line = LinearRegression().fit(D[rows], target[rows])
                    # A least-squares line shrinks towards the training mean (regression
                    # dilution), which biases a heavier hold-out low; regress the line's
                    # output back on the truth and invert that (classical calibration).
                    slope, offset = np.polyfit(target[rows], line.predict(D[rows]), 1)
                    self.mass_models_[k] = (line, float(offset), float(slope))
        self.feature_names_out_ = self._names_out(list(self.feature_names_in_))
        # A column no training row has a value for carries nothing (and trips tree binning).
        seen = self.transform(X).notna().any(axis=0)
        self.feature_names_out_ = [c for c in self.feature_names_out_ if seen[c] or c == MASS_COLUMN]
        return self

    def log_mass_ratio(self, X) -> np.ndarray:
        """Estimated ``log(1 + mu)`` per row (0 where the type or the orbits are unknown).

        Parameters
        ----------
        X : pandas.DataFrame

        Returns
        -------
        ndarray of float, shape (n_samples,)
        """
        check_is_fitted(self, "feature_names_out_")
        X = self._frame(X)
        kind = isolator_kind_rows(X)
        return self._log_mass(X, kind, self._log_tau(X, kind))

    def _log_mass(self, X: pd.DataFrame, kind: np.ndarray, log_tau: np.ndarray) -> np.ndarray:
        out = np.zeros(len(X))
        if not self.mass_models_:
            return out
        D = self._orbit_design(X, log_tau)
        for k, (line, offset, slope) in self.mass_models_.items():
            rows = (kind == k) & np.isfinite(D).all(axis=1)
            if rows.any():
                out[rows] = (line.predict(D[rows]) - offset) / slope
        return out

    def transform(self, X) -> pd.DataFrame:
        """Normalised features (see the class notes), shape (n_samples, n_out)."""
        check_is_fitted(self, "feature_names_out_")
        self._require(self._frame(X))      # the test-card columns first: the likelier mistake
        X = self._fitted_frame(X)
        kind = isolator_kind_rows(X)
        log_tau = self._log_tau(X, kind)
        m = self._log_mass(X, kind, log_tau)
        w = X[WEIGHT_COLUMN].to_numpy(dtype=float)
        out = {}
        with np.errstate(divide="ignore", invalid="ignore"):
            for c in self.feature_names_out_:
                if c == MASS_COLUMN:
                    out[c] = m
                elif c.startswith("phys.") and c.endswith(("_cos2", "_sin2")):
                    cos2, sin2 = _axial(X[c[len("phys."):-len("_cos2")]].to_numpy(dtype=float))
                    out[c] = cos2 if c.endswith("_cos2") else sin2
                elif _kept_as_is(c):
                    out[c] = X[c].to_numpy(dtype=float)
                elif c.endswith(".freq"):
                    out[c] = np.log(X[c].to_numpy(dtype=float)) - 0.5 * log_tau + 0.5 * m
                elif c.endswith(".width"):
                    out[c] = np.log(X[c].to_numpy(dtype=float) / X[c[: -len("width")] + "freq"].to_numpy(dtype=float))
                elif c.endswith(".orbit_length") and not c.startswith("share."):
                    out[c] = np.log(X[c].to_numpy(dtype=float) / w) + m
                else:
                    out[c] = X[c].to_numpy(dtype=float)
        frame = pd.DataFrame(out, index=X.index, columns=self.feature_names_out_)
        return frame.replace([np.inf, -np.inf], np.nan)

    @staticmethod
    def _names_out(names: list[str]) -> list[str]:
        present = set(names)
        keep = []
        for c in names:
            if _kept_as_is(c):
                keep.append(c)
            elif c.endswith(".orbit_angle"):
                keep += [f"phys.{c}_cos2", f"phys.{c}_sin2"]
            elif c.endswith(".freq"):
                keep.append(c)
            elif c.endswith(".width") and c[: -len("width")] + "freq" in present:
                keep.append(c)
            elif c.endswith(".orbit_length"):
                keep.append(c)
        return [*keep, MASS_COLUMN]


def physics_step(physics: Mapping | None) -> list[tuple[str, PhysicsNormaliser]]:
    """``[("physics", PhysicsNormaliser(**physics))]``, or ``[]`` when ``physics`` is None/False.

    Parameters
    ----------
    physics : mapping, bool or None
        Keyword arguments of :class:`~pipeline.learn.physics.PhysicsNormaliser`
        (``alpha_per_c``, ``reference_c``, ``estimate_mass``); ``True`` takes its defaults.
    """
    if physics is None or physics is False:
        return []
    kwargs = {} if physics is True else dict(physics)
    if "alpha_per_c" in kwargs and kwargs["alpha_per_c"] is not None:
        kwargs["alpha_per_c"] = {str(k): float(v) for k, v in dict(kwargs["alpha_per_c"]).items()}
    return [("physics", PhysicsNormaliser(**kwargs))]
