"""The hammer-fusion study: the campaign's hammer records as a second, small-amplitude witness.

Every config-3 study so far read the *operational* records, where the rig's Resatec runs far
along its softplus law and the old mount's +10 % tangent is hidden (the linear-rig study).  A
hammer test moves the screen by micrometres, where each mount is at its tangent: there the old
mount's stiffening holds.  The campaign has one hammer record per config and condition, which
training never simulated.  This study asks whether they help, first beside the shipped locator
(steps 1-3), then as its features (step 4):

1. **What a hammer test can tell.**  A stiffer corner raises the bounce (``z``) and pitch modes
   by different amounts: a rear corner (F2) mostly the bounce, a front one (F1) mostly the pitch;
   a common change (all corners, temperature) both alike.  Left against right it can hardly
   tell: on the Resatec screen the roll lies far above both, and +10 % at F2R or at F2L moves
   each by amounts within 0.12 % of each other (the simulator's 6-DOF model; the rig's twin
   0.08 %).  The end model therefore reads the *end* only: ``none``, ``front`` (F1R or F1L),
   ``back`` (F2R or F2L) or ``all``, and leaves left and right to the locator.
2. **Its inputs.**  The log-shift of the bounce and pitch frequencies of a test against its
   commissioning record, with the known heat softening taken off (the scenarios' per-kind
   coefficient, as the locator's physics does), their difference, and the isolator kind.  On the
   simulated rows they are the exact modes of the test's and its record's parameters in the
   linear model each run was simulated with (``dofs``: 6 for the shipped data), plus
   identification noise: what this module's EMA gets wrong on simulated hammer records of the
   same model, hit as the campaign's hammer hits (:func:`identification_noise`).  On the campaign they come from
   the ICP hammer record's identified modes, each labelled by its shape (:func:`label_modes`),
   against the hammer record of the kind's commissioning config (``reference.campaign``).
3. **Fusion.**  ``P(c | test, hammer) ∝ P_ref(c | test) · P_end(e(c) | hammer) / π(e(c))``, the
   shipped ``hgb_ref``'s probabilities times the end model's likelihood ratio (naive Bayes: the
   two are taken as independent given the class).  Where a hammer record gives no labelled bounce
   or pitch mode, the test keeps ``hgb_ref``'s reading.
4. **As features instead.**  The same four frequencies (test and record, bounce and pitch) given
   to ``hgb_ref`` as paired features, ``hammer.<mode>.freq`` beside ``ref.hammer.<mode>.freq``:
   its physics front takes the heat and build-up off them as off every frequency, and the trees
   read their change since commissioning together with the operational evidence (which can tell
   a softer end from a stiffer one; the hammer alone cannot, build-up and heat moving both modes
   alike).  Fitted on the variant studies' 6 000 training runs, against the same fit without them.

The rule for each, fixed before its first figure (though after seeing the campaign's raw hammer
frequencies: config 3's bounce rose more than its pitch, a rear corner's mark), is the variant
studies' ``earns``: config 3's truth ranked first, no fewer configs' truth first than the
comparison (``hgb_ref`` alone for 3, the fit without hammer features for 4), and a DVC hold-out
macro-F1 at most 0.01 below it on the same rows.  Neither earned it (figures in the README,
"Fault localisation"): the fusion loses 0.16 on the hold-out, and the features, which lift the
hold-out to 0.95, drop the campaign to 6 of 9.

``python -m pipeline.bench hammer-fusion`` writes ``reports/bench/hammer-fusion.json``.  A model
study, run by hand; no DVC stage.  About 8 minutes on 2 cores.
"""

from __future__ import annotations

import time
from dataclasses import fields
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

