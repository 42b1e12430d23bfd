"""A small PyTorch MLP fault locator behind the scikit-learn estimator API."""

from __future__ import annotations

import contextlib
import warnings
from collections.abc import Sequence

import numpy as np
import pandas as pd
import torch
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.model_selection import GroupShuffleSplit, train_test_split
from sklearn.pipeline import Pipeline
from sklearn.utils.class_weight import compute_class_weight
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, validate_data

from pipeline.learn.prep import prep_steps
from pipeline.learn.select import RankedFeatureSelector


def resolve_device(device: str = "auto") -> torch.device:
    """``"auto"`` -> CUDA when present, else CPU; otherwise ``torch.device(device)``."""
    if device in (None, "auto"):
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    return torch.device(device)


@contextlib.contextmanager
def _torch_determinism(seed: int, n_threads: int | None, device: torch.device):
    """Seed torch inside a forked RNG, deterministic kernels, fixed threads; restore after."""
    prev_det = torch.are_deterministic_algorithms_enabled()
    prev_warn = torch.is_deterministic_algorithms_warn_only_enabled()
    prev_threads = torch.get_num_threads()
    devices = [device.index or 0] if device.type == "cuda" else []
    try:
        with torch.random.fork_rng(devices=devices):
            torch.manual_seed(seed)
            if device.type == "cuda":
                torch.cuda.manual_seed_all(seed)
            torch.use_deterministic_algorithms(True, warn_only=True)
            if n_threads:
                torch.set_num_threads(int(n_threads))
            yield
    finally:
        torch.use_deterministic_algorithms(prev_det, warn_only=prev_warn)
        if n_threads:
            torch.set_num_threads(prev_threads)


