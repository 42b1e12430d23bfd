"""Fixtures of the learn tests (toy data lives in learn_toy.py)."""

from __future__ import annotations

import pytest

from learn_toy import make_toy


@pytest.fixture(scope="session")
def toy():
    return make_toy()


@pytest.fixture(scope="session")
def toy_shuffled():
    return make_toy(shuffle_labels=True, seed=3)


@pytest.fixture(scope="session")
def features(toy):
    return [c for c in toy.columns if "." in c]
