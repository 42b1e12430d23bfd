"""The feature preparation every locator and the state head can put in front of its model.

One chain, in this order, each step optional: the physics normaliser
(:mod:`pipeline.learn.physics`: mass, temperature and weight setting taken out), the mode
slots (:mod:`pipeline.learn.modes`: peaks re-slotted by the mode they lie at, on the
normalised frequencies) and the corner contrasts (:mod:`pipeline.learn.contrasts`: corner
differences, in which uniform nuisances cancel).  Written once here so that the trees, the
SVM, the MLP and the state head cannot drift apart in how they build it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from pipeline.learn.contrasts import contrast_step
from pipeline.learn.modes import modes_step
from pipeline.learn.physics import physics_step


def prep_steps(physics: Mapping | bool | None = None, modes: Mapping | bool | None = None,
               contrasts: bool | Sequence[str] | None = False) -> list[tuple[str, object]]:
    """Pipeline steps ``physics``, ``modes``, ``contrasts`` (each only when enabled).

    Parameters
    ----------
    physics : mapping, bool or None
        :class:`~pipeline.learn.physics.PhysicsNormaliser` keyword arguments (``True``: its
        defaults; ``None`` or ``False``: no normaliser).
    modes : mapping, bool or None
        :class:`~pipeline.learn.modes.ModeBands` keyword arguments; needs ``physics``.
    contrasts : bool, sequence of str or None
        All :data:`~pipeline.learn.contrasts.CONTRASTS` (``True``) or the named ones.

    Returns
    -------
    list of (str, transformer)

    Raises
    ------
    ValueError
        ``modes`` without ``physics``: the mode bands lie on the normalised frequencies.
    """
    has = lambda v: not (v is None or v is False)  # noqa: E731  ({} is a mapping of defaults)
    if has(modes) and not has(physics):
        raise ValueError("modes needs physics: the mode bands are taken on the normalised frequencies")
    return [*physics_step(physics), *modes_step(modes), *contrast_step(contrasts)]
