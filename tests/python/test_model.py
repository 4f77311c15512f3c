"""nrplanar.Model, kinmodel and dynmodel from Python, against independent numpy routes."""
import numpy as np
import pytest

import nrplanar
import reference as ref
from conftest import random_model_args


def test_model_attributes_and_repr():
    arm = nrplanar.Model([1.0, 0.5], [0.5, 0.2], [2.0, 1.0], [0.1, 0.05], B=0.3, m_load=0.7, g0=3.0)
    assert arm.n == 2
    np.testing.assert_array_equal(arm.L, [1.0, 0.5])
    np.testing.assert_array_equal(arm.Lc, [0.5, 0.2])
    np.testing.assert_array_equal(arm.m, [2.0, 1.0])
    np.testing.assert_array_equal(arm.I, [0.1, 0.05])
    np.testing.assert_array_equal(arm.B, 0.3 * np.eye(2))
    assert arm.m_load == 0.7 and arm.g0 == 3.0
    text = repr(arm)
    assert "n=2" in text and "0.05" in text and "m_load=0.7" in text


def test_pickle_round_trip(rng):
    import pickle

    arm = nrplanar.Model(**random_model_args(4, rng))
    back = pickle.loads(pickle.dumps(arm))
    for k in ("L", "Lc", "m", "I", "B", "m_load", "g0"):
        np.testing.assert_array_equal(getattr(back, k), getattr(arm, k))


def test_friction_forms():
    args = ([1.0, 1.0], [0.5, 0.5], [1.0, 1.0], [0.1, 0.1])
    np.testing.assert_array_equal(nrplanar.Model(*args).B, np.zeros((2, 2)))
    np.testing.assert_array_equal(nrplanar.Model(*args, B=[0.1, 0.2]).B, np.diag([0.1, 0.2]))
    full = np.array([[0.2, 0.05], [0.05, 0.1]])
    np.testing.assert_array_equal(nrplanar.Model(*args, B=full).B, full)


def test_uniform():
    arm = nrplanar.Model.uniform(4, length=0.5, mass=2.0)
    np.testing.assert_allclose(arm.I, 2.0 * 0.25 / 12 * np.ones(4), rtol=1e-15)
    np.testing.assert_array_equal(arm.Lc, 0.25 * np.ones(4))


@pytest.mark.parametrize("n", [1, 2, 5, 12])
def test_kinmodel_against_numpy(n, rng):
    p = random_model_args(n, rng)
    arm = nrplanar.Model(**p)
    q, qd = rng.uniform(-3, 3, n), rng.uniform(-3, 3, n)
    x, J, Jd = nrplanar.kinmodel(arm, q, qd)
    assert x.shape == (2,) and J.shape == (2, n) and Jd.shape == (2, n) and x.dtype == np.float64
    tip = lambda qq: ref.joints(p["L"], qq)[:, -1]
    np.testing.assert_allclose(x, tip(q), rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(J, ref.gradient(tip, q).T, rtol=1e-8, atol=1e-8)
    h = 1e-6
    Jdot = (nrplanar.kinmodel(arm, q + h * qd, qd)[1] - nrplanar.kinmodel(arm, q - h * qd, qd)[1]) / (2 * h)
    np.testing.assert_allclose(Jd, Jdot, rtol=1e-7, atol=1e-7)


@pytest.mark.parametrize("n", [1, 2, 5, 12])
def test_dynmodel_against_numpy(n, rng):
    p = random_model_args(n, rng)
    arm = nrplanar.Model(**p)
    q, qd = rng.uniform(-3, 3, n), rng.uniform(-3, 3, n)
    x, J, Jd, H, h, g = nrplanar.dynmodel(arm, q, qd)
    np.testing.assert_allclose(H, ref.inertia_by_polarisation(p, q), rtol=1e-11, atol=1e-11)
    np.testing.assert_allclose(g, ref.gradient(lambda qq: ref.potential_energy(p, qq), q), rtol=1e-7, atol=1e-7)
    # h = Hdot qd - d/dq (1/2 qd' H qd): Hdot along qd and the gradient of T by central differences
    step = 1e-6
    Hdot = (nrplanar.dynmodel(arm, q + step * qd, qd)[3] - nrplanar.dynmodel(arm, q - step * qd, qd)[3]) / (2 * step)
    dT = ref.gradient(lambda qq: ref.kinetic_energy(p, qq, qd), q)
    np.testing.assert_allclose(h, Hdot @ qd - dT, rtol=1e-6, atol=1e-6)


def test_two_link_closed_form():
    l1, lc1, lc2, m1, m2, I1, I2, g0 = 0.8, 0.35, 0.3, 2.0, 1.3, 0.12, 0.05, 9.81
    arm = nrplanar.Model([l1, 0.6], [lc1, lc2], [m1, m2], [I1, I2])
    q1, q2, qd1, qd2 = 0.4, -1.1, 0.7, -1.9
    _, _, _, H, h, g = nrplanar.dynmodel(arm, [q1, q2], [qd1, qd2])
    c2, s2 = np.cos(q2), np.sin(q2)
    H12 = m2 * (lc2**2 + l1 * lc2 * c2) + I2
    np.testing.assert_allclose(H, [[m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2) + I1 + I2, H12],
                                   [H12, m2 * lc2**2 + I2]], rtol=1e-14)
    np.testing.assert_allclose(h, [-m2 * l1 * lc2 * s2 * (2 * qd1 * qd2 + qd2**2), m2 * l1 * lc2 * s2 * qd1**2],
                               rtol=1e-14)
    np.testing.assert_allclose(g, [(m1 * lc1 + m2 * l1) * g0 * np.cos(q1) + m2 * lc2 * g0 * np.cos(q1 + q2),
                                   m2 * lc2 * g0 * np.cos(q1 + q2)], rtol=1e-14)


@pytest.mark.parametrize("bad, word", [
    (dict(L=[1.0, -1.0]), "L[1]"), (dict(L=[1.0, 0.0]), "L[1]"), (dict(Lc=[0.5, np.nan]), "Lc[1]"),
    (dict(m=[1.0, -2.0]), "m[1]"), (dict(I=[np.inf, 0.1]), "I[0]"), (dict(m=[1.0]), "m"),
    (dict(B=[[0.1, 0.2], [0.0, 0.1]]), "symmetric"), (dict(B=[-1.0, 1.0]), "semidefinite"),
    (dict(B=np.zeros((3, 3))), "B"), (dict(m_load=-1.0), "m_load"), (dict(g0=np.nan), "g0"), (dict(L=[]), "L"),
])
def test_invalid_parameters_raise_value_error(bad, word):
    args = dict(L=[1.0, 1.0], Lc=[0.5, 0.5], m=[1.0, 1.0], I=[0.1, 0.1]) | bad
    with pytest.raises(ValueError, match=word.replace("[", r"\[").replace("]", r"\]")):
        nrplanar.Model(**args)


@pytest.mark.parametrize("q, qd, word", [
    (np.zeros(2), np.zeros(3), "q"), (np.zeros(3), np.zeros((3, 1)), "qd"), ([0.0, np.nan, 0.0], np.zeros(3), r"q\[1\]"),
    (np.zeros(3), [0.0, 0.0, np.inf], r"qd\[2\]"),
])
def test_invalid_states_raise_value_error(q, qd, word):
    arm = nrplanar.Model.uniform(3)
    for f in (nrplanar.kinmodel, nrplanar.dynmodel):
        with pytest.raises(ValueError, match=word):
            f(arm, q, qd)
