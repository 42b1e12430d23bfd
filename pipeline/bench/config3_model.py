"""Config 3 in the training model: is its fault readable where the simulator's physics holds?

The campaign's config 3 (the old Resatec at F2R) is the one config ``hgb_ref`` misses: read
against config 2's cold record it reads ``all``.  Config 3 differs from config 2 by more than
its F2R mount: Table 6 has its three new mounts 6-7 degC warmer than F2R in the cold tests.
This study puts config 3's test card into the *training* model (the 6-DOF linear screen
``calibrated6/config2_cold``, the scenario temperature model) and scores the shipped
``hgb_ref`` and ``hgb`` on it:

- the record: config 2's cold tests, 5 runs per sensor family at Table 6's corner temperatures;
- config 3: F2R's tangent stiffness +10.0 % (the calibrated twin's, 591 351 against
  537 592 N/m), at Table 6's cold and hot corner temperatures and motor temperatures, weight
  setting 0.9 as the campaign ran, 8 runs per family and condition;
- each corner softened by its own temperature, ``1 - alpha (T_corner - T_ref)``, the test card
  giving the model the mean (``input.iso_temp_c``) as the campaign's does;
- ``alpha``: the training model's Resatec coefficient (``scenarios.temperature``, 0.0037 /degC,
  from Table 8's RBM 1-2 ratios), and the virtual rig's, 0.0058 /degC: the mean over the four
  corners of its 6-DOF hot fit against the cold one (``conf/campaign/calibrated_twin.yaml``,
  config 2; :func:`pipeline.bench.resatec_heat.rig_coefficient`), which the trees are never told.

- and config 3 *as the rig builds it* (:meth:`pipeline.rig.campaign.Campaign.corner_laws`): the
  twin table predicts config 3 from config 2's fits and the rig places those at config 3's own
  Table 6 temperatures, so its mounts are config 2's at config 2's temperatures (here with the
  rig's mean coefficient) while its card says config 3's, 5.5 degC warmer cold and 4 degC hot.

If the training model's config 3 reads F2R, the campaign's miss lies in what the rig adds (its
Resatec force law, its steeper temperature response, a card warmer than its mounts), not in the
corner temperatures.  Each card is read against a record simulated with its own coefficient.  ``python -m pipeline.bench config3-model`` writes
``reports/bench/config3-model.json``; a model study, run by hand; no DVC stage; under a minute.
"""

from __future__ import annotations

import dataclasses

import numpy as np

F2R_CHANGE = 591351.2 / 537592.0 - 1.0
PRESET = "calibrated6/config2_cold"
FAMILIES = ("ICP", "Dysinet")


def corner_scatter(temps, alpha: float, alpha_model: float, reference_c: float,
                   told=None) -> tuple[float, ...]:
    """Per-corner stiffness factors, relative to what the model assumes at the test card's temperature.

    The run's ``iso_temp_c`` is the mean of ``told`` (default ``temps``: the card the campaign's
    test card would be) and the simulator softens every corner by
    ``1 - alpha_model (T_told - T_ref)``; the returned fractions make corner ``i`` come out at
    ``1 - alpha (temps_i - T_ref)`` instead: ``temps`` are the temperatures the mounts' stiffness
    follows, which on the rig need not be the card's (:func:`run`, the ``as the rig builds it`` cards).
    """
    t = np.asarray(temps, dtype=float)
    t_told = float(np.mean(np.asarray(t if told is None else told, dtype=float)))
    return tuple(float(v) for v in (1.0 - alpha * (t - reference_c)) / (1.0 - alpha_model * (t_told - reference_c)) - 1.0)


@dataclasses.dataclass(frozen=True)
class Cards:
    """The simulated cards: ``table`` (one row per run, ``tag`` = its card), ``variants``
    (card tag -> (condition, the mounts' temperatures, coefficient)) and ``records`` (coefficient ->
    the tag of config 2's cold record simulated with it)."""

    table: object
    variants: dict
    records: dict
    alpha_model: float
    alpha_twin: float


