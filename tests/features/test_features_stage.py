"""The features stage's reading of campaign metadata."""

from pipeline.stages.features import _kind_of


def test_isolator_kind_comes_from_the_measurements_own_metadata():
    assert _kind_of({"F1R": {"kind": "Resatec"}, "F2L": {"kind": "Resatec"}}) == "resatec"
    assert _kind_of({"F1R": "coil spring", "F1L": "coil spring"}) == "coil"
    assert _kind_of({"F1R": {"kind": "rubber buffer"}}) == "rubber"
    # nothing to go on: unknown, which the model reads as NaN input.type_* columns
    assert _kind_of(None) is None and _kind_of({"F1R": {"kind": "air spring"}}) is None
