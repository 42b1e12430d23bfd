"""The gradient-boosted-trees fault locator (scikit-learn's histogram GBDT).

Trees take the normalised features as they come: NaN (a peak not found) is a branch of its
own instead of an imputed median, and a feature that only matters for one isolator type
does not blur a kernel distance for the other two.  On the simulated data this model
reads the per-corner stiffness out of the features better than the SVM or the MLP (see
the README's issue-8 table); it is a third ``model=`` option beside them.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from sklearn.ensemble import HistGradientBoostingClassifier
from sklearn.pipeline import Pipeline

from pipeline.learn.prep import prep_steps
from pipeline.learn.select import RankedFeatureSelector


def make_hgb(
    k_features: int | None = None,
    ranking=None,
    physics: Mapping | bool | None = True,
    modes: Mapping | bool | None = None,
    contrasts: bool | Sequence[str] = True,
    learning_rate: float = 0.1,
    max_iter: int = 300,
    max_leaf_nodes: int = 31,
    min_samples_leaf: int = 20,
    l2_regularization: float = 0.0,
    max_features: float = 1.0,
    early_stopping: bool | str = "auto",
    class_weight: str | None = "balanced",
    random_state: int | None = 0,
) -> Pipeline:
    """GBDT fault locator: physics normalisation -> ranked selection -> HistGradientBoosting.

    Parameters
    ----------
    k_features : int or None, default None
        Features kept from ``ranking`` (``None``: all).
    ranking : pandas.DataFrame, sequence of str or None
        Sensitivity ranking.
    physics : mapping, bool or None, default True
        :class:`~pipeline.learn.physics.PhysicsNormaliser` keyword arguments; ``None``
        or ``False`` trains on the raw features.
    modes : mapping, bool or None, default None
        :class:`~pipeline.learn.modes.ModeBands` keyword arguments: re-slot the normalised
        ``peakN`` columns by the mode they lie at (needs ``physics``); ``None`` or
        ``False`` keeps the frequency-ordered slots.
    contrasts : bool or sequence of str, default True
        Append the :class:`~pipeline.learn.contrasts.CornerContrasts` columns (all, or
        the named ones): a single split on a corner difference does what many splits on
        the four corners would approximate.
    learning_rate, max_iter, max_leaf_nodes, min_samples_leaf, l2_regularization,
    max_features, early_stopping, class_weight, random_state
        Passed to :class:`sklearn.ensemble.HistGradientBoostingClassifier`.

    Returns
    -------
    sklearn.pipeline.Pipeline
        Steps ``physics``, ``modes`` and ``contrasts`` (when enabled), ``select`` and ``clf``.
    """
    clf = HistGradientBoostingClassifier(
        learning_rate=learning_rate, max_iter=max_iter, max_leaf_nodes=max_leaf_nodes,
        min_samples_leaf=min_samples_leaf, l2_regularization=l2_regularization,
        max_features=max_features, early_stopping=early_stopping, class_weight=class_weight,
        random_state=random_state,
    )
    return Pipeline([*prep_steps(physics, modes, contrasts),
                     ("select", RankedFeatureSelector(ranking=ranking, k_features=k_features)),
                     ("clf", clf)])
