"""Every module a DVC stage runs is one of that stage's declared deps.

DVC reruns a stage only when a declared dep changes, so a module the stage runs but does not
declare goes stale silently (``pipeline/names.py`` once sat under every stage, declared by none).
Each stage is ``python -m pipeline.stages <stage> --params params.yaml``: the stage entry
(``pipeline/stages/__main__.py``) and the config loader it imports run first, then the stage's
module.  The imports are read from the source (``ast``), function-level
ones included since many stages import lazily, with what Python also runs: the parent
packages' ``__init__`` files and a package's lazily exported names (``pipeline.io._LAZY``).
Hydra builds the models from ``_target_`` strings no import names, so those count too.
"""

import ast
from pathlib import Path

import pytest
import yaml

from pipeline.paths import repo_root
from pipeline.stages.__main__ import stage_module

ROOT = repo_root()

#: What runs before the stage's module in every stage (its imports: pipeline.params, pipeline.config).
ENTRY = ("pipeline.stages.__main__",)
#: How every stage's command starts; what follows is the stage (tests/test_stage_entry.py runs it).
STAGE_CMD = ("python", "-m", "pipeline.stages")

#: MLflow run logging, with the model-registry helpers it imports, is left out of the stages that
#: only log through it and write nothing it returns.
LOGGING = "pipeline.learn.tracking"
LOGGING_ONLY = ("simulate", "sensitivity")

#: Stages that run what ``conf/model`` instantiates: train and train_reference build their
#: models' estimators, evaluate unpickles every model's.
TARGETS = {"train": ("conf/model/svm.yaml", "conf/model/mlp.yaml", "conf/model/hgb.yaml", "conf/model/corner_state"),
           "train_reference": ("conf/model/hgb_ref.yaml", "conf/model/corner_state"),
           "evaluate": ("conf/model",)}


def _file(module: str, base: Path = ROOT) -> Path | None:
    """Source file of ``module`` under ``base`` (the folder holding the ``pipeline`` package)."""
    p = base.joinpath(*module.split("."))
    for f in (p / "__init__.py", p.with_suffix(".py")):
        if f.is_file():
            return f
    return None


def _lazy_names(init: Path) -> dict[str, str]:
    """A package's ``_LAZY = {"name": "submodule", ...}`` table, where it has one."""
    for node in ast.parse(init.read_text()).body:
        if (isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "_LAZY" for t in node.targets)
                and isinstance(node.value, ast.Dict)):
            return {k.value: v.value for k, v in zip(node.value.keys, node.value.values)}
    return {}


def _imports(path: Path, base: Path = ROOT) -> set[str]:
    """``pipeline.*`` modules ``path`` imports anywhere in its body."""
    package = list(path.relative_to(base).parts[:-1])        # what `from . import x` is relative to
    found = set()
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.split(".")[0] == "pipeline"}
        elif isinstance(node, ast.ImportFrom):
            prefix = package[: len(package) - node.level + 1] if node.level else []
            module = ".".join(prefix + ([node.module] if node.module else []))
            if module.split(".")[0] != "pipeline":
                continue
            found.add(module)
            init = _file(module, base)
            lazy = _lazy_names(init) if init is not None and init.name == "__init__.py" else {}
            for a in node.names:
                if _file(f"{module}.{a.name}", base):
                    found.add(f"{module}.{a.name}")              # from package import module
                elif a.name in lazy:
                    found.add(f"{module}.{lazy[a.name]}")        # a name the package loads on first use
    return found


def _closure(modules, base: Path = ROOT, skip: frozenset = frozenset()) -> set[str]:
    """Files, relative to ``base``, of ``modules`` and of everything they run, less ``skip``'s."""
    missing = [m for m in modules if _file(m, base) is None]
    assert not missing, f"no source file for {missing}"
    seen, todo = set(), list(modules)
    while todo:
        m = todo.pop()
        if m in seen or m in skip or _file(m, base) is None:
            continue
        seen.add(m)
        parts = m.split(".")
        todo.extend(".".join(parts[:i]) for i in range(1, len(parts)))     # parent packages run first
        todo.extend(_imports(_file(m, base), base))
    return {str(_file(m, base).relative_to(base)) for m in seen}


