"""Time-optimal motion along the paper's Fig. 3 path: the 4-R arm of example 2 under torque and velocity limits,
once along the minimum-norm joint path (closed-loop inverse kinematics) and once along the joint path that the
redundancy makes fastest (nrplanar.time_optimal_redundant: a self-motion optimised with the exact gradient of the
time-optimal duration).

Writes <out>/timing4r.png (the tip path with arm snapshots along both joint paths; s_dot(s) against the maximum
velocity curves; the torques against their limits; the joint paths) and prints the durations and the saving.
Then real controllers follow the optimal timing in closed-loop simulations: a joint-space computed-torque law on the
redundancy-aware motion (nrplanar.TimedPath as the task) and the paper's task-space control (16) on the catalog
task TimeOptimalPathTask (minimum-norm joint path, as a run file would give it). Writes <out>/timing4r_tracking.png
(the Fig. 3 layout: tip path with arm snapshots, joint trajectories, path velocity; plus the torques against their
limits and s_dot(s) against the maximum velocity curve) and prints how close to the limits each controller stays.
Headless (matplotlib's Agg backend).

    python examples/timing4r.py [--out out] [--grid 600]
"""
import argparse
import os
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import nrplanar as nr
from nrplanar import plot as draw
from nrplanar import runfile

TAU_MAX = np.array([60.0, 35.0, 15.0, 5.0])  # [N m], joint 1 at the base
QD_MAX = np.full(4, 3.0)  # [rad/s]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="out", help="output folder for the PNG (default: out)")
    ap.add_argument("--grid", type=int, default=600, help="grid intervals of the time-optimal parameterisation")
    ap.add_argument("--iterations", type=int, default=20, help="quasi-Newton iterations over the self-motion")
    args = ap.parse_args(argv)

    run = runfile.example("path4r")  # the arm, the path points and the start of example 2
    arm = nr.example_arm("path4r")
    points = np.asarray(run.task["points"])
    q0 = np.asarray(run.initial["q"])
    wall = time.perf_counter()
    r = nr.time_optimal_redundant(arm, points, q0, tau_max=TAU_MAX, qd_max=QD_MAX, grid=args.grid,
                                  iterations=args.iterations)
    wall = time.perf_counter() - wall

    fig, ax = plt.subplots(2, 2, figsize=(12, 8.5))
    for path, result, style, name in ((r.path_min_norm, r.result_min_norm, "C0", "minimum norm"),
                                      (r.path, r.result, "C3", "redundancy-aware")):
        label = f"{name}: {result.duration:.3f} s"
        for s in np.linspace(path.knots[0], path.knots[-1], 7):
            joints = nr.joint_positions(arm, path(s))
            ax[0, 0].plot(joints[0], joints[1], "-o", color=style, alpha=0.45, lw=1.2, ms=2.5)
        ax[0, 1].plot(result.s, result.sd, color=style, label=label)
        ax[0, 1].plot(result.s, np.minimum(result.mvc, 3 * result.sd.max()), ":", color=style, lw=1)
        ax[1, 1].plot(result.s, result.q, color=style, lw=1.2)
    tip = nr.kinematics(arm, r.path(r.result.s), np.zeros((len(r.result.s), 4)))[0]
    ax[0, 0].plot(tip[:, 0], tip[:, 1], "k", lw=1.5)
    ax[0, 0].plot(points[:, 0], points[:, 1], "ks", ms=6)
    ax[0, 0].set(title="tip path; arms: minimum norm (blue), optimised (red)", xlabel="x [m]",
                 ylabel="y [m]", aspect="equal")
    ax[0, 1].set(title="path velocity s_dot(s) and the maximum velocity curves (dotted)", xlabel="s [m]",
                 ylabel="s_dot [m/s]")
    ax[0, 1].legend()
    for j in range(4):
        ax[1, 0].plot(r.result.t, r.result.tau[:, j] / TAU_MAX[j], label=f"joint {j + 1}")
    ax[1, 0].axhline(1.0, color="k", lw=0.8)
    ax[1, 0].axhline(-1.0, color="k", lw=0.8)
    ax[1, 0].set(title="torques of the optimised motion over their limits", xlabel="t [s]", ylabel="tau / tau_max")
    ax[1, 0].legend(ncol=4, fontsize=8)
    ax[1, 1].set(title="joint paths q(s): minimum norm (blue), optimised (red)", xlabel="s [m]", ylabel="q [rad]")
    fig.suptitle("Time-optimal motion of the 4-R arm along the Fig. 3 path under torque and velocity limits")
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    png = os.path.join(args.out, "timing4r.png")
    fig.savefig(png, dpi=100)

    worst = max(np.max(np.abs(r.result.tau) / TAU_MAX), np.max(np.abs(r.result.qd) / QD_MAX))
    print(f"timing4r: minimum-norm path {r.duration_min_norm:.4f} s, redundancy-aware {r.duration:.4f} s "
          f"({100 * r.saving:.1f} % faster; {r.iterations} iterations, {r.evaluations} durations, {wall:.2f} s); "
          f"tip error {r.tip_error:.1e} m; largest |tau|/tau_max, |qd|/qd_max on the grid {worst:.6f}")
    print(f"wrote {png}")
    assert r.tip_error < 1e-9 and r.duration <= r.duration_min_norm and worst <= 1 + 1e-6
    tracking(arm, r, points, args)
    return r


