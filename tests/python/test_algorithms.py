"""The recursive algorithms from Python against independent routes: the paper's dynmodel, numpy energies written
link by link, inverses of each other and central finite differences; plus shape and NaN errors."""
import numpy as np
import pytest

import nrplanar
import reference
from conftest import random_model_args

SIZES = [1, 2, 3, 5, 10, 30]


def state(n, rng):
    return rng.uniform(-3, 3, n), rng.uniform(-2, 2, n), rng.uniform(-5, 5, n)


def rel(a, b, floor=1e-300):
    """Norm-wise relative error of a against the reference b; floor keeps an all-zero reference meaningful."""
    return np.max(np.abs(np.asarray(a) - b)) / max(np.max(np.abs(b)), floor)


def central(f, x, step=1e-6):
    """Columns d f / d x_j by central differences."""
    return np.column_stack([(f(x + step * e) - f(x - step * e)) / (2 * step) for e in np.eye(len(x))])


@pytest.mark.parametrize("n", SIZES)
def test_inverse_dynamics_and_inertia_match_dynmodel(n, rng):
    p = random_model_args(n, rng)
    arm = nrplanar.Model(**p)
    q, qd, qdd = state(n, rng)
    x, J, Jd, H, h, g = nrplanar.dynmodel(arm, q, qd)
    tau = nrplanar.rnea(arm, q, qd, qdd)
    assert tau.dtype == np.float64 and tau.shape == (n,)
    assert rel(tau, H @ qdd + h + p["B"] @ qd + g) < 1e-11
    assert rel(nrplanar.nonlinear_effects(arm, q, qd), h + p["B"] @ qd + g) < 1e-11
    assert rel(nrplanar.gravity(arm, q), g) < 1e-11
    Hc = nrplanar.crba(arm, q)
    assert Hc.shape == (n, n) and rel(Hc, H) < 1e-11
    assert rel(nrplanar.crba(arm, q), reference.inertia_by_polarisation(p, q)) < 1e-10
    C = nrplanar.coriolis_matrix(arm, q, qd)
    assert rel(C @ qd, h, floor=1.0) < 1e-10
    e = 1e-6
    Hdot = (nrplanar.crba(arm, q + e * qd) - nrplanar.crba(arm, q - e * qd)) / (2 * e)
    assert rel(C + C.T, Hdot, floor=1.0) < 1e-7


@pytest.mark.parametrize("n", SIZES)
def test_forward_dynamics_inverts_rnea(n, rng):
    arm = nrplanar.Model(**random_model_args(n, rng))
    q, qd, qdd = state(n, rng)
    tau = nrplanar.rnea(arm, q, qd, qdd)
    tol = 1e-10 if n <= 10 else 1e-7  # the round trip multiplies rounding by cond(H)
    assert rel(nrplanar.aba(arm, q, qd, tau), qdd) < tol
    assert rel(nrplanar.forward_dynamics(arm, q, qd, tau), qdd) < tol
    _, _, _, H, h, g = nrplanar.dynmodel(arm, q, qd)
    assert rel(H @ nrplanar.aba(arm, q, qd, tau), H @ qdd) < 1e-11


@pytest.mark.parametrize("n", SIZES)
def test_kinematics_matches_kinmodel_and_link_sums(n, rng):
    p = random_model_args(n, rng)
    arm = nrplanar.Model(**p)
    q, qd, _ = state(n, rng)
    x, J, Jd, Jdqd, joints, com = nrplanar.kinematics(arm, q, qd)
    xr, Jr, Jdr = nrplanar.kinmodel(arm, q, qd)
    assert [a.shape for a in (x, J, Jd, Jdqd, joints, com)] == [(2,), (2, n), (2, n), (2,), (2, n + 1), (2, n)]
    np.testing.assert_allclose(x, xr, atol=1e-13)
    np.testing.assert_allclose(J, Jr, atol=1e-13)
    np.testing.assert_allclose(Jd, Jdr, atol=1e-12)
    np.testing.assert_allclose(Jdqd, Jdr @ qd, atol=1e-12)
    P = reference.joints(p["L"], q)
    np.testing.assert_allclose(joints, P, atol=1e-13)
    phi = np.cumsum(q)
    np.testing.assert_allclose(com, P[:, :-1] + p["Lc"] * np.vstack([np.cos(phi), np.sin(phi)]), atol=1e-13)