ENDS = ("none", "front", "back", "all")
END_OF = {"none": "none", "F1R": "front", "F1L": "front", "F2R": "back", "F2L": "back", "all": "all"}
MODES = ("z", "pitch")
COLUMNS = ("hammer.z.freq", "hammer.pitch.freq", "ref.hammer.z.freq", "ref.hammer.pitch.freq")   # Hz
HAMMER = ("hammer.shift_z", "hammer.shift_pitch")     # log frequency ratio, test over record
N_NOISE = 24          # simulated hammer records behind the identification noise
SEED = 7


# ----------------------------------------------------------------------------- the two sources

def exact_frequencies(specs: Sequence, ctx) -> np.ndarray:
    """Bounce and pitch frequencies (Hz) of each run's linear model (its ``dofs``), shape ``(len(specs), 2)``.

    The mode of each is the one whose kinetic energy is mostly in that DOF
    (:attr:`pipeline.dynamics.modal.Mode.dof`); NaN where no mode is.
    """
    from pipeline.dynamics.modal import modal_analysis
    from pipeline.scenarios.realise import realise

    out = np.full((len(specs), len(MODES)), np.nan)
    for i, s in enumerate(specs):
        modes = modal_analysis(realise(s, ctx)[0], int(s.dofs))
        for j, dof in enumerate(MODES):
            f = [m.freq_hz for m in modes if m.dof == dof]
            if f:
                out[i, j] = f[0]
    return out


def label_modes(freq: np.ndarray, shapes: np.ndarray, channels: Sequence[str], *,
                min_z_share: float = 0.5, min_cos: float = 0.9) -> dict[str, float]:
    """Bounce and pitch frequencies among identified modes, read from their shapes.

    Parameters
    ----------
    freq : ndarray, shape (n_modes,)
        Hz.
    shapes : ndarray, shape (n_out, n_modes)
        Real mode shapes at ``channels`` (:class:`pipeline.features.ema.ModalFit`).
    channels : sequence of str
        Sensor channel of each output row; the four ``<corner>_z`` ones are read.
    min_z_share : float
        Least share of a shape's squared norm in the vertical channels.
    min_cos : float
        Least cosine between the vertical part and the pattern: all four corners in phase for
        ``z``, front against rear for ``pitch``.

    Returns
    -------
    dict
        ``{"z": Hz or NaN, "pitch": Hz or NaN}``; of several candidates, the best-matching one.
    """
    from pipeline.names import CORNERS

    rows = [list(channels).index(f"{c}_z") if f"{c}_z" in channels else -1 for c in CORNERS]
    out = {m: np.nan for m in MODES}
    if min(rows) < 0 or not len(freq):
        return out
    patterns = {"z": np.array([1.0, 1.0, 1.0, 1.0]), "pitch": np.array([1.0, 1.0, -1.0, -1.0])}
    best = {m: min_cos for m in MODES}
    for k in range(len(freq)):
        s = np.asarray(shapes[:, k], dtype=float)
        zv = s[rows]
        nz = float(np.linalg.norm(zv))
        if nz == 0.0 or nz ** 2 < min_z_share * float(s @ s):
            continue
        for m, pat in patterns.items():
            cos = abs(float(zv @ pat)) / (nz * 2.0)
            if cos >= best[m]:
                best[m], out[m] = cos, float(freq[k])
    return out


