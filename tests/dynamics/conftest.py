import pytest

from pipeline.config import compose, to_dict
from pipeline.dynamics.config import excitation_from_cfg, screen_from_cfg


def load(*overrides):
    c = to_dict(compose(list(overrides)))
    return screen_from_cfg(c), excitation_from_cfg(c)


@pytest.fixture(scope="session")
def test_screen():
    return load()


@pytest.fixture(scope="session")
def presets():
    out = {}
    for s in ("test_screen", "validation_screen", "large_screen"):
        out[s] = load(f"screen={s}")[0]
    for iso in ("resatec_new", "resatec_old", "coil_d19", "coil_d20"):
        out[iso] = load(f"isolator={iso}")[0]
    return out
