"""Exact gradients of whole runs: the torques' and the task error's sensitivities against central differences of
whole runs, nrplanar.gradient against differences of the cost, the sensitivities in result files, nrplanar.tune
and the command line's tune; the refusals."""
import dataclasses

import numpy as np
import pytest

import nrplanar as nr
from nrplanar import build, cli, runfile
from nrplanar.gradient import METHODS, cost_of

Q0 = np.array([1.4, -0.5, -0.6, -0.5, -0.4])
OPTS = dict(rtol=1e-12, atol=1e-14, dt=0.05)


def example1(Kp=400.0, Kv=40.0, T=2.0, t_end=2.5, **kw):
    """The paper's example 1, shortened, on a controller built 10 % off the plant's masses."""
    plant = nr.Model.uniform(5, length=0.4, mass=2.0, friction=0.1, m_load=0.5)
    nominal = nr.Model.uniform(5, length=0.4, mass=2.2, friction=0.1, m_load=0.5)
    ctrl = nr.PseudoinverseControl(nominal, Kp=Kp, Kv=Kv, null_damping=2.0)
    x0 = nr.kinmodel(plant, Q0, np.zeros(5))[0]
    line = nr.LineTask(x0, [0.75, 0.55], T=T, t0=0.25)
    return nr.simulate(plant, ctrl, line, t_end, Q0, np.zeros(5), progress=False, **OPTS, **kw)


def central(f, p, h):
    """The fourth-order central difference of f at p with step h."""
    return (8 * (f(p + h) - f(p - h)) - (f(p + 2 * h) - f(p - 2 * h))) / (12 * h)


def close(S, D, rel=1e-6):
    return np.abs(S - D).max() <= rel * np.abs(S).max()


def test_torque_and_error_sensitivities_equal_central_differences_of_whole_runs():
    r = example1(T=2.02, sensitivities=["Kp", "T"])  # t0 + T off the samples: tau is not differentiable there
    T = len(r.t)
    assert r.tau_sensitivity["Kp"].shape == (T, 5, 1) and r.error_sensitivity["T"].shape == (T, 2, 1)
    assert list(r.tau_sensitivity) == list(r.error_sensitivity) == ["Kp", "T"]
    D_tau = central(lambda kp: example1(Kp=kp, T=2.02).tau, 400.0, 4.0)
    D_err = central(lambda kp: example1(Kp=kp, T=2.02).error, 400.0, 4.0)
    assert close(r.tau_sensitivity["Kp"][:, :, 0], D_tau)
    assert close(r.error_sensitivity["Kp"][:, :, 0], D_err)
    # the line's duration moves the reference itself: d x_ref/dT is in the error's sensitivity
    D_err = central(lambda d: example1(T=d).error, 2.02, 3e-3)
    assert close(r.error_sensitivity["T"][:, :, 0], D_err)
    D_tau = central(lambda d: example1(T=d).tau, 2.02, 3e-3)
    assert close(r.tau_sensitivity["T"][:, :, 0], D_tau)


def test_the_error_sensitivity_by_a_length_holds_the_tips_own_move():
    """e = x_ref - x(q; L): a longer link moves the tip at a fixed q too, besides through q's response."""
    base = nr.Model.uniform(5, length=0.4, mass=2.0, friction=0.1, m_load=0.5)
    nominal = nr.Model.uniform(5, length=0.4, mass=2.2, friction=0.1, m_load=0.5)
    x0 = nr.kinmodel(base, Q0, np.zeros(5))[0]

    def run(L2, **kw):
        p = base.params()
        p["L"] = [0.4, L2, 0.4, 0.4, 0.4]
        ctrl = nr.PseudoinverseControl(nominal, Kp=400.0, Kv=40.0, null_damping=2.0)
        line = nr.LineTask(x0, [0.75, 0.55], T=2.0, t0=0.25)
        return nr.simulate(nr.Model(**p), ctrl, line, 2.5, Q0, np.zeros(5), progress=False, **OPTS, **kw)

    S = run(0.4, sensitivities=["L"]).error_sensitivity["L"][:, :, 1]
    D = central(lambda v: run(v).error, 0.4, 1e-4)
    assert close(S, D)