def identification_noise(specs: Sequence, ctx, fcfg, hammer: Mapping, noise_rms: float, seed: int = SEED) -> dict:
    """Relative error of EMA-identified bounce and pitch frequencies on simulated hammer records.

    Each run's linear model (its ``dofs``) is hit as the campaign's hammer record is
    (``hammer``: the ``campaign.hammer`` settings, its point, direction, blow count, times, peak
    range and contact), ``noise_rms`` (m/s²) of white noise is added to every channel, and the
    modes are identified and labelled as the campaign's are.  One peak force per record (the
    rig draws one per blow): the H1 FRF of a linear model does not depend on it.  Returns the
    RMS relative error per mode and how many records gave each.
    """
    from pipeline.dynamics.modal import impulse_response
    from pipeline.features.ema import hammer_frf, identify_modes
    from pipeline.names import SENSOR_CHANNELS
    from pipeline.rig.campaign import blow_times
    from pipeline.scenarios.realise import realise

    rng = np.random.default_rng(seed)
    exact = exact_frequencies(specs, ctx)
    err: dict[str, list] = {m: [] for m in MODES}
    ec = fcfg.ema
    T, k = float(hammer["duration_s"]), int(hammer["impacts"])
    lo, hi = (float(v) for v in hammer["peak_n"])
    for i, s in enumerate(specs):
        impacts = tuple(blow_times(T, k, rng))
        force, resp = impulse_response(realise(s, ctx)[0], point=hammer["point"], direction=hammer["direction"],
                                       impacts=impacts, amplitude=float(rng.uniform(lo, hi)),
                                       contact=float(hammer["contact_s"]), duration=T, fs=float(fcfg.fs),
                                       dofs=int(s.dofs))
        acc = resp.acc + noise_rms * rng.standard_normal(resp.acc.shape)
        frf = hammer_frf(force, acc, float(fcfg.fs), ec)
        fit = identify_modes(frf.f, frf.receptance, ec.rbm_range, tau_s=frf.tau_s, cfg=ec)
        got = label_modes(fit.freq, fit.shapes, SENSOR_CHANNELS)
        for j, m in enumerate(MODES):
            if np.isfinite(got[m]):
                err[m].append(got[m] / exact[i, j] - 1.0)
    return {m: {"rms": float(np.sqrt(np.mean(np.square(e)))) if e else None, "n": len(e), "of": len(specs)}
            for m, e in err.items()}


# ----------------------------------------------------------------------------- the end model

def heat_shift(kind: Sequence[str], t_test, t_ref, alpha_per_c: Mapping[str, float]) -> np.ndarray:
    """Log frequency shift that the known heat softening alone gives a test against its record:
    ``½ ln((1 - α ΔT_test) / (1 - α ΔT_ref))`` with ``α`` of the isolator kind (ΔT from any one
    reference temperature, which cancels to first order)."""
    a = np.array([float(alpha_per_c.get(str(k), 0.0)) for k in kind])
    return 0.5 * (np.log1p(-a * (np.asarray(t_test, float) - 12.0)) - np.log1p(-a * (np.asarray(t_ref, float) - 12.0)))


def end_design(table: pd.DataFrame, alpha_per_c: Mapping[str, float]) -> np.ndarray:
    """The end model's inputs, shape ``(n, 6)``: bounce and pitch shifts with the heat shift taken
    off, their difference, and the isolator kind one-hot (resatec, coil, rubber)."""
    kinds = np.array(["resatec", "coil", "rubber"])
    onehot = table[[f"input.type_{k}" for k in kinds]].to_numpy(dtype=float)
    kind = kinds[onehot.argmax(1)]
    heat = heat_shift(kind, table["input.iso_temp_c"], table["ref.input.iso_temp_c"], alpha_per_c)
    z = table[HAMMER[0]].to_numpy(float) - heat
    p = table[HAMMER[1]].to_numpy(float) - heat
    return np.column_stack([z, p, z - p, onehot])


