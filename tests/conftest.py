import numpy as np
import pytest

from airshipsim.model.airship import load_airship


@pytest.fixture(scope="session")
def airship():
    return load_airship()


@pytest.fixture(scope="session")
def P(airship):
    return airship.plant()


@pytest.fixture
def rng():
    return np.random.default_rng(20261212)
