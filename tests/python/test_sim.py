"""nrplanar.simulate and simulate_kinematic: results against the closed-loop laws, built-in and Python controllers
giving the same run, errors carrying the partial result."""
import numpy as np
import pytest

import nrplanar as nr


def arm5():
    return nr.Model.uniform(5, length=0.5, mass=1.0, friction=0.1)


Q0 = np.array([0.3, 0.4, 0.5, 0.3, 0.2])


def tip(model, q):
    x, _, _ = nr.kinmodel(model, q, np.zeros(len(q)))
    return x


def test_control_16_keeps_the_line_and_returns_numpy_arrays():
    m = arm5()
    x0 = tip(m, Q0)
    line = nr.LineTask(x0, x0 + [-0.4, 0.3], 2.0, 0.2)
    r = nr.simulate(m, nr.PseudoinverseControl(m, Kp=100, Kv=20), line, 2.5, Q0, np.zeros(5),
                    rtol=1e-11, atol=1e-11, dt=0.01)
    assert isinstance(r.q, np.ndarray) and r.q.shape == (251, 5)
    assert r.t.shape == (251,) and r.x.shape == (251, 2) and r.tau.shape == (251, 5)
    assert np.max(np.linalg.norm(r.error, axis=1)) <= 1e-8
    np.testing.assert_allclose(r.x[-1], x0 + [-0.4, 0.3], atol=1e-8)
    assert r.stats["steps"] > 0 and r.stats["rhs_evals"] >= r.stats["steps"]
    # the recorded x, xd are those of the recorded q, qd
    x, J, _ = nr.kinmodel(m, r.q[100], r.qd[100])
    np.testing.assert_allclose(r.x[100], x, atol=1e-14)
    np.testing.assert_allclose(r.xd[100], J @ r.qd[100], atol=1e-14)


def test_off_path_error_decays_as_the_gains_predict():
    m = arm5()
    e0 = np.array([0.03, -0.02])
    task = nr.PointTask(tip(m, Q0) + e0)
    r = nr.simulate(m, nr.OperationalSpaceControl(m, Kp=49, Kv=14), task, 1.0, Q0, np.zeros(5),
                    rtol=1e-11, atol=1e-11, dt=0.05)
    predicted = np.outer(np.exp(-7 * r.t) * (1 + 7 * r.t), e0)  # critically damped, wn = 7
    np.testing.assert_allclose(r.error, predicted, atol=1e-8)


def test_python_controller_matches_the_built_in_one():
    m = arm5()
    q_ref = Q0 + 0.2

    def pd(t, q, qd):
        _, _, _, _, _, g = nr.dynmodel(m, q, qd)
        return 30 * (q_ref - q) - 6 * qd + g

    kw = dict(rtol=1e-10, atol=1e-10, dt=0.1)
    a = nr.simulate(m, nr.PdGravityControl(m, q_ref, Kp=30, Kd=6), None, 1.0, Q0, np.zeros(5), **kw)
    b = nr.simulate(m, pd, None, 1.0, Q0, np.zeros(5), **kw)
    np.testing.assert_allclose(a.q, b.q, atol=1e-12)
    assert np.isnan(a.x_ref).all() and np.isnan(a.error).all()


def test_python_controller_exception_propagates_as_itself_with_the_partial_result():
    m = arm5()

    class Boom(Exception):
        pass

    def ctrl(t, q, qd):
        if t > 0.5:
            raise Boom("at half time")
        return np.zeros(5)

    with pytest.raises(Boom, match="at half time") as info:
        nr.simulate(m, ctrl, None, 1.0, Q0, np.zeros(5), dt=0.01)
    partial = info.value.partial_result
    assert 0.4 <= partial.t[-1] <= 0.5 + 1e-12
    assert len(partial.t) >= 50 and partial.q.shape[1] == 5


def test_nan_controller_raises_simulation_error_near_half_time():
    m = arm5()

    def ctrl(t, q, qd):
        return np.full(5, np.nan) if t >= 0.5 else np.zeros(5)

    with pytest.raises(nr.SimulationError, match="non-finite torque") as info:
        nr.simulate(m, ctrl, None, 1.0, Q0, np.zeros(5), dt=0.01)
    e = info.value
    assert isinstance(e, RuntimeError)
    assert 0.5 - 1e-6 <= e.time <= 0.5 and e.flag < 0
    assert e.partial_result.t[-1] == pytest.approx(e.time)


