"""A trained fault locator as the scorer needs it: estimator, input columns, recipe.

:func:`load_locator` hides where a model comes from:

- a **bundle folder** ``models/<name>/`` written by the ``train`` stage::

      model.joblib          fitted fault-corner classifier (predict_proba, classes_), or a
                            dict {"estimator"/"model", "features", "feature_config", ...}
      features.json         optional: the input columns, in order (else feature_names_in_)
      corner_state.joblib   optional: a fitted CornerStateModel (per-corner Δk and state)
      bands/<type>.json     optional: PeakBands per isolator type (coil, resatec, rubber,
                            or a preset name; ``default.json`` is the fallback)
      bands.json            optional: one PeakBands for every test
      meta.json             optional: {"features", "feature_config", "classes", "inputs"}

- a joblib **file** (the same side files are looked for beside it);
- an MLflow **URI** (``models:/isolator-locator@hgb``, ``models:/name/3``,
  ``runs:/<id>/model``): the model folder is downloaded and loaded with
  :func:`pipeline.learn.tracking.load_model`; side files logged under its ``artifacts/``
  folder are used the same way as in a bundle.

Without a ``feature_config`` the caller's recipe (``cfg.features``) applies.
"""

from __future__ import annotations

import json
import numbers
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from pipeline.features.bands import PeakBands
from pipeline.features.config import FeatureConfig
from pipeline.io.manifest import MOTOR_TEMP_C, TEMP_C
from pipeline.learn.evaluate import PRED_COLUMN, PROBA_PREFIX, model_features, output_classes, predict_frame
from pipeline.names import CORNERS, FAULT_CLASSES, ISOLATOR_KINDS

MODEL_FILE = "model.joblib"
CORNER_STATE_FILE = "corner_state.joblib"
FEATURES_FILE = "features.json"
META_FILE = "meta.json"
BANDS_DIR = "bands"
BANDS_FILE = "bands.json"
INPUT_PREFIX = "input."


class ModelNotFound(FileNotFoundError):
    """The model reference names nothing loadable (the message says what was tried)."""


def is_uri(ref: str) -> bool:
    """True for MLflow URIs (``models:/...``, ``runs:/...``, ``file://...``, ``s3://...``)."""
    s = str(ref)
    return "://" in s or s.startswith(("models:", "runs:"))


def select_bands(bands: Mapping[str, PeakBands] | None, meta: Mapping[str, Any]) -> PeakBands | None:
    """The bands of a measurement's isolator preset, then its type, then ``default``."""
    if not bands:
        return None
    for key in isolator_keys(meta):
        if key in bands:
            return bands[key]
    if "default" in bands:
        return bands["default"]
    return next(iter(bands.values())) if len(bands) == 1 else None


