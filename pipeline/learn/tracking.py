"""MLflow helpers: tracking store, parent/child runs, params, metrics, figures, models.

The default store is ``sqlite:///<repo>/mlflow.db`` with artifacts under
``<repo>/mlartifacts/`` (``MLFLOW_TRACKING_URI`` overrides).  One parent run per
``dvc repro`` (found again by a ``screenwatch.repro_key`` tag, so separate stage
processes share it) holds one child run per model; :func:`repro_key` says which repro a
stage belongs to.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import subprocess
import tempfile
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from urllib.parse import unquote

import pandas as pd

import mlflow
from mlflow.tracking import MlflowClient

from pipeline.learn.evaluate import flat_metrics
from pipeline.learn.persist import load_estimator, save_estimator
from pipeline.learn.pyfunc import LocatorModel, predict_frame
from pipeline.names import REPRO_ENV  # re-exported: set by ``screenwatch pipeline``, the parent key
from pipeline.paths import repo_root

__all__ = [
    "configure", "default_tracking_uri", "get_or_create_experiment", "parent_run", "repro_key", "REPRO_ENV",
    "child_run", "flatten_params", "log_params", "log_metrics", "log_figure",
    "log_feature_list", "data_hash", "git_commit", "log_run_context", "log_model",
    "load_model", "save_estimator", "load_estimator", "REGISTERED_MODEL", "BUNDLE_TAG", "file_sha256",
    "find_bundle_run",
]

REGISTERED_MODEL = "isolator-locator"
REPRO_TAG = "screenwatch.repro_key"
PARENT_TAG = "mlflow.parentRunId"
#: The SHA-256 of the run's ``model.joblib``: how a later stage finds the run that trained a model
#: folder without the folder naming the run (a run id there would change the folder's DVC hash on
#: every retrain, so identical code and data would not give identical ``models/<name>/``).
BUNDLE_TAG = "screenwatch.model_sha256"
_MAX_PARAM_VALUE = 6000
_MAX_KEY = 250


def default_tracking_uri() -> str:
    """``MLFLOW_TRACKING_URI`` if set, else ``sqlite:///<repo root>/mlflow.db``."""
    return os.environ.get("MLFLOW_TRACKING_URI") or f"sqlite:///{repo_root() / 'mlflow.db'}"


def configure(tracking_uri: str | None = None) -> str:
    """Point MLflow at ``MLFLOW_TRACKING_URI`` if set, else ``tracking_uri``; return it.

    The environment wins because DVC stages read ``tracking.uri`` from the committed
    ``params.yaml``, which is composed without it (:mod:`pipeline.params`) and so always
    holds the embedded store: without this, a stage would ignore the server a user chose
    (and ``dvc exp run --temp`` would write into its throw-away copy of ``mlflow.db``).
    """
    uri = os.environ.get("MLFLOW_TRACKING_URI") or tracking_uri or default_tracking_uri()
    mlflow.set_tracking_uri(uri)
    if uri.startswith("sqlite:"):
        mlflow.set_registry_uri(uri)
    return uri


def _artifact_root(uri: str) -> Path:
    """``mlartifacts/`` beside a sqlite store, else under the repo root."""
    if uri.startswith("sqlite:///"):
        db = Path(unquote(uri[len("sqlite:///"):].split("?")[0]))
        return db.resolve().parent / "mlartifacts"
    return repo_root() / "mlartifacts"


def get_or_create_experiment(name: str, artifact_location: str | None = None) -> str:
    """Id of experiment ``name``, creating it (artifacts under ``mlartifacts/<name>``).

    Parameters
    ----------
    name : str
        Experiment name, e.g. ``"train"``.
    artifact_location : str, optional
        Overrides the default artifact root of a new experiment.

    Returns
    -------
    str
    """
    exp = mlflow.get_experiment_by_name(name)
    if exp is not None:
        return exp.experiment_id
    uri = mlflow.get_tracking_uri()
    if artifact_location is None and not uri.startswith(("http:", "https:", "databricks")):
        root = _artifact_root(uri) / name  # a server picks its own artifact root
        root.mkdir(parents=True, exist_ok=True)
        artifact_location = root.as_uri()
    return mlflow.create_experiment(name, artifact_location=artifact_location)


