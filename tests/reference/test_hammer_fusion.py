"""The hammer-fusion study's own pieces: labelling identified modes by shape, the heat shift, the
simulator's end signature, EMA on a simulated hammer record, and the fusion arithmetic."""

import dataclasses

import numpy as np
import pandas as pd
import pytest

from pipeline.bench.hammer_fusion import (END_OF, ENDS, HammerFused, exact_frequencies, heat_shift,
                                          identification_noise, label_modes, with_shifts)

CHANNELS = ["F1R_z", "F1R_x", "F1L_z", "F2R_z", "F2R_x", "F2L_z", "F2L_x"]     # the rig's ICP hammer record


def shape(z, x=(0.0, 0.0, 0.0)):
    """A column in ``CHANNELS`` order from the four z values (F1R, F1L, F2R, F2L) and three x values."""
    return np.array([z[0], x[0], z[1], z[2], x[1], z[3], x[2]])


def test_modes_are_labelled_by_their_shape_not_their_order():
    shapes = np.column_stack([
        shape([-0.5, 0.5, -0.5, 0.5]),                      # left against right: roll, neither
        shape([0.1, 0.1, -0.2, -0.2], [0.6, 0.5, 0.5]),     # mostly fore-aft x: neither
        shape([0.4, 0.4, 0.6, 0.6], [0.1, 0.1, 0.1]),       # bounce
        shape([0.55, 0.55, -0.3, -0.3], [-0.25, -0.25, -0.25]),   # pitch (F1 against F2), some x
    ])
    got = label_modes(np.array([3.4, 3.8, 5.6, 9.2]), shapes, CHANNELS)
    assert got == {"z": 5.6, "pitch": 9.2}
    # the same modes in another order give the same reading
    order = [3, 1, 0, 2]
    assert label_modes(np.array([3.4, 3.8, 5.6, 9.2])[order], shapes[:, order], CHANNELS) == got


def test_a_mode_is_left_unlabelled_below_the_pattern_or_the_vertical_share():
    # cos with the bounce pattern (0.9 + 0.1 + 0.9 + 0.1) / (2 |z|) = 2 / (2 * 1.2806) = 0.78 < 0.9
    skew = shape([0.9, 0.1, 0.9, 0.1])
    # in phase, but three quarters of the norm is horizontal
    flat = shape([0.25, 0.25, 0.25, 0.25], [0.5, 0.5, 0.5])
    got = label_modes(np.array([5.0, 6.0]), np.column_stack([skew, flat]), CHANNELS)
    assert np.isnan(got["z"]) and np.isnan(got["pitch"])
    # a record without one corner's vertical channel labels nothing
    lacking = [c if c != "F2L_z" else "F2L_y" for c in CHANNELS]
    got = label_modes(np.array([5.6]), shape([0.4, 0.4, 0.6, 0.6])[:, None], lacking)
    assert np.isnan(got["z"])


def test_the_heat_shift_is_half_the_log_of_the_stiffness_ratio():
    alpha = {"resatec": 0.0037, "coil": 0.0, "rubber": 0.0069}
    got = heat_shift(["resatec", "rubber", "coil"], [40.0, 30.0, 50.0], [12.0, 20.0, 10.0], alpha)
    want = [0.5 * np.log((1 - 0.0037 * 28) / 1.0), 0.5 * np.log((1 - 0.0069 * 18) / (1 - 0.0069 * 8)), 0.0]
    np.testing.assert_allclose(got, want, rtol=1e-12)


@pytest.fixture(scope="module")
def resatec_screen():
    from pipeline.config import compose, to_dict
    from pipeline.presets import load_presets
    from pipeline.scenarios import sample_runs
    from pipeline.scenarios.realise import SimContext

    c = to_dict(compose(["scenarios.n_runs=30"]))
    sc = c["scenarios"]
    ctx = SimContext(base={k: c[k] for k in ("screen", "exciter", "envelope", "sim")},
                     presets=load_presets(sorted(set(sc["presets"]))), scenarios=sc)
    spec = next(s for s in sample_runs(sc, "training") if s.preset.endswith("config2_cold"))
    clean = dataclasses.replace(spec, dk=(0.0,) * 4, dkx=(0.0,) * 4, scatter=(0.0,) * 4, mass_change=0.0,
                                cg_shift_x=0.0, cg_shift_z=0.0)
    return c, ctx, clean


