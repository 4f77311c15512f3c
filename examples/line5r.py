"""The paper's first example (Fig. 2): a 5-R arm moving along a straight line under the pseudoinverse control (16),
tau = H J^+ (xdd_r + Kv (xd_r - xd) + Kp (x_r - x) - Jd qd) + h + B qd + g.

Writes <out>/line5r.png (motion in the x-y plane with arm snapshots and the tip path; control signals and task
error versus time) and prints the accuracy and the solver's work. Headless (matplotlib's Agg backend).

    python examples/line5r.py [--out out] [--t-end 3] [--offset 0.02]
"""
import argparse
import os
import time

import matplotlib

matplotlib.use("Agg")
import numpy as np

import nrplanar as nr


def arm():
    n = 5
    L = np.full(n, 0.4)
    m = np.full(n, 2.0)
    return nr.Model(L=L, Lc=L / 2, m=m, I=m * L**2 / 12, B=0.1, m_load=0.5)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="out", help="output folder for the PNG (default: out)")
    ap.add_argument("--t-end", type=float, default=3.0, help="simulated time [s] (the line takes 2 s from 0.25 s)")
    ap.add_argument("--offset", type=float, default=0.0,
                    help="initial distance of the tip from the line start [m] (0: start on the path)")
    args = ap.parse_args(argv)

    model = arm()
    q0 = np.array([1.4, -0.5, -0.6, -0.5, -0.4])
    x0, _, _ = nr.kinmodel(model, q0, np.zeros(5))
    start = x0 + np.array([args.offset, 0.0])
    goal = start + np.array([-0.7, -0.5])
    line = nr.LineTask(start, goal, T=2.0, t0=0.25)
    control = nr.PseudoinverseControl(model, Kp=400.0, Kv=40.0, null_damping=2.0)

    wall = time.perf_counter()
    result = nr.simulate(model, control, line, args.t_end, q0, np.zeros(5), rtol=1e-8, atol=1e-10, dt=0.005)
    wall = time.perf_counter() - wall
    os.makedirs(args.out, exist_ok=True)
    png = os.path.join(args.out, "line5r.png")
    fig = result.plot(snapshots=8)
    fig.suptitle("Pseudoinverse control (16) of a 5-R manipulator along a straight line")
    fig.savefig(png, dpi=110)
    err = np.linalg.norm(result.error, axis=1)
    s = result.stats
    print(f"line5r: {args.t_end:g} s simulated in {wall * 1e3:.1f} ms wall, {s['steps']} steps, "
          f"{s['rhs_evals']} rhs evaluations; max task error {err.max():.3g} m, final {err[-1]:.3g} m")
    print(f"wrote {png}")
    return result


if __name__ == "__main__":
    main()