def repro_key(table: pd.DataFrame) -> str:
    """Parent-run key shared by the stages of one ``dvc repro``.

    ``screenwatch pipeline`` names its repro in :data:`REPRO_ENV`, so its stages keep one
    parent when a commit lands mid-repro, and a second repro of the same commit gets its
    own.  Stages run by a bare ``dvc repro`` or ``dvc exp run`` fall back to the code and
    the data: the git commit (``+dirty``) and :func:`data_hash` of ``table``.
    """
    given = os.environ.get(REPRO_ENV, "").strip()
    return given or f"{git_commit() or 'nogit'}:{data_hash(table)}"


def parent_run(
    experiment: str,
    repro_key: str,
    run_name: str | None = None,
    tags: Mapping[str, str] | None = None,
) -> str:
    """Id of the parent run tagged ``screenwatch.repro_key = repro_key``, created if absent.

    Several stage processes of one ``dvc repro`` pass the same key (e.g. the git
    commit plus the data hash) and so share one parent.  The parent is created in
    FINISHED state; children attach by the ``mlflow.parentRunId`` tag.

    Returns
    -------
    str
        The parent run id.
    """
    exp_id = get_or_create_experiment(experiment)
    key = str(repro_key).replace("'", "")
    found = mlflow.search_runs(
        experiment_ids=[exp_id], filter_string=f"tags.`{REPRO_TAG}` = '{key}'",
        output_format="list", max_results=1,
    )
    if found:
        return found[0].info.run_id
    client = MlflowClient()
    run = client.create_run(
        exp_id, run_name=run_name or f"repro-{key[:12]}", tags={REPRO_TAG: key, **(tags or {})}
    )
    client.set_terminated(run.info.run_id, "FINISHED")
    return run.info.run_id


@contextlib.contextmanager
def child_run(
    parent_run_id: str | None,
    run_name: str,
    tags: Mapping[str, str] | None = None,
    experiment: str | None = None,
) -> Iterator[mlflow.ActiveRun]:
    """Start (and end) a run nested under ``parent_run_id``; a plain run when ``None``.

    Parameters
    ----------
    parent_run_id : str or None
    run_name : str
        E.g. ``"svm"`` or ``"mlp"``.
    tags : mapping, optional
    experiment : str, optional
        Experiment name when there is no parent (default: the active experiment).

    Yields
    ------
    mlflow.ActiveRun
    """
    t = dict(tags or {})
    if parent_run_id is not None:
        exp_id = MlflowClient().get_run(parent_run_id).info.experiment_id
        t[PARENT_TAG] = parent_run_id
    else:
        exp_id = get_or_create_experiment(experiment) if experiment else None
    with mlflow.start_run(experiment_id=exp_id, run_name=run_name, tags=t, nested=True) as run:
        yield run


def flatten_params(params, sep: str = ".", prefix: str = "") -> dict[str, str]:
    """Nested dict / OmegaConf config -> flat ``{"model.estimator.C": "10.0"}``.

    Lists become their string form; ``None`` becomes ``"None"``.
    """
    try:
        from omegaconf import DictConfig, ListConfig, OmegaConf

        if isinstance(params, (DictConfig, ListConfig)):
            params = OmegaConf.to_container(params, resolve=True)
    except ImportError:  # pragma: no cover
        pass
    out: dict[str, str] = {}
    if isinstance(params, Mapping):
        for k, v in params.items():
            key = f"{prefix}{sep}{k}" if prefix else str(k)
            if isinstance(v, Mapping) and v:
                out.update(flatten_params(v, sep=sep, prefix=key))
            else:
                out[key] = str(v)
    else:
        out[prefix or "value"] = str(params)
    return out


def log_params(params) -> dict[str, str]:
    """Log a (nested) params dict, flattened, in batches; returns what was logged."""
    flat = flatten_params(params)
    flat = {k[:_MAX_KEY]: v[:_MAX_PARAM_VALUE] for k, v in flat.items()}
    items = list(flat.items())
    for i in range(0, len(items), 100):
        mlflow.log_params(dict(items[i : i + 100]))
    return flat


