"""The features stage's reading of campaign metadata."""

import numpy as np
import pandas as pd

from pipeline.stages.features import _kind_of, mostly_nan_rows


def test_isolator_kind_comes_from_the_measurements_own_metadata():
    assert _kind_of({"F1R": {"kind": "Resatec"}, "F2L": {"kind": "Resatec"}}) == "resatec"
    assert _kind_of({"F1R": "coil spring", "F1L": "coil spring"}) == "coil"
    assert _kind_of({"F1R": {"kind": "rubber buffer"}}) == "rubber"
    # nothing to go on: unknown, which the model reads as NaN input.type_* columns
    assert _kind_of(None) is None and _kind_of({"F1R": {"kind": "air spring"}}) is None


def test_mostly_nan_counts_feature_columns_not_dotted_metadata():
    nan = np.nan
    t = pd.DataFrame({
        "temperatures.F1R": [20.0, 21.0, 22.0], "phases.start": [0.0, 0.0, 0.0],
        "run.F1R_z.peak1.freq": [4.1, nan, nan], "run.F1R_z.peak1.mag": [1.0, nan, 2.0],
        "run.F1R_z.psd_rms": [0.3, nan, nan],
    })
    features = ["run.F1R_z.peak1.freq", "run.F1R_z.peak1.mag", "run.F1R_z.psd_rms", "absent.column"]
    # rows 1 (3 of 3 NaN) and 2 (2 of 3); counted over all five dotted columns, row 2 is 2 of 5
    assert mostly_nan_rows(t, features) == 2
    assert mostly_nan_rows(t, features, share=0.7) == 1
    assert mostly_nan_rows(t, ["not.there"]) == 0
