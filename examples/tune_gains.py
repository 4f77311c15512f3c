"""Gradient-based tuning of the gains Kp, Kv of control (16) on the paper's example 1, with the exact gradient of
the whole run (CVODES forward sensitivities) against the same optimiser without it (finite differences of runs).

The controller is built on a nominal model 10 % off the plant's masses, so the tip leaves the line; the cost trades
the tracking error against the gains:

    J(Kp, Kv) = integral_0^T |e(t)|^2 dt / (1e-6 m^2 s) + (Kp / 400)^2 + (Kv / 40)^2

with e = x_r - x(q). Its gradient is exact for the sampled cost: dJ/dp = integral 2 e . de/dp dt + the penalty's,
de/dp = -J(q) dq/dp from Result.sensitivity (the same trapezoidal rule on the same samples). scipy's L-BFGS-B runs
twice from the same start, with this gradient and with its own two-point differences; the script prints the
iterations and simulations each needed and draws both descents on the cost's contours.

    python examples/tune_gains.py [out/tune_gains.png] [--t-end 4]
"""

from __future__ import annotations

import argparse
import pathlib
import time

import numpy as np
from scipy.optimize import minimize

import nrplanar

Q0 = np.array([1.4, -0.5, -0.6, -0.5, -0.4])
PLANT = nrplanar.Model.uniform(5, length=0.4, mass=2.0, friction=0.1, m_load=0.5)
NOMINAL = nrplanar.Model.uniform(5, length=0.4, mass=2.2, friction=0.1, m_load=0.5)
SCALE = np.array([400.0, 40.0])  # the optimiser sees p / SCALE


def run(gains, t_end, sensitivities=None):
    kp, kv = gains
    ctrl = nrplanar.PseudoinverseControl(NOMINAL, Kp=kp, Kv=kv, null_damping=2.0)
    x0 = nrplanar.kinmodel(PLANT, Q0, np.zeros(5))[0]
    line = nrplanar.LineTask(x0, [0.75, 0.55], T=2.0, t0=0.25)
    return nrplanar.simulate(PLANT, ctrl, line, t_end, Q0, np.zeros(5), rtol=1e-9, atol=1e-11, dt=0.01,
                             sensitivities=sensitivities, progress=False)


def cost(gains, t_end, gradient=False):
    """J and, with `gradient`, dJ/d(Kp, Kv) from the run's sensitivities."""
    r = run(gains, t_end, ["Kp", "Kv"] if gradient else None)
    w = np.full(len(r.t), r.t[1] - r.t[0])  # trapezoidal weights on the uniform samples
    w[[0, -1]] /= 2
    e2 = np.sum(r.error ** 2, axis=1)
    J = w @ e2 / 1e-6 + np.sum((np.asarray(gains) / SCALE) ** 2)
    if not gradient:
        return J
    _, Jq, _ = nrplanar.kinmodel(PLANT, r.q, r.qd)  # (T, 2, n)
    n = PLANT.n
    dJ = np.empty(2)
    for k, name in enumerate(("Kp", "Kv")):
        dq = r.sensitivity[name][:, :n, 0]                   # (T, n)
        de = -np.einsum("tij,tj->ti", Jq, dq)                # (T, 2)
        dJ[k] = w @ (2 * np.sum(r.error * de, axis=1)) / 1e-6 + 2 * gains[k] / SCALE[k] ** 2
    return J, dJ


def tune(t_end, exact):
    runs = {"n": 0}

    def f(z):
        runs["n"] += 1
        gains = z * SCALE
        if not exact:
            return cost(gains, t_end)
        J, dJ = cost(gains, t_end, gradient=True)
        return J, dJ * SCALE

    path = []
    start = time.perf_counter()
    res = minimize(f, np.array([0.25, 0.5]), jac=exact, method="L-BFGS-B", bounds=[(0.01, 10.0), (0.01, 10.0)],
                   callback=lambda z: path.append(z * SCALE), options={"ftol": 1e-12, "gtol": 1e-8})
    return res, runs["n"], time.perf_counter() - start, np.array([[100.0, 20.0]] + path)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("figure", nargs="?", default="out/tune_gains.png", help="figure path (PNG)")
    parser.add_argument("--t-end", type=float, default=4.0, help="length of each run [s]")
    args = parser.parse_args(argv)

    J0, g0 = cost(np.array([100.0, 20.0]), args.t_end, gradient=True)
    h = 0.1  # the runs' own errors (rtol 1e-9) swamp smaller steps
    fd = [(cost(np.array([100.0, 20.0]) + d, args.t_end) - cost(np.array([100.0, 20.0]) - d, args.t_end)) / (2 * h)
          for d in (np.array([h, 0.0]), np.array([0.0, h]))]
    print(f"J(100, 20) = {J0:.6g}; exact gradient {g0}, central differences {np.array(fd)}")
    results = {}
    for exact in (True, False):
        res, runs, wall, path = tune(args.t_end, exact)
        results[exact] = path
        label = "exact gradient (forward sensitivities)" if exact else "two-point differences"
        print(f"{label:40s}: Kp = {res.x[0] * SCALE[0]:.2f}, Kv = {res.x[1] * SCALE[1]:.2f}, J = {res.fun:.6g}, "
              f"{res.nit} iterations, {runs} simulations, {wall:.2f} s")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    kp = np.linspace(50, 1500, 25)
    kv = np.linspace(5, 150, 25)
    grid = np.array([[cost(np.array([a, b]), args.t_end) for a in kp] for b in kv])
    fig, ax = plt.subplots(figsize=(6, 4.5))
    cs = ax.contour(kp, kv, np.log10(grid), levels=20, cmap="viridis")
    fig.colorbar(cs, ax=ax, label="log10 J")
    for exact, style in ((True, "o-"), (False, "x--")):
        p = results[exact]
        ax.plot(p[:, 0], p[:, 1], style, label="exact gradient" if exact else "finite differences")
    ax.set_xlabel("Kp [1/s^2]")
    ax.set_ylabel("Kv [1/s]")
    ax.set_title("Tuning control (16) on example 1")
    ax.legend()
    path = pathlib.Path(args.figure)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