def log_metrics(metrics: Mapping, prefix: str = "", step: int | None = None) -> dict[str, float]:
    """Log every finite scalar of a (nested) metrics dict as ``prefix`` + dotted key.

    Uses :func:`pipeline.learn.evaluate.flat_metrics`: ``per_class`` becomes
    ``recall.F2R`` / ``precision.F2R`` / ``f1.F2R``; lists (the confusion matrix) and
    ``None`` are skipped.  Returns what was logged.
    """
    flat = flat_metrics(dict(metrics), prefix=prefix)
    items = list(flat.items())
    for i in range(0, len(items), 500):
        mlflow.log_metrics(dict(items[i : i + 500]), step=step)
    return flat


def log_figure(path: str | os.PathLike, artifact_path: str = "figures") -> None:
    """Log a figure file (PNG) as a run artifact under ``artifact_path``."""
    mlflow.log_artifact(str(path), artifact_path=artifact_path)


def log_feature_list(features: Iterable[str], name: str = "features.txt") -> None:
    """Log the model's feature columns as a text artifact and ``n_features`` param."""
    features = list(features)
    mlflow.log_text("\n".join(features) + "\n", name)
    mlflow.log_param("n_features", len(features))


def file_sha256(path: str | os.PathLike) -> str:
    """SHA-256 of a file's bytes (64 hex digits)."""
    with open(path, "rb") as f:
        return hashlib.file_digest(f, "sha256").hexdigest()


def find_bundle_run(model_file: str | os.PathLike, experiment: str) -> str | None:
    """Id of the newest run in ``experiment`` tagged :data:`BUNDLE_TAG` = the file's SHA-256.

    ``None`` when the store holds no such run: a model folder restored from the DVC cache into
    a fresh tracking store, or a store the training did not log to.

    Parameters
    ----------
    model_file : path
        The bundle's ``model.joblib``.
    experiment : str
        The experiment the train stage logs to, e.g. ``"train"``.
    """
    exp = mlflow.get_experiment_by_name(experiment)
    if exp is None:
        return None
    found = mlflow.search_runs(
        experiment_ids=[exp.experiment_id], filter_string=f"tags.`{BUNDLE_TAG}` = '{file_sha256(model_file)}'",
        order_by=["attributes.start_time DESC"], output_format="list", max_results=1,
    )
    return found[0].info.run_id if found else None


def data_hash(df: pd.DataFrame) -> str:
    """Stable SHA-256 of a table: column names, dtypes, index and values.

    The same table gives the same hash in every process and session (pandas'
    fixed-key row hashing, not Python's salted ``hash``).

    Returns
    -------
    str
        64 hex digits.
    """
    h = hashlib.sha256()
    for c in df.columns:
        h.update(f"{c}\x1f{df[c].dtype}\x1e".encode())
    h.update(pd.util.hash_pandas_object(df, index=True).to_numpy().tobytes())
    return h.hexdigest()


#: Tracked files DVC itself rewrites during a repro (the lock, the ``cache: false`` metrics and
#: reports): a change there says nothing about the code or config a run used.  reports/bench is
#: not among them: the studies there are written by hand and committed, so an edit counts.
_NOT_DIRTY = (":(exclude)dvc.lock", ":(exclude)reports/metrics", ":(exclude)reports/sensitivity")
#: Git settings that would read ``:(exclude)`` as a literal file name, and so report DVC's own
#: outputs as dirty again.
_PATHSPEC_ENV = ("GIT_LITERAL_PATHSPECS", "GIT_GLOB_PATHSPECS", "GIT_NOGLOB_PATHSPECS", "GIT_ICASE_PATHSPECS")


def git_commit(root: str | os.PathLike | None = None) -> str | None:
    """HEAD commit of the repository at ``root``, or ``None``.

    ``+dirty`` is appended when a tracked file other than DVC's own outputs (:data:`_NOT_DIRTY`)
    differs from it.
    """
    cwd = str(root or repo_root())
    try:
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=cwd, capture_output=True,
                             text=True, timeout=10, check=True).stdout.strip()
        env = {k: v for k, v in os.environ.items() if k not in _PATHSPEC_ENV}
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--", ".", *_NOT_DIRTY],
                               cwd=cwd, capture_output=True, text=True, timeout=10, env=env).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return sha + ("+dirty" if dirty else "") if sha else None


