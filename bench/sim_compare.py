"""Simulation speed of the paper's example 1 (line5r: 5-R arm, straight line, control (16)) for 10 s, side by side:

  nrplanar from Python, built-in controller (CVODE Adams, the loop in C++ without the GIL)
  nrplanar from Python, the same control law as a Python callable
  scipy.integrate.solve_ivp (LSODA and RK45, same rtol/atol) on a numpy implementation of the model and law

The numpy route is written here from the paper's equations (centre-of-mass Jacobians, eqs. 8-15) and is checked to
give the same trajectory before anything is timed. Best of several runs; compare the ratios.

    python bench/sim_compare.py [--t-end 10] [--repeat 3]
"""

import argparse
import time

import numpy as np

import nrplanar as nr

RTOL, ATOL = 1e-8, 1e-10
KP, KV, NULL_DAMPING = 400.0, 40.0, 2.0


def arm():
    return nr.Model.uniform(5, length=0.4, mass=2.0, friction=0.1, m_load=0.5)


class NumpyArm:
    """tau = H qdd + h + B qd + g for uniform rods, from the centre-of-mass Jacobians (paper eqs. 8-15), in numpy."""

    def __init__(self, model):
        self.L, self.Lc, self.m, self.I = model.L, model.Lc, model.m, model.I
        self.B, self.ml, self.g0, self.n = model.B, model.m_load, model.g0, model.n
        self.lower = np.tril(np.ones((self.n, self.n)))  # phi = lower @ q

    def terms(self, q, qd):
        phi, phid = self.lower @ q, self.lower @ qd
        c, s = np.cos(phi), np.sin(phi)
        P = np.vstack([np.zeros(2), np.cumsum(np.column_stack([self.L * c, self.L * s]), axis=0)])  # joints, tip
        H = np.zeros((self.n, self.n))
        h = np.zeros(self.n)
        g = np.zeros(self.n)
        bodies = [(i, P[i] + self.Lc[i] * np.array([c[i], s[i]]), self.m[i], self.I[i]) for i in range(self.n)]
        bodies.append((self.n - 1, P[self.n], self.ml, 0.0))
        for i, C, m, inertia in bodies:
            d = C - P[: i + 1]                       # joint j -> body, j <= i
            JL = np.zeros((2, self.n))
            JL[0, : i + 1], JL[1, : i + 1] = -d[:, 1], d[:, 0]
            # the body's acceleration at qdd = 0: -sum_k phid_k^2 (r_k) over the segments from joint k
            seg = np.diff(np.vstack([P[: i + 1], C]), axis=0)
            a = -(phid[: i + 1] ** 2) @ seg
            H += m * JL.T @ JL
            H[: i + 1, : i + 1] += inertia
            h += m * JL.T @ a
            g += m * self.g0 * JL[1]
        P_tip = P[self.n]
        d = P_tip - P[: self.n]
        J = np.vstack([-d[:, 1], d[:, 0]])
        Jdqd = -(phid ** 2) @ np.diff(P, axis=0)
        return P_tip, J, Jdqd, H, h, g


def line_reference(t, x0, x1, T, t0):
    tau = np.clip((t - t0) / T, 0.0, 1.0)
    s = tau ** 3 * (10 - 15 * tau + 6 * tau ** 2)
    moving = t0 < t < t0 + T
    sd = 30 * tau ** 2 * (1 - tau) ** 2 / T if moving else 0.0
    sdd = 60 * tau * (1 - tau) * (1 - 2 * tau) / T ** 2 if moving else 0.0
    return x0 + s * (x1 - x0), sd * (x1 - x0), sdd * (x1 - x0)


