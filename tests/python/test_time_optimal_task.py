"""The time-optimal motion as a task: the catalog kind time_optimal_path (Python, run files) built for the run's arm,
its reference the same as TimedPath's on time_optimal_redundant's minimum-norm joint path, a computed-torque run
within the torque limits, a run file that round-trips, and the requests it refuses by name."""
import numpy as np
import pytest

import nrplanar
from nrplanar import catalog, runfile, study

ARM = {"n": 4, "length": 0.5}
Q0 = np.array([0.9, -0.6, -0.5, -0.4])
TAU_MAX = [60.0, 35.0, 15.0, 5.0]


def setup():
    arm = nrplanar.Model.uniform(**ARM)
    x = nrplanar.kinmodel(arm, Q0, np.zeros(4))[0]
    points = np.array([x, x + [-0.15, 0.1], x + [-0.3, 0.05], x + [-0.4, -0.1]])
    return arm, points


def test_the_reference_is_timed_paths_on_the_minimum_norm_joint_path():
    arm, points = setup()
    task = catalog.build("task", "time_optimal_path", arm,
                         {"points": points.tolist(), "qd_max": [2.0], "tau_max": TAU_MAX, "grid": 300, "q0": Q0,
                          "t0": 0.2})
    r = nrplanar.time_optimal_redundant(arm, points, Q0, qd_max=np.full(4, 2.0), tau_max=TAU_MAX, grid=300,
                                        iterations=0)
    timed = nrplanar.TimedPath(arm, r.path_min_norm, r.result_min_norm, t0=0.2)
    assert task.duration == timed.duration == 0.2 + r.duration_min_norm
    for t in np.linspace(0.0, task.duration + 0.1, 57):
        for mine, theirs in zip(task(t), timed(t)):
            np.testing.assert_array_equal(mine, theirs)
    # at the grid times the joint reference is the result's samples (from t0 = 0: 0.2 + t_i - 0.2 may round into the
    # interval before, whose s_ddot differs)
    res = r.result_min_norm
    from_zero = nrplanar.TimedPath(arm, r.path_min_norm, res)
    for i in range(1, len(res.t) - 1, 7):
        q, qd, qdd = from_zero.joint_reference(res.t[i])
        np.testing.assert_allclose(q, res.q[i], rtol=0, atol=1e-12)
        np.testing.assert_allclose(qd, res.qd[i], rtol=0, atol=1e-11)
        np.testing.assert_allclose(qdd, res.qdd[i], rtol=0, atol=1e-8)


def test_without_the_arm_it_is_built_by_simulate_for_the_runs_arm_and_start():
    arm, points = setup()
    task = nrplanar.TimeOptimalPathTask(points=points, tau_max=TAU_MAX, grid=300)
    with pytest.raises(ValueError, match="its reference needs the arm"):
        task(0.1)
    bound = catalog.build("task", "time_optimal_path", arm, {**task.params, "q0": Q0})
    ctrl = nrplanar.PseudoinverseControl(arm, Kp=400.0, Kv=40.0)
    a = nrplanar.simulate(arm, ctrl, task, bound.duration, Q0, np.zeros(4), dt=0.01)
    b = nrplanar.simulate(arm, ctrl, bound, bound.duration, Q0, np.zeros(4), dt=0.01)
    np.testing.assert_array_equal(a.x_ref, b.x_ref)
    np.testing.assert_array_equal(a.q, b.q)
    assert a.meta["task"]["kind"] == "time_optimal_path"
    # bound(model, q0): what simulate does, for the window's preview and run files; other tasks come back as they are
    again = task.bound(arm, Q0)
    assert again.duration == bound.duration and again.params == task.params
    for t in np.linspace(0.0, bound.duration, 23):
        for mine, theirs in zip(again(t), bound(t)):
            np.testing.assert_array_equal(mine, theirs)
    line = nrplanar.LineTask(x0=points[0], x1=points[1])
    assert line.bound(arm, Q0).params == line.params
    np.testing.assert_allclose(a.x_ref[-1], points[-1], rtol=0, atol=1e-9)  # at rest at the last point


