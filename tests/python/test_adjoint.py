"""Adjoint gradients of whole runs (nrplanar.gradient(..., method="adjoint")): against the forward sensitivities
where both compute the same cost (a terminal one), against central differences of the adjoint's own continuous
cost, a callable cost at one sample per call, the cost's one declaration, and the refusals."""
import dataclasses

import numpy as np
import pytest

import nrplanar as nr
from nrplanar import _nrplanar, catalog
from nrplanar.gradient import COSTS
from test_gradient import central, short_run  # line5r shortened, its line off the tip; the fourth-order difference


WRT = ["Kp", "Kv", "null_damping", "T", "x1", "L", "m", "I", "B", "g0", "q0", "qd0"]


def test_a_terminal_cost_has_the_same_gradient_by_both_methods_for_every_kind_of_parameter():
    """|e(T)|^2 needs no quadrature: the forward route's 2 e(T) . de/dp(T) is exact, and so must the adjoint be (at
    t = 0.6 s, in the middle of the line, where the error is not yet gone)."""
    fwd = nr.gradient(short_run(0.6), "terminal", wrt=WRT)
    adj = nr.gradient(short_run(0.6), "terminal", wrt=WRT, method="adjoint")
    assert list(adj.gradient) == WRT
    assert adj.value == pytest.approx(fwd.value, rel=1e-9)
    top = max(np.abs(g).max() for g in fwd.gradient.values())
    for name in WRT:
        assert adj.gradient[name].shape == fwd.gradient[name].shape
        np.testing.assert_allclose(adj.gradient[name], fwd.gradient[name], rtol=1e-6, atol=1e-6 * top, err_msg=name)
    assert adj.result.meta["adjoint"]["steps"] > 0 and adj.result.t[-1] == pytest.approx(0.6)


def tight_run(**controller):
    """short_run at rtol 1e-12: the differences of a cost need its runs' global errors far below their step."""
    run = short_run(**controller)
    return dataclasses.replace(run, solver={**run.solver, "rtol": 1e-12, "atol": 1e-14})


def test_the_adjoint_gradient_of_an_integral_cost_equals_central_differences_of_that_cost():
    cost = {"tracking": 1e6, "effort": 1e-4, "terminal": 1e3}
    g = nr.gradient(tight_run(), cost, wrt=["Kp", "Kv", "T", "m"], method="adjoint")
    assert set(g.terms) == set(cost) | {"energy"}  # every built-in term, weighted or not
    assert g.value == pytest.approx(sum(w * g.terms[k] for k, w in cost.items()), rel=1e-14)
    # T's step is larger than the forward route's test takes: the continuous cost's value is a quadrature of the
    # backward run, whose errors (4e-11 of the cost) divided by a step of 1e-2 still scatter the difference by 1e-6
    # of dG/dT (0.1982201, 0.1982198, 0.1982201 for h = 5e-3, 1e-2, 2e-2); at 2e-2 its truncation is 1e-7
    for name, p, h in (("Kp", 400.0, 4.0), ("Kv", 40.0, 0.4), ("T", 2.0, 2e-2)):
        section = "task" if name == "T" else "controller"

        def value(v):
            run = tight_run()
            return nr.gradient(dataclasses.replace(run, **{section: {**getattr(run, section), name: v}}), cost,
                               wrt=["Kp"], method="adjoint").value

        assert g.gradient[name][0] == pytest.approx(central(value, p, h), rel=1e-6), name
    # the continuous integral against the sampled one of the forward route: close, not equal (dt = 0.01)
    f = nr.gradient(tight_run(), cost, wrt=["Kp", "Kv", "T", "m"])
    assert g.value == pytest.approx(f.value, rel=1e-3)
    for name in g.gradient:
        np.testing.assert_allclose(g.gradient[name], f.gradient[name], rtol=1e-2, err_msg=name)


def test_a_callable_cost_is_called_per_sample_and_differentiated_exactly():
    def cost(t, q, qd, tau, e):
        e2 = np.sum(e ** 2, axis=1)
        l = e2 ** 2 + 1e-6 * np.sum(tau ** 2, axis=1) + np.sum(qd ** 2, axis=1)
        return l, {"error": 4 * e2[:, None] * e, "tau": 2e-6 * tau, "qd": 2 * qd}

    # at rtol 1e-12: at 1e-11 the runs' errors scatter the difference by 1e-6 of dG/dKp
    g = nr.gradient(tight_run(), cost, wrt=["Kp", "m"], method="adjoint")
    assert set(g.terms) == {"tracking", "effort", "energy", "terminal", "user"} and g.value == g.terms["user"]
    D = central(lambda v: nr.gradient(tight_run(Kp=v), cost, wrt=["Kp"], method="adjoint").value, 400.0, 4.0)
    assert g.gradient["Kp"][0] == pytest.approx(D, rel=1e-6)
    f = nr.gradient(tight_run(), cost, wrt=["Kp", "m"])  # the same callable, all samples at once
    np.testing.assert_allclose(g.gradient["m"], f.gradient["m"], rtol=1e-2)


