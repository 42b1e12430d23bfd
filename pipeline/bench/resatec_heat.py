"""The Resatec heat study: the training model with the rig's temperature coefficient for the Resatec.

Two parts of screenwatch read the Resatec's heat response off the thesis's Table 8 and disagree:
the scenarios' temperature model (``scenarios.temperature.alpha_per_c.resatec`` = 0.0037 /degC,
from the RBM 1-2 frequency ratios through ``f ~ sqrt(k)``) and the virtual rig's 6-DOF hot fit
of config 2 (:func:`rig_coefficient`: 0.0058 /degC, the mean over the corners of
``(1 - kz_hot / kz_cold) / (T_hot - T_cold)``).  For the rubber they agree (0.0069 both).  The
config3-model study found that the rig's coefficient turns config 3's hot card from F2R to F1L.

This is a training-model variant study (:mod:`pipeline.bench.variant_sets`: 6 000 runs, their
hold-out and records, ``hgb_ref`` fitted and scored, against the same 2 000 scenarios as shipped)
whose variant is the rig's coefficient for the stiffness (the physics normaliser follows it: its
``alpha_per_c`` is the scenarios'; the damping keeps its own coefficient, since the rig's damping
does not follow temperature at all and the study changes one thing).

The rule, fixed before the first figure (:func:`pipeline.bench.variant_sets.earns`): the rig's
coefficient earns a full resimulation if the variant ranks config 3's truth first, ranks at least
as many configs' truth first as the control, and its hold-out macro-F1 is at most 0.01 below the
control's.  The coefficient is the rig's
calibration to Table 8, set before any campaign score was seen; no campaign figure chooses it.

``python -m pipeline.bench resatec-heat`` writes ``reports/bench/resatec-heat.json``.
A model study, run by hand; no DVC stage.  About 25 minutes on 2 cores (8 800 runs, two fits).
"""

from __future__ import annotations

import numpy as np


def rig_coefficient(twin: dict, campaign: dict, config: int = 2) -> float:
    """The rig's Resatec stiffness coefficient, 1/degC, from the calibrated twin's cold and hot fits of ``config``.

    ``twin``: ``conf/campaign/calibrated_twin.yaml`` (``configs.<n>.<cond>.corners.<corner>.kz``);
    ``campaign``: the ``campaign`` node (Table 6's corner temperatures).
    """
    from pipeline.names import CORNERS

    fits, temps = twin["configs"][config], campaign["configs"][config]
    vals = [(1.0 - float(fits["hot"]["corners"][k]["kz"]) / float(fits["cold"]["corners"][k]["kz"]))
            / (float(temps["hot"]["temperatures"][k]) - float(temps["cold"]["temperatures"][k])) for k in CORNERS]
    return float(np.mean(vals))


def run() -> dict:
    import yaml

    from pipeline.bench.variant_sets import BASE, control, earns, report, variant
    from pipeline.config import compose, to_dict
    from pipeline.paths import repo_root, resolve
    from pipeline.stages.evaluate import load_trained

    base = to_dict(compose(list(BASE)))
    twin = yaml.safe_load((repo_root() / base["campaign"]["twin_table"]).read_text())
    alpha = round(rig_coefficient(twin, base["campaign"]), 4)
    _, meta = load_trained(resolve(base["paths"]["models"]), "hgb_ref")
    out: dict = {"alpha_shipped": float(base["scenarios"]["temperature"]["alpha_per_c"]["resatec"]), "alpha_rig": alpha}
    print(f"Resatec coefficient: shipped {out['alpha_shipped']} /degC, rig {alpha} /degC", flush=True)
    out["control"], campaign = control(base, meta)
    report("control (shipped coefficient)", out["control"])
    var, c = variant([f"scenarios.temperature.alpha_per_c.resatec={alpha}"], meta, campaign)
    assert c["model"]["estimator"]["physics"]["alpha_per_c"]["resatec"] == alpha, "the normaliser must follow the scenarios"
    out["rig_coefficient"] = var
    report(f"rig coefficient {alpha}", var)
    out["earns_a_resimulation"] = earns(out["control"], var)
    return out