def log_run_context(
    config=None,
    table: pd.DataFrame | None = None,
    features: Iterable[str] | None = None,
) -> dict[str, str]:
    """Log the composed config (flattened), git commit, data hash and feature list.

    Returns
    -------
    dict
        The tags set (``git_commit``, ``data_hash``).
    """
    tags: dict[str, str] = {}
    commit = git_commit()
    if commit:
        tags["git_commit"] = commit
        tags["mlflow.source.git.commit"] = commit.split("+")[0]
    if table is not None:
        tags["data_hash"] = data_hash(table)
        mlflow.log_param("data_hash", tags["data_hash"])
        mlflow.log_param("n_rows", len(table))
    if tags:
        mlflow.set_tags(tags)
    if config is not None:
        log_params(config)
    if features is not None:
        log_feature_list(features)
    return tags


def _pip_requirements() -> list[str]:
    from importlib.metadata import PackageNotFoundError, version

    reqs = []
    for pkg in ("mlflow", "scikit-learn", "torch", "pandas", "numpy", "joblib"):
        try:
            reqs.append(f"{pkg}=={version(pkg)}")
        except PackageNotFoundError:  # pragma: no cover
            pass
    return reqs


def log_model(
    estimator,
    X_example: pd.DataFrame,
    name: str = "model",
    registered_model_name: str | None = REGISTERED_MODEL,
    n_example: int = 3,
    alias: str | None = None,
):
    """Log a fitted classifier as an MLflow pyfunc model, with signature and example.

    The estimator is saved with joblib as the ``estimator`` artifact of a
    :class:`~pipeline.learn.pyfunc.LocatorModel`, whose ``predict`` takes a feature
    DataFrame and returns the predicted ``fault_corner`` and ``p_<class>`` columns.  Loading it
    needs screenwatch installed: the package does not go along as ``code_paths``, because
    MLflow (3.18) then refuses to load the model unless ``MLFLOW_ALLOW_MODEL_CODE_EXECUTION``
    is set, and every ``models:/`` load here would need it.

    Parameters
    ----------
    estimator : fitted classifier
    X_example : pandas.DataFrame
        Rows of the training features (the first ``n_example`` are the input example;
        all of them feed the signature).
    name : str, default "model"
        Model name within the run.
    registered_model_name : str or None, default "isolator-locator"
        Register a new version under this name; ``None`` skips the registry.
    n_example : int, default 3
    alias : str, optional
        Registry alias moved to the new version (``models:/<registered_model_name>@<alias>``),
        e.g. the model kind, so that a repro that retrains only one kind cannot change
        what another kind's alias serves, as ``latest`` would.

    Returns
    -------
    mlflow.models.model.ModelInfo
    """
    from mlflow.models import infer_signature

    if mlflow.active_run() is None:
        raise RuntimeError("log_model needs an active MLflow run (use child_run)")
    names = getattr(estimator, "feature_names_in_", None)
    X = X_example.loc[:, [str(n) for n in names]] if names is not None else X_example
    X = X.astype("float64")
    example = X.head(n_example)
    signature = infer_signature(X, predict_frame(estimator, example))
    if alias is not None and registered_model_name is None:
        raise ValueError(f"alias {alias!r} needs a registered_model_name to point into")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "estimator.joblib"
        save_estimator(estimator, path)
        info = mlflow.pyfunc.log_model(
            name=name,
            python_model=LocatorModel(),
            artifacts={"estimator": str(path)},
            signature=signature,
            input_example=example,
            registered_model_name=registered_model_name,
            pip_requirements=_pip_requirements(),
        )
    if alias is not None:
        MlflowClient().set_registered_model_alias(registered_model_name, alias, str(info.registered_model_version))
    return info


def load_model(uri: str | os.PathLike):
    """A fitted classifier from a registry/run URI or a local file.

    Parameters
    ----------
    uri : str or path-like
        ``models:/isolator-locator@hgb`` (an alias), ``models:/name/3``, ``runs:/<id>/model``,
        ``models:/m-...``, a logged model folder, or a joblib file from
        :func:`save_estimator`.

    Returns
    -------
    estimator
        The unwrapped classifier (``predict``, ``predict_proba``, ``classes_``); for a
        pyfunc model that is not a :class:`LocatorModel`, the pyfunc model itself.
    """
    s = str(uri)
    p = Path(s)
    if "://" not in s and not s.startswith("models:") and p.is_file():
        return load_estimator(p)
    model = mlflow.pyfunc.load_model(s)
    try:
        inner = model.unwrap_python_model()
    except Exception:  # not a python_model flavour
        return model
    return inner.estimator if isinstance(inner, LocatorModel) else model
