"""The regressor and the identification from Python: Y @ theta against rnea, the regrouping map, recovery of the
base parameters from exact, noisy and simulated runs (with the coverage of the reported standard errors over many
seeds), the excitation trajectory, and the errors."""
import numpy as np
import pytest

import nrplanar
from conftest import random_model_args


def random_states(rng, k, n):
    return (rng.uniform(-3.2, 3.2, (k, n)), rng.uniform(-2, 2, (k, n)), rng.uniform(-5, 5, (k, n)))


def relative(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


@pytest.mark.parametrize("n", [1, 2, 4, 7, 12])
@pytest.mark.parametrize("friction", [None, "none", "diagonal"])
def test_regressor_times_parameters_is_rnea(rng, n, friction):
    args = random_model_args(n, rng)
    if friction is not None:  # reduce B to what the layout holds
        args["B"] = None if friction == "none" else np.diag(args["B"])
    arm = nrplanar.Model(**args)
    q, qd, qdd = random_states(rng, 20, n)
    tau = nrplanar.rnea(arm, q, qd, qdd)
    for i in range(3):  # single calls
        Y = nrplanar.regressor(arm, q[i], qd[i], qdd[i], friction=friction)
        assert Y.shape == (n, len(nrplanar.parameter_names(arm, friction=friction)))
        assert relative(Y @ nrplanar.base_parameters(arm, friction=friction), tau[i]) < 1e-12
    Y = nrplanar.regressor(arm, q, qd, qdd, friction=friction)  # a batch (k, n) -> (k, n, p)
    assert Y.shape[:2] == (20, n)
    assert relative(Y @ nrplanar.base_parameters(arm, friction=friction), tau) < 1e-12
    Ys = nrplanar.regressor(arm, q, qd, qdd, friction=friction, standard=True)
    assert relative(Ys @ nrplanar.standard_parameters(arm, friction=friction), tau) < 1e-12
    K = nrplanar.base_map(arm, friction=friction)  # the regrouping: Y_standard = Y_base K, base = K standard
    assert relative(Y @ K, Ys) < 1e-13
    assert relative(K @ nrplanar.standard_parameters(arm, friction=friction),
                    nrplanar.base_parameters(arm, friction=friction)) < 1e-14


def test_base_parameter_count_and_names():
    for n in range(1, 11):
        arm = nrplanar.Model.uniform(n, 0.5, 1.0, 0.2)
        assert len(nrplanar.base_parameters(arm)) == 3 * n  # ZZR, MXR and B_ii per joint
        flat = nrplanar.Model.uniform(n, 0.5, 1.0, 0.2, g0=0.0)
        assert nrplanar.parameter_names(flat)[:n + 1] == [f"ZZR[{i}]" for i in range(n)] + (["MXR[1]"] if n > 1 else ["B[0,0]"])
        assert len(nrplanar.parameter_names(flat, friction="full")) == 2 * n - 1 + n * (n + 1) // 2
        assert len(nrplanar.parameter_names(arm, standard=True)) == 4 * n + 1


def excitation(arm, seed=0, harmonics=4, period=6.0):
    return nrplanar.excitation_trajectory(arm, -2.0, 2.0, qd_max=2.5, qdd_max=10.0, period=period,
                                          harmonics=harmonics, seed=seed)


@pytest.fixture(scope="module")
def arm4():
    rng = np.random.default_rng(7)
    args = random_model_args(4, rng)
    args["B"] = np.diag(args["B"]) + 0.1
    return nrplanar.Model(**args)


@pytest.fixture(scope="module")
def trajectory(arm4):
    return excitation(arm4)


def test_fourier_trajectory_derivatives_and_period(trajectory):
    t = np.linspace(0.0, trajectory.period, 37)
    q, qd, qdd = trajectory(t)
    h = 1e-5
    qp, qdp, _ = trajectory(t + h)
    qm, qdm, _ = trajectory(t - h)
    assert np.abs((qp - qm) / (2 * h) - qd).max() < 1e-8 * (1 + np.abs(qd).max())
    assert np.abs((qdp - qdm) / (2 * h) - qdd).max() < 1e-8 * (1 + np.abs(qdd).max())
    assert np.allclose(q[0], q[-1], atol=1e-12) and np.allclose(qd[0], qd[-1], atol=1e-12)
    assert np.allclose(trajectory.sample(400)[1].mean(axis=0), trajectory.q0, atol=1e-12)  # the mean over a period


def test_excitation_respects_the_limits_and_improves_the_condition(arm4, trajectory):
    _, q, qd, qdd = trajectory.sample(5000)
    assert q.min() >= -2.0 - 1e-9 and q.max() <= 2.0 + 1e-9
    assert np.abs(qd).max() <= 2.5 + 1e-9 and np.abs(qdd).max() <= 10.0 + 1e-9
    start = nrplanar.excitation_trajectory(arm4, -2.0, 2.0, qd_max=2.5, qdd_max=10.0, period=6.0, harmonics=4,
                                           maxiter=1)
    assert trajectory.condition < 0.7 * start.condition
    _, q, qd, qdd = trajectory.sample(20 * trajectory.harmonics)
    assert trajectory.condition == pytest.approx(nrplanar.stacked_condition(arm4, q, qd, qdd), rel=1e-12)
    assert trajectory.condition == pytest.approx(nrplanar.identify(arm4, q, qd, qdd, nrplanar.rnea(arm4, q, qd, qdd))
                                                 .condition, rel=1e-10)


def test_noise_free_identification_recovers_the_base_parameters(arm4, trajectory):
    _, q, qd, qdd = trajectory.sample(200)
    est = nrplanar.identify(arm4, q, qd, qdd, nrplanar.rnea(arm4, q, qd, qdd))
    truth = nrplanar.base_parameters(arm4)
    assert est.names == nrplanar.parameter_names(arm4)
    assert np.abs(est.theta - truth).max() < 1e-9 * np.abs(truth).max()
    assert est.samples == 200 and est.sigma < 1e-12


def test_noisy_identification_lies_within_the_reported_standard_errors(arm4, trajectory):
    _, q, qd, qdd = trajectory.sample(250)
    tau = nrplanar.rnea(arm4, q, qd, qdd)
    truth = nrplanar.base_parameters(arm4)
    noise = 0.2  # N m, on every joint
    z = []
    for seed in range(40):
        measured = tau + np.random.default_rng(seed).normal(0.0, noise, tau.shape)
        est = nrplanar.identify(arm4, q, qd, qdd, measured)
        assert est.sigma == pytest.approx(noise, rel=0.15)
        z.append((est.theta - truth) / est.std_error)
    z = np.array(z)  # (seeds, p) normalised errors
    assert np.abs(z).max() < 4.5  # 40 x 12 values: each beyond 4.5 with probability 7e-6
    assert np.mean(z**2) == pytest.approx(1.0, abs=0.2)  # unit variance (480 values: sd of the mean 0.065)
    assert np.abs(z.mean()) < 0.2


def test_identification_from_a_simulated_run(arm4, trajectory):
    """Computed-torque tracking of the excitation, simulated by CVODE; the Result's qdd is aba of its tau."""
    def controller(t, q, qd):
        qr, qdr, qddr = trajectory(t)
        return nrplanar.rnea(arm4, q, qd, qddr + 40.0 * (qdr - qd) + 400.0 * (qr - q))

    q0, qd0, _ = trajectory(0.0)
    run = nrplanar.simulate(arm4, controller, None, t_end=trajectory.period, q0=q0, qd0=qd0, dt=0.02)
    est = nrplanar.identify(arm4, run)
    truth = nrplanar.base_parameters(arm4)
    assert np.abs(est.theta - truth).max() < 1e-9 * np.abs(truth).max()
    noisy = nrplanar.identify(arm4, run.q, run.qd, run.qdd, run.tau + np.random.default_rng(1).normal(0, 0.05, run.tau.shape))
    assert np.all(np.abs(noisy.theta - truth) < 4.5 * noisy.std_error)


def test_a_singular_excitation_names_the_unexcited_parameters(arm4):
    rng = np.random.default_rng(3)
    q = rng.uniform(-2, 2, (50, 4))  # a static run: gravity alone
    zero = np.zeros_like(q)
    with pytest.raises(nrplanar.ExcitationError, match=r"does not identify ZZR\[0\], ZZR\[1\], ZZR\[2\], ZZR\[3\], "
                                                         r"B\[0,0\], B\[1,1\], B\[2,2\], B\[3,3\]") as info:
        nrplanar.identify(arm4, q, zero, zero, nrplanar.gravity(arm4, q))
    assert info.value.unexcited == ["ZZR[0]", "ZZR[1]", "ZZR[2]", "ZZR[3]", "B[0,0]", "B[1,1]", "B[2,2]", "B[3,3]"]
    assert isinstance(info.value, ValueError)


def test_bad_input_gets_a_clear_error(arm4, trajectory):
    _, q, qd, qdd = trajectory.sample(40)
    tau = nrplanar.rnea(arm4, q, qd, qdd)
    with pytest.raises(ValueError, match=r"tau: expected shape \(40, 4\), got \(39, 4\)"):
        nrplanar.identify(arm4, q, qd, qdd, tau[1:])
    with pytest.raises(ValueError, match=r"qd: expected shape \(k, 4\), got \(40, 3\)"):
        nrplanar.identify(arm4, q, qd[:, :3], qdd, tau)
    bad = tau.copy()
    bad[5, 2] = np.nan
    with pytest.raises(ValueError, match=r"tau\[5,2\]: must be finite"):
        nrplanar.identify(arm4, q, qd, qdd, bad)
    with pytest.raises(TypeError, match="give q, qd, qdd and tau"):
        nrplanar.identify(arm4, q, qd)
    with pytest.raises(ValueError, match="friction: expected None, 'none', 'diagonal' or 'full', got 'viscous'"):
        nrplanar.regressor(arm4, q[0], qd[0], qdd[0], friction="viscous")
    with pytest.raises(ValueError, match="B: has off-diagonal entries"):
        nrplanar.base_parameters(nrplanar.Model(**random_model_args(3, np.random.default_rng(0))), friction="diagonal")
    with pytest.raises(ValueError, match="q_max must exceed q_min"):
        nrplanar.excitation_trajectory(arm4, 1.0, -1.0)
    with pytest.raises(ValueError, match=r"qdd: expected shape \(4,\) or \(k, 4\)"):
        nrplanar.regressor(arm4, q[0], qd[0], qdd[0, :2])


def test_the_example_identifies_the_4r_arm_and_writes_its_figure(tmp_path, capsys):
    import importlib.util
    import pathlib

    path = pathlib.Path(__file__).parents[2] / "examples" / "identify4r.py"
    spec = importlib.util.spec_from_file_location("identify4r", path)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    example.main([str(tmp_path / "fig.png"), "--seed", "3"])
    out = capsys.readouterr().out
    assert (tmp_path / "fig.png").stat().st_size > 10_000
    worst = float(out.split("max |error|/se")[1].split()[0])
    assert worst < 4.5
    assert len([line for line in out.splitlines() if line.startswith(("ZZR[", "MXR[", "B["))]) == 12


def test_the_command_line_identifies_a_saved_run(arm4, trajectory, tmp_path, capsys):
    """nrplanar identify FILE: the saved run's motion and torques give its model's base parameters."""
    from nrplanar import cli

    def controller(t, q, qd):
        qr, qdr, qddr = trajectory(t)
        return nrplanar.rnea(arm4, q, qd, qddr + 40.0 * (qdr - qd) + 400.0 * (qr - q))

    q0, qd0, _ = trajectory(0.0)
    run = nrplanar.simulate(arm4, controller, None, t_end=trajectory.period, q0=q0, qd0=qd0, dt=0.02)
    path = run.save(tmp_path / "excited.npz")
    truth = nrplanar.base_parameters(arm4)

    def table(argv):
        assert cli.main(["identify", path, *argv]) == 0
        lines = capsys.readouterr().out.splitlines()
        rows = [line.split() for line in lines[2:]]
        assert [r[0] for r in rows] == nrplanar.parameter_names(arm4)
        return np.array([[float(v) for v in r[1:4]] for r in rows])  # estimate, std error, model

    t = table([])
    np.testing.assert_allclose(t[:, 2], truth, rtol=1e-7)  # printed with 8 digits
    assert np.abs(t[:, 0] - truth).max() < 1e-7 * np.abs(truth).max()
    t = table(["--noise", "0.05", "--seed", "3"])
    assert np.all(np.abs(t[:, 0] - truth) < 4.5 * t[:, 1])
    states = nrplanar.simulate(arm4, controller, None, t_end=0.5, q0=q0, qd0=qd0, dt=0.02, record_torques=False)
    assert cli.main(["identify", states.save(tmp_path / "states.npz")]) == 2
    assert "no commanded torques or accelerations" in capsys.readouterr().err
