"""The sensitivity grid of thesis Section 4.3.1, for every corner and preset."""

from __future__ import annotations

from typing import Any, Mapping

from pipeline.names import CORNERS
from pipeline.scenarios.sampler import lift_off_kinds
from pipeline.scenarios.spec import RunSpec


def sensitivity_grid(sc: Mapping[str, Any]) -> list[RunSpec]:
    """Baseline per preset, then each ``dk`` applied to all corners and to one corner at a time.

    Parameters
    ----------
    sc : mapping
        The ``scenarios`` config node (uses ``sensitivity`` and ``seed``).

    Returns
    -------
    list of RunSpec
        Noise-free, nominal-nuisance runs (the thesis's study), in a fixed order.
    """
    sens = sc["sensitivity"]
    coupling = float(sens.get("coupling", 1.0))
    specs: list[RunSpec] = []
    for preset in sens["presets"]:
        def add(sweep: str, dks: tuple[float, ...], fault: str) -> None:
            i = len(specs)
            dkx = tuple(coupling * d for d in dks)
            specs.append(RunSpec(run_id=f"sens-{preset}-{sweep}-{i:04d}", dataset="sensitivity", group=i, repeat=0,
                                 seed=int(sc["seed"]) + i, preset=preset, fault_corner=fault, sweep=sweep,
                                 dk=dks, dkx=dkx, coastdown=str(sens.get("coastdown", "linear")),
                                 dofs=int(sens.get("dofs", 4)), lift_off=lift_off_kinds(sens)))

        add("baseline", (0.0,) * 4, "none")
        for sweep in sens["sweeps"]:
            for d in sens["dk"]:
                d = float(d)
                if sweep == "all":
                    add("all", (d,) * 4, "all")
                else:
                    add(sweep, tuple(d if c == sweep else 0.0 for c in CORNERS), sweep)
    return specs
