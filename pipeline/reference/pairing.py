"""A feature table with each test's commissioning reference beside it.

The reference's features go in as ``ref.<feature>`` columns (still feature columns: they hold
a ``.``), so a paired table trains, scores and logs like any other and the reference locator
(:mod:`pipeline.reference.locator`) splits it back.  A record of several runs (the campaign's
five cold repetitions, a plant's commissioning tests) is their feature-wise median.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

REF = "ref."
#: Columns that pair a simulated test with its scenario's reference run.
SIM_KEY = ("dataset", "group")


def ref_name(feature: str) -> str:
    """Column of ``feature``'s reference value (``ref.stop.pitch_R.peak2.mag``)."""
    return REF + feature


def reads_reference(features: Sequence[str]) -> bool:
    """Whether a model with input ``features`` reads each test beside its record (``ref.<feature>`` inputs)."""
    return any(f.startswith(REF) for f in features)


def split_columns(columns: Sequence[str]) -> tuple[list[str], list[str]]:
    """``(test, referenced)`` feature names of a paired table, in the test columns' order.

    ``referenced`` are the test features that have a ``ref.`` column.  A training table can
    lose a column on one side only (a peak never found in any test, or in any reference:
    :func:`pipeline.learn.features.validate_training_table` drops all-NaN columns), so the
    sides need not match; a ``ref.`` column without its test feature carries nothing.

    Raises
    ------
    ValueError
        When there is no ``ref.`` column at all.
    """
    cols = [str(c) for c in columns]
    ref = {c[len(REF):] for c in cols if c.startswith(REF)}
    if not ref:
        raise ValueError("no ref.<feature> columns: the reference locator reads a test beside its commissioning "
                         "reference (pipeline.reference.pairing)")
    test = [c for c in cols if not c.startswith(REF)]
    return test, [c for c in test if c in ref]


def record(rows: pd.DataFrame, features: Sequence[str]) -> pd.Series:
    """The commissioning record of ``rows`` (one screen's reference tests): the feature-wise median.

    A feature NaN in every row stays NaN (its peak was not found).
    """
    if rows.empty:
        raise ValueError("a commissioning record needs at least one reference test")
    X = rows.reindex(columns=list(features)).to_numpy(dtype=float)
    with np.errstate(all="ignore"):
        med = np.full(X.shape[1], np.nan)
        seen = np.isfinite(X).any(axis=0)
        med[seen] = np.nanmedian(X[:, seen], axis=0)
    return pd.Series(med, index=list(features))


def attach(tests: pd.DataFrame, reference: pd.DataFrame | pd.Series, features: Sequence[str]) -> pd.DataFrame:
    """``tests`` with ``ref.<feature>`` columns: one reference row per test, or one record for all.

    Parameters
    ----------
    tests : pandas.DataFrame, shape (n, ...)
    reference : pandas.DataFrame of n rows aligned with ``tests``, or pandas.Series (one record)
    features : sequence of str
        The feature columns to pair; absent ones are NaN on both sides.
    """
    feats = list(features)
    if isinstance(reference, pd.Series):
        R = np.broadcast_to(reference.reindex(feats).to_numpy(dtype=float), (len(tests), len(feats)))
    else:
        if len(reference) != len(tests):
            raise ValueError(f"{len(tests)} tests but {len(reference)} reference rows")
        R = reference.reindex(columns=feats).to_numpy(dtype=float)
    refs = pd.DataFrame(R, columns=[ref_name(f) for f in feats], index=tests.index)
    return pd.concat([tests.drop(columns=[c for c in refs.columns if c in tests.columns]), refs], axis=1)


def pair_simulated(tests: pd.DataFrame, refs: pd.DataFrame, features: Sequence[str]) -> tuple[pd.DataFrame, dict]:
    """Simulated tests beside their scenario's reference run, matched on (``dataset``, ``group``).

    Tests whose reference run failed (non-empty ``error``) are dropped and counted.

    Returns
    -------
    paired : pandas.DataFrame
    report : dict
        ``n_tests``, ``n_paired`` and ``dropped``: the (dataset, group) keys whose
        reference failed.

    Raises
    ------
    ValueError
        When a scenario has no reference run at all (the reference stage ran on other
        scenarios), or one has two.
    """
    key = list(SIM_KEY)
    dup = refs.duplicated(key, keep=False)
    if dup.any():
        raise ValueError(f"{int(dup.sum())} reference runs share a (dataset, group): e.g. "
                         f"{refs.loc[dup, key].head(3).to_dict(orient='records')}")
    have = pd.MultiIndex.from_frame(refs[key])
    want = pd.MultiIndex.from_frame(tests[key])
    absent = want.difference(have)
    if len(absent):
        raise ValueError(f"{len(absent)} scenarios have no reference run, e.g. {list(absent[:3])}: rerun the "
                         "simulate_reference stage on this scenario set")
    failed = refs["error"].fillna("") != "" if "error" in refs else pd.Series(False, index=refs.index)
    bad = pd.MultiIndex.from_frame(refs.loc[failed, key])
    keep = ~want.isin(bad)
    t = tests[keep].reset_index(drop=True)
    r = refs.set_index(key).loc[pd.MultiIndex.from_frame(t[key])].reset_index()
    return attach(t, r, features), {"n_tests": len(tests), "n_paired": len(t),
                                    "dropped": [list(map(str, k)) for k in bad.intersection(want)]}


def pair_campaign(campaign: pd.DataFrame, configs: Mapping[str, int], condition: str,
                  features: Sequence[str]) -> pd.DataFrame:
    """Campaign tests beside their isolator kind's commissioning record.

    The record of kind ``k`` is the median of config ``configs[k]``'s ``condition``
    operational tests with the same sensor family.

    Raises
    ------
    ValueError
        When a test's isolator kind has no config in ``configs``, or its record config
        has no such tests.
    """
    kinds = set(campaign["isolator_kind"].astype(str))
    lacking = sorted(kinds - set(configs))
    if lacking:
        raise ValueError(f"reference.campaign.configs names no commissioning config for isolator kind(s) {lacking}")
    op = campaign[campaign["kind"] == "operational"] if "kind" in campaign else campaign
    parts = []
    for (kind, family), g in campaign.groupby(["isolator_kind", "sensor_family"], sort=False):
        no = int(configs[str(kind)])
        rows = op[(op["config"] == no) & (op["condition"] == condition) & (op["sensor_family"] == family)]
        if rows.empty:
            raise ValueError(f"reference.campaign: config {no} has no {condition} operational {family} tests "
                             f"to be the {kind} record")
        parts.append(attach(g, record(rows, features), features).assign(reference_config=no))
    return pd.concat(parts).loc[campaign.index]
