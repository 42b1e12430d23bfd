"""The softplus-reference study: the reference locator trained on the rig's Resatec force law.

The linear-rig study found that the rig's Resatec force law is what hides config 3 (on a rig with
a linear Resatec, config 3 reads F2R).  Training on that law (``scenarios.resatec_law=softplus``:
the rig's preloaded mount in the training engine, :func:`pipeline.dynamics.contact.softplus_laws`)
was tried before the commissioning reference existed, for ``hgb`` alone: hold-out 0.848 against
0.893, campaign 7 of 9 with configs 2 and 3 undecided (README).  This asks it of ``hgb_ref``: a
training-model variant study (:mod:`pipeline.bench.variant_sets`) whose variant is the softplus
law for the training runs, their hold-out and their records alike.

The rule, fixed before the first figure, is the variant studies' (:func:`pipeline.bench.variant_sets.earns`):
config 3's truth first, no fewer configs' truth first than the control, and a hold-out macro-F1 at
most 0.01 below the control's (its hold-out has the softplus law too).  Then it earns the full
repro (``dvc exp run -S scenarios.resatec_law=softplus``, about 4 h).

``python -m pipeline.bench softplus-reference`` writes ``reports/bench/softplus-reference.json``.
A model study, run by hand; no DVC stage.  About 30 minutes on 2 cores (8 800 runs, a third of
them Resatec runs at ~1.6 times the linear engine's cost, and two fits).
"""

from __future__ import annotations

OVERRIDES = ("scenarios.resatec_law=softplus",)


def run() -> dict:
    from pipeline.bench.variant_sets import BASE, control, earns, report, variant
    from pipeline.config import compose, to_dict
    from pipeline.paths import resolve
    from pipeline.stages.evaluate import load_trained

    base = to_dict(compose(list(BASE)))
    _, meta = load_trained(resolve(base["paths"]["models"]), "hgb_ref")
    out: dict = {}
    out["control"], campaign = control(base, meta)
    report("control (linear Resatec law in training)", out["control"])
    out["softplus"], c = variant(list(OVERRIDES), meta, campaign)
    assert c["scenarios"]["resatec_law"] == "softplus"
    report("softplus Resatec law in training", out["softplus"])
    out["earns_a_full_repro"] = earns(out["control"], out["softplus"])
    return out
