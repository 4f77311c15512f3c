"""The paper's second example (Fig. 3): trajectory generation for a 4-R arm along a path through given points,
with cubic splines between them and constant path velocity (smooth start and stop), by a kinematic closed-loop
simulation: qd = J^+ (xd_r + K (x_r - x)) + (I - J^+ J) z, z climbing the manipulability.

Writes <out>/path4r.png (the path with arm snapshots and the points; joint trajectories; path velocity) and prints
the accuracy. Headless (matplotlib's Agg backend).

    python examples/path4r.py [--out out] [--v 0.3]
"""
import argparse
import os
import time

import matplotlib

matplotlib.use("Agg")
import numpy as np

import nrplanar as nr

POINTS = np.array([[1.2, 0.2], [1.0, 0.8], [0.4, 1.1], [-0.1, 0.8], [0.2, 0.4], [0.7, 0.5]])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="out", help="output folder for the PNG (default: out)")
    ap.add_argument("--v", type=float, default=0.3, help="path velocity [m/s]")
    ap.add_argument("--ramp", type=float, default=0.5, help="duration of the smooth start and stop [s]")
    args = ap.parse_args(argv)

    model = nr.Model.uniform(4, length=0.45, mass=1.0)
    path = nr.SplinePathTask(POINTS, v=args.v, t_ramp=args.ramp)
    # An initial configuration with the tip on the first point: a few Newton steps from a bent posture.
    q0 = np.array([0.9, -0.7, -0.6, -0.5])
    for _ in range(50):
        x, J, _ = nr.kinmodel(model, q0, np.zeros(4))
        q0 = q0 + np.linalg.pinv(J) @ (POINTS[0] - x)
    clik = nr.ClikControl(model, K=20.0, criterion=nr.Manipulability(model), criterion_gain=0.5)

    wall = time.perf_counter()
    result = nr.simulate_kinematic(model, clik, path, path.duration, q0, rtol=1e-9, atol=1e-11, dt=0.01)
    wall = time.perf_counter() - wall
    os.makedirs(args.out, exist_ok=True)
    png = os.path.join(args.out, "path4r.png")
    fig = result.plot_trajectory(points=POINTS, snapshots=10)
    fig.suptitle("Trajectory generation for a 4-R manipulator: splined path at constant path velocity")
    fig.savefig(png, dpi=110)
    speed = np.linalg.norm(result.xd, axis=1)
    cruise = (result.t > args.ramp + 0.01) & (result.t < path.duration - args.ramp - 0.01)
    length = float(np.sum(np.linalg.norm(np.diff(result.x, axis=0), axis=1)))
    print(f"path4r: path length {length:.4f} m in {path.duration:.3f} s ({wall * 1e3:.1f} ms wall); max task error "
          f"{np.max(np.linalg.norm(result.error, axis=1)):.3g} m; path velocity on the constant segment "
          f"{speed[cruise].min():.6f} .. {speed[cruise].max():.6f} m/s")
    print(f"wrote {png}")
    return result


if __name__ == "__main__":
    main()
