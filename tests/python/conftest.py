import numpy as np
import pytest


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def random_model_args(n, rng):
    """Parameters of a random arm: lengths, centres of mass, masses, inertias, SPD friction, load, gravity."""
    L = 0.2 + 1.3 * rng.random(n)
    A = rng.random((n, n)) - 0.5
    return dict(L=L, Lc=L * (-0.1 + 1.1 * rng.random(n)), m=0.1 + 4.9 * rng.random(n),
                I=0.001 + 0.5 * rng.random(n), B=A @ A.T, m_load=2.0 * rng.random(), g0=5 + 10 * rng.random())
