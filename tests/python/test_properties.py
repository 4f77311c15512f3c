"""Property tests: on random arms and states the model's identities hold, and bad input is refused cleanly."""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import nrplanar

finite = st.floats(-4.0, 4.0, allow_nan=False)
positive = st.floats(0.05, 3.0)


@st.composite
def arms(draw, max_n=8):
    n = draw(st.integers(1, max_n))
    L = np.array(draw(st.lists(positive, min_size=n, max_size=n)))
    # exactly zero or clearly not: an inertia of 1e-213 makes any solver's qdd meaningless, and says nothing
    fraction = st.one_of(st.just(0.0), st.floats(0.05, 1.0), st.floats(-0.2, -0.05))
    Lc = L * np.array(draw(st.lists(fraction, min_size=n, max_size=n)))
    m = np.array(draw(st.lists(st.floats(0.01, 5.0), min_size=n, max_size=n)))
    I = np.array(draw(st.lists(st.one_of(st.just(0.0), st.floats(1e-4, 0.5)), min_size=n, max_size=n)))
    A = np.array(draw(st.lists(st.floats(-1.0, 1.0), min_size=n * n, max_size=n * n))).reshape(n, n)
    return nrplanar.Model(L, Lc, m, I, B=A @ A.T, m_load=draw(st.one_of(st.just(0.0), st.floats(1e-3, 2.0))), g0=draw(st.floats(-20.0, 20.0)))


@st.composite
def arm_and_state(draw):
    arm = draw(arms())
    vec = arrays(np.float64, arm.n, elements=finite)
    return arm, draw(vec), draw(vec), draw(vec)


@settings(max_examples=60, deadline=None, derandomize=True)
@given(arm_and_state())
def test_identities_hold(case):
    arm, q, qd, qdd = case
    x, J, Jd, H, h, g = nrplanar.dynmodel(arm, q, qd)
    scale = 1.0 + np.abs(H).max() * (1 + np.abs(qdd).max() + np.abs(qd).max() ** 2) + np.abs(g).max()
    tau = nrplanar.rnea(arm, q, qd, qdd)
    np.testing.assert_allclose(tau, H @ qdd + h + arm.B @ qd + g, atol=1e-10 * scale)
    np.testing.assert_allclose(nrplanar.crba(arm, q), H, atol=1e-11 * (1 + np.abs(H).max()))
    assert np.linalg.eigvalsh(H).min() >= -1e-12 * (1 + np.abs(H).max())  # semidefinite: a link may be massless
    np.testing.assert_allclose(nrplanar.coriolis_matrix(arm, q, qd) @ qd, h, atol=1e-10 * scale)
    # aba through its residual, which holds however badly H is conditioned (a nearly massless tip load, say)
    nle = h + arm.B @ qd + g
    try:
        qdd_aba = nrplanar.aba(arm, q, qd, tau)
    except ValueError as e:  # only for an arm with a joint that moves no inertia: H singular
        assert "carries no inertia" in str(e) and np.linalg.eigvalsh(H).min() <= 1e-12 * (1 + np.abs(H).max())
    else:
        np.testing.assert_allclose(H @ qdd_aba, tau - nle, atol=1e-9 * scale)
    np.testing.assert_allclose(nrplanar.joint_positions(arm, q)[:, -1], x, atol=1e-12)


bad_values = st.sampled_from([np.nan, np.inf, -np.inf])


@settings(max_examples=40, deadline=None, derandomize=True)
@given(arms(max_n=5), st.data())
def test_any_bad_state_raises_value_error(arm, data):
    n = arm.n
    q = np.zeros(n)
    kind = data.draw(st.sampled_from(["nan", "short", "long", "matrix"]))
    if kind == "nan":
        q[data.draw(st.integers(0, n - 1))] = data.draw(bad_values)
    elif kind == "short":
        q = np.zeros(n - 1)
    elif kind == "long":
        q = np.zeros(n + 1)
    else:
        q = np.zeros((2, n + 1))
    for call in (lambda: nrplanar.kinmodel(arm, q, np.zeros(n)), lambda: nrplanar.dynmodel(arm, np.zeros(n), q),
                 lambda: nrplanar.rnea(arm, q, np.zeros(n), np.zeros(n)),
                 lambda: nrplanar.aba(arm, np.zeros(n), np.zeros(n), q)):
        try:
            call()
        except ValueError as e:
            assert "q" in str(e) or "qd" in str(e) or "tau" in str(e)
        else:
            raise AssertionError(f"no ValueError for {kind} input")


@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.integers(1, 5), st.sampled_from(["L", "Lc", "m", "I"]), st.data())
def test_any_bad_parameter_raises_value_error_naming_it(n, name, data):
    params = dict(L=np.ones(n), Lc=np.full(n, 0.5), m=np.ones(n), I=np.full(n, 0.1))
    i = data.draw(st.integers(0, n - 1))
    bad = data.draw(bad_values if name == "Lc" else st.one_of(bad_values, st.floats(-10.0, -1e-9)))
    params[name][i] = bad
    try:
        nrplanar.Model(**params)
    except ValueError as e:
        assert f"{name}[{i}]" in str(e)
    else:
        raise AssertionError(f"{name}[{i}] = {bad} accepted")