def simulate_cards(c: dict) -> Cards:
    """Config 3's cards and config 2's records in the training model composed as ``c`` (its
    ``scenarios.resatec_law`` included)."""
    import yaml

    from pipeline.bench.resatec_heat import rig_coefficient
    from pipeline.names import CORNERS
    from pipeline.paths import repo_root
    from pipeline.scenarios import sample_runs
    from pipeline.stages.simulate_reference import simulate_table

    sc = c["scenarios"]
    camp = c["campaign"]["configs"]
    temp = sc["temperature"]
    ref_c, alpha_model = float(temp["reference_c"]), float(temp["alpha_per_c"]["resatec"])
    twin_alpha = round(rig_coefficient(yaml.safe_load((repo_root() / c["campaign"]["twin_table"]).read_text()),
                                       c["campaign"]), 4)
    base = sample_runs(dict(sc, n_runs=1), "holdout")[0]
    seeds = np.random.default_rng(20261222)

    def spec(tag: str, i: int, fam: str, card: dict, mounts: dict, dk_f2r: float, alpha: float):
        told = [float(card["temperatures"][k]) for k in CORNERS]
        temps = [float(mounts["temperatures"][k]) for k in CORNERS]
        dk = tuple(dk_f2r if k == "F2R" else 0.0 for k in CORNERS)
        return dataclasses.replace(
            base, run_id=f"{tag}/{fam}/{i}", dataset="holdout", group=i, repeat=i, seed=int(seeds.integers(2**31 - 1)),
            preset=PRESET, fault_corner="F2R" if dk_f2r else "none", dk=dk, dkx=dk,
            scatter=corner_scatter(temps, alpha, alpha_model, ref_c, told=told), mass_change=0.0, cg_shift_x=0.0,
            cg_shift_z=0.0, iso_temp_c=float(np.mean(told)),
            motor_temp_c=float(np.mean(list(card["motor_temperatures"].values()))),
            weight_setting=0.9, speed_factor=float(seeds.uniform(0.998, 1.002)),
            phase_mismatch_deg=float(seeds.uniform(-3, 3)), speed_mismatch=0.0, sensor_family=fam,
            noise_rms=float(sc["sensor_noise_rms"][fam]))

    # (card, mounts' temperatures, coefficient): the mounts at the card's own temperatures, with either
    # coefficient; and as the rig builds config 3 (pipeline.rig.campaign.Campaign.corner_laws): the twin
    # table predicts it from config 2's fits, placed at config 3's own Table 6 temperatures, so its mounts
    # are config 2's at config 2's temperatures while its card says config 3's
    variants = {f"{cond}, alpha {a}": (cond, camp[3][cond], a) for a in (alpha_model, twin_alpha) for cond in ("cold", "hot")}
    variants.update({f"{cond}, as the rig builds it": (cond, camp[2][cond], twin_alpha) for cond in ("cold", "hot")})
    records = {a: f"record, alpha {a}" for a in (alpha_model, twin_alpha)}
    specs = [spec(tag, i, fam, camp[2]["cold"], camp[2]["cold"], 0.0, a)
             for a, tag in records.items() for fam in FAMILIES for i in range(5)]
    for tag, (cond, mounts, a) in variants.items():
        specs += [spec(tag, i, fam, camp[3][cond], mounts, F2R_CHANGE, a) for fam in FAMILIES for i in range(8)]
    table = simulate_table(specs, c, desc="config 3 in the training model")
    if (table["error"] != "").any():
        raise RuntimeError(f"runs failed: {table.loc[table['error'] != '', 'error'].head(3).tolist()}")
    table["tag"] = table["run_id"].str.split("/").str[0]
    return Cards(table, variants, records, alpha_model, twin_alpha)


def read_cards(est, meta: dict, cards: Cards, name: str) -> dict:
    """Each card as ``est`` (features ``meta["features"]``) reads it: mean probabilities, the verdict,
    F2R's rank and the per-test verdicts.  A model with ``ref.`` features reads each card against
    the record simulated with the card's coefficient."""
    import pandas as pd

    from pipeline.reference.pairing import attach, reads_reference, record
    from pipeline.stages.evaluate import score_rows

    table, paired = cards.table, reads_reference(meta["features"])
    feats = [f for f in meta["features"] if not f.startswith("ref.")]
    out: dict = {}
    for tag in cards.variants:
        parts = []
        for fam in FAMILIES:
            t = table[(table["tag"] == tag) & (table["sensor_family"] == fam)].reset_index(drop=True)
            if paired:
                rec = table[(table["tag"] == cards.records[cards.variants[tag][2]]) & (table["sensor_family"] == fam)]
                t = attach(t, record(rec, feats), feats)
            parts.append(score_rows(est, t, meta["features"]))
        p = pd.concat(parts)
        mean = p[[k for k in p.columns if k.startswith("p_")]].mean()
        order = list(mean.sort_values(ascending=False).index.str[2:])
        verdicts = p["fault_corner"].astype(str).value_counts()
        out[tag] = {"p": mean.round(4).to_dict(), "predicted": order[0], "rank_of_truth": order.index("F2R") + 1,
                    "test_accuracy": float((p["fault_corner"] == "F2R").mean()),
                    "verdicts": {str(k): int(v) for k, v in verdicts.items()}}
        print(f"{name:7s} {tag}: reads {order[0]} (F2R rank {out[tag]['rank_of_truth']}), tests {out[tag]['verdicts']}",
              flush=True)
    return out


def run(overrides: tuple[str, ...] = ()) -> dict:
    """The cards in the training model composed with ``overrides``, read by the shipped ``hgb_ref`` and ``hgb``."""
    from pipeline.config import compose, to_dict
    from pipeline.paths import resolve
    from pipeline.stages.evaluate import load_trained

    c = to_dict(compose(list(overrides)))
    cards = simulate_cards(c)
    models = resolve(c["paths"]["models"])
    out: dict = {"f2r_change": F2R_CHANGE, "alpha_model": cards.alpha_model, "alpha_twin": cards.alpha_twin, "variants": {}}
    for name in ("hgb_ref", "hgb"):
        est, meta = load_trained(models, name)
        for tag, res in read_cards(est, meta, cards, name).items():
            out["variants"].setdefault(tag, {})[name] = res
    return out
