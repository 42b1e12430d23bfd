"""The pair_reference stage refuses a campaign record that is not a healthy screen of its kind."""

import pandas as pd
import pytest

from pipeline.stages.pair_reference import check_records


def campaign():
    return pd.DataFrame({"config": [2, 2, 3, 5, 9], "isolator_kind": ["resatec", "resatec", "resatec", "coil", "rubber"],
                         "fault_corner": ["none", "none", "F2R", "none", "none"]})


def test_a_healthy_config_of_its_own_kind_is_a_record_and_an_absent_kind_needs_none():
    check_records(campaign(), {"resatec": 2, "coil": 5, "rubber": 9})
    check_records(campaign()[lambda t: t["isolator_kind"] == "resatec"], {"resatec": 2, "coil": 5, "rubber": 8})


@pytest.mark.parametrize("configs, message", [
    ({"resatec": 3}, r"configs.resatec: config 3 is not healthy \(fault \['F2R'\]\)"),
    ({"coil": 2}, r"configs.coil: config 2 has \['resatec'\] isolators"),
    ({"rubber": 8}, "configs.rubber: config 8 is not in the campaign"),
])
def test_a_record_that_is_faulty_of_another_kind_or_absent_is_refused_by_name(configs, message):
    with pytest.raises(ValueError, match=message):
        check_records(campaign(), configs)
