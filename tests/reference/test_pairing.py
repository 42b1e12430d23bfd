"""Each test beside its reference: simulated scenarios by (dataset, group), campaign configs by
their isolator kind's commissioning record (a median), with hand-computed answers."""

import numpy as np
import pandas as pd
import pytest

from pipeline.reference.pairing import attach, pair_campaign, pair_simulated, record, split_columns

F = ["stop.pitch_R.peak1.freq", "stop.pitch_R.peak1.mag"]


def sim_tests():
    return pd.DataFrame({"dataset": ["training"] * 3 + ["holdout"] * 2, "group": [0, 0, 1, 0, 1],
                         "fault_corner": ["F1R", "F1R", "none", "all", "F2L"],
                         F[0]: [10.0, 11.0, 12.0, 13.0, 14.0], F[1]: [1.0, 2.0, 3.0, 4.0, 5.0]})


def sim_refs():
    # the hold-out's group 0 is another scenario than the training's group 0
    return pd.DataFrame({"dataset": ["training", "training", "holdout", "holdout"], "group": [1, 0, 0, 1],
                         "error": ["", "", "", ""], F[0]: [9.1, 9.0, 8.0, 7.0], F[1]: [0.1, 0.0, 0.5, 0.7]})


def test_a_simulated_test_gets_its_own_scenarios_reference():
    paired, rep = pair_simulated(sim_tests(), sim_refs(), F)
    assert paired["ref." + F[0]].tolist() == [9.0, 9.0, 9.1, 8.0, 7.0]
    assert paired["ref." + F[1]].tolist() == [0.0, 0.0, 0.1, 0.5, 0.7]
    assert paired[F[0]].tolist() == sim_tests()[F[0]].tolist() and list(paired["fault_corner"]) == list(sim_tests()["fault_corner"])
    assert rep == {"n_tests": 5, "n_paired": 5, "dropped": []}


def test_a_failed_reference_drops_its_scenarios_tests_and_says_so():
    refs = sim_refs()
    refs.loc[1, "error"] = "integration diverged"            # training group 0
    paired, rep = pair_simulated(sim_tests(), refs, F)
    assert len(paired) == 3 and rep["n_paired"] == 3 and rep["dropped"] == [["training", "0"]]
    assert paired["ref." + F[0]].tolist() == [9.1, 8.0, 7.0]


def test_a_scenario_without_a_reference_or_with_two_is_refused():
    with pytest.raises(ValueError, match=r"1 scenarios have no reference run, e\.g\. \[\('holdout', 1\)\]"):
        pair_simulated(sim_tests(), sim_refs().iloc[:3], F)
    with pytest.raises(ValueError, match="2 reference runs share a \\(dataset, group\\)"):
        pair_simulated(sim_tests(), pd.concat([sim_refs(), sim_refs().iloc[[0]]]), F)


def test_a_record_is_the_feature_wise_median_and_keeps_an_all_nan_feature_nan():
    rows = pd.DataFrame({"a": [1.0, 3.0, 10.0], "b": [np.nan, 2.0, 4.0], "c": [np.nan] * 3})
    rec = record(rows, ["a", "b", "c", "d"])
    assert rec["a"] == 3.0 and rec["b"] == 3.0 and np.isnan(rec["c"]) and np.isnan(rec["d"])
    with pytest.raises(ValueError, match="at least one reference test"):
        record(rows.iloc[:0], ["a"])


def test_attach_broadcasts_one_record_and_refuses_misaligned_rows():
    t = pd.DataFrame({"a": [1.0, 2.0]}, index=[5, 7])
    out = attach(t, pd.Series({"a": 0.5}), ["a"])
    assert out.index.tolist() == [5, 7] and out["ref.a"].tolist() == [0.5, 0.5]
    with pytest.raises(ValueError, match="2 tests but 1 reference rows"):
        attach(t, pd.DataFrame({"a": [0.0]}), ["a"])


def test_split_columns_names_the_test_features_and_which_have_a_reference():
    assert split_columns(["x.a", "ref.x.a", "x.b", "ref.x.b"]) == (["x.a", "x.b"], ["x.a", "x.b"])
    # a column lost on one side only (all NaN there): the test feature stays, without its reference
    assert split_columns(["x.a", "ref.x.a", "x.b", "ref.x.c"]) == (["x.a", "x.b"], ["x.a"])
    with pytest.raises(ValueError, match="no ref.<feature> columns"):
        split_columns(["x.a"])


def campaign():
    rows = []
    for config, kind, truth in ((2, "resatec", "none"), (3, "resatec", "F2R"), (5, "coil", "none")):
        for cond in ("cold", "hot"):
            for rep in (1, 2, 3):
                for fam in ("ICP", "Dysinet"):
                    rows.append({"config": config, "isolator_kind": kind, "fault_corner": truth, "condition": cond,
                                 "repetition": rep, "sensor_family": fam, "kind": "operational",
                                 F[0]: 100 * config + 10 * (cond == "hot") + rep + (0.5 if fam == "ICP" else 0.0)})
    rows.append({**rows[0], "kind": "hammer", F[0]: -1e6})    # a hammer record is nobody's reference
    return pd.DataFrame(rows)


def test_a_campaign_test_is_read_against_its_kinds_cold_record_of_the_same_sensor_family():
    c = campaign()
    p = pair_campaign(c, {"resatec": 2, "coil": 5}, "cold", F)
    assert p.index.equals(c.index) and p[F[0]].equals(c[F[0]])
    ref = dict(zip(zip(p["config"], p["sensor_family"]), p["ref." + F[0]]))
    # median over repetitions 1-3 of the cold tests: 202 (Dysinet) and 202.5 (ICP)
    assert ref[(3, "Dysinet")] == 202.0 and ref[(3, "ICP")] == 202.5 and ref[(2, "ICP")] == 202.5
    assert ref[(5, "Dysinet")] == 502.0
    assert set(p["reference_config"]) == {2, 5} and np.isnan(p["ref." + F[1]]).all()


def test_a_campaign_kind_without_a_record_is_refused_by_name():
    with pytest.raises(ValueError, match=r"no commissioning config for isolator kind\(s\) \['coil'\]"):
        pair_campaign(campaign(), {"resatec": 2}, "cold", F)
    with pytest.raises(ValueError, match="config 3 has no warm operational ICP tests to be the resatec record"):
        pair_campaign(campaign(), {"resatec": 3, "coil": 5}, "warm", F)