@dataclass
class Locator:
    """A fitted fault locator and what it needs to score a measurement.

    Attributes
    ----------
    estimator : classifier
        ``predict_proba`` and ``classes_`` (or an MLflow pyfunc model returning
        ``fault_corner`` + ``p_<class>``).
    features : list of str
        Model input columns in order (vibration features and ``input.*`` columns).
    classes : list of str
        Probability columns ``p_<class>`` the locator returns.
    feature_config : FeatureConfig or None
        Recipe the model was trained with; ``None``: the caller's recipe.
    bands : dict of str to PeakBands
        Peak bands by isolator type; key ``"default"`` applies to every other type.
    corner_state : CornerStateModel or None
    inputs : list of str
        Non-vibration input columns (temperatures, isolator type) among ``features``.
    used : list of str
        The features the estimator actually looks at (its selector's choice), else
        ``features``; the unscorable test counts NaN among these.
    source : str
        Path or URI it came from.
    """

    estimator: Any
    features: list[str]
    classes: list[str]
    feature_config: FeatureConfig | None = None
    bands: dict[str, PeakBands] = field(default_factory=dict)
    corner_state: Any = None
    inputs: list[str] = field(default_factory=list)
    used: list[str] = field(default_factory=list)
    source: str = ""
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not self.used:
            self.used = list(self.features)
        if not self.inputs:
            self.inputs = [c for c in self.features if c.startswith(INPUT_PREFIX)]

    @property
    def vibration_features(self) -> list[str]:
        """Features that come from the signals (not ``inputs``)."""
        inputs = set(self.inputs)
        return [c for c in self.features if c not in inputs]

    def bands_for(self, meta: Mapping[str, Any]) -> PeakBands | None:
        """Peak bands for a measurement, by its isolator type (then ``default``)."""
        return select_bands(self.bands, meta)

    def predict(self, X: pd.DataFrame) -> pd.DataFrame:
        """``fault_corner`` and ``p_<class>`` (columns ``self.classes``) for each row of ``X``."""
        X = X.reindex(columns=self.features).astype(float)
        if hasattr(self.estimator, "predict_proba") and hasattr(self.estimator, "classes_"):
            return predict_frame(self.estimator, X)
        out = self.estimator.predict(X)  # an MLflow pyfunc model
        out = pd.DataFrame(out, index=X.index)
        if PRED_COLUMN not in out.columns:
            raise ValueError(f"model {self.source} returned columns {list(out.columns)[:8]}, expected "
                             f"{PRED_COLUMN!r} and {PROBA_PREFIX}<class>")
        return out

    def predict_corner_state(self, X: pd.DataFrame) -> pd.DataFrame | None:
        """``dk_est_<corner>`` and ``state_<corner>`` per row, or None without a corner-state model."""
        cs = self.corner_state
        if cs is None:
            return None
        names = _state_features(cs) or self.features
        Xc = X.reindex(columns=names).astype(float)
        dk = cs.predict(Xc)
        dk = pd.DataFrame(np.asarray(dk, dtype=float), index=X.index, columns=[f"dk_{c}" for c in CORNERS])
        from pipeline.learn.corner_state import state_from_dk

        band = float(getattr(cs, "band", 0.05))
        st = state_from_dk(dk.to_numpy(), band)
        out = pd.DataFrame(index=X.index)
        for j, c in enumerate(CORNERS):
            out[f"state_{c}"] = st[:, j]
        for j, c in enumerate(CORNERS):
            out[f"dk_est_{c}"] = dk.iloc[:, j].to_numpy()
        return out


def isolator_keys(meta: Mapping[str, Any]) -> list[str]:
    """Names to look a measurement's isolators up by, most specific first.

    ``meta["isolators"]`` is ``{corner: preset name}`` (ingest) or ``{corner: {"kind": ...}}``
    (simulation); ``coil_d20`` also yields ``coil``.
    """
    iso = meta.get("isolators") or {}
    names: list[str] = []
    vals = iso.values() if isinstance(iso, Mapping) else ([iso] if isinstance(iso, str) else [])
    for v in vals:
        if isinstance(v, Mapping):
            v = v.get("kind") or v.get("name")
        if v:
            names.append(str(v))
    for k in ("isolator_type", "isolator_kind", "isolator_set"):
        if meta.get(k):
            names.append(str(meta[k]))
    out: list[str] = []
    for n in names:
        out.append(n)
        out.append(n.split("_")[0])
    return list(dict.fromkeys(out))


def isolator_kind(meta: Mapping[str, Any]) -> str | None:
    """``resatec``, ``coil`` or ``rubber`` when all corners agree on one, else None."""
    kinds = {k for k in isolator_keys(meta) if k in ISOLATOR_KINDS}
    return kinds.pop() if len(kinds) == 1 else None


#: What a measurement's metadata may say before a model reads it as an input (°C; weight fraction):
#: the temperature bounds a manifest row is held to at ingest, so both edges agree.  A reading past
#: them is a unit slip (kelvin) or a typo, not a screen; °F stays inside them and cannot be caught.
INPUT_LIMITS = {"temperatures": TEMP_C, "iso_temp_c": TEMP_C,
                "motor_temperatures": MOTOR_TEMP_C, "motor_temp_c": MOTOR_TEMP_C,
                "weight_setting": (0.0, 2.0)}


