"""Second head: estimated stiffness change Δk per corner and its softer/healthy/stiffer state."""

from __future__ import annotations

import inspect
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from sklearn.base import BaseEstimator, RegressorMixin
from sklearn.ensemble import HistGradientBoostingRegressor
from sklearn.impute import SimpleImputer
from sklearn.linear_model import Ridge
from sklearn.multioutput import MultiOutputRegressor
from sklearn.neural_network import MLPRegressor
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.utils.validation import check_is_fitted

from pipeline.learn.prep import prep_steps
from pipeline.learn.select import RankedFeatureSelector
from pipeline.names import CORNERS, DK_COLUMNS

STATES: tuple[str, ...] = ("softer", "healthy", "stiffer")


def state_from_dk(dk, band: float = 0.05) -> np.ndarray:
    """Isolator state from a relative stiffness change.

    Parameters
    ----------
    dk : array-like
        Δk/k (fraction); negative is softer.
    band : float, default 0.05
        |Δk/k| <= band counts as healthy.

    Returns
    -------
    ndarray of str
        ``"softer"``, ``"healthy"`` or ``"stiffer"`` (same shape as ``dk``).
    """
    dk = np.asarray(dk, dtype=float)
    out = np.full(dk.shape, "healthy", dtype=object)
    out[dk < -band] = "softer"
    out[dk > band] = "stiffer"
    return out


def corner_from_dk(dk: pd.DataFrame, band: float = 0.05) -> np.ndarray:
    """A ``fault_corner`` label from per-corner Δk: none, one corner, or all.

    Rows where no corner leaves the band are ``"none"``; rows where every corner does
    are ``"all"``; otherwise the corner with the largest |Δk|.

    Parameters
    ----------
    dk : pandas.DataFrame
        Columns ``dk_F1R`` ... ``dk_F2L``.
    band : float, default 0.05

    Returns
    -------
    ndarray of str
    """
    v = dk.loc[:, list(DK_COLUMNS)].to_numpy(dtype=float)
    off = np.abs(v) > band
    out = np.asarray(CORNERS, dtype=object)[np.argmax(np.abs(v), axis=1)]
    out[~off.any(axis=1)] = "none"
    out[off.all(axis=1)] = "all"
    return out


class CornerStateModel(RegressorMixin, BaseEstimator):
    """Multi-output regression of ``dk_F1R..dk_F2L`` from features, thresholded to states.

    Parameters
    ----------
    regressor : {"ridge", "mlp", "hgb"}, default "ridge"
        Ridge regression (multi-output), scikit-learn's small MLPRegressor, or one
        histogram gradient-boosted regressor per corner (NaN handled natively, no
        imputation or scaling).
    alpha : float, default 1.0
        Ridge penalty (or MLP L2 penalty).
    hidden_sizes : sequence of int, default (32,)
        MLP hidden layers (``regressor="mlp"`` only).
    band : float, default 0.05
        Healthy band on |Δk/k| used by :meth:`predict_state`.
    k_features : int or None, default None
        Features kept from ``ranking``.
    ranking : pandas.DataFrame, sequence of str or None
    random_state : int, default 0
    physics : mapping, bool or None, default None
        :class:`~pipeline.learn.physics.PhysicsNormaliser` keyword arguments (needs
        ``mass_change`` in :meth:`fit`); ``None``: raw features.
    contrasts : bool or sequence of str, default False
        Append the :class:`~pipeline.learn.contrasts.CornerContrasts` columns after the
        normaliser.
    modes : mapping, bool or None, default None
        :class:`~pipeline.learn.modes.ModeBands` keyword arguments (after the normaliser;
        the modes are those of the runs whose Δk all lie inside ``band``).

    Attributes
    ----------
    pipeline_ : sklearn.pipeline.Pipeline
        (physics -> modes -> contrasts ->) select -> impute -> scale -> regressor (hgb: no impute/scale).
    targets_ : list of str
        ``DK_COLUMNS``.
    """

    def __init__(
        self,
        regressor: str = "ridge",
        alpha: float = 1.0,
        hidden_sizes: Sequence[int] = (32,),
        band: float = 0.05,
        k_features: int | None = None,
        ranking=None,
        random_state: int = 0,
        physics=None,
        contrasts=False,
        modes=None,
    ):
        self.physics = physics
        self.contrasts = contrasts
        self.modes = modes
        self.regressor = regressor
        self.alpha = alpha
        self.hidden_sizes = hidden_sizes
        self.band = band
        self.k_features = k_features
        self.ranking = ranking
        self.random_state = random_state

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.allow_nan = True
        tags.target_tags.multi_output = True
        return tags

    def fit(self, X, Y, mass_change=None):
        """Fit the Δk regression.

        Parameters
        ----------
        X : pandas.DataFrame
            Feature columns (NaN allowed).
        Y : pandas.DataFrame or array-like of shape (n_samples, 4)
            ``dk_F1R..dk_F2L`` (DataFrame columns are picked by name).
        mass_change : array-like of shape (n_samples,), optional
            Known mass change of each training run, for the physics normaliser.

        Returns
        -------
        self
        """
        Yv = self._targets(Y)
        if np.isnan(Yv).any():
            raise ValueError("Δk targets contain NaN; train the corner-state head on labelled rows")
        if self.regressor == "ridge":
            reg = Ridge(alpha=self.alpha)
        elif self.regressor == "mlp":
            reg = MLPRegressor(
                hidden_layer_sizes=tuple(int(h) for h in self.hidden_sizes), alpha=self.alpha,
                max_iter=500, early_stopping=True, random_state=self.random_state,
            )
        elif self.regressor == "hgb":
            reg = MultiOutputRegressor(HistGradientBoostingRegressor(max_iter=300, random_state=self.random_state))
        else:
            raise ValueError(f"regressor must be 'ridge', 'mlp' or 'hgb', got {self.regressor!r}")
        dense = [] if self.regressor == "hgb" else [
            ("impute", SimpleImputer(strategy="median", keep_empty_features=True)), ("scale", StandardScaler())]
        prep = prep_steps(self.physics, self.modes, self.contrasts)
        self.pipeline_ = Pipeline(
            [*prep, ("select", RankedFeatureSelector(ranking=self.ranking, k_features=self.k_features)),
             *dense, ("reg", reg)]
        )
        # The F-test fallback and the mode bands need a class label: the dominant corner.
        y_sel = corner_from_dk(pd.DataFrame(Yv, columns=list(DK_COLUMNS)), self.band)
        for name, step in prep:
            if name == "physics":
                X = step.fit_transform(X, mass_change=mass_change)
            else:
                X = step.fit_transform(X, y_sel) if name == "modes" else step.fit_transform(X)
        self.pipeline_.named_steps["select"].fit(X, y_sel)
        Xs = self.pipeline_.named_steps["select"].transform(X)
        Pipeline(self.pipeline_.steps[len(prep) + 1:]).fit(Xs, Yv)
        self.targets_ = list(DK_COLUMNS)
        self.n_features_in_ = self.pipeline_.steps[0][1].n_features_in_
        return self

    @staticmethod
    def _targets(Y) -> np.ndarray:
        if isinstance(Y, pd.DataFrame):
            absent = [c for c in DK_COLUMNS if c not in Y.columns]
            if absent:
                raise ValueError(f"Δk target table lacks columns {absent}")
            return Y.loc[:, list(DK_COLUMNS)].to_numpy(dtype=float)
        Yv = np.asarray(Y, dtype=float)
        if Yv.ndim != 2 or Yv.shape[1] != len(DK_COLUMNS):
            raise ValueError(f"Δk targets must have shape (n, {len(DK_COLUMNS)}), got {Yv.shape}")
        return Yv

    def predict(self, X) -> pd.DataFrame:
        """Estimated Δk/k per corner, columns ``dk_F1R..dk_F2L``."""
        check_is_fitted(self, "pipeline_")
        index = X.index if isinstance(X, pd.DataFrame) else None
        return pd.DataFrame(self.pipeline_.predict(X), columns=self.targets_, index=index)

    def predict_state(self, X) -> pd.DataFrame:
        """State per corner, columns ``state_F1R..state_F2L`` (softer/healthy/stiffer)."""
        dk = self.predict(X)
        return pd.DataFrame(
            state_from_dk(dk.to_numpy(), self.band),
            columns=[f"state_{c}" for c in CORNERS], index=dk.index,
        )

    def score(self, X, Y, sample_weight=None):
        """Mean R² over the four corners."""
        from sklearn.metrics import r2_score

        return float(r2_score(self._targets(Y), self.predict(X).to_numpy(),
                              sample_weight=sample_weight))


