"""The physics normaliser: known answers of the rigid-body scaling laws, and its errors."""

import numpy as np
import pandas as pd
import pytest

from pipeline.learn.gbt import make_hgb
from pipeline.learn.mlp import make_mlp
from pipeline.learn.physics import MASS_COLUMN, PhysicsNormaliser, isolator_kind_rows, stiffness_fraction
from pipeline.learn.svm import group_fit_params, make_svm
from pipeline.names import CORNERS

ALPHA = {"rubber": 0.0069, "resatec": 0.0037, "coil": 0.0}
F0 = {"rubber": 3.0, "resatec": 5.6, "coil": 2.8}      # Hz, a healthy cold screen's bounce
L0 = 8.0e-3                                            # m, full-weight orbit of the healthy mass


def _screens(n, mu, temp, weight, kind, rng, noise=0.004):
    """Feature rows that obey the laws exactly (plus a little orbit noise).

    f = f0 sqrt(tau / (1 + mu)), orbit = L0 w / (1 + mu), a peak height that grows with mu
    (a slower coast-down), and corner shares that the nuisances do not touch.
    """
    kind = np.asarray(kind, dtype=object)
    tau = stiffness_fraction(kind, temp, ALPHA, 12.0)
    f = np.array([F0[k] for k in kind]) * np.sqrt(tau / (1.0 + mu))
    rows = {"stop.F1R_z.peak1.freq": f, "stop.F1R_z.peak1.width": 0.05 * f,
            "stop.F1R_z.peak1.mag": 1.0 + mu, "share.stop.F1R_z.peak1.mag": np.full(n, 0.25)}
    for c in CORNERS:
        size = L0 * weight / (1.0 + mu) * np.exp(noise * rng.standard_normal(n))
        rows[f"steady.{c}.orbit_length"] = size
        rows[f"steady.{c}.orbit_width"] = 0.1 * size
        rows[f"steady.{c}.orbit_angle"] = 45.0 + rng.standard_normal(n)
    rows["input.iso_temp_c"] = temp
    rows["input.motor_temp_c"] = temp
    rows["input.weight_setting"] = weight
    for k in ALPHA:
        rows[f"input.type_{k}"] = (kind == k).astype(float)
    return pd.DataFrame(rows)


@pytest.fixture(scope="module")
def training():
    rng = np.random.default_rng(0)
    n = 600
    kind = rng.choice(list(ALPHA), n)
    mu = rng.uniform(0.0, 0.15, n)                     # the training build-up range
    X = _screens(n, mu, rng.uniform(10.0, 40.0, n), rng.uniform(0.8, 1.0, n), kind, rng)
    return X, mu


def test_stiffness_fraction_known_values():
    tau = stiffness_fraction(np.array(["rubber", "resatec", "coil", ""]), np.array([55.0, 31.5, 55.0, 80.0]),
                             ALPHA, 12.0)
    np.testing.assert_allclose(tau, [1 - 0.0069 * 43, 1 - 0.0037 * 19.5, 1.0, 1.0])
    np.testing.assert_allclose(stiffness_fraction(np.array(["rubber"]), np.array([np.nan]), ALPHA, 12.0), [1.0])


def test_stiffness_fraction_refuses_kelvin():
    with pytest.raises(ValueError, match=r"row 0: rubber isolator at 300.0 °C would keep .*units"):
        stiffness_fraction(np.array(["rubber"]), np.array([300.0]), ALPHA, 12.0)


def test_mass_estimate_extrapolates_to_a_heavier_screen(training):
    X, mu = training
    pn = PhysicsNormaliser(alpha_per_c=ALPHA).fit(X, mass_change=mu)
    rng = np.random.default_rng(1)
    heavy = np.full(90, 0.22)                          # beyond the 0-15 % seen in training
    Xh = _screens(90, heavy, np.full(90, 50.0), np.full(90, 0.85), np.repeat(list(ALPHA), 30), rng)
    est = pn.log_mass_ratio(Xh)
    assert abs(np.mean(est) - np.log1p(0.22)) < 0.005, np.mean(est)
    assert np.std(est) < 0.01