def test_singular_start_raises_and_dls_passes():
    m = nr.Model.uniform(3)
    target = nr.PointTask([2.4, 0.6])
    with pytest.raises(nr.SimulationError, match="singular configuration") as info:
        nr.simulate(m, nr.PseudoinverseControl(m), target, 1.0, np.zeros(3), np.zeros(3))
    assert info.value.time == 0.0
    r = nr.simulate(m, nr.DampedLeastSquaresControl(m, Kp=25, Kv=10), target, 4.0, np.zeros(3), np.zeros(3))
    assert np.linalg.norm(r.error[-1]) < 1e-4


def test_invalid_options_name_the_option():
    m = arm5()
    c = nr.PdGravityControl(m, Q0)
    z = np.zeros(5)
    for kw, name in [(dict(rtol=-1.0), "rtol"), (dict(atol=0.0), "atol"), (dict(dt=0.0), "dt"),
                     (dict(output_times=[0.0, 0.5, 0.2]), "output_times"), (dict(control_period=-1.0), "control_period"),
                     (dict(method="rk45"), "method")]:
        with pytest.raises(ValueError, match=name):
            nr.simulate(m, c, None, 1.0, Q0, z, **kw)
    with pytest.raises(ValueError, match="t_end"):
        nr.simulate(m, c, None, 0.0, Q0, z)
    with pytest.raises(ValueError, match="q0"):
        nr.simulate(m, c, None, 1.0, np.zeros(4), z)
    with pytest.raises(TypeError, match="unexpected keyword argument 'rtl'"):
        nr.simulate(m, c, None, 1.0, Q0, z, rtl=1e-6)
    with pytest.raises(ValueError, match="joints"):
        nr.simulate(nr.Model.uniform(3), c, None, 1.0, np.zeros(3), np.zeros(3))


def test_sampled_control_and_output_times():
    m = arm5()
    r = nr.simulate(m, nr.PdGravityControl(m, Q0 + 0.1), None, 0.1, Q0, np.zeros(5),
                    output_times=[0.0, 0.012, 0.018, 0.02], control_period=0.01)
    np.testing.assert_array_equal(r.t, [0.0, 0.012, 0.018, 0.02])
    np.testing.assert_array_equal(r.tau[1], r.tau[2])  # held between the ticks at 0.01 and 0.02
    assert not np.array_equal(r.tau[2], r.tau[3])
    assert r.stats["reinits"] == 2


def test_kinematic_simulation_on_a_splined_path():
    m = nr.Model.uniform(4, length=0.5)
    q0 = np.array([0.4, 0.6, 0.5, 0.4])
    x0 = tip(m, q0)
    P = x0 + np.array([[0, 0], [-0.3, 0.2], [-0.6, 0.0], [-0.8, 0.3]])
    path = nr.SplinePathTask(P, v=0.3, t_ramp=0.4)
    clik = nr.ClikControl(m, K=20, criterion=nr.Manipulability(m), criterion_gain=0.5)
    r = nr.simulate_kinematic(m, clik, path, path.duration, q0, rtol=1e-11, atol=1e-11, dt=0.01)
    assert np.max(np.linalg.norm(r.error, axis=1)) <= 1e-8
    assert r.tau.shape == (len(r.t), 0)
    speed = np.linalg.norm(r.xd, axis=1)
    inner = (r.t > 0.45) & (r.t < path.duration - 0.45)
    np.testing.assert_allclose(speed[inner], 0.3, atol=1e-6)
    x, xd, xdd = path(1.0)
    assert x.shape == (2,) and np.linalg.norm(xd) == pytest.approx(0.3)
    with pytest.raises(TypeError, match="kinematic"):
        nr.simulate(m, clik, path, 1.0, q0, np.zeros(4))