def check_input_meta(meta: Mapping[str, Any]) -> None:
    """Refuse metadata a model input would be computed from when it is no number or out of range.

    ``temperatures`` and ``motor_temperatures`` may be a number or a mapping of corner/side to a
    number; None or NaN means unknown and is allowed (the input is NaN).

    Raises
    ------
    ValueError
        Naming the key (``temperatures.F1R``), the value and the accepted range.
    """
    for key, (lo, hi) in INPUT_LIMITS.items():
        v = meta.get(key)
        items = v.items() if isinstance(v, Mapping) else [(None, v)]
        for sub, x in items:
            name = key if sub is None else f"{key}.{sub}"
            if x is None:
                continue
            if isinstance(x, bool) or not isinstance(x, (numbers.Real, str)):
                raise ValueError(f"metadata {name} = {x!r} is not a number")
            try:
                f = float(x)
            except ValueError:
                raise ValueError(f"metadata {name} = {x!r} is not a number") from None
            if key == "weight_setting":
                if np.isfinite(f) and not lo < f <= hi:
                    hint = " (a percentage?)" if hi < f <= 100 else ""
                    raise ValueError(f"metadata {name} = {f:g} is outside the fraction ({lo:g}, {hi:g}] of full "
                                     f"unbalance{hint}")
            elif np.isfinite(f) and not lo <= f <= hi:
                hint = " (kelvin?)" if f > 200 else ""
                raise ValueError(f"metadata {name} = {f:g} °C is outside {lo:g} to {hi:g} °C{hint}")


def input_values(meta: Mapping[str, Any], names: list[str]) -> dict[str, float]:
    """Values of the model's non-vibration inputs from a measurement's metadata (NaN if unknown).

    ``input.iso_temp_c`` / ``input.motor_temp_c`` / ``input.weight_setting`` /
    ``input.type_<kind>`` come from ``temperatures``, ``motor_temperatures``,
    ``weight_setting`` and ``isolators``
    (:func:`pipeline.learn.inputs.input_row`); any other name is looked up in the
    metadata, dotted (``temperatures.F1R``) or flat (``iso_temp_c``).
    """
    if not names:
        return {}
    iso_t = meta.get("temperatures")
    if iso_t in (None, {}):
        iso_t = meta.get("iso_temp_c")
    mot_t = meta.get("motor_temperatures")
    if mot_t in (None, {}):
        mot_t = meta.get("motor_temp_c")
    try:
        from pipeline.learn.inputs import input_row

        known = input_row(iso_t, mot_t, isolator_kind(meta), meta.get("weight_setting"))
    except ImportError:  # pragma: no cover
        known = {}
    out: dict[str, float] = {}
    for n in names:
        if n in known:
            out[n] = float(known[n])
            continue
        key = n[len(INPUT_PREFIX):] if n.startswith(INPUT_PREFIX) else n
        out[n] = _lookup(meta, key)
    return out


def _lookup(meta: Mapping[str, Any], key: str) -> float:
    v: Any = meta.get(key)
    if v is None and "." in key:
        v = meta
        for part in key.split("."):
            v = v.get(part) if isinstance(v, Mapping) else None
    if isinstance(v, Mapping):
        vals = [x for x in v.values() if isinstance(x, (int, float)) and not isinstance(x, bool)]
        return float(np.mean(vals)) if vals else np.nan
    try:
        return float(v)
    except (TypeError, ValueError):
        return np.nan


# ----------------------------------------------------------------------------- loading


def _state_features(cs) -> list[str] | None:
    names = getattr(cs, "feature_names_in_", None)
    if names is None:
        pipe = getattr(cs, "pipeline_", None)
        step = pipe.steps[0][1] if pipe is not None else None
        names = getattr(step, "feature_names_in_", None)
    return None if names is None else [str(n) for n in names]


def _used_features(est, features: list[str]) -> list[str]:
    """Columns a fitted sklearn pipeline's first step (a selector) keeps, else all."""
    steps = getattr(est, "steps", None)
    if steps:
        first = steps[0][1]
        sel = getattr(first, "selected_", None)
        if sel is None and hasattr(first, "get_support") and hasattr(first, "feature_names_in_"):
            try:
                sel = list(np.asarray(first.feature_names_in_)[first.get_support()])
            except Exception:  # noqa: BLE001 - not a selector after all
                sel = None
        if sel is not None:
            keep = [str(c) for c in sel]
            return [c for c in features if c in set(keep)] or features
    return features