class HammerFused:
    """``hgb_ref``'s probabilities reweighted by the hammer end model's likelihood ratio.

    Parameters
    ----------
    locator : fitted classifier
        The operational model.
    features : sequence of str
        Its input columns.
    alpha_per_c : mapping
        Heat coefficient per isolator kind, 1/°C.
    """

    def __init__(self, locator, features: Sequence[str], alpha_per_c: Mapping[str, float]):
        self.locator = locator
        self.features = list(features)
        self.alpha_per_c = dict(alpha_per_c)

    def fit(self, table: pd.DataFrame, y) -> "HammerFused":
        from sklearn.ensemble import HistGradientBoostingClassifier

        ends = np.array([END_OF[str(v)] for v in y])
        X = end_design(table, self.alpha_per_c)
        keep = np.isfinite(X[:, :3]).all(1)
        self.end_ = HistGradientBoostingClassifier(max_iter=300, learning_rate=0.05, random_state=0)
        self.end_.fit(X[keep], ends[keep])
        self.prior_ = {e: float(np.mean(ends[keep] == e)) for e in self.end_.classes_}
        self.classes_ = np.asarray(self.locator.classes_)
        self.feature_names_in_ = np.array([*self.features, *HAMMER], dtype=object)
        return self

    def end_proba(self, table: pd.DataFrame) -> np.ndarray:
        """P(end | hammer) per row in ``ENDS`` order; NaN rows where the hammer gave no shift."""
        X = end_design(table, self.alpha_per_c)
        out = np.full((len(table), len(ENDS)), np.nan)
        ok = np.isfinite(X[:, :3]).all(1)
        if ok.any():
            P = self.end_.predict_proba(X[ok])
            cols = [list(self.end_.classes_).index(e) for e in ENDS]
            out[ok] = P[:, cols]
        return out

    def predict_proba(self, X: pd.DataFrame) -> np.ndarray:
        P = self.locator.predict_proba(X[self.features])
        E = self.end_proba(X)
        ok = np.isfinite(E).all(1)
        w = np.ones_like(P)
        for j, c in enumerate(self.classes_):
            e = END_OF[str(c)]
            w[ok, j] = E[ok, ENDS.index(e)] / self.prior_[e]
        Q = P * w
        return Q / Q.sum(1, keepdims=True)

    def predict(self, X: pd.DataFrame) -> np.ndarray:
        return self.classes_[self.predict_proba(X).argmax(1)]


# ----------------------------------------------------------------------------- the tables

def _spec(row: Mapping) -> object:
    from pipeline.names import CORNERS
    from pipeline.scenarios.spec import RunSpec

    kw = {f.name: row[f.name] for f in fields(RunSpec) if f.name in row and f.name not in ("dk", "dkx", "scatter", "extra")}
    for name in ("dk", "dkx", "scatter"):
        kw[name] = tuple(float(row[f"{name}_{c}"]) for c in CORNERS)
    for k in ("group", "repeat", "seed", "dofs"):
        kw[k] = int(kw[k])
    kw["lift_off"] = kw.get("lift_off") or ""
    return RunSpec(**kw)


def simulated_frequencies(paired: pd.DataFrame, runs: pd.DataFrame, refs: pd.DataFrame, ctx,
                          sigma: Mapping[str, float], seed: int = SEED) -> pd.DataFrame:
    """``COLUMNS`` for the paired simulated rows: the exact bounce and pitch frequencies (Hz)
    of each test and of its record, each with its own ``N(0, sigma)`` relative identification error.

    ``runs`` and ``refs``: the simulate and simulate_reference stages' ``runs.parquet`` tables.
    """
    runs = runs.set_index("run_id")
    refs = refs.set_index(["dataset", "group"])
    tests = runs.loc[paired["run_id"]].reset_index()
    f_test = exact_frequencies([_spec(r) for r in tests.to_dict("records")], ctx)
    keys = sorted(set(zip(paired["dataset"], paired["group"].astype(int))))
    rec = refs.loc[keys].reset_index()
    f_rec = dict(zip(keys, exact_frequencies([_spec(r) for r in rec.to_dict("records")], ctx)))
    f_ref = np.array([f_rec[(d, int(g))] for d, g in zip(paired["dataset"], paired["group"])])
    rng = np.random.default_rng(seed)
    s = np.array([float(sigma[m]) for m in MODES])
    noisy = lambda f: f * (1.0 + s * rng.standard_normal(f.shape))  # noqa: E731
    return pd.DataFrame(np.hstack([noisy(f_test), noisy(f_ref)]), columns=list(COLUMNS), index=paired.index)