def test_hot_heavy_screen_normalises_to_the_cold_light_one(training):
    X, mu = training
    pn = PhysicsNormaliser(alpha_per_c=ALPHA).fit(X, mass_change=mu)
    rng = np.random.default_rng(2)
    kinds = np.repeat(list(ALPHA), 20)
    cold = pn.transform(_screens(60, np.zeros(60), np.full(60, 12.0), np.full(60, 1.0), kinds, rng, noise=0.0))
    hot = pn.transform(_screens(60, np.full(60, 0.22), np.full(60, 55.0), np.full(60, 0.8), kinds, rng, noise=0.0))
    raw_cold = np.log(np.array([F0[k] for k in kinds]))
    # log f - log(tau)/2 + log(1 + mu)/2 = log f0 for both, within the mass estimate's error.
    np.testing.assert_allclose(cold["stop.F1R_z.peak1.freq"], raw_cold, atol=0.004)
    np.testing.assert_allclose(hot["stop.F1R_z.peak1.freq"], raw_cold, atol=0.004)
    np.testing.assert_allclose(hot["steady.F1R.orbit_length"], np.log(L0), atol=0.01)
    np.testing.assert_allclose(hot["stop.F1R_z.peak1.width"], np.log(0.05))
    np.testing.assert_allclose(hot[MASS_COLUMN], np.log1p(0.22), atol=0.008)


def test_output_columns(training):
    X, mu = training
    pn = PhysicsNormaliser(alpha_per_c=ALPHA).fit(X, mass_change=mu)
    out = list(pn.get_feature_names_out())
    assert out == list(pn.transform(X).columns)
    assert "stop.F1R_z.peak1.mag" not in out              # absolute height: coast-down dependent
    assert "input.iso_temp_c" not in out and "input.weight_setting" not in out   # used up
    assert {"share.stop.F1R_z.peak1.mag", "input.type_rubber", "phys.steady.F2L.orbit_angle_cos2", MASS_COLUMN} <= set(out)
    assert "steady.F2L.orbit_angle" not in out               # wraps at ±90°: goes on as cos 2a, sin 2a


def test_fdd_shapes_pass_unchanged_and_their_frequency_is_normalised(training):
    X, mu = training
    X = X.assign(**{"stop.ods.peak1.shape_F2L_z": np.linspace(-1.0, 1.0, len(X)),
                    "stop.ods.peak1.freq": X["stop.F1R_z.peak1.freq"], "stop.ods.peak1.mag": 2.0})
    pn = PhysicsNormaliser(alpha_per_c=ALPHA).fit(X, mass_change=mu)
    out = pn.transform(X)
    np.testing.assert_array_equal(out["stop.ods.peak1.shape_F2L_z"], X["stop.ods.peak1.shape_F2L_z"])
    np.testing.assert_allclose(out["stop.ods.peak1.freq"], out["stop.F1R_z.peak1.freq"])
    assert "stop.ods.peak1.mag" not in out


def test_without_mass_estimate_only_temperature_is_removed(training):
    X, _ = training
    pn = PhysicsNormaliser(alpha_per_c=ALPHA, estimate_mass=False).fit(X)
    row = X.iloc[[0]]
    tau = stiffness_fraction(isolator_kind_rows(row), row["input.iso_temp_c"].to_numpy(), ALPHA, 12.0)
    expect = np.log(row["stop.F1R_z.peak1.freq"].to_numpy()) - 0.5 * np.log(tau)
    np.testing.assert_allclose(pn.transform(row)["stop.F1R_z.peak1.freq"], expect)
    assert pn.transform(row)[MASS_COLUMN].iloc[0] == 0.0


