"""Python-level simulation: Result records, partial results, parallel studies on threads, processes and Dask."""
import concurrent.futures

import numpy as np
import pytest

import nrplanar
from nrplanar import runfile, study
from nrplanar.result import Result


def pd_run(target, t_end=0.5):
    arm = nrplanar.Model.uniform(3, length=0.4, friction=0.1)
    return dict(model=arm, controller=nrplanar.PdGravityControl(arm, np.full(3, target), Kp=50.0, Kd=10.0),
                t_end=t_end, q0=np.zeros(3), dt=0.05)


def test_simulate_returns_a_result_with_the_model():
    r = nrplanar.simulate(**pd_run(0.3))
    assert isinstance(r, Result) and r.q.shape == (11, 3)
    np.testing.assert_array_equal(r.model().B, 0.1 * np.eye(3))
    assert r.meta["controller"]["kind"] == "pd_gravity" and r.meta["controller"]["Kp"] == 50.0
    assert np.isnan(r.x_ref).all()  # no task


def test_python_controller_error_keeps_the_partial_result_as_a_result():
    arm = nrplanar.Model.uniform(2)

    def controller(t, q, qd):
        if t > 0.3:
            raise KeyError("boom")
        return np.zeros(2)

    with pytest.raises(KeyError) as info:
        nrplanar.simulate(arm, controller, None, 1.0, [0.1, 0.2], dt=0.05)
    partial = info.value.partial_result
    assert isinstance(partial, Result)
    assert 0.25 <= partial.t[-1] <= 0.3 + 1e-12
    # up to there it is the passive arm: the same as a run that stops before the failure
    clean = nrplanar.simulate(arm, lambda t, q, qd: np.zeros(2), None, partial.t[-1], [0.1, 0.2], dt=0.05)
    np.testing.assert_allclose(partial.q, clean.q[: len(partial.t)], rtol=1e-7, atol=1e-9)


def test_kinematic_controller_with_qd0_is_refused():
    arm = nrplanar.Model.uniform(3)
    with pytest.raises(TypeError, match="kinematic"):
        nrplanar.simulate(arm, nrplanar.ClikControl(arm), nrplanar.PointTask([1.0, 1.0]), 0.1, np.ones(3),
                          np.zeros(3))


def test_simulate_many_on_threads_equals_one_by_one():
    runs = [pd_run(t) for t in np.linspace(-0.5, 0.5, 6)]
    many = nrplanar.simulate_many(runs, workers=2, progress=False)
    for run, r in zip(runs, many):
        np.testing.assert_array_equal(r.q, nrplanar.simulate(**run).q)


def test_simulate_many_returns_exceptions_in_place():
    bad = pd_run(0.1)
    bad["q0"] = np.zeros(2)
    out = nrplanar.simulate_many([pd_run(0.1), bad], progress=False, return_exceptions=True)
    assert isinstance(out[0], Result) and isinstance(out[1], ValueError) and "q0" in str(out[1])
    with pytest.raises(ValueError, match="q0"):
        nrplanar.simulate_many([pd_run(0.1), bad], progress=False)


def study_runs(k):
    base = runfile.example("line5r")
    runs = []
    for gain in np.linspace(100.0, 400.0, k):
        run = runfile.loads(runfile.dumps(base))
        run.controller["Kp"] = float(gain)
        run.solver["t_end"] = 0.5
        runs.append(run)
    return runs


def test_simulate_many_on_a_process_pool_with_run_descriptions():
    runs = study_runs(3)
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        many = nrplanar.simulate_many(runs, executor=pool, progress=False)
    for run, r in zip(runs, many):
        np.testing.assert_array_equal(r.q, study.simulate_run(run).q)


def test_simulate_many_on_a_local_dask_cluster():
    distributed = pytest.importorskip("dask.distributed")
    runs = study_runs(4)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        many = nrplanar.simulate_many(runs, executor=client.get_executor(), progress=False)
    for run, r in zip(runs, many):
        np.testing.assert_array_equal(r.q, study.simulate_run(run).q)