def test_criteria_gradients_against_finite_differences():
    m = nr.Model.uniform(4, length=0.6)
    q = np.array([0.3, -0.5, 0.9, 0.4])
    for c in [nr.Manipulability(m), nr.ConditionNumber(m), nr.DynamicManipulability(m),
              nr.JointLimitDistance(m, np.full(4, -2.0), np.full(4, 2.0))]:
        w, g = c.gradient(q)
        assert w == pytest.approx(c.value(q))
        h = 1e-6
        fd = [(c.value(q + h * e) - c.value(q - h * e)) / (2 * h) for e in np.eye(4)]
        np.testing.assert_allclose(g, fd, rtol=1e-6, atol=1e-6)  # FD noise ~ 1e-8 |w| / h


def test_python_task_callable():
    m = arm5()
    x0 = tip(m, Q0)
    task = lambda t: (x0, np.zeros(2), np.zeros(2))  # noqa: E731
    r = nr.simulate(m, nr.PseudoinverseControl(m), task, 0.5, Q0, np.zeros(5), rtol=1e-11, atol=1e-11)
    assert np.max(np.abs(r.error)) <= 1e-8


def test_controller_call_for_one_state_matches_the_law():
    m = arm5()
    q, qd = Q0, np.linspace(-0.3, 0.3, 5)
    task = nr.PointTask(tip(m, Q0) + [0.01, 0.02])
    tau = nr.PseudoinverseControl(m, Kp=100, Kv=20)(0.0, q, qd, task)
    x, J, Jd, H, h, g = nr.dynmodel(m, q, qd)
    qdd = np.linalg.solve(H, tau - h - m.B @ qd - g)
    a = 20 * (0 - J @ qd) + 100 * (task(0.0)[0] - x) - Jd @ qd
    np.testing.assert_allclose(J @ qdd, a, atol=1e-10)
    qd_cmd = nr.ClikControl(m, K=5)(0.0, q, task=task)
    np.testing.assert_allclose(J @ qd_cmd, 5 * (task(0.0)[0] - x), atol=1e-12)


def test_passive_arm_conserves_energy_and_friction_dissipates_it():
    q0, qd0 = np.array([0.5, -0.3, 0.8]), np.array([1.0, -1.0, 0.5])
    zero = lambda t, q, qd: np.zeros(3)  # noqa: E731
    free = nr.Model.uniform(3, length=0.8, mass=1.5)
    r = nr.simulate(free, zero, None, 5.0, q0, qd0, rtol=1e-12, atol=1e-12, dt=0.05)
    E = nr.energy(free, r.q, r.qd)
    assert np.max(np.abs(E - E[0])) <= 1e-8 * abs(E[0])
    B = np.diag([0.4, 0.3, 0.2])
    damped = nr.Model(L=free.L, Lc=free.Lc, m=free.m, I=free.I, B=B)
    r = nr.simulate(damped, nr.PdGravityControl(damped, q0, Kp=0.0, Kd=0.0), None, 2.0, q0, qd0,
                    rtol=1e-12, atol=1e-12, dt=1e-3, method="bdf")
    # the PD with zero gains leaves only gravity compensation: d/dt (T + V) = -qd^T B qd + qd^T g(q)
    E = nr.energy(damped, r.q, r.qd)
    _, _, _, _, _, g = nr.dynmodel(damped, r.q, r.qd)
    power = np.einsum("ki,ki->k", r.qd, g) - np.einsum("ki,ij,kj->k", r.qd, B, r.qd)
    w = np.ones(len(r.t))  # composite Simpson weights
    w[1:-1:2], w[2:-1:2] = 4, 2
    np.testing.assert_allclose(E[-1] - E[0], 1e-3 / 3 * w @ power, rtol=1e-8)


@pytest.mark.parametrize("script", ["line5r", "path4r"])
def test_paper_examples_write_their_figures(tmp_path, script):
    import importlib.util
    import pathlib

    path = pathlib.Path(__file__).resolve().parents[2] / "examples" / f"{script}.py"
    spec = importlib.util.spec_from_file_location(script, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    result = module.main(["--out", str(tmp_path)])
    assert (tmp_path / f"{script}.png").stat().st_size > 10_000
    assert np.max(np.linalg.norm(result.error, axis=1)) <= 1e-7