def head_from_config(node, *, ranking=None, random_state: int = 0,
                     where: str = "model.corner_state") -> CornerStateModel:
    """The unfitted head of a ``conf/model/corner_state`` node.

    Parameters
    ----------
    node : mapping
        :class:`CornerStateModel` keyword arguments (``regressor``, ``k_features``,
        ``physics``, ``modes``, ``contrasts``, ``band``, ...); a key left out takes the
        estimator's default.
    ranking : pandas.DataFrame, sequence of str or None
        Sensitivity ranking for the head's feature selection.
    random_state : int, default 0
        The run's seed.
    where : str
        Where ``node`` sits in the composed config, for the error messages.

    Returns
    -------
    CornerStateModel

    Raises
    ------
    ValueError
        ``node`` is missing (a model yaml without ``corner_state`` in its ``defaults``) or
        names a key the head does not take.
    """
    if not isinstance(node, Mapping):
        raise ValueError(f"{where} is missing: every conf/model/<name>.yaml lists `- corner_state: default` "
                         "in its defaults (conf/model/corner_state/default.yaml)")
    allowed = set(inspect.signature(CornerStateModel).parameters) - {"ranking", "random_state"}
    unknown = sorted(set(node) - allowed)
    if unknown:
        raise ValueError(f"{where} has unknown key(s) {unknown}; the head takes {sorted(allowed)}")
    return CornerStateModel(**dict(node), ranking=ranking, random_state=random_state)


def evaluate_corner_state(dk_true, dk_pred, band: float = 0.05) -> dict:
    """MAE of Δk and accuracy of the derived state, per corner and overall.

    Parameters
    ----------
    dk_true, dk_pred : pandas.DataFrame or array-like of shape (n, 4)
        Δk/k per corner (``DK_COLUMNS`` order when arrays).
    band : float, default 0.05

    Returns
    -------
    dict
        ``dk_mae``, ``dk_mae_<corner>``, ``state_accuracy``, ``state_accuracy_<corner>``,
        ``state_exact_match`` (all four corners right), ``n``.
    """
    t = CornerStateModel._targets(dk_true)
    p = CornerStateModel._targets(dk_pred)
    if t.shape != p.shape:
        raise ValueError(f"shape mismatch: {t.shape} vs {p.shape}")
    st, sp = state_from_dk(t, band), state_from_dk(p, band)
    out: dict = {"n": int(len(t))}
    err = np.abs(t - p)
    out["dk_mae"] = float(err.mean())
    ok = st == sp
    out["state_accuracy"] = float(ok.mean())
    out["state_exact_match"] = float(ok.all(axis=1).mean())
    for j, c in enumerate(CORNERS):
        out[f"dk_mae_{c}"] = float(err[:, j].mean())
        out[f"state_accuracy_{c}"] = float(ok[:, j].mean())
    return out
