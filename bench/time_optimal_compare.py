"""Time-optimal path parameterisation, side by side in one run: nrplanar.time_optimal against toppra (TOPP-RA, the
same algorithm, with its seidel LP solver and nrplanar.rnea as the inverse dynamics) on the same joint paths and
limits (joint velocity, acceleration, torque; interpolation scheme), 4-R, 10-R and 30-R arms, 1000 grid intervals.

Both must give the same duration (0.5 %) before anything is timed. Each time is the best of several calls, from
Python, the whole request: path, constraint coefficients along the grid, the two passes, the sampled trajectory.

    python bench/time_optimal_compare.py [--grid 1000] [--repeat 7]
"""

import argparse
import time

import numpy as np

import nrplanar

import toppra
import toppra.algorithm
import toppra.constraint as constraint
from scipy.interpolate import CubicSpline


def case(n, seed=0, k=6):
    """A uniform n-R arm, a smooth random joint path through k waypoints, limits it can meet."""
    rng = np.random.default_rng(seed)
    arm = nrplanar.Model.uniform(n, length=1.8 / n, mass=4.0 / n)
    s = np.linspace(0.0, 1.0, k)
    Q = np.cumsum(0.5 * rng.uniform(-1, 1, (k, n)), axis=0)
    g = np.abs(nrplanar.gravity(arm, CubicSpline(s, Q)(np.linspace(0, 1, 400)))).max()
    return arm, s, Q, dict(qd_max=np.full(n, 2.0), qdd_max=np.full(n, 8.0), tau_max=np.full(n, 2.5 * g))


def ours(arm, s, Q, lim, grid):
    return nrplanar.time_optimal(arm, s, Q, grid=grid, **lim).duration


def theirs(arm, s, Q, lim, grid):
    scheme = constraint.DiscretizationType.Interpolation
    tau = lim["tau_max"]
    constraints = [constraint.JointVelocityConstraint(lim["qd_max"]),
                   constraint.JointAccelerationConstraint(lim["qdd_max"], discretization_scheme=scheme),
                   constraint.JointTorqueConstraint(lambda q, qd, qdd: nrplanar.rnea(arm, q, qd, qdd),
                                                    np.c_[-tau, tau], np.zeros(len(tau)), discretization_scheme=scheme)]
    gridpoints = np.linspace(0, 1, grid + 1)
    instance = toppra.algorithm.TOPPRA(constraints, toppra.SplineInterpolator(s, Q), gridpoints=gridpoints,
                                       solver_wrapper="seidel")
    _, sd, _, _ = instance.compute_parameterization(0, 0, return_data=True)
    return np.sum(2 * np.diff(gridpoints) / (sd[:-1] + sd[1:]))


def best(f, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--grid", type=int, default=1000)
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    toppra.setup_logging("WARNING")
    from importlib.metadata import version
    print(f"toppra {version('toppra')}, grid {args.grid}, best of {args.repeat}")
    print(f"{'arm':>5} {'T nrplanar [s]':>15} {'T toppra [s]':>13} {'rel. diff':>10} {'nrplanar [ms]':>14} "
          f"{'toppra [ms]':>12} {'speed-up':>9}")
    for n in (4, 10, 30):
        arm, s, Q, lim = case(n)
        T_ours, T_theirs = ours(arm, s, Q, lim, args.grid), theirs(arm, s, Q, lim, args.grid)
        rel = T_ours / T_theirs - 1
        if abs(rel) > 5e-3:
            raise SystemExit(f"{n}-R: the durations differ by {rel:.2e}: not the same problem, nothing timed")
        t_ours = best(lambda: ours(arm, s, Q, lim, args.grid), args.repeat)
        t_theirs = best(lambda: theirs(arm, s, Q, lim, args.grid), args.repeat)
        print(f"{n:>3}-R {T_ours:>15.9f} {T_theirs:>13.9f} {rel:>10.1e} {1e3 * t_ours:>14.2f} {1e3 * t_theirs:>12.1f} "
              f"{t_theirs / t_ours:>8.1f}x")


if __name__ == "__main__":
    main()
