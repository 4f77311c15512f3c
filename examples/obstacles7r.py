"""Issue 12's example: a 7-R arm whose tip follows a straight line past two circular obstacles.

Four runs of the same task: the plain control (16) with a little self-motion damping (its elbow runs into a circle:
the time and place of the contact are reported), (16) with the clearance criterion climbed in its null space,
the task-priority controller with the clearance task of Maciejewski and Klein below the tip task (both pass, their
minimum clearances reported), and the same arm with joint limits under saturation in the null space (SNS: the
limits hold, the task scale is reported). Writes <out>/obstacles7r.png (the four motions in the task plane and the
clearance over time) and prints the numbers. Headless (matplotlib's Agg backend).

    python examples/obstacles7r.py [--out out]
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import nrplanar as nr

N = 7
Q0 = np.array([1.3, -0.35, -0.35, -0.35, -0.35, -0.35, -0.35])
OBSTACLES = [nr.Circle([0.45, 0.99], 0.08), nr.Circle([0.05, 0.58], 0.07)]
GAINS = {"Kp": 400.0, "Kv": 40.0}
ACTIVATION = 0.15  # [m] the clearance below which the avoidance acts
T_END = 3.0


def arm():
    L = np.full(N, 0.3)
    m = np.full(N, 1.0)
    return nr.Model(L=L, Lc=L / 2, m=m, I=m * L**2 / 12, B=0.1)


def line(model):
    x0, _, _ = nr.kinmodel(model, Q0, np.zeros(N))
    return nr.LineTask(x0, x0 + np.array([-1.0, 0.0]), T=2.0, t0=0.25)


def run(model, control, task, limits=None):
    """The run and how it ended: (result, None) or (partial result, the CollisionError)."""
    try:
        return nr.simulate(model, control, task, T_END, Q0, np.zeros(N), obstacles=OBSTACLES, limits=limits,
                           dt=0.005), None
    except nr.CollisionError as e:
        return e.partial_result, e


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="out", help="output folder for the PNG (default: out)")
    args = ap.parse_args(argv)

    model, task = arm(), line(arm())
    clearance = nr.ObstacleClearance(model, obstacles=OBSTACLES, activation=ACTIVATION)
    q_min, q_max = np.full(N, -1.2), np.full(N, 1.2)
    q_min[0], q_max[0] = 1.0, 1.7  # (16) would turn the first joint to 1.9 rad
    limits = nr.Limits(q_min=q_min, q_max=q_max)
    runs = {
        "(16), null-space damping": nr.PseudoinverseControl(model, **GAINS, null_damping=2.0),
        "(16) + clearance criterion": nr.PseudoinverseControl(model, **GAINS, null_damping=2.0, criterion=clearance,
                                                              criterion_gain=400.0),
        "task priority + clearance task": nr.TaskPriorityControl(model, **GAINS, null_damping=2.0,
                                                                  obstacles=OBSTACLES, activation=ACTIVATION),
        "SNS within joint limits + criterion": nr.SnsControl(model, **GAINS, null_damping=2.0, criterion=clearance,
                                                             criterion_gain=400.0, q_min=q_min, q_max=q_max,
                                                             qd_max=np.full(N, 3.0)),
    }
    fig, axes = plt.subplots(1, 5, figsize=(22, 4.6), gridspec_kw={"width_ratios": [1, 1, 1, 1, 1.3]})
    for (name, control), ax in zip(runs.items(), axes):
        sns = name.startswith("SNS")
        result, hit = run(model, control, task, limits if sns else None)
        err = np.linalg.norm(result.error, axis=1)
        if hit is not None:
            print(f"{name}: collision at t = {hit.time:.4f} s, link {hit.link + 1} on obstacle {hit.obstacle + 1} "
                  f"at ({hit.point[0]:.4f}, {hit.point[1]:.4f}) m; task error until then {err.max():.2e} m")
        else:
            print(f"{name}: passes, min clearance {result.clearance.min():.4f} m, max task error {err.max():.2e} m")
        if sns:
            inside = np.all((result.q >= q_min) & (result.q <= q_max))
            margin = np.minimum(result.q - q_min, q_max - result.q).min(axis=0)
            j = int(np.argmin(margin))
            print(f"  joint limits held on every sample: {inside}; closest: joint {j + 1}, {margin[j]:.2e} rad from "
                  f"its limit; the plant's stops were never touched: {not result.events}")
        draw(ax, model, result, name, hit)
        axes[-1].plot(result.t, result.clearance, label=name)
    axes[-1].axhline(0.0, color="k", lw=0.8)
    axes[-1].axhline(ACTIVATION, color="gray", ls=":", lw=0.8)
    axes[-1].set(xlabel="t [s]", ylabel="clearance [m]", title="smallest link-obstacle distance")
    axes[-1].legend(fontsize=7)
    fig.suptitle("A 7-R arm along a line past two circles: plain (16), null-space avoidance, task priority, SNS")
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    png = os.path.join(args.out, "obstacles7r.png")
    fig.savefig(png, dpi=100)
    print(f"wrote {png}")


def draw(ax, model, result, name, hit):
    for o in OBSTACLES:
        ax.add_patch(plt.Circle(o.params["center"], o.params["radius"], color="tab:red", alpha=0.5))
    for k in np.linspace(0, len(result.t) - 1, 7).astype(int):
        p = nr.joint_positions(model, result.q[k])
        ax.plot(p[0], p[1], "-o", color=plt.cm.viridis(k / max(len(result.t) - 1, 1)), ms=2, lw=1)
    ax.plot(result.x_ref[:, 0], result.x_ref[:, 1], "k--", lw=0.8)
    if hit is not None:
        ax.plot(*hit.point, "rx", ms=10, mew=2)
    ax.set(aspect="equal", xlim=(-0.5, 1.8), ylim=(-0.7, 1.4), title=name)
    ax.title.set_fontsize(9)


if __name__ == "__main__":
    main()
