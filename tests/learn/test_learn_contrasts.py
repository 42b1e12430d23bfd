"""Corner contrasts: hand-computed values, uniform changes cancel, a single corner shows."""

import numpy as np
import pandas as pd
import pytest

from pipeline.learn.contrasts import CornerContrasts, contrast_step, corner_quartets
from pipeline.learn.corner_state import CornerStateModel
from pipeline.learn.gbt import make_hgb
from pipeline.learn.mlp import make_mlp
from pipeline.learn.svm import make_svm
from pipeline.names import CORNERS, DK_COLUMNS


def _quartet(values, name="stop.{c}_z.peak1.freq"):
    """One four-corner feature, rows of (F1R, F1L, F2R, F2L)."""
    v = np.atleast_2d(np.asarray(values, dtype=float))
    return pd.DataFrame({name.format(c=c): v[:, j] for j, c in enumerate(CORNERS)})


def test_known_contrasts_by_hand():
    X = _quartet([[1.0, 2.0, 4.0, 8.0]]).assign(**{"input.type_coil": 1.0})
    out = CornerContrasts().fit(X).transform(X)
    t = "stop.C_z.peak1.freq"
    assert out[f"contrast.lr1.{t}"].item() == -1.0          # 1 - 2
    assert out[f"contrast.lr2.{t}"].item() == -4.0          # 4 - 8
    assert out[f"contrast.fb.{t}"].item() == -9.0           # (1 + 2) - (4 + 8)
    assert out[f"contrast.tw.{t}"].item() == 3.0            # (1 - 2) - (4 - 8)
    assert list(out.columns[:5]) == [*X.columns]            # the originals first, as they were


def test_a_uniform_shift_cancels_and_a_single_corner_shows():
    rng = np.random.default_rng(0)
    base = rng.normal(size=(50, 4))
    t = CornerContrasts().fit(_quartet(base))
    names = [f"contrast.{k}.stop.C_z.peak1.freq" for k in ("lr1", "lr2", "fb", "tw")]
    healthy = t.transform(_quartet(base))[names].to_numpy()
    # log f of a hot, heavy screen: every corner moves by the same amount
    shifted = t.transform(_quartet(base + rng.normal(size=(50, 1))))[names].to_numpy()
    np.testing.assert_allclose(shifted, healthy, atol=1e-12)
    # a softer F2R: lr2, fb and tw move, lr1 (the feed end) does not
    f2r = base.copy()
    f2r[:, 2] -= 0.1
    d = t.transform(_quartet(f2r))[names].to_numpy() - healthy
    np.testing.assert_allclose(d, np.tile([0.0, -0.1, 0.1, 0.1], (50, 1)), atol=1e-12)


def test_quartets_need_all_four_corners_and_unseen_contrasts_are_dropped():
    X = _quartet([[1.0, 2.0, 3.0, 4.0]]).join(_quartet([[np.nan, 1.0, 1.0, 1.0]], "share.stop.{c}_x.psd_rms"))
    X = X.drop(columns="stop.F2L_z.peak1.freq")             # an incomplete quartet gives no contrast
    assert corner_quartets(X.columns) == [("share.stop.C_x.psd_rms", tuple(f"share.stop.{c}_x.psd_rms" for c in CORNERS))]
    t = CornerContrasts().fit(X)
    # F1R of the share is NaN in every training row: its contrasts carry nothing and are not returned
    assert t.contrasts_ == []
    assert list(t.transform(X).columns) == list(X.columns)


def test_errors_name_the_problem():
    X = _quartet([[1.0, 2.0, 3.0, 4.0]])
    with pytest.raises(TypeError, match="pass a pandas DataFrame, not ndarray"):
        CornerContrasts().fit(X.to_numpy())
    with pytest.raises(ValueError, match=r"unknown corner contrast\(s\) \['diag'\]"):
        CornerContrasts(kinds=("lr1", "diag")).fit(X)
    t = CornerContrasts(kinds=("lr1",), keep_original=False).fit(X)
    assert list(t.get_feature_names_out()) == ["contrast.lr1.stop.C_z.peak1.freq"]
    with pytest.raises(ValueError, match="input lacks 1 columns seen in fit"):
        t.transform(X.drop(columns="stop.F1L_z.peak1.freq"))
    assert contrast_step(False) == [] and contrast_step(None) == []
    assert contrast_step(["fb"])[0][1].kinds == ("fb",)


def _corner_table(n, rng):
    """A fault shows only as a corner difference; the common level is a nuisance."""
    cls = rng.choice(["none", *CORNERS], n)
    level = rng.normal(0.0, 1.0, (n, 1))                     # as large as the fault: uniform nuisance
    v = level + rng.normal(0.0, 0.03, (n, 4))
    dk = np.zeros((n, 4))
    for j, c in enumerate(CORNERS):
        v[cls == c, j] -= 0.3
        dk[cls == c, j] = -0.2
    X = _quartet(v)
    return X, cls, pd.DataFrame(dk, columns=list(DK_COLUMNS))


def test_trees_read_a_corner_fault_through_the_contrasts():
    rng = np.random.default_rng(1)
    X, y, _ = _corner_table(600, rng)
    Xt, yt, _ = _corner_table(300, rng)
    with_c = make_hgb(physics=None, contrasts=True, max_iter=100, random_state=0).fit(X, y)
    assert [s for s, _ in with_c.steps] == ["contrasts", "select", "clf"]
    assert (with_c.predict(Xt) == yt).mean() > 0.95
    # the same trees on the four corners alone do measurably worse
    without = make_hgb(physics=None, contrasts=False, max_iter=100, random_state=0).fit(X, y)
    assert (without.predict(Xt) == yt).mean() < (with_c.predict(Xt) == yt).mean() - 0.05


def test_corner_state_head_takes_contrasts():
    rng = np.random.default_rng(2)
    X, _, dk = _corner_table(600, rng)
    head = CornerStateModel(regressor="hgb", contrasts=True).fit(X, dk)
    assert [s for s, _ in head.pipeline_.steps] == ["contrasts", "select", "reg"]
    Xt, _, dkt = _corner_table(200, rng)
    assert np.abs(head.predict(Xt).to_numpy() - dkt.to_numpy()).mean() < 0.03


@pytest.mark.parametrize("make", [
    lambda c: make_svm(k_features=None, contrasts=c),
    lambda c: make_mlp(contrasts=c, hidden_sizes=(32,), max_epochs=80, patience=10, random_state=0),
], ids=["svm", "mlp"])
def test_svm_and_mlp_take_the_contrasts(make):
    rng = np.random.default_rng(3)
    X, y, _ = _corner_table(600, rng)
    Xt, yt, _ = _corner_table(300, rng)
    model = make(True).fit(X, y)
    assert [s for s, _ in model.steps][:2] == ["contrasts", "select"]
    assert any(c.startswith("contrast.") for c in model.named_steps["select"].selected_)
    assert (model.predict(Xt) == yt).mean() > 0.9
    assert [s for s, _ in make(False).steps][0] == "select"