def test_the_cost_terms_are_the_catalogs_one_declaration():
    e = catalog.entry("cost", "cost")
    assert list(COSTS) == [f.name for f in e.fields] == ["tracking", "effort", "energy", "criterion", "terminal"]
    assert _nrplanar.Cost(tracking=2.0).to_dict() == {"tracking": 2.0, "effort": 0.0, "energy": 0.0,
                                                      "criterion": 0.0, "terminal": 0.0}
    with pytest.raises(ValueError, match="tracking"):
        _nrplanar.Cost(tracking=-1.0)
    assert _nrplanar.Cost(criterion=-1.0).criterion == -1.0  # any sign: a negative weight climbs the criterion


def test_bad_adjoint_requests_get_clear_errors():
    with pytest.raises(ValueError, match="method: expected one of forward, adjoint"):
        nr.gradient(short_run(), method="backward")
    with pytest.raises(ValueError, match="unknown parameter 'mass'"):
        nr.gradient(short_run(), wrt=["mass"], method="adjoint")
    with pytest.raises(ValueError, match="unknown term 'speed'"):
        nr.gradient(short_run(), "speed", method="adjoint")

    def nan_late(t, q, qd, tau, e):
        return np.where(t > 1.0, np.nan, 1.0), {}

    with pytest.raises(nr.SimulationError, match="not finite") as info:
        nr.gradient(short_run(), nan_late, wrt=["Kp"], method="adjoint")
    assert info.value.partial_result.t[-1] == pytest.approx(1.5)  # the whole forward run is kept
    with pytest.raises(ValueError, match="l has 3 values"):
        nr.gradient(short_run(), lambda t, q, qd, tau, e: (np.zeros(3), {}), method="adjoint")


def test_tune_and_the_command_line_take_the_adjoint_route(tmp_path, capsys):
    from nrplanar import cli, runfile

    run = short_run(Kp=100.0, Kv=10.0)
    cost = {"tracking": 1e6, "effort": 1e-5}
    t = nr.tune(run, cost, ["Kp", "Kv"], max_iterations=10, method="adjoint")
    assert t.cost_tuned < 0.9 * t.cost_start
    assert nr.gradient(t.run, cost, method="adjoint").value == pytest.approx(t.cost_tuned, rel=1e-9)
    path = tmp_path / "run.toml"
    path.write_text(runfile.dumps(run))
    assert cli.main(["tune", str(path), "--cost", "tracking=1e6", "--cost", "effort=1e-5", "--max-iterations", "10",
                     "--method", "adjoint", "--out", str(tmp_path)]) == 0
    assert "Kp: 100 ->" in capsys.readouterr().out
    assert runfile.load(tmp_path / "line5r.tuned.toml").controller["Kp"] == pytest.approx(t.tuned["Kp"], rel=1e-6)


@pytest.mark.parametrize("c, k", [(c, k) for c in range(6) for k in range(4) if c >= 2 or k == 0])
def test_every_builtin_controller_and_task_has_the_forward_routes_terminal_gradient(c, k):
    """The adjoint pass through each controller and task: |e(T)|^2 by q0, Kp, L and m at t = 0.3 s, the arm started
    off the task (its error still decaying then), against the forward sensitivities' exact 2 e(T) . de/dp(T). The
    arm's parameters fill a pass of their own, which skips the controller and the task."""
    from test_sensitivity import _controllers, _tasks

    m = nr.Model.uniform(3, length=0.5, mass=1.0, friction=0.1, m_load=0.2)
    q = np.array([0.4, 0.6, 0.5])
    x0 = nr.kinmodel(m, q, np.zeros(3))[0]
    ctrl, task = _controllers(m, q)[c], _tasks(x0)[k]
    opts = dict(rtol=1e-12, atol=1e-14, dt=0.05)
    start = q + [0.05, -0.05, 0.03]
    wrt = ["q0", "Kp", "L", "m"]
    r = nr.simulate(m, ctrl, task, 0.3, start, sensitivities=wrt, **opts)
    e = r.error[-1]
    assert e @ e > 1e-8
    out = _nrplanar.adjoint_gradient(m, ctrl, task, start, np.zeros(3), nr.SolverOptions(t_end=0.3, **opts),
                                     wrt, _nrplanar.Cost(terminal=1.0))
    assert out["value"] == pytest.approx(e @ e, rel=1e-9)
    for name in wrt:
        fwd = 2 * e @ r.error_sensitivity[name][-1]
        np.testing.assert_allclose(out["gradient"][name], fwd, rtol=1e-6, atol=1e-7 * np.abs(fwd).max(),
                                   err_msg=name)


def test_a_cost_near_zero_keeps_the_backward_steps_to_the_forward_runs():
    """An arm that tracks its line leaves a terminal error of 1e-9, a cost of 1e-18: the error weights' floor (the
    state's atol) keeps the backward run near the forward run's steps instead of crawling at rtol times that cost."""
    from test_sensitivity import _controllers, _tasks

    m = nr.Model.uniform(3, length=0.5, mass=1.0, friction=0.1, m_load=0.2)
    q = np.array([0.4, 0.6, 0.5])
    ctrl, task = _controllers(m, q)[2], _tasks(nr.kinmodel(m, q, np.zeros(3))[0])[1]
    out = _nrplanar.adjoint_gradient(m, ctrl, task, q, np.zeros(3),
                                     nr.SolverOptions(t_end=0.7, rtol=1e-12, atol=1e-14, dt=0.05), ["q0", "Kp"],
                                     _nrplanar.Cost(terminal=1.0))
    assert out["value"] < 1e-15
    assert out["backward"]["steps"] <= 2 * out["result"].stats["steps"]