def with_shifts(table: pd.DataFrame) -> pd.DataFrame:
    """``table`` with the ``HAMMER`` log shifts of its ``COLUMNS``, test over record."""
    out = table.copy()
    for h, m in zip(HAMMER, MODES):
        out[h] = np.log(table[f"hammer.{m}.freq"] / table[f"ref.hammer.{m}.freq"])
    return out


def campaign_frequencies(campaign: pd.DataFrame, measurements, fcfg, configs: Mapping[str, int],
                         condition: str) -> tuple[pd.DataFrame, dict]:
    """``COLUMNS`` for the campaign's tests: the labelled bounce and pitch frequencies (Hz) of each
    config and condition's ICP hammer record, and of its kind's commissioning config's
    ``condition`` hammer record; and what each record gave."""
    from pipeline.features.ema import ema_features
    from pipeline.io.measurement import read_measurement

    freqs: dict = {}
    for (n, cond), _ in campaign.groupby(["config", "condition"]):
        path = measurements / f"c{int(n)}_{cond}_hammer_r1_ICP.parquet"
        got = {m: np.nan for m in MODES}
        if path.exists():
            r = ema_features(read_measurement(path), fcfg)
            fit = r.details.get("rbm")
            if fit is not None and len(fit.freq):
                got = label_modes(fit.freq, fit.shapes, r.details["channels"])
        freqs[(int(n), str(cond))] = got
    nan = {m: np.nan for m in MODES}
    out = pd.DataFrame(np.nan, index=campaign.index, columns=list(COLUMNS))
    for i, row in campaign.iterrows():
        f = freqs[(int(row["config"]), str(row["condition"]))]
        f0 = freqs.get((int(configs[str(row["isolator_kind"])]), condition), nan)
        out.loc[i, list(COLUMNS)] = [f[m] for m in MODES] + [f0[m] for m in MODES]
    return out, {f"{n}/{cond}": v for (n, cond), v in freqs.items()}


# ----------------------------------------------------------------------------- the study