def test_a_computed_torque_run_follows_it_within_the_torque_limits():
    arm, points = setup()
    r = nrplanar.time_optimal_redundant(arm, points, Q0, qd_max=np.full(4, 2.0), tau_max=TAU_MAX, grid=300,
                                        iterations=0)
    timed = nrplanar.TimedPath(arm, r.path_min_norm, r.result_min_norm)
    Kp, Kv = 400.0, 40.0

    def computed_torque(t, q, qd):
        q_r, qd_r, qdd_r = timed.joint_reference(t)
        return nrplanar.rnea(arm, q, qd, qdd_r + Kv * (qd_r - qd) + Kp * (q_r - q))

    q_start = timed.joint_reference(0.0)[0]
    run = nrplanar.simulate(arm, computed_torque, timed, timed.duration, q_start, np.zeros(4), dt=0.005,
                            max_step=1e-3)
    worst = np.max(np.abs(run.tau) / TAU_MAX)
    tip = np.max(np.linalg.norm(run.x - run.x_ref, axis=1))
    # started on the reference with the exact model: no transient, so the limits hold up to the grid's
    # O(delta^2) between grid points, and they are touched (the motion is time-optimal)
    assert tip < 1e-5
    assert 0.999 < worst <= 1 + 1e-3


def test_a_run_file_round_trips_and_runs_as_the_python_keywords():
    arm, points = setup()
    sections = {"arm": ARM, "controller": {"kind": "pseudoinverse", "Kp": 400.0, "Kv": 40.0},
                "initial": {"q": Q0.tolist()},
                "task": {"kind": "time_optimal_path", "points": points.tolist(), "tau_max": TAU_MAX,
                         "qd_max": [2.0], "grid": 200},
                "solver": {"t_end": 0.5, "dt": 0.01}}
    text = runfile.dumps(sections)
    run = runfile.loads(text, "timed.toml")
    again = runfile.loads(runfile.dumps(run), "again.toml")
    assert again.as_dict() == run.as_dict()
    assert run.task["kind"] == "time_optimal_path" and run.task["tau_max"] == TAU_MAX and run.task["grid"] == 200
    from_file = study.simulate_run(run)
    task = nrplanar.TimeOptimalPathTask(points=points, tau_max=TAU_MAX, qd_max=[2.0], grid=200)
    by_hand = nrplanar.simulate(arm, nrplanar.PseudoinverseControl(arm, Kp=400.0, Kv=40.0), task, 0.5, Q0,
                                np.zeros(4), dt=0.01)
    for key in ("t", "q", "tau", "x_ref"):
        np.testing.assert_array_equal(getattr(from_file, key), getattr(by_hand, key), err_msg=key)


def test_requests_it_cannot_serve_are_refused_by_name():
    arm, points = setup()
    with pytest.raises(nrplanar.ParameterError, match="tau_max: expected .* got 2 numbers"):
        catalog.check("task", "time_optimal_path", {"points": points.tolist(), "tau_max": [1.0, 2.0]}, 4)
    with pytest.raises(nrplanar.ParameterError, match="give at least one of qd_max, qdd_max, tau_max"):
        nrplanar.TimeOptimalPathTask(points=points, qd_max=[])
    ctrl = nrplanar.PseudoinverseControl(arm)
    weak = nrplanar.TimeOptimalPathTask(points=points, tau_max=[60.0, 35.0, 15.0, 0.5])
    with pytest.raises(nrplanar.InfeasiblePathError, match="TimeOptimalPathTask: .*joint 3 cannot hold") as e:
        nrplanar.simulate(arm, ctrl, weak, 1.0, Q0, np.zeros(4))
    assert e.value.field == "tau_max" and e.value.index == 3 and e.value.grid_index in (0, 500)
    far = nrplanar.TimeOptimalPathTask(points=[points[0], [3.0, 0.0]], tau_max=TAU_MAX)
    out_of_reach = r"TimeOptimalPathTask: .*cannot follow the tip path at s = "
    with pytest.raises(nrplanar.ParameterError, match=out_of_reach) as e:
        nrplanar.simulate(arm, ctrl, far, 1.0, Q0, np.zeros(4))
    assert e.value.field == "tip"
    task = nrplanar.TimeOptimalPathTask(points=points, tau_max=TAU_MAX, grid=100)
    with pytest.raises(TypeError, match="sensitivities: nrplanar.TimeOptimalPathTask.*cannot be differentiated"):
        nrplanar.simulate(arm, nrplanar.PseudoinverseControl(arm), task, 0.2, Q0, np.zeros(4), sensitivities=["Kp"])
