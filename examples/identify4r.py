"""Identification of a 4-R arm's base parameters from a noisy run.

An excitation trajectory (a Fourier series per joint, Swevers et al. 1997) is optimised for the condition number of
the stacked base regressor within joint, velocity and acceleration limits; the arm tracks it under computed-torque
control in a CVODE simulation; the measured torques get Gaussian noise; least squares gives the base parameters with
their standard errors, printed against the truth. The figure shows the estimates with 2-sigma error bars relative to
the truth, and the measured against the predicted torques.

    python examples/identify4r.py [out/identify4r.png] [--noise 0.5] [--seed 1]
"""

from __future__ import annotations

import argparse
import pathlib
import time

import numpy as np

import nrplanar


def true_arm() -> nrplanar.Model:
    """The arm to identify: 4 links with unequal masses and inertias, centres of mass off mid-length, a load and
    viscous friction at every joint."""
    return nrplanar.Model(L=[0.5, 0.45, 0.4, 0.3], Lc=[0.22, 0.25, 0.18, 0.16], m=[4.0, 3.0, 2.2, 1.2],
                          I=[0.09, 0.055, 0.032, 0.011], B=[0.8, 0.6, 0.4, 0.25], m_load=0.5, g0=9.81)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("figure", nargs="?", default="out/identify4r.png", help="figure path (PNG)")
    parser.add_argument("--noise", type=float, default=0.5, help="torque noise standard deviation [N m]")
    parser.add_argument("--seed", type=int, default=1, help="seed of the noise")
    args = parser.parse_args(argv)
    start = time.perf_counter()

    arm = true_arm()
    traj = nrplanar.excitation_trajectory(arm, q_min=[-2.0, -2.2, -2.2, -2.2], q_max=[2.0, 2.2, 2.2, 2.2],
                                          qd_max=2.0, qdd_max=8.0, period=10.0, harmonics=5)

    def computed_torque(t, q, qd):  # tracks the excitation: qdd = qdd_r + Kv (qd_r - qd) + Kp (q_r - q)
        qr, qdr, qddr = traj(t)
        return nrplanar.rnea(arm, q, qd, qddr + 40.0 * (qdr - qd) + 400.0 * (qr - q))

    q0, qd0, _ = traj(0.0)
    run = nrplanar.simulate(arm, computed_torque, None, t_end=2 * traj.period, q0=q0, qd0=qd0, dt=0.01)
    rng = np.random.default_rng(args.seed)
    measured = run.tau + rng.normal(0.0, args.noise, run.tau.shape)
    est = nrplanar.identify(arm, run.q, run.qd, run.qdd, measured)
    truth = nrplanar.base_parameters(arm)

    z = (est.theta - truth) / est.std_error
    print(f"excitation: {traj.harmonics} harmonics, period {traj.period} s, condition {traj.condition:.3f}; "
          f"run: {len(run.t)} samples over {run.t[-1]:.1f} s, torque noise {args.noise} N m")
    print(f"{'parameter':10s} {'truth':>10s} {'estimate':>10s} {'std error':>10s} {'error/se':>9s}")
    for name, t, e, s, zi in zip(est.names, truth, est.theta, est.std_error, z):
        print(f"{name:10s} {t:10.5f} {e:10.5f} {s:10.5f} {zi:9.2f}")
    print(f"residual sigma {est.sigma:.4f} N m (noise {args.noise}), condition {est.condition:.3f}, "
          f"max |error|/se {np.abs(z).max():.2f}")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    predicted = nrplanar.regressor(arm, run.q, run.qd, run.qdd) @ est.theta
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 7.5), constrained_layout=True)
    x = np.arange(len(est.names))
    scale = np.abs(truth)
    ax1.axhline(1.0, color="0.5", lw=1, label="truth")
    ax1.errorbar(x, est.theta / scale, yerr=2 * est.std_error / scale, fmt="o", capsize=4, label="estimate ± 2σ")
    ax1.set_xticks(x, est.names, rotation=45)
    ax1.set_ylabel("estimate / truth")
    ax1.set_title(f"Base parameters of the 4-R arm from a noisy run (σ = {args.noise} N m)")
    ax1.legend()
    for j in range(arm.n):
        line, = ax2.plot(run.t, measured[:, j], ".", ms=2, alpha=0.35)
        ax2.plot(run.t, predicted[:, j], "-", color=line.get_color(), lw=1.2, label=f"τ{j + 1}")
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("torque [N m]")
    ax2.set_title("measured (dots) and predicted by the estimates (lines)")
    ax2.legend(ncol=4)
    path = pathlib.Path(args.figure)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    print(f"wrote {path} in {time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()