def _read_json(p: Path) -> Any:
    try:
        return json.loads(p.read_text())
    except (OSError, ValueError) as exc:
        raise ModelNotFound(f"{p}: not readable JSON ({exc})") from exc


def _load_bands(folder: Path) -> dict[str, PeakBands]:
    out: dict[str, PeakBands] = {}
    if (folder / BANDS_FILE).is_file():
        out["default"] = PeakBands.load(folder / BANDS_FILE)
    d = folder / BANDS_DIR
    if d.is_dir():
        for p in sorted(d.glob("*.json")):
            out[p.stem] = PeakBands.load(p)
    return out


def _unpack(obj: Any) -> dict[str, Any]:
    """A joblib payload as ``{"estimator", ...}``: a bare estimator or a dict-like bundle."""
    if isinstance(obj, Mapping):
        d = dict(obj)
        est = d.pop("estimator", None) or d.pop("model", None) or d.pop("classifier", None)
        if est is None:
            raise ModelNotFound(f"model bundle has keys {sorted(d)} but no 'estimator' (or 'model')")
        return {"estimator": est, **d}
    if not hasattr(obj, "predict_proba") and hasattr(obj, "estimator") and hasattr(obj.estimator, "predict_proba"):
        extra = {k: getattr(obj, k) for k in ("features", "feature_config", "corner_state", "bands", "inputs", "classes")
                 if getattr(obj, k, None) is not None}  # fmt: skip
        return {"estimator": obj.estimator, **extra}
    return {"estimator": obj}


def _assemble(parts: dict[str, Any], folder: Path | None, source: str) -> Locator:
    """Combine the estimator payload with the side files of ``folder``."""
    meta: dict[str, Any] = {}
    if folder is not None and (folder / META_FILE).is_file():
        meta = _read_json(folder / META_FILE) or {}
        if not isinstance(meta, Mapping):
            raise ModelNotFound(f"{folder / META_FILE}: expected a JSON object, got {type(meta).__name__}")
    est = parts["estimator"]
    features = parts.get("features")
    if features is None and folder is not None and (folder / FEATURES_FILE).is_file():
        f = _read_json(folder / FEATURES_FILE)
        features = f.get("features") if isinstance(f, Mapping) else f
    if features is None:
        features = meta.get("features")
    if features is None:
        features = model_features(est)
    if features is None:
        features = _schema_features(est)
    if not features:
        raise ModelNotFound(
            f"{source}: cannot tell the model's input columns (no features.json, no 'features' in "
            f"{META_FILE}, no feature_names_in_ on the estimator)"
        )
    if isinstance(features, str) or not all(isinstance(c, str) for c in features):
        raise ModelNotFound(f"{source}: the model's input columns must be a list of names, got {features!r:.80}")
    features = [str(c) for c in features]
    fc = parts.get("feature_config", meta.get("feature_config"))
    if isinstance(fc, Mapping):
        fc = FeatureConfig.from_dict(fc)
    cs = parts.get("corner_state")
    if cs is None and folder is not None and (folder / CORNER_STATE_FILE).is_file():
        cs = _load_pickle(folder / CORNER_STATE_FILE)
    bands = parts.get("bands")
    if isinstance(bands, PeakBands):
        bands = {"default": bands}
    elif isinstance(bands, Mapping):
        bands = {k: (v if isinstance(v, PeakBands) else PeakBands.from_dict(v)) for k, v in bands.items()}
    elif folder is not None:
        bands = _load_bands(folder)
    if hasattr(est, "classes_"):
        classes = output_classes(est)
    else:
        classes = [str(c) for c in (parts.get("classes") or meta.get("classes") or FAULT_CLASSES)]
    inputs = parts.get("inputs", meta.get("inputs")) or []
    inputs = [str(c) for c in inputs if str(c) in features] or [c for c in features if c.startswith(INPUT_PREFIX)]
    return Locator(estimator=est, features=features, classes=classes, feature_config=fc, bands=bands or {},
                   corner_state=cs, inputs=inputs, used=_used_features(est, features), source=source, meta=meta)  # fmt: skip


def _schema_features(model) -> list[str] | None:
    """Input column names of an MLflow pyfunc model's signature."""
    try:
        schema = model.metadata.get_input_schema()
        return list(schema.input_names()) if schema is not None else None
    except Exception:  # noqa: BLE001 - no signature
        return None