def test_without_torques_or_task_the_extra_sensitivities_are_empty():
    r = example1(sensitivities=["Kp"], record_torques=False)
    assert r.tau_sensitivity == {} and r.error_sensitivity["Kp"].shape == (len(r.t), 2, 1)
    # the samples' pass then runs the task alone, not the controller: the error sensitivities stay the same
    full = example1(sensitivities=["Kp"]).error_sensitivity["Kp"]
    assert np.abs(full).max() > 0
    np.testing.assert_allclose(r.error_sensitivity["Kp"], full, rtol=0, atol=1e-14 * np.abs(full).max())
    m = nr.Model.uniform(3, length=0.5, mass=1.0)
    q = np.array([0.4, 0.6, 0.5])
    r = nr.simulate(m, nr.PdGravityControl(m, q_ref=q + 0.1, Kp=50.0, Kd=10.0), None, 0.5, q,
                    sensitivities=["Kp"], progress=False)
    assert r.error_sensitivity == {} and r.tau_sensitivity["Kp"].shape == (len(r.t), 3, 1)


def short_run(t_end=1.5, **controller):
    """line5r for t_end, its line starting 2.2 cm off the tip, so that the gains shape the error's decay."""
    run = runfile.example("line5r")
    tip = nr.kinmodel(build.model(run.arm), np.array(run.initial["q"]), np.zeros(run.n))[0]
    return dataclasses.replace(run, controller={**run.controller, **controller},
                               task={**run.task, "x0": (tip + [0.02, -0.01]).tolist()},
                               solver={**run.solver, "t_end": t_end, "rtol": 1e-11, "atol": 1e-13, "dt": 0.01})


def test_gradient_equals_central_differences_of_the_cost():
    cost = {"tracking": 1e6, "effort": 1e-4, "terminal": 1e3}
    g = nr.gradient(short_run(), cost, wrt=["Kp", "Kv", "T"])
    assert set(g.terms) == set(cost)
    assert g.value == pytest.approx(sum(cost[k] * v for k, v in g.terms.items()), rel=1e-14)
    for name, p, h in (("Kp", 400.0, 4.0), ("Kv", 40.0, 0.4), ("T", 2.0, 3e-3)):  # T: the line's, a task's
        section = "task" if name == "T" else "controller"

        def value(v):
            run = short_run()
            return nr.gradient(dataclasses.replace(run, **{section: {**getattr(run, section), name: v}}), cost,
                               wrt=["Kp"]).value

        D = central(value, p, h)
        assert g.gradient[name].shape == (1,)
        assert g.gradient[name][0] == pytest.approx(D, rel=1e-6), name
    # the tracking term by hand: the trapezoidal rule on the samples
    r = g.result
    e2 = np.sum(r.error ** 2, axis=1)
    assert g.terms["tracking"] == pytest.approx(np.sum((e2[1:] + e2[:-1]) / 2 * np.diff(r.t)), rel=1e-12)


def test_the_energy_term_is_each_joints_absolute_work_and_its_gradient_central_differences():
    routes = {m: nr.gradient(short_run(), "energy", wrt=["Kp", "Kv", "m"], method=m) for m in METHODS}
    f = routes["forward"]
    r = f.result
    power = np.abs(r.tau * r.qd)  # (T, n): each joint's |tau_i qd_i| [W]
    assert f.terms["energy"] > 0.1 and f.value == f.terms["energy"]
    assert f.terms["energy"] == pytest.approx(np.sum((power[1:] + power[:-1]).sum(axis=1) / 2 * np.diff(r.t)),
                                              rel=1e-12)
    # each joint's power changes sign twice: a step of Kp >= 1 moves a sign change across a sample, where the
    # sampled cost has a kink, so the steps stay below; dG/dKp is 1.4 % of G / Kp, and the runs' errors (1e-11 of
    # G) over h make 3e-6 of it
    for method, steps in (("forward", (0.1, 0.01)), ("adjoint", (1.0, 0.1))):
        for name, p, h in (("Kp", 400.0, steps[0]), ("Kv", 40.0, steps[1])):
            D = central(lambda v: nr.gradient(short_run(**{name: v}), "energy", wrt=["Kp"], method=method).value,
                        p, h)
            assert routes[method].gradient[name][0] == pytest.approx(D, rel=1e-5), (method, name)
    # the adjoint's continuous integral against the sampled one (dt = 0.01): at the power's kinks the trapezoidal
    # rule is only first-order, so the gradients differ by up to 3 %
    a = routes["adjoint"]
    assert a.terms["energy"] == pytest.approx(f.terms["energy"], rel=1e-4)
    for name in a.gradient:
        np.testing.assert_allclose(a.gradient[name], f.gradient[name], rtol=5e-2, err_msg=name)