def test_a_stiffer_rear_corner_raises_the_bounce_more_and_a_front_one_the_pitch(resatec_screen):
    _, ctx, clean = resatec_screen
    specs = [clean]
    for i in range(4):
        dk = [0.0] * 4
        dk[i] = 0.1
        specs.append(dataclasses.replace(clean, dk=tuple(dk), dkx=tuple(dk)))
    specs.append(dataclasses.replace(clean, dk=(0.1,) * 4, dkx=(0.1,) * 4))
    f = exact_frequencies(specs, ctx)
    r = f[1:] / f[0] - 1.0                    # per case: (bounce, pitch)
    front, rear, every = r[:2], r[2:4], r[4]
    assert (rear[:, 0] > 1.5 * rear[:, 1]).all() and (front[:, 1] > 1.5 * front[:, 0]).all()
    # all four +10 %: every frequency as sqrt(1.1)
    np.testing.assert_allclose(every, np.sqrt(1.1) - 1.0, rtol=1e-9)


def test_ema_of_a_simulated_hammer_record_finds_bounce_and_pitch_within_half_a_percent(resatec_screen):
    from pipeline.features.config import FeatureConfig

    c, ctx, clean = resatec_screen
    got = identification_noise([clean], ctx, FeatureConfig.from_dict(c["features"]), c["campaign"]["hammer"],
                               noise_rms=0.0098)
    for m in ("z", "pitch"):
        assert got[m]["n"] == 1 and got[m]["rms"] < 0.005


class Fixed:
    """A fitted 'locator' whose probabilities are a column of the table."""

    classes_ = np.array(["F1L", "F1R", "F2L", "F2R", "all", "none"])

    def predict_proba(self, X):
        return np.tile(np.array([0.24, 0.02, 0.04, 0.07, 0.36, 0.27]), (len(X), 1))


def end_table(n, rng, back_shift=0.0):
    """Rows of one kind and temperature; the fault end sets the bounce-over-pitch shift."""
    y = rng.choice(["none", "F1R", "F1L", "F2R", "F2L", "all"], n)
    z = np.where([END_OF[v] == "back" for v in y], 0.01, 0.0) + np.where(y == "all", 0.03, 0.0)
    p = np.where([END_OF[v] == "front" for v in y], 0.01, 0.0) + np.where(y == "all", 0.03, 0.0)
    t = pd.DataFrame({"input.type_resatec": 1.0, "input.type_coil": 0.0, "input.type_rubber": 0.0,
                      "input.iso_temp_c": 12.0, "ref.input.iso_temp_c": 12.0, "fault_corner": y,
                      "hammer.z.freq": 5.0 * np.exp(z + 0.001 * rng.standard_normal(n)), "ref.hammer.z.freq": 5.0,
                      "hammer.pitch.freq": 9.0 * np.exp(p + 0.001 * rng.standard_normal(n)), "ref.hammer.pitch.freq": 9.0})
    return with_shifts(t)


def test_fusion_multiplies_by_the_ends_likelihood_ratio_and_leaves_a_test_without_hammer_alone():
    rng = np.random.default_rng(0)
    train = end_table(3000, rng)
    fused = HammerFused(Fixed(), [], {"resatec": 0.0037}).fit(train, train["fault_corner"])
    assert set(fused.prior_) == set(ENDS)
    test = end_table(4, rng).assign(**{"hammer.z.freq": 5.0 * np.exp(0.01), "hammer.pitch.freq": 9.0})
    test = with_shifts(test)
    test.loc[3, "hammer.z.freq"] = np.nan
    test = with_shifts(test)
    E = fused.end_proba(test)
    assert np.isnan(E[3]).all() and (E[:3, ENDS.index("back")] > 0.9).all()
    P = fused.predict_proba(test)
    base = Fixed().predict_proba(test)
    np.testing.assert_array_equal(P[3], base[3])
    w = np.array([E[0, ENDS.index(END_OF[c])] / fused.prior_[END_OF[c]] for c in Fixed.classes_])
    np.testing.assert_allclose(P[0], base[0] * w / (base[0] * w).sum(), rtol=1e-12)
    # a rear reading puts the rear corner the locator favours (F2R) first, over its `all` and `none`
    assert fused.predict(test)[0] == "F2R"
