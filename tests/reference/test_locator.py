"""The reference locator reads a fault that only the change since commissioning shows."""

import numpy as np
import pandas as pd
import pytest
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.ensemble import HistGradientBoostingClassifier
from sklearn.metrics import accuracy_score

from pipeline.learn.persist import load_estimator, save_estimator
from pipeline.reference.locator import ReferenceLocator, make_hgb_ref, spread_columns
from pipeline.reference.pairing import attach

N = 8
NAMES = [f"steady.sig{i:02d}.feat" for i in range(N)]
CLASSES = np.array(["none", "F1R", "F2L"], dtype=object)


def screens(n_screens: int = 150, repeats: int = 3, seed: int = 0) -> pd.DataFrame:
    """Each screen has its own healthy offset (sd 5), far larger than a fault's signature (1.5);
    its reference is the offset alone.  Only the difference shows the fault."""
    rng = np.random.default_rng(seed)
    sig = np.zeros((len(CLASSES), N))
    sig[1, :3], sig[2, 3:6] = 1.5, -1.5
    rows, refs, y, g = [], [], [], []
    for s in range(n_screens):
        off, cls = rng.normal(0.0, 5.0, N), s % len(CLASSES)
        ref = off + rng.normal(0.0, 0.2, N)
        for _ in range(repeats):
            rows.append(off + sig[cls] + rng.normal(0.0, 0.2, N))
            refs.append(ref)
            y.append(CLASSES[cls])
            g.append(s)
    t = pd.DataFrame(rows, columns=NAMES).assign(fault_corner=y, group=g)
    return attach(t, pd.DataFrame(refs, columns=NAMES), NAMES)


class MassRecorder(TransformerMixin, BaseEstimator):
    """Identity front that keeps the ``mass_change`` its fit was given."""

    def fit(self, X, y=None, mass_change=None):
        self.mass_change_ = mass_change
        return self

    def transform(self, X):
        return X


def hgb():
    return HistGradientBoostingClassifier(max_iter=60, random_state=0)


@pytest.fixture(scope="module")
def data():
    t = screens()
    fit, test = t[t["group"] < 100], t[t["group"] >= 100]
    return fit, test, [c for c in t.columns if "." in c]


def test_the_change_since_commissioning_finds_what_the_test_alone_cannot(data):
    fit, test, cols = data
    loc = ReferenceLocator(front=MassRecorder(), classifier=hgb()).fit(fit[cols], fit["fault_corner"])
    alone = hgb().fit(fit[NAMES], fit["fault_corner"])
    with_ref = accuracy_score(test["fault_corner"], loc.predict(test[cols]))
    without = accuracy_score(test["fault_corner"], alone.predict(test[NAMES]))
    assert with_ref >= 0.95 and without <= 0.6, (with_ref, without)
    P = loc.predict_proba(test[cols])
    assert P.shape == (len(test), 3) and np.allclose(P.sum(axis=1), 1.0)
    assert set(loc.classes_) == set(CLASSES) and loc.delta_keep_.all() and loc.test_keep_.all()


def test_the_columns_may_come_in_any_order_and_the_mass_line_reaches_the_front(data):
    fit, test, cols = data
    m = np.linspace(0.0, 0.1, len(fit))
    loc = ReferenceLocator(front=MassRecorder(), classifier=hgb()).fit(fit[cols], fit["fault_corner"], mass_change=m)
    assert np.array_equal(loc.front_.mass_change_, m)
    shuffled = test[cols[::-1]]
    assert np.array_equal(loc.predict(shuffled), loc.predict(test[cols]))


def test_a_saved_and_reloaded_locator_predicts_the_same(data, tmp_path):
    fit, test, cols = data
    loc = make_hgb_ref(physics=None, contrasts=False, max_iter=40).fit(fit[cols], fit["fault_corner"])
    save_estimator(loc, tmp_path / "model.joblib")
    again = load_estimator(tmp_path / "model.joblib")
    assert np.array_equal(again.predict_proba(test[cols]), loc.predict_proba(test[cols]))
    assert accuracy_score(test["fault_corner"], loc.predict(test[cols])) >= 0.95


def test_make_hgb_ref_is_the_trees_front_and_classifier():
    loc = make_hgb_ref(physics=None, contrasts=True, learning_rate=0.05, max_iter=7, max_leaf_nodes=15)
    assert [n for n, _ in loc.front.steps] == ["contrasts", "select"]
    clf = loc.classifier
    assert isinstance(clf, HistGradientBoostingClassifier) and (clf.learning_rate, clf.max_iter, clf.max_leaf_nodes) == (0.05, 7, 15)


def test_bad_input_is_refused_with_what_is_wrong(data):
    fit, test, cols = data
    loc = ReferenceLocator(front=MassRecorder(), classifier=hgb())
    with pytest.raises(ValueError, match="no ref.<feature> columns"):
        loc.fit(fit[NAMES], fit["fault_corner"])
    with pytest.raises(TypeError, match="pass a pandas DataFrame, not ndarray"):
        loc.fit(fit[cols].to_numpy(), fit["fault_corner"])
    with pytest.raises(ValueError, match="needs a front and a classifier"):
        ReferenceLocator().fit(fit[cols], fit["fault_corner"])
    loc.fit(fit[cols], fit["fault_corner"])
    with pytest.raises(ValueError, match=r"lacks the reference of 1 features seen in fit: \['ref.steady.sig00.feat'\]"):
        loc.predict(test[[c for c in cols if c != "ref.steady.sig00.feat"]])
    with pytest.raises(ValueError, match=r"lacks 1 test features seen in fit: \['steady.sig01.feat'\]"):
        loc.predict(test[[c for c in cols if c != "steady.sig01.feat"]])


def test_spread_columns_keep_only_differences_with_a_spread():
    d = np.array([[1.0, np.nan, 2.0, 0.5], [3.0, np.nan, 2.0, np.nan]])
    assert spread_columns(d).tolist() == [True, False, False, False]


def test_a_feature_never_seen_in_training_is_left_out(data):
    fit, test, cols = data
    blind = fit.copy()
    blind[NAMES[0]] = blind["ref." + NAMES[0]] = np.nan
    loc = ReferenceLocator(front=MassRecorder(), classifier=hgb()).fit(blind[cols], blind["fault_corner"])
    assert not loc.test_keep_[0] and not loc.delta_keep_[0] and loc.test_keep_[1:].all()
    assert accuracy_score(test["fault_corner"], loc.predict(test[cols])) >= 0.95


def test_a_feature_whose_reference_was_lost_reads_it_as_nan(data):
    """validate_training_table drops an all-NaN column on one side only: the test feature stays."""
    fit, test, cols = data
    kept = [c for c in cols if c != "ref." + NAMES[0]]
    loc = ReferenceLocator(front=MassRecorder(), classifier=hgb()).fit(fit[kept], fit["fault_corner"])
    assert loc.features_ == NAMES and loc.referenced_ == NAMES[1:]
    assert loc.test_keep_.all() and not loc.delta_keep_[0] and loc.delta_keep_[1:].all()
    assert np.array_equal(loc.predict(test[kept]), loc.predict(test[cols]))     # an extra reference is ignored