@pytest.mark.parametrize("n", SIZES)
def test_energies_and_centre_of_mass(n, rng):
    p = random_model_args(n, rng)
    arm = nrplanar.Model(**p)
    q, qd, _ = state(n, rng)
    T, V = nrplanar.kinetic_energy(arm, q, qd), nrplanar.potential_energy(arm, q)
    assert isinstance(T, float) and isinstance(V, float)
    assert T == pytest.approx(reference.kinetic_energy(p, q, qd), rel=1e-12)
    assert V == pytest.approx(reference.potential_energy(p, q), rel=1e-12, abs=1e-12)
    assert nrplanar.energy(arm, q, qd) == pytest.approx(T + V, rel=1e-15, abs=1e-15)
    P = reference.joints(p["L"], q)
    phi = np.cumsum(q)
    com = P[:, :-1] + p["Lc"] * np.vstack([np.cos(phi), np.sin(phi)])
    M = p["m"].sum() + p["m_load"]
    c = (com @ p["m"] + p["m_load"] * P[:, -1]) / M
    np.testing.assert_allclose(nrplanar.center_of_mass(arm, q), c, atol=1e-13)
    Jc = nrplanar.jacobian_com(arm, q)
    assert Jc.shape == (2, n)
    np.testing.assert_allclose(Jc, central(lambda x: nrplanar.center_of_mass(arm, x), q), atol=1e-8)
    np.testing.assert_allclose(p["g0"] * M * Jc[1], nrplanar.gravity(arm, q), rtol=1e-11, atol=1e-11)


@pytest.mark.parametrize("n", SIZES)
def test_derivatives_against_central_differences(n, rng):
    arm = nrplanar.Model(**random_model_args(n, rng))
    q, qd, qdd = state(n, rng)
    dq, dqd = nrplanar.rnea_derivatives(arm, q, qd, qdd)
    assert dq.shape == dqd.shape == (n, n)
    assert rel(dq, central(lambda x: nrplanar.rnea(arm, x, qd, qdd), q)) < 1e-7
    assert rel(dqd, central(lambda x: nrplanar.rnea(arm, q, x, qdd), qd)) < 1e-7
    tau = rng.uniform(-5, 5, n)
    aq, aqd, atau = nrplanar.aba_derivatives(arm, q, qd, tau)
    tol = 1e-6 if n <= 10 else 1e-4
    assert rel(aq, central(lambda x: nrplanar.aba(arm, x, qd, tau), q)) < tol
    assert rel(aqd, central(lambda x: nrplanar.aba(arm, q, x, tau), qd)) < tol
    assert rel(atau, np.linalg.inv(nrplanar.crba(arm, q))) < (1e-10 if n <= 10 else 1e-7)


def test_batches_equal_single_calls(rng):
    n, k = 4, 6
    arm = nrplanar.Model(**random_model_args(n, rng))
    Q, Qd, Qdd = rng.uniform(-3, 3, (k, n)), rng.uniform(-2, 2, (k, n)), rng.uniform(-5, 5, (k, n))
    tau = nrplanar.rnea(arm, Q, Qd, Qdd)
    E = nrplanar.energy(arm, Q, Qd)
    dq, dqd = nrplanar.rnea_derivatives(arm, Q, Qd, Qdd)
    assert tau.shape == (k, n) and E.shape == (k,) and dq.shape == (k, n, n)
    for i in range(k):
        np.testing.assert_array_equal(tau[i], nrplanar.rnea(arm, Q[i], Qd[i], Qdd[i]))
        assert E[i] == nrplanar.energy(arm, Q[i], Qd[i])
        np.testing.assert_array_equal(dqd[i], nrplanar.rnea_derivatives(arm, Q[i], Qd[i], Qdd[i])[1])
        np.testing.assert_array_equal(nrplanar.aba(arm, Q[i], Qd[i], tau[i]), nrplanar.aba(arm, Q, Qd, tau)[i])


CALLS = {
    "rnea": 3, "nonlinear_effects": 2, "gravity": 1, "crba": 1, "aba": 3, "forward_dynamics": 3,
    "coriolis_matrix": 2, "kinematics": 2, "kinetic_energy": 2, "potential_energy": 1, "energy": 2,
    "center_of_mass": 1, "jacobian_com": 1, "rnea_derivatives": 3, "aba_derivatives": 3,
}


@pytest.mark.parametrize("name", sorted(CALLS))
def test_bad_shapes_and_nan_raise_value_error(name):
    arm = nrplanar.Model.uniform(3)
    f = getattr(nrplanar, name)
    args = [np.zeros(3)] * CALLS[name]
    f(arm, *args)
    for i in range(CALLS[name]):
        bad = list(args)
        bad[i] = np.zeros(4)
        with pytest.raises(ValueError, match="expected shape"):
            f(arm, *bad)
        bad[i] = np.array([0.0, np.nan, 0.0])
        with pytest.raises(ValueError, match="must be finite"):
            f(arm, *bad)
    assert f.__doc__ and "[" in f.__doc__  # units in the docstring


def test_singular_inertia_and_massless_arm_raise_value_error():
    massless_tip = nrplanar.Model([1.0, 1.0], [0.5, 0.5], [1.0, 0.0], [0.1, 0.0])
    with pytest.raises(ValueError, match="positive definite"):
        nrplanar.forward_dynamics(massless_tip, np.zeros(2), np.zeros(2), np.zeros(2))
    empty = nrplanar.Model([1.0], [0.5], [0.0], [0.0])
    with pytest.raises(ValueError, match="mass"):
        nrplanar.center_of_mass(empty, np.zeros(1))