def tracking(arm, r, points, args):
    """Closed-loop runs that follow the optimal timing, and their figure."""
    Kp, Kv = 400.0, 40.0
    timed = nr.TimedPath(arm, r.path, r.result)  # the redundancy-aware motion, as a task

    def computed_torque(t, q, qd):  # tau = H (qdd_r + Kv e_d + Kp e) + h + g, on the exact model
        q_r, qd_r, qdd_r = timed.joint_reference(t)
        return nr.rnea(arm, q, qd, qdd_r + Kv * (qd_r - qd) + Kp * (q_r - q))

    wall = time.perf_counter()
    ct = nr.simulate(arm, computed_torque, timed, timed.duration, timed.joint_reference(0.0)[0], np.zeros(4),
                     dt=0.005, max_step=2e-3)
    task = nr.TimeOptimalPathTask(points=points, tau_max=TAU_MAX.tolist(), qd_max=QD_MAX.tolist(), grid=args.grid)
    start = r.path_min_norm(r.path_min_norm.knots[0])  # the run's q0 moved onto the first point, as the task does
    ts = nr.simulate(arm, nr.PseudoinverseControl(arm, Kp=Kp, Kv=Kv), task, r.duration_min_norm, start,
                     np.zeros(4), dt=0.005, max_step=2e-3)
    wall = time.perf_counter() - wall
    tip = nr.JointPath(r.path.knots, nr.kinematics(arm, r.path(r.path.knots), np.zeros((len(r.path.knots), 4)))[0])

    fig = plt.figure(figsize=(15, 8.5), layout="constrained")
    grid = fig.add_gridspec(2, 3)
    plane = fig.add_subplot(grid[:, 0])
    draw.snapshots(arm, ct.q, plane, count=10)
    plane.plot(points[:, 0], points[:, 1], "ks", ms=5, label="path points")
    plane.legend(loc="best", fontsize="small")
    plane.set_title("computed torque along the redundancy-aware path")
    ax_q, ax_v = fig.add_subplot(grid[0, 1]), fig.add_subplot(grid[1, 1])
    ax_tau, ax_sd = fig.add_subplot(grid[0, 2]), fig.add_subplot(grid[1, 2])
    for run, style, name, result, path in ((ct, "-", "computed torque", r.result, "redundancy-aware"),
                                           (ts, "--", "task-space (16), minimum norm", r.result_min_norm,
                                            "minimum-norm")):
        for j in range(4):
            ax_q.plot(run.t, run.q[:, j], style, color=f"C{j}", lw=1.2, label=f"q{j + 1}" if style == "-" else None)
        ax_v.plot(run.t, np.linalg.norm(run.xd, axis=1), style, label=name)
        ratio = np.abs(run.tau) / TAU_MAX
        ax_tau.plot(run.t, ratio.max(axis=1), style, label=f"{name}: max {ratio.max():.3f}")
        # s_dot of the run: the tip speed over |x'(s)| at the reference's s (chord-length s)
        s_ref = np.interp(run.t, result.t, result.s)
        ax_sd.plot(s_ref, np.linalg.norm(run.xd, axis=1) / np.linalg.norm(tip(s_ref, 1), axis=1), style,
                   label=f"{name} (run)")
        ax_sd.plot(result.s, np.minimum(result.mvc, 3 * result.sd.max()), ":", lw=1,
                   label=f"maximum velocity curve, {path} path")
    ax_q.set(title="joint trajectories (solid: computed torque, dashed: task-space)", xlabel="t [s]", ylabel="q [rad]")
    ax_q.legend(ncol=4, fontsize=8)
    ax_v.set(title="path velocity |xd|", xlabel="t [s]", ylabel="[m/s]")
    ax_v.legend(fontsize=8)
    ax_tau.axhline(1.0, color="k", lw=0.8)
    ax_tau.set(title="largest |tau_i| / tau_max_i of the runs", xlabel="t [s]", ylabel="ratio")
    ax_tau.legend(fontsize=8)
    ax_sd.set(title="s_dot(s) of the runs, maximum velocity curves", xlabel="s [m]", ylabel="s_dot [1/s]")
    ax_sd.legend(fontsize=7)
    fig.suptitle("Real controllers following the time-optimal timing of the Fig. 3 path")
    png = os.path.join(args.out, "timing4r_tracking.png")
    fig.savefig(png, dpi=100)
    worst_ct, worst_ts = (np.max(np.abs(run.tau) / TAU_MAX) for run in (ct, ts))
    err_ct, err_ts = (np.max(np.linalg.norm(run.error, axis=1)) for run in (ct, ts))
    print(f"timing4r tracking ({wall:.2f} s): computed torque on the redundancy-aware motion: largest |tau|/tau_max "
          f"{worst_ct:.4f}, tip error {err_ct:.1e} m; task-space control (16) on TimeOptimalPathTask (minimum norm): "
          f"{worst_ts:.4f}, tip error {err_ts:.1e} m")
    print(f"wrote {png}")
    assert worst_ct <= 1 + 1e-3 and err_ct < 1e-5


if __name__ == "__main__":
    main()
