"""The observer of a simulation: called at every output sample, it can watch, pause and stop a run."""
import threading
import time

import numpy as np
import pytest

import nrplanar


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
