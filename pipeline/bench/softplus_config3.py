"""Config 3 under the rig's Resatec law, inside the training engine: readable at all?

Two studies bracket config 3's miss.  On a rig whose Resatec is linear, config 3 reads F2R (the
linear-rig study); with the rig's softplus law in the *training engine*, the config 3 cards of the
config3-model study read ``all`` for the shipped ``hgb_ref`` (cold, F2R third), as the campaign does.
So the law alone hides the fault, and the engines agree on it.  The softplus-reference study then
trained ``hgb_ref`` on that law and still missed config 3 on the rig.  What it did not ask: does a
locator trained on the law read config 3 *in the world it was trained in*?

This study fits ``hgb_ref`` on the softplus variant set (:mod:`pipeline.bench.variant_sets`:
6 000 runs, 600 hold-out runs, a record per scenario, all with ``scenarios.resatec_law=softplus``)
and reads the config3-model cards simulated with the same law
(:func:`pipeline.bench.config3_model.simulate_cards`), beside the shipped (linear-trained) ``hgb_ref``
on the same cards as the control.  Its own hold-out and campaign figures repeat the
softplus-reference study's (the same draws, the same fit).

The reading, fixed before the first figure: config 3's +10 % old Resatec is *readable under the
law* if the softplus-trained ``hgb_ref`` ranks F2R first on both the cold and the hot card at the
model's own heat coefficient (``cold, alpha 0.0037`` and ``hot, alpha 0.0037``: cards with the physics
it was trained on).  Readable: what is left on the rig is the rig's remaining differences and the
training set's size, and the full softplus repro is the next step.  Not readable: under the
nonlinear law the run-down features do not carry a +10 % change at one Resatec corner at this
training size, and the campaign goal needs another witness.

``python -m pipeline.bench softplus-config3`` writes ``reports/bench/softplus-config3.json``.  A model
study, run by hand; no DVC stage.  About 30 minutes on 2 cores.
"""

from __future__ import annotations

OVERRIDES = ("scenarios.resatec_law=softplus",)
OWN_WORLD = ("cold, alpha 0.0037", "hot, alpha 0.0037")


def readable(cards: dict) -> bool:
    """The reading above: F2R ranked first on both of the cards with the model's own physics."""
    return all(cards[tag]["rank_of_truth"] == 1 for tag in OWN_WORLD)


def by_condition(est, campaign, features: list[str], ev: dict) -> dict:
    """The campaign read as ``evaluate`` reads it, cold and hot tests apart: per condition and config,
    the verdict, the truth's rank and its mean probability."""
    from pipeline.stages.evaluate import campaign_report, score_rows, unscorable

    out: dict = {}
    for cond, t in campaign.groupby("condition"):
        t = t.reset_index(drop=True)
        ok = ~unscorable(t, features, float(ev.get("max_nan_fraction", 0.5)))
        per_config, _ = campaign_report(t, score_rows(est, t, features), ok)
        out[str(cond)] = {int(r["config"]): {"predicted": r["predicted"], "rank_of_truth": r["rank_of_truth"],
                                             "p_truth": round(float(r.get(f"p_{r['truth']}", float("nan"))), 4)}
                          for r in per_config.to_dict(orient="records")}
    return out


def fit_softplus_locator(base: dict, meta: dict, campaign) -> tuple[dict, object]:
    """``hgb_ref`` fitted on the softplus variant set (the softplus-reference study's draws and fit):
    its variant result and the fitted estimator.  Refitted by each study that needs it: the set
    reproduces from its seeds, and a scratch model on disk would outlive the code that made it."""
    from pipeline.bench.variant_sets import configured_model, report, variant

    est = configured_model(base)
    res, c = variant(list(OVERRIDES), meta, campaign, est)
    assert c["scenarios"]["resatec_law"] == "softplus"
    report("softplus-trained hgb_ref", res)
    if res["features_lacking"]:                     # the fit's columns must be the shipped model's
        raise RuntimeError(f"the softplus set lacks {res['features_lacking']} of the shipped features")
    return res, est


def print_reading(name: str, reading: dict) -> None:
    """One line per condition of a :func:`by_condition` reading: configs 2 and 3."""
    for cond, v in reading.items():
        print(f"{name} {cond}: config 2 {v[2]['predicted']}, config 3 {v[3]['predicted']} "
              f"(F2R rank {v[3]['rank_of_truth']}, p {v[3]['p_truth']})", flush=True)


def run() -> dict:
    from pipeline.bench.config3_model import read_cards, simulate_cards
    from pipeline.bench.variant_sets import BASE
    from pipeline.config import compose, to_dict
    from pipeline.paths import resolve
    from pipeline.stages.evaluate import load_trained, paired_tables

    base = to_dict(compose(list(BASE)))
    shipped, meta = load_trained(resolve(base["paths"]["models"]), "hgb_ref")
    _, campaign = paired_tables(resolve(base["paths"]["features"]))
    cards = simulate_cards(to_dict(compose([*BASE, *OVERRIDES])))
    out: dict = {"overrides": list(OVERRIDES), "own_world_cards": list(OWN_WORLD)}
    out["shipped_on_softplus_cards"] = read_cards(shipped, meta, cards, "shipped")
    res, est = fit_softplus_locator(base, meta, campaign)
    out["softplus_trained"] = {k: v for k, v in res.items() if k != "campaign"}
    out["softplus_trained"]["campaign_rank_of_truth"] = {int(r["config"]): r["rank_of_truth"] for r in res["campaign"]}
    out["softplus_trained_on_softplus_cards"] = read_cards(est, meta, cards, "softplus")
    out["readable_under_the_law"] = readable(out["softplus_trained_on_softplus_cards"])
    ev = base.get("evaluate") or {}
    out["campaign_by_condition"] = {"shipped": by_condition(shipped, campaign, meta["features"], ev),
                                    "softplus_trained": by_condition(est, campaign, meta["features"], ev)}
    for name, reading in out["campaign_by_condition"].items():
        print_reading(name, reading)
    print(f"readable under the law: {out['readable_under_the_law']}", flush=True)
    return out
