"""The linear-rig study: configs 2 and 3 recorded on the virtual rig with a linear Resatec.

The config3-model study found that config 3's fault reads F2R wherever the training model's
physics holds, under its own test card or built as the rig builds it.  What the rig has and the
training model lacks is chiefly the Resatec's force law: a preloaded softplus whose tangent falls
steeply as a corner rises (:mod:`pipeline.rig.isolators`), with the old mount's smaller shape
length making it the more nonlinear one.  This writes configs 2 and 3 on the rig twice, through
the campaign, ingest and features code of the DVC stages into a scratch folder:

- ``as configured``: the rig as shipped, the control; it must give the evaluate stage's readings;
- ``linear Resatec``: every Resatec on the rig's ``linear`` law (``F = kz d``, the same tangent
  at the operating point; :func:`pipeline.rig.isolators.at_operating_point` leaves it be), all
  else as configured, drives, sensors and temperatures included.

Each test is read against config 2's cold record *of its own rig*, by the shipped ``hgb_ref`` and
``hgb``.  If config 3 reads F2R on the linear rig, the force law is what hides it.

``python -m pipeline.bench linear-rig`` writes ``reports/bench/linear-rig.json``.  A model study,
run by hand; no DVC stage.  About 4 minutes on 2 cores.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

CONFIGS = (2, 3)
VARIANTS = {
    "as configured": [],
    "linear Resatec": ["campaign.isolator_types.resatec_new.law=linear", "campaign.isolator_types.resatec_old.law=linear"],
}


def record_campaign(overrides: list[str], folder: Path):
    """Configs ``CONFIGS`` written, ingested and feature-extracted under ``folder``: the operational,
    labelled tests as the features stage's campaign table lays them out."""
    from pipeline.config import compose, to_dict
    from pipeline.features.config import FeatureConfig
    from pipeline.stages import campaign as campaign_stage
    from pipeline.stages import ingest as ingest_stage
    from pipeline.stages.features import campaign_table

    cfg = compose([f"paths.raw={folder / 'raw'}", f"paths.measurements={folder / 'measurements'}",
                   f"campaign.configs_to_write=[{','.join(map(str, CONFIGS))}]", "campaign.ifm.configs=[]", *overrides])
    campaign_stage.run(cfg)
    ingest_stage.run(cfg)
    c = to_dict(cfg)
    t = campaign_table(folder / "measurements", FeatureConfig.from_dict(c["features"]))
    return t[(t["kind"] == "operational") & t["fault_corner"].notna()].reset_index(drop=True)


def against_record(table, c: dict, features: list[str]):
    """A rig's Resatec tests beside the record of its healthy Resatec config (``reference.campaign``),
    in the ``features`` a reference model reads."""
    from pipeline.reference.pairing import pair_campaign, split_columns

    rc = c["reference"]["campaign"]
    return pair_campaign(table, {"resatec": int(rc["configs"]["resatec"])}, str(rc["condition"]),
                         split_columns(features)[0])


def run() -> dict:
    from pipeline.config import compose, to_dict
    from pipeline.paths import resolve
    from pipeline.stages.evaluate import campaign_report, load_trained, score_rows, unscorable

    c = to_dict(compose([]))
    ev = c.get("evaluate") or {}
    models = resolve(c["paths"]["models"])
    out: dict = {"configs": list(CONFIGS), "variants": {}}
    for variant, overrides in VARIANTS.items():
        t0 = time.perf_counter()
        with tempfile.TemporaryDirectory(prefix="linear-rig-") as tmp:
            table = record_campaign(overrides, Path(tmp))
        res: dict = {"overrides": overrides, "n_tests": len(table), "seconds": time.perf_counter() - t0}
        for name in ("hgb_ref", "hgb"):
            est, meta = load_trained(models, name)
            feats = meta["features"]
            t = table
            if name == "hgb_ref":
                t = against_record(table, c, feats)
            ok = ~unscorable(t, feats, float(ev.get("max_nan_fraction", 0.5)))
            per_config, _ = campaign_report(t, score_rows(est, t, feats), ok)
            res[name] = per_config.replace({np.nan: None}).to_dict(orient="records")
            for r in res[name]:
                print(f"{variant}, {name}: config {r['config']} (truth {r['truth']}) reads {r['predicted']}, "
                      f"truth rank {r['rank_of_truth']}, test accuracy {r['test_accuracy']:.2f}", flush=True)
        out["variants"][variant] = res
    return out