def test_the_criterion_term_integrates_w_and_is_differentiated_by_q_and_by_the_arms_lengths():
    cost = {"tracking": 1e6, "criterion": -10.0}  # track the line, and climb the manipulability
    g = nr.gradient(short_run(), cost, wrt=["Kp", "L"], criterion="manipulability")
    r = g.result
    w = nr.Manipulability(r.model())
    wq = np.array([w.value(q) for q in r.q])  # [m^2]
    assert g.terms["criterion"] > 0.01
    assert g.terms["criterion"] == pytest.approx(np.sum((wq[1:] + wq[:-1]) / 2 * np.diff(r.t)), rel=1e-12)
    assert g.value == pytest.approx(1e6 * g.terms["tracking"] - 10.0 * g.terms["criterion"], rel=1e-12)
    D = central(lambda v: nr.gradient(short_run(Kp=v), cost, wrt=["Kp"], criterion="manipulability").value,
                400.0, 4.0)
    assert g.gradient["Kp"][0] == pytest.approx(D, rel=1e-6)

    # w(q) itself changes with the lengths: the plant's L_2 and L_5 moved under the same controller (built on the
    # unchanged arm, as the sensitivity by L is the plant's), by fourth-order central differences; the run is
    # strongly nonlinear in L_2 (h = 1e-3 is 3 % off), so h = 1e-4
    o = build.objects(short_run())

    def at_length(i, v):
        p = o.model.params()
        p["L"] = np.array(p["L"], dtype=float)
        p["L"][i] = v
        r = nr.simulate(nr.Model(**p), o.controller, o.task, None, o.q0, o.qd0, options=o.options,
                        sensitivities=["Kp"], progress=False)
        return cost_of(r, cost, "manipulability").value

    for i in (1, 4):
        D = central(lambda v: at_length(i, v), 0.4, 1e-4)
        assert g.gradient["L"][i] == pytest.approx(D, rel=1e-5), i
    # the adjoint route: the continuous integral, close to the sampled one (dt = 0.01)
    a = nr.gradient(short_run(), cost, wrt=["Kp", "L"], method="adjoint", criterion="manipulability")
    assert a.terms["criterion"] == pytest.approx(g.terms["criterion"], rel=1e-3)
    for name in a.gradient:
        np.testing.assert_allclose(a.gradient[name], g.gradient[name], rtol=1e-2, err_msg=name)


def test_the_criterion_term_is_reported_unweighted_and_refused_where_it_cannot_be_differentiated():
    for method in ("forward", "adjoint"):
        g = nr.gradient(short_run(), "tracking", wrt=["Kv"], method=method, criterion=nr.Manipulability(
            build.model(short_run().arm)))
        assert g.terms["criterion"] > 0.01 and g.value == pytest.approx(g.terms["tracking"], rel=1e-12)
        with pytest.raises(ValueError, match="give criterion="):
            nr.gradient(short_run(), {"criterion": 1.0}, wrt=["Kv"], method=method)
        with pytest.raises(ValueError, match="obstacles"):
            nr.gradient(short_run(), {"criterion": 1.0}, wrt=["Kv"], method=method,
                        criterion={"kind": "obstacle_clearance",
                                   "obstacles": [nr.Circle(center=[0.5, 0.5], radius=0.1)]})
        with pytest.raises(ValueError, match="unknown criterion|no_such"):
            nr.gradient(short_run(), {"criterion": 1.0}, wrt=["Kv"], method=method, criterion="no_such")
    with pytest.raises(ValueError, match="a callable cost takes no criterion"):
        nr.gradient(short_run(), lambda *a: None, criterion="manipulability")


def test_sensitivities_survive_the_result_files(tmp_path):
    r = example1(sensitivities=["Kp", "m"])
    for name in ("r.npz", "r.csv"):
        back = nr.Result.load(r.save(tmp_path / name))
        for d in ("sensitivity", "tau_sensitivity", "error_sensitivity"):
            assert list(getattr(back, d)) == ["Kp", "m"]
            for k, a in getattr(r, d).items():
                np.testing.assert_array_equal(getattr(back, d)[k], a)
    bad = tmp_path / "bad.npz"
    arrays = {k: np.asarray(v) for k, v in np.load(tmp_path / "r.npz").items()}
    arrays["tau_sensitivity.Kp"] = arrays["tau_sensitivity.Kp"][:, :3]
    import json
    header = json.loads(str(arrays.pop("header")))
    header["shapes"]["tau_sensitivity.Kp"] = list(arrays["tau_sensitivity.Kp"].shape)
    np.savez(bad, header=np.array(json.dumps(header)), **arrays)
    with pytest.raises(ValueError, match=r"tau_sensitivity.Kp has shape .*expected \(\d+, 5, size >= 1\)"):
        nr.Result.load(bad)