class TorchMLPClassifier(ClassifierMixin, BaseEstimator):
    """Multi-layer perceptron classifier (PyTorch) with built-in imputation and scaling.

    NaN features are replaced by the training medians, then standardised with the
    training mean/std; training uses AdamW and cross-entropy, with early stopping on
    a held-out validation split (the best epoch's weights are kept).  Fitting is
    seeded and deterministic on CPU; the fitted weights are stored as NumPy arrays so
    the estimator pickles without torch device state.  With ``n_members`` > 1 several
    networks are trained this way, each from its own seed, and their probabilities averaged.

    Parameters
    ----------
    hidden_sizes : sequence of int, default (64, 32)
        Widths of the hidden layers.
    dropout : float, default 0.1
        Dropout after each hidden ReLU.
    lr : float, default 1e-3
        AdamW learning rate.
    weight_decay : float, default 1e-4
        AdamW weight decay.
    max_epochs : int, default 200
    patience : int, default 20
        Epochs without validation-loss improvement before stopping.
    val_fraction : float, default 0.2
        Share of the training rows held out for early stopping (stratified, or by
        group when ``groups`` is passed to :meth:`fit`); 0 disables early stopping.
    batch_size : int, default 64
    class_weight : "balanced", dict or None, default None
        Loss weighting of the classes (as in scikit-learn).
    random_state : int, default 0
        Seed of the split, the initial weights, dropout and batch order.
    device : str, default "auto"
        ``"auto"`` (CUDA when present, else CPU), ``"cpu"``, ``"cuda"``, ``"cuda:1"`` ...
    n_threads : int or None, default 1
        Torch intra-op threads during fit/predict (fixed for reproducibility).
    n_members : int, default 1
        Networks trained with seeds ``random_state + i`` (each with its own validation
        split and early stopping); :meth:`predict_proba` averages their softmax.  Beyond
        the training ranges one network's answer depends on its seed, and the mean of
        several does much less (a deep ensemble).

    Attributes
    ----------
    classes_ : ndarray
        Class labels (e.g. the ``fault_corner`` strings), sorted.
    feature_names_in_ : ndarray of str
        Only when fitted on a DataFrame.
    members_ : list of dict
        Per network: imputation ``median``, scaling ``mean`` and ``scale``, the best
        epoch's ``state_dict`` (NumPy arrays), ``n_epochs``, ``best_epoch``, ``history``.
    n_epochs_, best_epoch_ : int
        Of the first member.
    history_ : list of dict
        The first member's per-epoch ``train_loss``, ``val_loss``, ``val_accuracy``.
    """

    def __init__(
        self,
        hidden_sizes: Sequence[int] = (64, 32),
        dropout: float = 0.1,
        lr: float = 1e-3,
        weight_decay: float = 1e-4,
        max_epochs: int = 200,
        patience: int = 20,
        val_fraction: float = 0.2,
        batch_size: int = 64,
        class_weight: str | None = None,
        random_state: int = 0,
        device: str = "auto",
        n_threads: int | None = 1,
        n_members: int = 1,
    ):
        self.hidden_sizes = hidden_sizes
        self.dropout = dropout
        self.lr = lr
        self.weight_decay = weight_decay
        self.max_epochs = max_epochs
        self.patience = patience
        self.val_fraction = val_fraction
        self.batch_size = batch_size
        self.class_weight = class_weight
        self.random_state = random_state
        self.device = device
        self.n_threads = n_threads
        self.n_members = n_members

    def __setstate__(self, state):
        # Pickles from before the seed ensemble (commit 2b30727; older MLflow registry
        # versions) hold one network as median_/mean_/scale_/state_dict_ and no n_members:
        # read them as a one-member ensemble, which predicts exactly what that network did.
        if "state_dict_" in state and "members_" not in state:
            state = dict(state)
            state.setdefault("n_members", 1)
            state["members_"] = [{
                "median": state.pop("median_"), "mean": state.pop("mean_"),
                "scale": state.pop("scale_"), "state_dict": state.pop("state_dict_"),
                "n_epochs": state.get("n_epochs_"), "best_epoch": state.get("best_epoch_"),
                "history": state.get("history_"),
            }]
        super().__setstate__(state)

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.allow_nan = True
        return tags

    # ------------------------------------------------------------------ fitting
    def fit(self, X, y, groups=None):
        """Train the network.

        Parameters
        ----------
        X : pandas.DataFrame or array-like of shape (n_samples, n_features)
            Features; NaN allowed.
        y : array-like of shape (n_samples,)
            Labels (strings such as ``"F2R"``, or any sortable labels).
        groups : array-like of shape (n_samples,), optional
            Scenario ids; the validation split then holds out whole groups.

        Returns
        -------
        self
        """
        self._check_params()
        arr, y = validate_data(self, X, y, ensure_all_finite="allow-nan", dtype=np.float64,
                               y_numeric=False)
        if pd.isna(y).any():
            raise ValueError("y contains missing labels")
        check_classification_targets(y)
        self.classes_, y_idx = np.unique(y, return_inverse=True)
        if len(self.classes_) < 2:
            raise ValueError(
                f"y has only one class {str(self.classes_[0])!r}; a classifier needs at least two"
            )
        seed = int(self.random_state or 0)
        device = resolve_device(self.device)
        self.device_ = str(device)
        # Member i is seeded seed + i (its validation split, initial weights, dropout and
        # batch order), so member 0 is the single network of n_members=1.
        self.members_ = [self._fit_member(arr, y, y_idx, groups, seed + i, device)
                         for i in range(int(self.n_members))]
        first = self.members_[0]
        self.n_epochs_, self.best_epoch_, self.history_ = first["n_epochs"], first["best_epoch"], first["history"]
        return self

    def _fit_member(self, arr, y, y_idx, groups, seed: int, device: torch.device) -> dict:
        """Train one network; its imputation medians, scaling and weights as a dict."""
        tr, va = self._split(len(arr), y_idx, groups, seed)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns
            med = np.nanmedian(arr[tr], axis=0)
        median = np.nan_to_num(med, nan=0.0)
        filled = np.where(np.isnan(arr), median, arr)
        mean = filled[tr].mean(axis=0)
        std = filled[tr].std(axis=0)
        scale = np.where(std > 1e-12, std, 1.0)
        Z = ((filled - mean) / scale).astype(np.float32)

        n_classes = len(self.classes_)
        with _torch_determinism(seed, self.n_threads, device):
            net = self._build(arr.shape[1], n_classes).to(device)
            weight = None
            if self.class_weight is not None:
                w = compute_class_weight(self.class_weight, classes=self.classes_, y=y)
                weight = torch.as_tensor(w, dtype=torch.float32, device=device)
            loss_fn = torch.nn.CrossEntropyLoss(weight=weight)
            opt = torch.optim.AdamW(net.parameters(), lr=self.lr, weight_decay=self.weight_decay)
            Xt = torch.from_numpy(Z[tr]).to(device)
            yt = torch.from_numpy(y_idx[tr].astype(np.int64)).to(device)
            Xv = torch.from_numpy(Z[va]).to(device) if len(va) else None
            yv = torch.from_numpy(y_idx[va].astype(np.int64)).to(device) if len(va) else None
            gen = torch.Generator().manual_seed(seed)
            best_loss, best_epoch, best_state, bad = np.inf, 0, None, 0
            history = []
            bs = max(1, int(self.batch_size))
            for epoch in range(1, int(self.max_epochs) + 1):
                net.train()
                perm = torch.randperm(len(tr), generator=gen).to(device)
                total = 0.0
                for start in range(0, len(tr), bs):
                    idx = perm[start : start + bs]
                    opt.zero_grad(set_to_none=True)
                    loss = loss_fn(net(Xt[idx]), yt[idx])
                    loss.backward()
                    opt.step()
                    total += float(loss.detach()) * len(idx)
                rec = {"epoch": epoch, "train_loss": total / len(tr)}
                if Xv is not None:
                    net.eval()
                    with torch.no_grad():
                        logits = net(Xv)
                        vloss = float(loss_fn(logits, yv))
                        vacc = float((logits.argmax(1) == yv).float().mean())
                    rec.update(val_loss=vloss, val_accuracy=vacc)
                    monitored = vloss
                else:
                    monitored = rec["train_loss"]
                history.append(rec)
                if monitored < best_loss - 1e-6:
                    best_loss, best_epoch, bad = monitored, epoch, 0
                    best_state = {k: v.detach().cpu().numpy().copy()
                                  for k, v in net.state_dict().items()}
                else:
                    bad += 1
                    if Xv is not None and bad >= int(self.patience):
                        break
        return {"median": median, "mean": mean, "scale": scale, "state_dict": best_state,
                "n_epochs": len(history), "best_epoch": best_epoch, "history": history}

    def _check_params(self):
        if not 0.0 <= float(self.val_fraction) < 1.0:
            raise ValueError(f"val_fraction must be in [0, 1), got {self.val_fraction}")
        if int(self.max_epochs) < 1:
            raise ValueError(f"max_epochs must be >= 1, got {self.max_epochs}")
        if not 0.0 <= float(self.dropout) < 1.0:
            raise ValueError(f"dropout must be in [0, 1), got {self.dropout}")
        if not (self.class_weight is None or self.class_weight == "balanced"
                or isinstance(self.class_weight, dict)):
            raise ValueError(
                f"class_weight must be None, 'balanced' or a dict, got {self.class_weight!r}"
            )
        if int(self.n_members) < 1:
            raise ValueError(f"n_members must be >= 1, got {self.n_members}")
        if any(int(h) < 1 for h in self.hidden_sizes):
            raise ValueError(f"hidden_sizes must be positive, got {self.hidden_sizes}")

    def _split(self, n, y_idx, groups, seed):
        all_idx = np.arange(n)
        frac = float(self.val_fraction)
        if frac <= 0 or n < 10:
            return all_idx, np.array([], dtype=int)
        if groups is not None:
            groups = np.asarray(groups)
            if len(np.unique(groups)) >= 2:
                gss = GroupShuffleSplit(n_splits=1, test_size=frac, random_state=seed)
                tr, va = next(gss.split(all_idx, y_idx, groups))
                return np.sort(tr), np.sort(va)
        counts = np.bincount(y_idx)
        n_val = int(np.ceil(frac * n))
        stratify = y_idx if counts.min() >= 2 and n_val >= len(counts) else None
        tr, va = train_test_split(all_idx, test_size=frac, random_state=seed, stratify=stratify)
        return np.sort(tr), np.sort(va)

    def _build(self, n_in: int, n_out: int) -> torch.nn.Module:
        layers: list[torch.nn.Module] = []
        width = n_in
        for h in self.hidden_sizes:
            layers += [torch.nn.Linear(width, int(h)), torch.nn.ReLU()]
            if self.dropout:
                layers.append(torch.nn.Dropout(float(self.dropout)))
            width = int(h)
        layers.append(torch.nn.Linear(width, n_out))
        return torch.nn.Sequential(*layers)

    # --------------------------------------------------------------- prediction
    def _as_array(self, X) -> np.ndarray:
        """Validated float array for prediction; DataFrames are matched by column name."""
        if isinstance(X, pd.DataFrame) and hasattr(self, "feature_names_in_"):
            names = list(self.feature_names_in_)
            absent = [c for c in names if c not in X.columns]
            if absent:
                raise ValueError(f"input lacks feature columns: {absent[:10]}")
            X = X.loc[:, names]
        return validate_data(self, X, reset=False, ensure_all_finite="allow-nan",
                             dtype=np.float64)

    def _module(self, state_dict: dict, device: torch.device) -> torch.nn.Module:
        net = self._build(self.n_features_in_, len(self.classes_))
        net.load_state_dict({k: torch.from_numpy(np.asarray(v)) for k, v in state_dict.items()})
        return net.to(device).eval()

    def predict_proba(self, X) -> np.ndarray:
        """Class probabilities (the members' mean), columns in the order of ``classes_``.

        Parameters
        ----------
        X : pandas.DataFrame or array-like of shape (n_samples, n_features)

        Returns
        -------
        ndarray of shape (n_samples, n_classes)
        """
        check_is_fitted(self, "members_")
        arr = self._as_array(X)
        device = resolve_device(self.device)
        if device.type == "cuda" and not torch.cuda.is_available():
            device = torch.device("cpu")  # fitted on a GPU machine, used on a CPU one
        prev = torch.get_num_threads()
        if self.n_threads:
            torch.set_num_threads(int(self.n_threads))
        try:
            proba = np.zeros((len(arr), len(self.classes_)))
            for m in self.members_:
                Z = ((np.where(np.isnan(arr), m["median"], arr) - m["mean"]) / m["scale"]).astype(np.float32)
                with torch.no_grad():
                    logits = self._module(m["state_dict"], device)(torch.from_numpy(Z).to(device))
                    proba += torch.softmax(logits.double(), dim=1).cpu().numpy()
        finally:
            if self.n_threads:
                torch.set_num_threads(prev)
        return proba / len(self.members_)

    def predict(self, X) -> np.ndarray:
        """Most probable class per row (an element of ``classes_``)."""
        check_is_fitted(self, "members_")
        return self.classes_[np.argmax(self.predict_proba(X), axis=1)]


