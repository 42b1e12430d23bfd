"""The rig-effects study: which of the rig's effects beyond the Resatec law moves config 3's cold tests?

The softplus-config3 study trained ``hgb_ref`` on the rig's Resatec law and found that it reads
config 3's cold card in the training engine as F2R in every test, but the rig's cold config 3 as
F1L, with F2R second.  So on the rig something besides the law moves the cold tests.  This
study switches off, one at a time and then all together, three effects that a Resatec screen
feels on the rig:

- ``campaign.twin.tangential``: the weights' tangential force ``S Phi''``, which drives the
  see-saw coast-down; the training engine's exciter has no such term;
- ``campaign.twin.lateral``: the lateral forcing of motors out of step; the training engine has
  it too (6-DOF side motors), but the rig's motors slip by the rig's own drive dynamics;
- ``campaign.scatter.temperature_drift_c``: the mounts warming (cold) or cooling (hot) over the
  five repetitions of a card.  The card carries the drift, and the cold tests drift away from
  the cold record, by up to 3 degC at the fifth repetition.

Each rig variant writes configs 2 and 3 through the campaign, ingest and features code
(:func:`pipeline.bench.linear_rig.record_campaign`). Its config 3 is read against config 2's cold
record *of the same rig* by two models: the softplus variant's ``hgb_ref`` (fitted here as in
the softplus-config3 study: the same draws and fit, so it reproduces that study's 0.804) and the
shipped ``hgb_ref``.

The reading was fixed before the first figure. An effect *moves the cold tests* if, with it
switched off, the softplus-trained model ranks F2R first on config 3's cold tests. As
configured, it ranks F2R second.

``python -m pipeline.bench rig-effects`` writes ``reports/bench/rig-effects.json``.  A model
study, run by hand; no DVC stage.  About 35 minutes on 2 cores.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

VARIANTS: dict[str, list[str]] = {
    "as configured": [],
    "no tangential weight force": ["campaign.twin.tangential=false"],
    "no lateral forcing": ["campaign.twin.lateral=false"],
    "no temperature drift over repetitions": ["campaign.scatter.temperature_drift_c.cold=0.0",
                                              "campaign.scatter.temperature_drift_c.hot=0.0"],
}
VARIANTS["none of the three"] = [o for v in list(VARIANTS.values())[1:] for o in v]


def moves_the_cold_tests(reading: dict) -> bool:
    """The reading above: F2R ranked first on config 3's cold tests by the softplus-trained model."""
    return reading["softplus_trained"]["cold"][3]["rank_of_truth"] == 1


def run() -> dict:
    from pipeline.bench.linear_rig import against_record, record_campaign
    from pipeline.bench.softplus_config3 import by_condition, fit_softplus_locator, print_reading
    from pipeline.bench.variant_sets import BASE
    from pipeline.config import compose, to_dict
    from pipeline.paths import resolve
    from pipeline.stages.evaluate import load_trained, paired_tables

    base = to_dict(compose(list(BASE)))
    ev = base.get("evaluate") or {}
    shipped, meta = load_trained(resolve(base["paths"]["models"]), "hgb_ref")
    _, campaign = paired_tables(resolve(base["paths"]["features"]))
    res, est = fit_softplus_locator(base, meta, campaign)
    out: dict = {"softplus_trained_holdout_macro_f1": res["holdout_macro_f1"],
                 "softplus_trained_campaign_truth_ranked_first": res["campaign_truth_ranked_first"], "variants": {}}
    for name, overrides in VARIANTS.items():
        t0 = time.perf_counter()
        with tempfile.TemporaryDirectory(prefix="rig-effects-") as tmp:
            table = record_campaign(overrides, Path(tmp))
        paired = against_record(table, base, meta["features"])
        reading = {"overrides": overrides, "n_tests": len(table), "seconds": time.perf_counter() - t0,
                   "softplus_trained": by_condition(est, paired, meta["features"], ev),
                   "shipped": by_condition(shipped, paired, meta["features"], ev)}
        reading["moves_the_cold_tests"] = moves_the_cold_tests(reading)
        for model in ("softplus_trained", "shipped"):
            print_reading(f"{name}, {model}", reading[model])
        out["variants"][name] = reading
    return out
