"""Screen and isolator presets by name: what a dataset's ``scenarios.presets`` list names.

Its own module because two stages read it: ``simulate`` builds its runs' screens from it, and
``features`` only looks up each preset's isolator kind, so it should not depend on the engines.
"""

from __future__ import annotations

from omegaconf import OmegaConf

from pipeline.config import compose, conf_dir, to_dict


def load_presets(names) -> dict:
    """Preset name -> ``{"screen": node or None, "isolator": node}``.

    A name that is a screen option (``conf/screen/<name>.yaml``, e.g. the calibrated
    ``calibrated/config2_cold``) brings its own geometry, inertias and isolators; any other
    name is an isolator option (``conf/isolator/<name>.yaml``) on the configured screen.
    """
    out = {}
    for n in names:
        if (conf_dir() / "screen" / f"{n}.yaml").exists():
            c = to_dict(compose([f"screen={n}"]))
            out[n] = {"screen": c["screen"], "isolator": c["isolator"]}
            continue
        path = conf_dir() / "isolator" / f"{n}.yaml"
        if not path.exists():
            raise ValueError(f"no screen or isolator preset {n!r} (looked for conf/screen/{n}.yaml and {path})")
        out[n] = {"screen": None, "isolator": OmegaConf.to_container(OmegaConf.load(path), resolve=True)}
    return out