def test_tune_lowers_the_cost_within_the_ranges_and_the_command_line_writes_the_tuned_run(tmp_path, capsys):
    run = short_run(Kp=100.0, Kv=10.0)
    cost = {"tracking": 1e6, "effort": 1e-5}
    t = nr.tune(run, cost, ["Kp", "Kv"], max_iterations=15)
    assert t.cost_tuned < 0.9 * t.cost_start
    assert t.tuned["Kp"] > 0 and t.tuned["Kv"] > 0
    assert t.run.controller["Kp"] == pytest.approx(t.tuned["Kp"])
    assert nr.gradient(t.run, cost).value == pytest.approx(t.cost_tuned, rel=1e-9)
    path = tmp_path / "run.toml"
    path.write_text(runfile.dumps(run))
    assert cli.main(["tune", str(path), "--cost", "tracking=1e6", "--cost", "effort=1e-5", "--max-iterations", "15",
                     "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "Kp: 100 ->" in out and "differentiated runs" in out
    tuned = runfile.load(tmp_path / "line5r.tuned.toml")
    assert tuned.controller["Kp"] == pytest.approx(t.tuned["Kp"], rel=1e-6)
    # a criterion term from the command line: the same tuning as tune(..., criterion=...)
    assert cli.main(["tune", str(path), "--cost", "tracking=1e6", "--cost", "criterion=-10", "--criterion",
                     "manipulability", "--max-iterations", "3", "--out", str(tmp_path)]) == 0
    by_cli = runfile.load(tmp_path / "line5r.tuned.toml").controller["Kp"]
    t = nr.tune(run, {"tracking": 1e6, "criterion": -10}, ["Kp", "Kv"], max_iterations=3, criterion="manipulability")
    assert by_cli == pytest.approx(t.tuned["Kp"], rel=1e-6)


def test_bad_gradient_requests_get_clear_errors():
    with pytest.raises(ValueError, match="unknown term 'speed'.*tracking, effort, energy, criterion, terminal"):
        nr.gradient(short_run(), "speed")
    with pytest.raises(ValueError, match="weight of 'tracking' must be a finite number"):
        nr.gradient(short_run(), {"tracking": float("nan")})
    with pytest.raises(ValueError, match="unknown parameter 'mass'"):
        nr.gradient(short_run(), wrt=["mass"])
    with pytest.raises(ValueError, match="no sensitivities"):
        cost_of(example1())
    with pytest.raises(ValueError, match="'effort' needs the torques' sensitivities"):
        cost_of(example1(sensitivities=["Kp"], record_torques=False), "effort")
    with pytest.raises(ValueError, match="'energy' needs the torques' sensitivities"):
        cost_of(example1(sensitivities=["Kp"], record_torques=False), "energy")
    with pytest.raises(ValueError, match="no controller or task parameter 'L'"):
        nr.tune(short_run(), wrt=["L"])
    with pytest.raises(ValueError, match="neither a run file nor an embedded example"):
        nr.gradient("no_such_run")


def test_a_callable_cost_is_differentiated_exactly_through_its_partials():
    """l = |e|^4 + 1e-6 |tau|^2 + |qd|^2, given with its partials: against central differences of its integral."""
    def cost(t, q, qd, tau, e):
        e2 = np.sum(e ** 2, axis=1)
        l = e2 ** 2 + 1e-6 * np.sum(tau ** 2, axis=1) + np.sum(qd ** 2, axis=1)
        return l, {"error": 4 * e2[:, None] * e, "tau": 2e-6 * tau, "qd": 2 * qd}

    g = nr.gradient(short_run(), cost, wrt=["Kp"])
    D = central(lambda v: nr.gradient(short_run(Kp=v), cost, wrt=["Kp"]).value, 400.0, 4.0)
    assert g.gradient["Kp"][0] == pytest.approx(D, rel=1e-6)
    with pytest.raises(ValueError, match="unknown partial 'x'"):
        nr.gradient(short_run(), lambda t, q, qd, tau, e: (np.zeros(len(t)), {"x": q}))
    with pytest.raises(ValueError, match="l has shape"):
        nr.gradient(short_run(), lambda t, q, qd, tau, e: (np.zeros(3), {}))
    with pytest.raises(ValueError, match="not finite"):
        nr.gradient(short_run(), lambda t, q, qd, tau, e: (np.full(len(t), np.nan), {}))