def make_mlp(k_features: int | None = None, ranking=None, physics=None, modes=None, contrasts=False,
             exclude=(), **mlp_params) -> Pipeline:
    """MLP fault locator: (physics, modes, contrasts) -> ranked selection -> :class:`TorchMLPClassifier`.

    Parameters
    ----------
    k_features : int or None, default None
        Features kept from ``ranking`` (``None``: all).
    ranking : pandas.DataFrame, sequence of str or None
        Sensitivity ranking.
    physics : mapping, bool or None, default None
        :class:`~pipeline.learn.physics.PhysicsNormaliser` keyword arguments; ``None``:
        raw features.
    modes : mapping, bool or None, default None
        :class:`~pipeline.learn.modes.ModeBands` keyword arguments (needs ``physics``).
    contrasts : bool or sequence of str, default False
        Append the :class:`~pipeline.learn.contrasts.CornerContrasts` columns.
    exclude : str or sequence of str, default ()
        Feature-name prefixes the network never sees
        (:class:`~pipeline.learn.select.RankedFeatureSelector` ``exclude``).
    **mlp_params
        Passed to :class:`TorchMLPClassifier` (``hidden_sizes`` lists are made tuples).

    Returns
    -------
    sklearn.pipeline.Pipeline
        Steps (``physics``, ``modes``, ``contrasts``), ``select`` and ``clf``.
    """
    if "hidden_sizes" in mlp_params:
        mlp_params["hidden_sizes"] = tuple(int(h) for h in mlp_params["hidden_sizes"])
    return Pipeline(
        [
            *prep_steps(physics, modes, contrasts),
            ("select", RankedFeatureSelector(ranking=ranking, k_features=k_features, exclude=exclude)),
            ("clf", TorchMLPClassifier(**mlp_params)),
        ]
    )