def _targets(*confs: str) -> set[str]:
    """Modules named by the ``_target_`` values of the ``confs`` files and folders (``pipeline.x.y.name`` -> ``pipeline.x.y``)."""
    def walk(node):
        if isinstance(node, dict):
            for k, v in node.items():
                if k == "_target_" and isinstance(v, str):
                    yield v
                yield from walk(v)
        elif isinstance(node, list):
            for v in node:
                yield from walk(v)

    found = set()
    files = [f for c in confs for f in ([ROOT / c] if (ROOT / c).is_file() else sorted((ROOT / c).rglob("*.yaml")))]
    for f in files:
        for target in walk(yaml.safe_load(f.read_text())):
            module = target.rsplit(".", 1)[0]
            while module and _file(module) is None:              # pipeline.x.y.Class.method
                module = module.rpartition(".")[0]
            assert module.startswith("pipeline"), f"{f}: _target_ {target!r} is not a pipeline module"
            found.add(module)
    return found


def _stages() -> dict[str, dict]:
    stages = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]
    return {name: st.get("do", st) for name, st in stages.items()}


def stage_modules(stage: str) -> set[str]:
    """Repo-relative files of every module ``stage`` runs."""
    cmd = _stages()[stage]["cmd"].split()
    assert tuple(cmd[:3]) == STAGE_CMD, f"dvc.yaml stage {stage!r}: {' '.join(cmd)!r} does not start with {STAGE_CMD}"
    roots = {*ENTRY, stage_module(cmd[3]), *(_targets(*TARGETS[stage]) if stage in TARGETS else ())}
    return _closure(roots, skip=frozenset({LOGGING}) if stage in LOGGING_ONLY else frozenset())


@pytest.mark.parametrize("stage", sorted(_stages()))
def test_stage_declares_every_module_it_runs(stage):
    deps = [d if isinstance(d, str) else next(iter(d)) for d in _stages()[stage].get("deps", [])]
    covered = [d.rstrip("/") for d in deps if "${" not in d]
    missing = sorted(f for f in stage_modules(stage) if not any(f == d or f.startswith(d + "/") for d in covered))
    assert not missing, f"dvc.yaml stage {stage!r} runs but does not declare: {missing}"


@pytest.mark.parametrize("stage", sorted(_stages()))
def test_stage_declares_no_module_it_does_not_run(stage):
    """A declared code dep the stage never runs reruns it for nothing (features once declared
    the engines, for a preset lookup)."""
    runs = stage_modules(stage)
    code = [d for d in (d if isinstance(d, str) else next(iter(d)) for d in _stages()[stage].get("deps", []))
            if d.startswith("pipeline/") and "${" not in d]
    unused = [d for d in code if not any(f == d or f.startswith(d.rstrip("/") + "/") for f in runs)]
    assert not unused, f"dvc.yaml stage {stage!r} declares code it does not run: {unused}"


def test_the_import_reader_sees_what_python_runs(tmp_path):
    campaign = stage_modules("campaign")
    assert "pipeline/rig/campaign.py" in campaign           # imported only inside run()
    assert {"pipeline/stages/__main__.py", "pipeline/params.py", "pipeline/config.py", "pipeline/__init__.py"} <= campaign
    assert not any("pipeline/cli.py" in stage_modules(st) for st in _stages())      # the CLI runs no stage
    assert "pipeline/learn/mlp.py" in stage_modules("evaluate")   # a _target_ (conf/model/mlp.yaml) only
    assert "pipeline/learn/tracking.py" in stage_modules("train")
    simulate = {*ENTRY, "pipeline.stages.simulate_dataset"}
    assert {"pipeline/learn/tracking.py", "pipeline/learn/pyfunc.py"} <= _closure(simulate)   # what LOGGING_ONLY leaves out
    assert "pipeline/learn/pyfunc.py" not in stage_modules("simulate")
    assert _targets("conf/model") >= {"pipeline.learn.svm", "pipeline.learn.mlp", "pipeline.learn.gbt",
                                      "pipeline.reference.locator"}
    assert "pipeline/reference/locator.py" in stage_modules("evaluate")
    assert "pipeline/reference/locator.py" not in stage_modules("train")   # only train_reference builds it
    # relative imports, parent packages and a lazily exported name, in a scratch package
    pkg = tmp_path / "pipeline"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "sub" / "__init__.py").write_text('_LAZY = {"thing": "lazy"}\n')
    (pkg / "sub" / "lazy.py").write_text("")
    (pkg / "sub" / "sibling.py").write_text("")
    (pkg / "other.py").write_text("")
    (pkg / "sub" / "a.py").write_text("from . import sibling\nfrom ..other import x\n\n"
                                      "def f():\n    from pipeline.sub import thing\n")
    assert _closure(["pipeline.sub.a"], base=tmp_path) == {
        "pipeline/__init__.py", "pipeline/sub/__init__.py", "pipeline/sub/a.py", "pipeline/sub/sibling.py",
        "pipeline/other.py", "pipeline/sub/lazy.py"}