def run() -> dict:
    from pipeline.bench.variant_sets import BASE, N_RUNS, configured_model, earns, fit_and_score, report
    from pipeline.config import compose, to_dict
    from pipeline.features.config import FeatureConfig
    from pipeline.paths import resolve
    from pipeline.presets import load_presets
    from pipeline.scenarios.realise import SimContext
    from pipeline.stages.evaluate import campaign_report, load_trained, paired_tables, score_holdout, score_rows, unscorable

    t0 = time.perf_counter()
    c = to_dict(compose([]))
    ev, rc = c.get("evaluate") or {}, c["reference"]["campaign"]
    fcfg = FeatureConfig.from_dict(c["features"])
    sc = c["scenarios"]
    alpha = dict(sc["temperature"]["alpha_per_c"])
    ctx = SimContext(base={k: c[k] for k in ("screen", "exciter", "envelope", "sim")},
                     presets=load_presets(sorted(set(sc["presets"]))), scenarios=sc)
    runs = pd.read_parquet(resolve(c["paths"]["sim"]) / "runs.parquet")
    pick = runs[(runs["dataset"] == "training") & (runs["error"] == "")].groupby("preset").head(N_NOISE // 3)
    noise = identification_noise([_spec(r) for r in pick.to_dict("records")], ctx, fcfg, c["campaign"]["hammer"],
                                 float(sc["sensor_noise_rms"]["ICP"]))
    sigma = {m: noise[m]["rms"] or 0.0 for m in MODES}
    out: dict = {"identification_noise": noise}

    models = resolve(c["paths"]["models"])
    locator, meta = load_trained(models, "hgb_ref")
    feats = list(meta["features"])
    sim = pd.read_parquet(resolve(c["paths"]["paired"]) / "sim.parquet")
    sim = sim[sim["error"] == ""].reset_index(drop=True) if "error" in sim else sim
    refs = pd.read_parquet(resolve(c["paths"]["reference"]) / "runs.parquet")
    sim = with_shifts(pd.concat([sim, simulated_frequencies(sim, runs, refs, ctx, sigma)], axis=1))
    train = sim[sim["dataset"] == "training"].reset_index(drop=True)
    holdout = sim[sim["dataset"] == "holdout"].reset_index(drop=True)
    fused = HammerFused(locator, feats, alpha).fit(train, train["fault_corner"].astype(str))

    _, campaign = paired_tables(resolve(c["paths"]["paired"]))
    freqs, read = campaign_frequencies(campaign, resolve(c["paths"]["measurements"]), fcfg,
                                       {k: int(v) for k, v in rc["configs"].items()}, str(rc["condition"]))
    campaign = with_shifts(pd.concat([campaign, freqs], axis=1))
    out["campaign_hammer_hz"] = read
    ends = fused.end_proba(campaign)
    per = pd.DataFrame(ends, columns=[f"p_{e}" for e in ENDS]).assign(config=campaign["config"].to_numpy(),
                                                                      condition=campaign["condition"].to_numpy())
    out["campaign_end_proba"] = {f"{int(n)}/{cond}": {k: (None if not np.isfinite(v) else float(v)) for k, v in g.iloc[0].items()
                                                      if k.startswith("p_")}
                                 for (n, cond), g in per.groupby(["config", "condition"])}
    end_true = np.array([END_OF[str(v)] for v in holdout["fault_corner"]])
    E = fused.end_proba(holdout)
    out["holdout_end_accuracy"] = float(np.mean(np.array(ENDS)[np.nan_to_num(E, nan=-1).argmax(1)] == end_true))
    ok = ~unscorable(campaign, feats, float(ev.get("max_nan_fraction", 0.5)))

    # A: the shipped hgb_ref, alone and fused with the end model
    out["fusion"] = {}
    for name, est, cols in (("hgb_ref", locator, feats), ("hammer_fused", fused, [*feats, *HAMMER])):
        _, r = score_holdout(est, holdout, cols, ev)
        per_config, csum = campaign_report(campaign, score_rows(est, campaign, cols), ok)
        out["fusion"][name] = {"holdout_macro_f1": r["holdout"]["macro_f1"], "holdout_interval": r["holdout_interval"],
                               "campaign_truth_ranked_first": csum["configs_truth_ranked_first"],
                               "campaign": per_config.replace({np.nan: None}).to_dict(orient="records")}
        report(name, {**out["fusion"][name], "seconds": time.perf_counter() - t0})
    out["fusion"]["earns"] = earns(out["fusion"]["hgb_ref"], out["fusion"]["hammer_fused"])

    # B: hgb_ref refitted with the hammer frequencies as paired features, against the same fit without
    cb = to_dict(compose(list(BASE)))
    rows = train[train["group"] < N_RUNS // int(sc["repeats"])].reset_index(drop=True)
    hammer_feats = [COLUMNS[0], COLUMNS[1], COLUMNS[2], COLUMNS[3]]
    out["features"] = {}
    for name, cols in (("control", feats), ("with hammer", [*feats, *hammer_feats])):
        est = configured_model(cb)
        if name != "control":
            # the sensitivity ranking has no hammer feature, so the selector keeps them by name too
            always = est.get_params()["front__select__always"]
            est.set_params(front__select__always=(*((always,) if isinstance(always, str) else always), "hammer."))
        out["features"][name] = fit_and_score(cb, rows, holdout, campaign, cols, est=est)
        kept = [f for f in est.front_.named_steps["select"].selected_ if f.startswith("hammer.")]
        out["features"][name]["hammer_inputs"] = kept
        report(name, out["features"][name])
    out["features"]["earns"] = earns(out["features"]["control"], out["features"]["with hammer"])
    out["seconds"] = time.perf_counter() - t0
    print(f"identification noise {sigma}; hold-out end accuracy {out['holdout_end_accuracy']:.3f}; earns: "
          f"fusion {out['fusion']['earns']}, features {out['features']['earns']} ({out['seconds']:.0f} s)")
    return out
