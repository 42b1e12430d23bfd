"""Fixtures of the scoring tests: a toy model bundle and a batch of test measurements."""

from __future__ import annotations

import pytest

from tests.scoring.helpers import save_bundle, training_table, write_batch


@pytest.fixture(scope="session")
def table():
    return training_table()


@pytest.fixture(scope="session")
def bundle(tmp_path_factory, table):
    return save_bundle(tmp_path_factory.mktemp("models") / "toy", table)


@pytest.fixture(scope="session")
def batch(tmp_path_factory):
    return write_batch(tmp_path_factory.mktemp("meas"))
