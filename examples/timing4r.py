"""Time-optimal motion along the paper's Fig. 3 path: the 4-R arm of example 2 under torque and velocity limits,
once along the minimum-norm joint path (closed-loop inverse kinematics) and once along the joint path that the
redundancy makes fastest (nrplanar.time_optimal_redundant: a self-motion optimised with the exact gradient of the
time-optimal duration).

Writes <out>/timing4r.png (the tip path with arm snapshots along both joint paths; s_dot(s) against the maximum
velocity curves; the torques against their limits; the joint paths) and prints the durations and the saving.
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
    return r


if __name__ == "__main__":
    main()
