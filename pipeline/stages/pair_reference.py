"""``screenwatch pair-reference`` / DVC stage ``pair_reference``: each test beside its reference.

Writes ``data/paired/sim.parquet`` (the simulated training and hold-out tests, each with its
scenario's reference run as ``ref.<feature>``), ``data/paired/campaign.parquet`` (each
campaign test with its isolator kind's commissioning record, ``reference.campaign``) and
``data/paired/pairing.json`` (what was paired and what was dropped).  The layout is the
features stage's, so ``paths=paired`` trains on it unchanged; evaluate reads it from
``paths.paired`` for a model read against the reference.
"""

from __future__ import annotations

import json

import pandas as pd

from pipeline.config import to_dict
from pipeline.io.atomic import atomic_path, write_text
from pipeline.learn.features import feature_columns
from pipeline.paths import resolve
from pipeline.reference.pairing import pair_campaign, pair_simulated


def check_records(campaign: pd.DataFrame, configs: dict) -> None:
    """The record config of each isolator kind the campaign has must be a healthy config of that kind.

    A kind the campaign lacks needs no record (``campaign=small`` writes Resatec configs only).

    Raises
    ------
    ValueError
        Naming the ``reference.campaign.configs`` entry that is absent, of another kind, or
        faulty: a record of a faulty screen would read its healthy configs as faults.
    """
    present = set(campaign["isolator_kind"].astype(str))
    for kind, no in configs.items():
        if str(kind) not in present:
            continue
        rows = campaign[campaign["config"] == int(no)]
        if rows.empty:
            raise ValueError(f"reference.campaign.configs.{kind}: config {no} is not in the campaign")
        kinds, truth = set(rows["isolator_kind"].astype(str)), set(rows["fault_corner"].astype(str))
        if kinds != {str(kind)}:
            raise ValueError(f"reference.campaign.configs.{kind}: config {no} has {sorted(kinds)} isolators")
        if truth != {"none"}:
            raise ValueError(f"reference.campaign.configs.{kind}: config {no} is not healthy (fault {sorted(truth)}); "
                             "a commissioning record is a healthy screen")


def run(cfg) -> dict:
    c = to_dict(cfg)
    feats, out = resolve(c["paths"]["features"]), resolve(c["paths"]["paired"])
    ref_path = resolve(c["paths"]["reference"]) / "runs.parquet"
    if not ref_path.exists():
        raise FileNotFoundError(f"{ref_path}: no reference runs (run the simulate_reference stage first)")
    sim, refs = pd.read_parquet(feats / "sim.parquet"), pd.read_parquet(ref_path)
    datasets = list(c["reference"]["datasets"])
    tests = sim[sim["dataset"].isin(datasets) & (sim["error"] == "")].reset_index(drop=True)
    features = [f for f in feature_columns(tests) if f != "nan_reasons" and f in refs.columns]
    paired, report = pair_simulated(tests, refs, features)
    with atomic_path(out / "sim.parquet") as tmp:
        paired.to_parquet(tmp, index=False)
    camp_path = feats / "campaign.parquet"
    if camp_path.exists():
        rc = c["reference"]["campaign"]
        camp = pd.read_parquet(camp_path)
        check_records(camp, rc["configs"])
        camp = pair_campaign(camp, rc["configs"], str(rc["condition"]), features)
        with atomic_path(out / "campaign.parquet") as tmp:
            camp.to_parquet(tmp, index=False)
        report["campaign"] = {"n_tests": len(camp), "records": {k: int(v) for k, v in rc["configs"].items()},
                              "condition": rc["condition"]}
    report["n_features"] = len(features)
    write_text(out / "pairing.json", json.dumps(report, indent=1) + "\n")
    print(f"pair-reference: {report['n_paired']} of {report['n_tests']} simulated tests paired "
          f"({len(report['dropped'])} scenarios dropped: their reference failed), "
          f"{report.get('campaign', {}).get('n_tests', 0)} campaign tests; {len(features)} features; wrote {out}")
    return report
