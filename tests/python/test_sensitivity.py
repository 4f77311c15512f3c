"""nrplanar.simulate(..., sensitivities=[...]): named d[q, qd]/dp of whole runs against central differences of
whole runs, through the built-in controller and task; the refusals."""
import numpy as np
import pytest

import nrplanar as nr

Q0 = np.array([1.4, -0.5, -0.6, -0.5, -0.4])


def example1(model, nominal=None, Kp=400.0, Kv=40.0, t_end=3.0, q0=Q0, **kw):
    """The paper's example 1 (bench/sim_compare.py), shortened: control (16) on a line, the controller built on
    `nominal` (the plant's model by default)."""
    ctrl = nr.PseudoinverseControl(model if nominal is None else nominal, Kp=Kp, Kv=Kv, null_damping=2.0)
    x0 = nr.kinmodel(model, Q0, np.zeros(5))[0]
    line = nr.LineTask(x0, [0.75, 0.55], T=2.0, t0=0.25)
    return nr.simulate(model, ctrl, line, t_end, q0, np.zeros(5), rtol=1e-12, atol=1e-14, dt=0.05, **kw)


def arm(mass=2.0):
    return nr.Model.uniform(5, length=0.4, mass=mass, friction=0.1, m_load=0.5)


def trajectory(r):
    return np.hstack([r.q, r.qd])


def test_sensitivities_are_named_shaped_and_equal_central_differences_of_whole_runs():
    plant, nominal = arm(), arm(2.2)  # a controller 10 % off in mass, so that the plant's mass matters
    r = example1(plant, nominal, sensitivities=["Kp", "m", "q0"])
    assert list(r.sensitivity) == ["Kp", "m", "q0"]
    T = len(r.t)
    assert r.sensitivity["Kp"].shape == (T, 10, 1)
    assert r.sensitivity["m"].shape == (T, 10, 5) and r.sensitivity["q0"].shape == (T, 10, 5)
    np.testing.assert_array_equal(r.sensitivity["q0"][0], np.vstack([np.eye(5), np.zeros((5, 5))]))
    # dy/dKp by the fourth-order difference of whole runs
    h = 4.0
    y = {s: trajectory(example1(plant, nominal, Kp=400.0 + s * h)) for s in (-2, -1, 1, 2)}
    D = (8 * (y[1] - y[-1]) - (y[2] - y[-2])) / (12 * h)
    S = r.sensitivity["Kp"][:, :, 0]
    assert np.abs(S - D).max() <= 1e-6 * np.abs(S).max()
    # dy/dm_2 (the plant's third link): the controller's model stays as built
    h = 1e-4
    def moved(s):
        p = plant.params()
        p["m"] = np.array(p["m"], dtype=float)
        p["m"][2] += s * h
        return trajectory(example1(nr.Model(**p), nominal))
    D = (8 * (moved(1) - moved(-1)) - (moved(2) - moved(-2))) / (12 * h)
    S = r.sensitivity["m"][:, :, 2]
    assert np.abs(S - D).max() <= 1e-6 * np.abs(S).max()
    assert r.stats["sensitivity_rhs_evals"] > 0


def test_the_exact_jacobian_gives_the_same_run():
    plant = arm()
    a = example1(plant, method="bdf", exact_jacobian=True)
    b = example1(plant, method="bdf")
    np.testing.assert_allclose(a.q, b.q, atol=1e-8)
    assert a.sensitivity == {}


def test_bad_sensitivity_requests_get_clear_errors():
    plant = arm()
    with pytest.raises(ValueError, match="unknown parameter 'mass'.*Kp, Kv"):
        example1(plant, sensitivities=["mass"])
    with pytest.raises(TypeError, match="built-in controller"):
        nr.simulate(plant, lambda t, q, qd: np.zeros(5), None, 1.0, Q0, sensitivities=["m"])
    with pytest.raises(ValueError, match="limits"):
        example1(plant, sensitivities=["Kp"], tau_max=np.full(5, 100.0))


def _controllers(m, q):
    return [nr.PdGravityControl(m, q_ref=q + 0.1, Kp=50.0, Kd=10.0),
            nr.ComputedTorqueControl(m, q_ref=q + 0.1, Kp=50.0, Kv=14.0),
            nr.PseudoinverseControl(m, Kp=100.0, Kv=20.0, null_damping=2.0),
            nr.DampedLeastSquaresControl(m, Kp=100.0, Kv=20.0, null_damping=2.0),
            nr.OperationalSpaceControl(m, Kp=100.0, Kv=20.0, null_damping=2.0),
            nr.MinimumTorqueControl(m, Kp=100.0, Kv=20.0)]


def _tasks(x0):
    return [nr.PointTask(x0 + [0.05, -0.05]), nr.LineTask(x0, x0 + [-0.2, 0.1], T=0.6),
            nr.CircleTask(center=x0 - [0.1, 0.0], radius=0.1, omega=2.0),
            nr.SplinePathTask(np.vstack([x0, x0 + [-0.1, 0.1], x0 + [-0.2, 0.0]]), v=0.3, t_ramp=0.2)]


# controllers 0 and 1 are joint-space ones: they ignore the task, so they run with the first task only
@pytest.mark.parametrize("c, k", [(c, k) for c in range(6) for k in range(4) if c >= 2 or k == 0])
def test_every_builtin_controller_and_task_differentiates_exactly(c, k):
    """d y / d q0 evolves by the closed-loop Jacobian f_y alone: against central differences of whole runs it
    checks the AutoDiff pass through each controller and task (and d y / d Kp the parameter path)."""
    m = nr.Model.uniform(3, length=0.5, mass=1.0, friction=0.1, m_load=0.2)
    q = np.array([0.4, 0.6, 0.5])
    x0 = nr.kinmodel(m, q, np.zeros(3))[0]
    ctrl, task = _controllers(m, q)[c], _tasks(x0)[k]
    opts = dict(rtol=1e-12, atol=1e-14, dt=0.05)
    r = nr.simulate(m, ctrl, task, 1.0, q, sensitivities=["q0", "Kp"], **opts)
    h = 1e-4
    for i in (0, 2):  # the fourth-order difference of whole runs by q0[i]
        def y(step):
            start = q.copy()
            start[i] += step * h
            run = nr.simulate(m, ctrl, task, 1.0, start, **opts)
            return np.hstack([run.q, run.qd])
        D = (8 * (y(1) - y(-1)) - (y(2) - y(-2))) / (12 * h)
        S = r.sensitivity["q0"][:, :, i]
        assert np.abs(S - D).max() <= 1e-6 * np.abs(S).max(), (i, np.abs(S - D).max(), np.abs(S).max())
    assert np.abs(r.sensitivity["Kp"]).max() > 0
