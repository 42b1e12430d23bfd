"""``python -m pipeline.bench NAME``: run one benchmark and write reports/bench/NAME.json."""

from __future__ import annotations

import importlib
import json
import sys

from pipeline.io.atomic import write_text
from pipeline.paths import repo_root

BENCHES = {
    "simulate": "pipeline.bench.simulate",
    "sweep": "pipeline.bench.sweep",
    "features": "pipeline.bench.features",
    "nuisance-split": "pipeline.bench.nuisance_split",   # a model study, run by hand like the benchmarks
    "front-ends": "pipeline.bench.front_ends",           # another: the SVM's and MLP's feature preparation
    "tree-variants": "pipeline.bench.tree_variants",     # and the trees' three candidate changes
    "learning-curve": "pipeline.bench.learning_curve",   # and the trees' gain per doubling of the runs
    "soft-vote": "pipeline.bench.soft_vote",             # and the trees' and network's probabilities averaged
    "large-holdout": "pipeline.bench.large_holdout",     # and the hold-out's precision and what hides small faults
    "commissioning-reference": "pipeline.bench.commissioning_reference",   # and a test read against the new screen
    "reference-holdout": "pipeline.bench.reference_holdout",   # and that reference locator on the fresh hold-out
    "reference-ageing": "pipeline.bench.reference_ageing",     # and how much of its gain survives mounts that drift
    "change-only": "pipeline.bench.change_only",               # and that locator on the change since commissioning alone
    "config3-model": "pipeline.bench.config3_model",           # and the campaign's config 3 put into the training model
    "resatec-heat": "pipeline.bench.resatec_heat",             # and the training model with the rig's Resatec heat response
    "linear-rig": "pipeline.bench.linear_rig",                 # and configs 2 and 3 on a rig whose Resatec is linear
    "softplus-reference": "pipeline.bench.softplus_reference", # and the reference locator trained on the rig's Resatec law
    "hammer-fusion": "pipeline.bench.hammer_fusion",           # and the campaign's hammer records as a second witness
    "softplus-config3": "pipeline.bench.softplus_config3",     # and config 3 read in the softplus-trained locator's own world
    "rig-effects": "pipeline.bench.rig_effects",               # and which of the rig's other effects moves config 3's cold tests
}


def main(argv: list[str]) -> int:
    if len(argv) != 1 or argv[0] not in BENCHES:
        print(f"usage: python -m pipeline.bench {{{','.join(BENCHES)}}}", file=sys.stderr)
        return 2
    name = argv[0]
    result = importlib.import_module(BENCHES[name]).run()
    out = repo_root() / "reports" / "bench" / f"{name}.json"
    write_text(out, json.dumps(result, indent=2) + "\n")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
