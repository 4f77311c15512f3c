"""Simulation speed of the paper's example 1 (line5r: 5-R arm, straight line, control (16)) for 10 s, side by side:

  nrplanar from C++ (bench/sim_loop: sim::simulate, Google Benchmark), when --sim-loop names its binary, also
    recording the state alone (Options::record_torques = false)
  nrplanar from Python, built-in controller (CVODE Adams, the loop in C++ without the GIL)
  nrplanar from Python, the same control law as a Python callable
  scipy.integrate.solve_ivp (LSODA and RK45, same rtol/atol) on a numpy implementation of the model and law

The numpy route is written here from the paper's equations (centre-of-mass Jacobians, eqs. 8-15) and is checked to
give the same trajectory before anything is timed (and solve_ivp must report success). Best of several runs, wall
and CPU time (the machine may be shared: CPU time is the steadier one); compare the ratios.

    python bench/sim_compare.py [--t-end 10] [--repeat 3] [--sim-loop build/dev/bench/sim_loop] [--out FILE.md]
"""

import argparse
import json
import subprocess
import tempfile
import time
from pathlib import Path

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
    """(best wall time [s], best CPU time [s], the last result) of `repeat` calls."""
    walls, cpus, out = [], [], None
    for _ in range(repeat):
        start, start_cpu = time.perf_counter(), time.process_time()
        out = fn()
        walls.append(time.perf_counter() - start)
        cpus.append(time.process_time() - start_cpu)
    return min(walls), min(cpus), out


def cxx_route(binary, t_end):
    """bench/sim_loop: its trajectory (t, q, qd rows) and counters, then its Google Benchmark times of the 10 s run."""
    if t_end != 10.0:
        raise SystemExit("--sim-loop times the 10 s run only: leave --t-end at 10")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "trajectory.txt"
        subprocess.run([binary, f"--trajectory={path}"], check=True)
        header = path.read_text().splitlines()[0].split()
        data = np.loadtxt(path)
    counters = dict(zip(header[1::2], map(int, header[2::2])))
    out = subprocess.run([binary, "--benchmark_filter=BM_line5r_10s$|BM_line5r_10s_states|BM_line5r_10s_two_samples|BM_line5r_rhs",
                          "--benchmark_format=json", "--benchmark_min_time=0.5"], check=True, capture_output=True,
                         text=True).stdout
    times = {b["name"]: b for b in json.loads(out)["benchmarks"]}
    scale = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9}
    get = lambda name, key: times[name][key] * scale[times[name]["time_unit"]]  # noqa: E731
    run = "BM_line5r_10s"
    return dict(wall=get(run, "real_time"), cpu=get(run, "cpu_time"), q=data[:, 1:6], counters=counters,
                two_samples_cpu=get("BM_line5r_10s_two_samples", "cpu_time"), rhs_cpu=get("BM_line5r_rhs", "cpu_time"),
                states_wall=get("BM_line5r_10s_states", "real_time"), states_cpu=get("BM_line5r_10s_states", "cpu_time"))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--t-end", type=float, default=10.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--sim-loop", help="the bench/sim_loop binary: adds the C++ route")
    ap.add_argument("--out", help="also write the table (markdown) to this file")
    args = ap.parse_args(argv)
    from scipy.integrate import solve_ivp

    model = arm()
    q0 = np.array([1.4, -0.5, -0.6, -0.5, -0.4])
    x0 = nr.kinmodel(model, q0, np.zeros(5))[0]
    x1 = np.array([0.75, 0.55])
    T, t0, dt = 2.0, 0.25, 0.01  # 1001 samples over 10 s, as bench/sim_loop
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
        if sol.status != 0 or not sol.success:
            raise RuntimeError(f"solve_ivp {method} failed (status {sol.status}): {sol.message}")
        return sol, evals["n"]

    rows = []  # name, wall [s], cpu [s], steps (or solve_ivp's samples), rhs evals, q at the samples, bound on dev
    wall, cpu, r = best(builtin, args.repeat)
    # Routes on the same solver agree to its accuracy, not bit for bit: a rounding apart in the inputs (the line's
    # start from kinmodel here, fast_kinematics in C++) and CVODE picks other steps. Bound: 10 rtol.
    rows.append(("nrplanar from Python, built-in controller", wall, cpu, r.stats["steps"], r.stats["rhs_evals"], r.q,
                 10 * RTOL))
    notes = []
    if args.sim_loop:
        c = cxx_route(args.sim_loop, args.t_end)
        rows.insert(0, ("nrplanar from C++, sim::simulate (bench/sim_loop)", c["wall"], c["cpu"], c["counters"]["steps"],
                        c["counters"]["rhs_evals"], c["q"], 0.0))
        rows.insert(1, ("nrplanar from C++, the state alone (record_torques = false)", c["states_wall"], c["states_cpu"],
                        c["counters"]["steps"], c["counters"]["rhs_evals"], c["q"], 0.0))
        n_rhs = c["counters"]["rhs_evals"]
        work = n_rhs * c["rhs_cpu"]
        notes += [f"C++ run, CPU time {c['cpu'] * 1e3:.3f} ms: model work (task, controller (16), aba) "
                  f"{n_rhs} x {c['rhs_cpu'] * 1e9:.0f} ns = {work * 1e3:.3f} ms; "
                  f"{len(t_out) - 2} more output samples {(c['cpu'] - c['two_samples_cpu']) * 1e3:.3f} ms; "
                  f"CVODE and the driver {(c['two_samples_cpu'] - work) * 1e3:.3f} ms."]
    wall, cpu, rp = best(in_python, args.repeat)
    rows.append(("nrplanar from Python, Python controller", wall, cpu, rp.stats["steps"], rp.stats["rhs_evals"], rp.q,
                 10 * RTOL))
    for method in ("LSODA", "RK45"):
        wall, cpu, (sol, n_rhs) = best(lambda: scipy_run(method), max(1, args.repeat - 2))
        rows.append((f"scipy solve_ivp {method} + numpy model", wall, cpu, len(sol.t), n_rhs, sol.y[:5].T, 1e-5))

    reference, base = rows[0][5], rows[0]
    lines = [f"line5r, {args.t_end:g} s simulated, rtol {RTOL:g}, atol {ATOL:g}, {len(t_out)} output samples", "",
             f"| route | wall [ms] | CPU [ms] | steps / samples | rhs evals | CPU per rhs [us] | CPU vs {base[0]} | "
             "max abs(q - q_first) |", "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for name, wall, cpu, steps, n_rhs, q, bound in rows:
        dev = np.max(np.abs(q - reference))
        if dev > max(bound, 1e-12):
            raise RuntimeError(f"{name} disagrees with the first route by {dev:.3g} rad: they do not simulate the same")
        lines.append(f"| {name} | {wall * 1e3:.3f} | {cpu * 1e3:.3f} | {steps} | {n_rhs} | {cpu / n_rhs * 1e6:.2f} | "
                     f"{cpu / base[2]:.1f}x | {dev:.2g} |")
    text = "\n".join(lines + [""] + notes) + "\n"
    print(text)
    if args.out:
        Path(args.out).write_text(text)


if __name__ == "__main__":
    main()