def _load_pickle(path: Path):
    """A joblib file, or ModelNotFound naming it (a truncated or foreign file raises anything)."""
    from pipeline.learn.persist import load_estimator

    try:
        return load_estimator(path)
    except FileNotFoundError as exc:
        raise ModelNotFound(str(exc)) from exc
    except Exception as exc:  # noqa: BLE001 - unpickling fails in many ways; all mean "not a model file"
        raise ModelNotFound(f"{path}: not a readable joblib model file ({type(exc).__name__}: {exc})") from exc


def _from_path(p: Path) -> Locator:
    if p.is_dir():
        if (p / "MLmodel").is_file():  # a downloaded MLflow model folder
            return _from_mlflow_dir(p, str(p))
        f = p / MODEL_FILE
        if not f.is_file():
            cands = sorted(p.glob("*.joblib"))
            cands = [c for c in cands if c.name != CORNER_STATE_FILE]
            if len(cands) != 1:
                raise ModelNotFound(f"{p}: model folder has no {MODEL_FILE}"
                                    + (f" (found {[c.name for c in cands]})" if cands else ""))
            f = cands[0]
        return _assemble(_unpack(_load_pickle(f)), p, str(p))
    return _assemble(_unpack(_load_pickle(p)), p.parent, str(p))


def _from_mlflow_dir(local: Path, source: str) -> Locator:
    from pipeline.learn.tracking import load_model

    model = load_model(str(local))
    parts = _unpack(model)
    if "features" not in parts and model_features(parts["estimator"]) is None:
        try:
            import mlflow.pyfunc

            feats = _schema_features(mlflow.pyfunc.load_model(str(local)))
        except Exception:  # noqa: BLE001
            feats = None
        if feats:
            parts["features"] = feats
    side = local / "artifacts"
    return _assemble(parts, side if side.is_dir() else None, source)


def _from_uri(uri: str) -> Locator:
    import mlflow

    try:
        local = Path(mlflow.artifacts.download_artifacts(artifact_uri=uri))
    except Exception as exc:  # noqa: BLE001 - MLflow raises many kinds; name the URI
        raise ModelNotFound(f"model {uri!r} not found in the tracking store {mlflow.get_tracking_uri()}: "
                            f"{' '.join(str(exc).split())[:300]}") from exc
    return _from_mlflow_dir(local, uri)


def _ensure_tracking() -> None:
    """Point MLflow at screenwatch's store unless someone already chose one."""
    try:
        from mlflow.tracking._tracking_service.utils import is_tracking_uri_set
    except ImportError:  # pragma: no cover - older/newer MLflow
        def is_tracking_uri_set() -> bool:
            return False
    if not is_tracking_uri_set():
        from pipeline.learn.tracking import configure

        configure()


def load_locator(ref: str | os.PathLike, models_dir: str | os.PathLike | None = None) -> Locator:
    """The locator behind a registry URI, a model folder or a joblib file.

    Parameters
    ----------
    ref : str or path-like
        ``models:/isolator-locator@hgb``, ``runs:/<id>/model``, ``models/svm`` (a bundle
        folder), ``svm`` (a folder under ``models_dir``), or a ``.joblib`` file.
        Relative paths are tried against the repository root (never the CWD), then
        ``models_dir``.
    models_dir : path-like, optional
        Where bare model names live (default ``<repo>/models``).

    Raises
    ------
    ModelNotFound
        Naming the path or URI (and the places tried) when nothing loadable is there.
    """
    s = str(ref).strip()
    if not s:
        raise ModelNotFound("no model given (score.model / --model)")
    if is_uri(s):
        _ensure_tracking()
        return _from_uri(s)
    from pipeline.paths import repo_root, resolve

    p = Path(s).expanduser()
    mdir = Path(models_dir or repo_root() / "models")
    tried = [p] if p.is_absolute() else [resolve(p)] + ([mdir / p] if p.parts[0] != "models" else [])
    for cand in dict.fromkeys(tried):
        if cand.exists():
            return _from_path(cand)
    raise ModelNotFound(f"no model at {s!r} (tried {', '.join(str(t) for t in dict.fromkeys(tried))})")