def control_16(t, q, qd, terms, ref):
    """The paper's eq. (16) with self-motion damping: qdd = J+ a + (I - J+ J)(-d qd), tau = H qdd + h + B qd + g."""
    x, J, Jdqd, H, h, g, B = terms
    xr, xdr, xddr = ref(t)
    a = xddr + KV * (xdr - J @ qd) + KP * (xr - x) - Jdqd
    Jp = J.T @ np.linalg.inv(J @ J.T)
    qdd = Jp @ a - NULL_DAMPING * (qd - Jp @ (J @ qd))
    return H @ qdd + h + B @ qd + g


def best(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - start)
    return min(times), out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--t-end", type=float, default=10.0)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    from scipy.integrate import solve_ivp

    model = arm()
    q0 = np.array([1.4, -0.5, -0.6, -0.5, -0.4])
    x0 = nr.kinmodel(model, q0, np.zeros(5))[0]
    x1 = np.array([0.75, 0.55])
    T, t0, dt = 2.0, 0.25, 0.005
    t_out = np.arange(0.0, args.t_end + 1e-12, dt)
    ref = lambda t: line_reference(t, x0, x1, T, t0)  # noqa: E731

    builtin = lambda: nr.simulate(model, nr.PseudoinverseControl(model, Kp=KP, Kv=KV, null_damping=NULL_DAMPING),  # noqa: E731
                                  nr.LineTask(x0, x1, T=T, t0=t0), args.t_end, q0, np.zeros(5), rtol=RTOL, atol=ATOL,
                                  dt=dt)

    def python_controller(t, q, qd):
        x, J, Jd, H, h, g = nr.dynmodel(model, q, qd)
        return control_16(t, q, qd, (x, J, Jd @ qd, H, h, g, model.B), ref)

    in_python = lambda: nr.simulate(model, python_controller, None, args.t_end, q0, np.zeros(5), rtol=RTOL,  # noqa: E731
                                    atol=ATOL, dt=dt)
    numpy_arm = NumpyArm(model)
    evals = {"n": 0}

    def rhs(t, y):
        evals["n"] += 1
        q, qd = y[:5], y[5:]
        x, J, Jdqd, H, h, g = numpy_arm.terms(q, qd)
        tau = control_16(t, q, qd, (x, J, Jdqd, H, h, g, model.B), ref)
        return np.concatenate([qd, np.linalg.solve(H, tau - h - model.B @ qd - g)])

    def scipy_run(method):
        evals["n"] = 0
        sol = solve_ivp(rhs, (0.0, args.t_end), np.concatenate([q0, np.zeros(5)]), method=method, t_eval=t_out,
                        rtol=RTOL, atol=ATOL)
        return sol, evals["n"]

    rows = []
    wall, r = best(builtin, args.repeat)
    rows.append(("nrplanar, built-in controller (C++ loop)", wall, r.stats["steps"], r.stats["rhs_evals"], r.q))
    wall, rp = best(in_python, args.repeat)
    rows.append(("nrplanar, Python controller", wall, rp.stats["steps"], rp.stats["rhs_evals"], rp.q))
    for method in ("LSODA", "RK45"):
        wall, (sol, n_rhs) = best(lambda: scipy_run(method), max(1, args.repeat - 2))
        rows.append((f"scipy solve_ivp {method} + numpy model", wall, len(sol.t), n_rhs, sol.y[:5].T))

    reference = rows[0][4]
    print(f"line5r, {args.t_end:g} s simulated, rtol {RTOL:g}, atol {ATOL:g}, {len(t_out)} output samples\n")
    print("| route | wall [ms] | steps / samples | rhs evals | rhs evals per s | slower than built-in | max |q - q_builtin| |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name, wall, steps, n_rhs, q in rows:
        dev = np.max(np.abs(q - reference))
        if dev > 1e-5:
            raise RuntimeError(f"{name} disagrees with nrplanar by {dev:.3g} rad: the routes do not simulate the same")
        print(f"| {name} | {wall * 1e3:.2f} | {steps} | {n_rhs} | {n_rhs / wall:.3g} | {wall / rows[0][1]:.1f}x | "
              f"{dev:.2g} |")


if __name__ == "__main__":
    main()
