"""Headless matplotlib for every figure the pipeline writes.

Stages run on servers and in CI with no display, so figures use the Agg backend; the
import is lazy so that modules which only sometimes plot do not pay for matplotlib.
"""

from __future__ import annotations


def pyplot():
    """``matplotlib.pyplot`` on the Agg backend (kept if a backend was already chosen)."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt
