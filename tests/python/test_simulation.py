"""nrplanar.simulate and simulate_kinematic: results against the closed-loop laws, built-in and Python controllers
giving the same run, errors carrying the partial result."""
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import nrplanar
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
    assert 0.5 - 1e-6 <= e.time <= 0.5 and e.flag <= 0  # CVODE found it, or the output sample at 0.5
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


# the observer: called at every output sample, it can watch, pause and stop a run ----------------------------
def pd(arm):
    return nrplanar.PdGravityControl(arm, np.full(arm.n, 0.4), Kp=50.0, Kd=10.0)


def test_observer_sees_every_sample_of_the_result():
    arm = nrplanar.Model.uniform(3)
    seen = []
    r = nrplanar.simulate(arm, pd(arm), None, 0.5, np.zeros(3), dt=0.05,
                          observer=lambda t, q, x, steps: seen.append((t, q.copy(), x.copy(), steps)))
    assert [s[0] for s in seen] == list(r.t)
    np.testing.assert_array_equal(np.array([s[1] for s in seen]), r.q)
    np.testing.assert_array_equal(np.array([s[2] for s in seen]), r.x)
    steps = [s[3] for s in seen]
    assert steps == sorted(steps) and steps[-1] == r.stats["steps"]
    assert "observer" not in r.meta["options"]


def test_observer_stops_the_run_and_the_partial_result_is_kept():
    arm = nrplanar.Model.uniform(3)
    with pytest.raises(nrplanar.SimulationError, match="stopped by the observer") as info:
        nrplanar.simulate(arm, pd(arm), None, 1.0, np.zeros(3), dt=0.05, observer=lambda t, q, x, s: t < 0.3)
    partial = info.value.partial_result
    full = nrplanar.simulate(arm, pd(arm), None, 1.0, np.zeros(3), dt=0.05)
    assert partial.t[-1] == pytest.approx(0.3)
    np.testing.assert_array_equal(partial.q, full.q[: len(partial.t)])


def test_observer_exception_propagates_with_the_partial_result():
    arm = nrplanar.Model.uniform(2)

    def observer(t, q, x, steps):
        if t >= 0.2:
            raise ArithmeticError("watching failed")

    with pytest.raises(ArithmeticError) as info:
        nrplanar.simulate(arm, pd(arm), None, 1.0, np.zeros(2), dt=0.1, observer=observer)
    assert info.value.partial_result.t[-1] == pytest.approx(0.2)


def test_a_blocking_observer_pauses_the_run_while_other_threads_go_on():
    arm = nrplanar.Model.uniform(3)
    go = threading.Event()
    out = {}

    def observer(t, q, x, steps):
        if t >= 0.2:
            go.wait()  # Pause: the simulating thread waits here

    worker = threading.Thread(target=lambda: out.update(r=nrplanar.simulate(
        arm, pd(arm), None, 0.5, np.zeros(3), dt=0.05, observer=observer)))
    worker.start()
    time.sleep(0.2)
    assert worker.is_alive() and "r" not in out  # paused
    go.set()
    worker.join(timeout=10)
    assert len(out["r"]) == 11


def test_progress_bar_leaves_the_numbers_alone_and_chains_the_observer(capsys):
    arm = nrplanar.Model.uniform(3)
    seen = []
    plain = nrplanar.simulate(arm, pd(arm), None, 0.5, np.zeros(3), dt=0.05, progress=False)
    with_bar = nrplanar.simulate(arm, pd(arm), None, 0.5, np.zeros(3), dt=0.05, progress=True,
                                 observer=lambda t, q, x, steps: seen.append(t))
    np.testing.assert_array_equal(with_bar.q, plain.q)
    assert seen == list(plain.t)
    with pytest.raises(nrplanar.SimulationError, match="stopped by the observer"):
        nrplanar.simulate(arm, pd(arm), None, 0.5, np.zeros(3), dt=0.05, progress=True,
                          observer=lambda t, q, x, steps: t < 0.2)


# runs that can always be stopped -----------------------------------------------------------------------------
LONG_RUN = textwrap.dedent("""
    import signal, sys, numpy as np, nrplanar
    signal.signal(signal.SIGINT, signal.default_int_handler)  # also under a parent that ignores it (nohup, a job)
    arm = nrplanar.Model.uniform(4, friction=0.1)
    c = nrplanar.PdGravityControl(arm, np.full(4, 0.5), Kp=50.0, Kd=10.0)
    print("started", flush=True)
    try:
        nrplanar.simulate(arm, c, None, 1e5, np.zeros(4), dt=1e-3, progress=False)
    except KeyboardInterrupt as e:
        print("interrupted at", e.partial_result.t[-1], len(e.partial_result.t), flush=True)
        sys.exit(3)
""")


def interrupt_after_start(proc, wait=1.0):
    assert proc.stdout.readline().strip() == "started"
    time.sleep(wait)
    proc.send_signal(signal.SIGINT)
    try:
        return proc.communicate(timeout=120)  # unstopped, the run would go on for hours: a timeout fails the test
    finally:
        if proc.poll() is None:  # and does not leave it running (its samples would fill the memory)
            proc.kill()
            proc.communicate()


def test_ctrl_c_stops_a_run_without_python_callbacks_promptly_with_its_partial_result():
    proc = subprocess.Popen([sys.executable, "-c", LONG_RUN], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    out, err = interrupt_after_start(proc)
    assert proc.returncode == 3, err
    words = out.split()
    assert words[0] == "interrupted" and 0 <= float(words[2]) < 1e5 and int(words[3]) >= 1


def test_ctrl_c_stops_simulate_many_on_threads():
    script = LONG_RUN.replace(
        "nrplanar.simulate(arm, c, None, 1e5, np.zeros(4), dt=1e-3, progress=False)",
        "nrplanar.simulate_many([dict(model=arm, controller=c, t_end=1e5, q0=np.zeros(4), dt=1e-3)] * 4, workers=2, "
        "progress=False)").replace('print("interrupted at", e.partial_result.t[-1], len(e.partial_result.t), '
                                   'flush=True)', 'print("interrupted at 1 2", flush=True)')
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    out, err = interrupt_after_start(proc)
    assert proc.returncode == 3, err


def test_a_cancel_event_stops_a_run():
    arm = nr.Model.uniform(3)
    cancel = threading.Event()
    threading.Timer(0.2, cancel.set).start()
    with pytest.raises(nr.SimulationError, match="interrupted") as info:
        nr.simulate(arm, nr.PdGravityControl(arm, np.zeros(3)), None, 1e5, np.full(3, 0.3), dt=0.01, cancel=cancel)
    r = info.value.partial_result
    assert 0 <= r.t[-1] < 1e5 and r.q.shape == (len(r.t), 3)


def test_a_daemon_thread_inside_a_run_at_exit_does_not_abort_the_interpreter():
    script = textwrap.dedent("""
        import threading, numpy as np, nrplanar
        arm = nrplanar.Model.uniform(4, friction=0.1)
        c = nrplanar.PdGravityControl(arm, np.full(4, 0.5))
        for kw in (dict(observer=lambda *a: True), dict(progress=True)):
            threading.Thread(target=nrplanar.simulate, args=(arm, c, None, 1e5, np.zeros(4)), kwargs=kw,
                             daemon=True).start()
        import time; time.sleep(0.5)
        print("main ends", flush=True)
    """)
    for attempt in range(3):
        done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
        assert done.returncode == 0, done.stderr
        assert "terminate called" not in done.stderr and done.stdout.strip() == "main ends"
