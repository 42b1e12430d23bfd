"""The change-only study: the reference locator without the test's own (absolute) features.

``hgb_ref`` (:class:`pipeline.reference.locator.ReferenceLocator`) gives its trees
``[Z_test, Z_test - Z_ref]``.  On the campaign the absolute block is where the virtual rig's
Resatec law differs from the training model: config 2's own cold tests, read against a record
of themselves, still put up to 0.8 on ``all``, and config 3 (the old Resatec at F2R) reads
``all``.  A test's change since commissioning cancels what the rig and the training model
share wrongly, so this asks whether the trees on the change alone,
``[inputs, inputs - ref inputs, Z_test - Z_ref]`` (the test card's temperature, weight setting
and isolator type kept, since the front's normaliser is told them), localise config 3 and what
they cost on the simulated hold-out.

The rule (written after two scratch fits of this design, on 6 000 and 12 000 rows: hold-out
0.81 and 0.82, config 3's truth second and fourth): change-only replaces the shipped design if, fitted on
the same rows, its DVC hold-out macro-F1 is at most 0.01 below the configured design's *and*
it ranks config 3's truth first.  Both are fitted on every ``STRIDE``-th training scenario of
the paired table (12 000 of the 24 000 rows: two fits inside 10 minutes; the learning-curve
study puts the configured design's cost of halving at about 0.02).

Hand-written: the variant is a :class:`ReferenceLocator` whose design matrix drops a block,
which no scikit-learn estimator does.  It lives here, not in :mod:`pipeline.reference`,
because it is a study, not a shipped option.

``python -m pipeline.bench change-only`` writes ``reports/bench/change-only.json``.
A model study, run by hand; no DVC stage.  About 8 minutes on 2 cores.
"""

from __future__ import annotations

import numpy as np
from sklearn.base import clone

from pipeline.reference.locator import ReferenceLocator, spread_columns

STRIDE = 2
MAX_DROP = 0.01


class ChangeOnlyLocator(ReferenceLocator):
    """:class:`ReferenceLocator` whose trees get the test card's inputs and the change since
    commissioning, not the test's front-end features.

    Attributes (beyond the parent's)
    --------------------------------
    inputs_ : list of str
        The ``input.*`` test columns (raw), given as they are and as test minus reference.
    """

    def _change_design(self, T, R) -> tuple[np.ndarray, np.ndarray]:
        """``(Z_test - Z_ref, [inputs, inputs - ref inputs])``."""
        d = np.asarray(self.front_.transform(T), dtype=float) - np.asarray(self.front_.transform(R), dtype=float)
        inp = T[self.inputs_].to_numpy(dtype=float)
        return d, np.hstack([inp, inp - R[self.inputs_].to_numpy(dtype=float)])

    def _design(self, X) -> np.ndarray:
        d, inp = self._change_design(*self._fitted_blocks(X))
        return np.hstack([inp, d[:, self.delta_keep_]])

    def fit(self, X, y, mass_change=None):
        T, R = self._fit_front(X, y, mass_change)
        self.inputs_ = [c for c in self.features_ if c.startswith("input.")]
        d, inp = self._change_design(T, R)
        self.test_keep_ = np.zeros(0, dtype=bool)
        self.delta_keep_ = spread_columns(d)
        self.classifier_ = clone(self.classifier).fit(np.hstack([inp, d[:, self.delta_keep_]]), y)
        self.classes_ = self.classifier_.classes_
        return self


def run() -> dict:
    import pandas as pd

    from pipeline.bench.variant_sets import BASE, configured_model, fit_and_score, report
    from pipeline.config import compose, to_dict
    from pipeline.paths import resolve
    from pipeline.stages.evaluate import load_trained, paired_tables

    c = to_dict(compose(list(BASE)))
    _, meta = load_trained(resolve(c["paths"]["models"]), "hgb_ref")
    sim = pd.read_parquet(resolve(c["paths"]["features"]) / "sim.parquet")
    train = sim[(sim["dataset"] == "training") & (sim["error"] == "") & (sim["group"] % STRIDE == 0)]
    train = train.reset_index(drop=True)
    holdout, campaign = paired_tables(resolve(c["paths"]["features"]))
    configured = configured_model(c)
    out: dict = {"fit_rows": len(train), "stride": STRIDE}
    for name, est in (("configured", configured),
                      ("change_only", ChangeOnlyLocator(front=configured.front, classifier=configured.classifier))):
        out[name] = fit_and_score(c, train, holdout, campaign, meta["features"], est=est)
        report(name, out[name])
    drop = out["configured"]["holdout_macro_f1"] - out["change_only"]["holdout_macro_f1"]
    c3 = next(r for r in out["change_only"]["campaign"] if r["config"] == 3)["rank_of_truth"]
    out["holdout_drop"] = drop
    out["config3_rank_change_only"] = c3
    out["adopt"] = bool(drop <= MAX_DROP and c3 == 1)
    return out