def test_errors_name_what_is_missing(training):
    X, mu = training
    with pytest.raises(ValueError, match=r"needs columns \['input.weight_setting'\]"):
        PhysicsNormaliser().fit(X.drop(columns=["input.weight_setting"]), mass_change=mu)
    with pytest.raises(ValueError, match="needs the training runs' mass_change"):
        PhysicsNormaliser().fit(X)
    with pytest.raises(ValueError, match=r"mass_change has shape \(3,\), expected \(600,\)"):
        PhysicsNormaliser().fit(X, mass_change=[0.0, 0.1, 0.2])
    with pytest.raises(TypeError, match="pass a pandas DataFrame"):
        PhysicsNormaliser().fit(X.to_numpy(), mass_change=mu)
    bad = X.copy()
    bad["input.weight_setting"] = -1.0
    with pytest.raises(ValueError, match="positive fraction"):
        PhysicsNormaliser().fit(bad, mass_change=mu)


def test_side_information_reaches_the_steps_that_take_it():
    groups, mass = np.arange(4), np.zeros(4)
    assert set(group_fit_params(make_hgb(), groups, mass)) == {"physics__mass_change"}
    assert set(group_fit_params(make_mlp(physics=True), groups, mass)) == {"physics__mass_change", "clf__groups"}
    assert group_fit_params(make_svm(), groups, mass) == {}
    assert set(group_fit_params(make_mlp(), groups)) == {"clf__groups"}


def _soft_or_healthy(n, mu_range, temp_range, seed):
    """Screens whose isolators are healthy ("none") or all 20 % softer ("all", f x sqrt(0.8)).

    A rubber mount at 40 °C is itself 19 % softer than at 12 °C, so the raw frequency mixes the
    fault with the temperature and the build-up; the normalised one holds only the fault.
    """
    rng = np.random.default_rng(seed)
    kind = rng.choice(list(ALPHA), n)
    mu = rng.uniform(*mu_range, n)
    X = _screens(n, mu, rng.uniform(*temp_range, n), rng.uniform(0.8, 1.0, n), kind, rng)
    soft = rng.random(n) < 0.5
    for col in ("stop.F1R_z.peak1.freq", "stop.F1R_z.peak1.width"):
        X.loc[soft, col] *= np.sqrt(0.8)
    return X, np.where(soft, "all", "none"), mu


def test_hgb_pipeline_carries_the_fault_beyond_the_training_nuisances():
    """Trained at 10-40 °C and 0-15 % build-up, scored at 40-55 °C and 15-25 %: through the
    normaliser the trees read the hotter, heavier screens right; on the raw features, which leave
    the training range, they cannot (measured 0.998 against 0.63)."""
    X, y, mu = _soft_or_healthy(600, (0.0, 0.15), (10.0, 40.0), seed=0)
    far, y_far, _ = _soft_or_healthy(400, (0.15, 0.25), (40.0, 55.0), seed=1)
    scores = {}
    for name, physics in (("normalised", {"alpha_per_c": ALPHA}), ("raw", None)):
        model = make_hgb(physics=physics, max_iter=50)
        model.fit(X, y, **group_fit_params(model, None, mu))
        assert np.mean(model.predict(X) == y) == 1.0
        scores[name] = np.mean(model.predict(far) == y_far)
    assert scores["normalised"] >= 0.97 and scores["raw"] <= 0.8, scores


def test_orbit_inclination_is_an_axis(training):
    X, mu = training
    pn = PhysicsNormaliser(alpha_per_c=ALPHA).fit(X, mass_change=mu)
    rows = X.iloc[:2].copy()
    rows["steady.F1R.orbit_angle"] = [89.0, -89.0]          # 2° apart as axes
    out = pn.transform(rows)
    np.testing.assert_allclose(out["phys.steady.F1R.orbit_angle_cos2"], np.cos(np.deg2rad(178.0)))
    np.testing.assert_allclose(out["phys.steady.F1R.orbit_angle_sin2"], [np.sin(np.deg2rad(178.0)),
                                                                         -np.sin(np.deg2rad(178.0))])
    # Wrapping the angle by 180° leaves the mass estimate alone.
    wrapped = X.iloc[:50].copy()
    wrapped[[f"steady.{c}.orbit_angle" for c in CORNERS]] -= 180.0
    np.testing.assert_allclose(pn.log_mass_ratio(wrapped), pn.log_mass_ratio(X.iloc[:50]), atol=1e-9)
