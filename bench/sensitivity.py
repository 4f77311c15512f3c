"""Cost of forward sensitivities against the finite differences they replace, on the paper's example 1 (5-R arm,
control (16) on a line, 10 s), side by side in one run:

  a plain run (Adams with fixed-point iteration, the default, and BDF with Newton)
  the same run with forward sensitivities for p = 1, 5, 20 parameters (the state and its sensitivities one
    augmented CVODES state; AutoDiff, 8 directions a pass), also without the torques' records
    (record_torques=False, against the plain run without them)
  the adjoint gradient of a cost (tracking 1e6, effort 1e-4) for the same sets and for all 27 arm parameters:
    one forward run with checkpoints and one backward BDF integration of the adjoint system
  p + 1 plain runs (one-sided finite differences of whole runs; their derivative checked by a central one)
  a stiff variant (Kp = 1e6, BDF): CVODE's difference-quotient Jacobian against the exact one (AutoDiff)

Targets (issue 14): forward sensitivities <= 1 + 0.5 p plain runs, the adjoint gradient <= 5 plain runs whatever
p. Best CPU time of --repeat runs; compare the ratios.

    python bench/sensitivity.py [--t-end 10] [--repeat 3]
"""

import argparse

import numpy as np
from sim_compare import best  # the best-of-n timer of the simulation bench (bench/ is on the path of a script in it)

import nrplanar as nr
from nrplanar import _nrplanar

RTOL, ATOL = 1e-8, 1e-10
Q0 = np.array([1.4, -0.5, -0.6, -0.5, -0.4])
SETS = {
    1: ["Kp"],
    5: ["m"],
    20: ["Kp", "Kv", "null_damping", "x0", "x1", "T", "t0", "m", "I", "g0"],
}


ARM = ["L", "Lc", "m", "I", "B", "m_load", "g0"]  # all 27 of the arm's parameters


def example1(Kp=400.0, Kv=40.0):
    plant = nr.Model.uniform(5, length=0.4, mass=2.0, friction=0.1, m_load=0.5)
    nominal = nr.Model.uniform(5, length=0.4, mass=2.2, friction=0.1, m_load=0.5)
    x0 = nr.kinmodel(plant, Q0, np.zeros(5))[0]
    ctrl = nr.PseudoinverseControl(nominal, Kp=Kp, Kv=Kv, null_damping=2.0)
    return plant, ctrl, nr.LineTask(x0, [0.75, 0.55], T=2.0, t0=0.25)


def run(t_end, Kp=400.0, Kv=40.0, sensitivities=None, **kw):
    plant, ctrl, line = example1(Kp, Kv)
    opts = dict(rtol=RTOL, atol=ATOL, dt=0.01)
    opts.update(kw)
    return nr.simulate(plant, ctrl, line, t_end, Q0, np.zeros(5), sensitivities=sensitivities, progress=False, **opts)


def adjoint(t_end, wrt, method):
    """The adjoint gradient of tracking 1e6 + effort 1e-4 on example 1 (the native call nrplanar.gradient makes)."""
    plant, ctrl, line = example1()
    opts = nr.SolverOptions(t_end=t_end, rtol=RTOL, atol=ATOL, dt=0.01, method=method)
    out = _nrplanar.adjoint_gradient(plant, ctrl, line, Q0, np.zeros(5), opts, wrt,
                                     _nrplanar.Cost(tracking=1e6, effort=1e-4))
    assert out["result"].t[-1] == t_end and all(np.isfinite(g).all() for g in out["gradient"].values())
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--t-end", type=float, default=10.0)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    T = args.t_end

    for method in ("adams", "bdf"):
        _, plain_cpu, plain = best(lambda: run(T, method=method), args.repeat)
        if method == "adams":  # the alternative computes the same thing: dy/dKp by differences of runs
            h = 1.0  # large: dy/dKp is small (1e-5), a small step differences the runs' own errors
            up, down = run(T, Kp=400.0 + h), run(T, Kp=400.0 - h)
            fd = (np.hstack([up.q, up.qd]) - np.hstack([down.q, down.qd])) / (2 * h)
            sens = run(T, sensitivities=["Kp"]).sensitivity["Kp"][:, :, 0]
            agree = np.abs(fd - sens).max() / np.abs(sens).max()
            print(f"central difference (h = {h:g}) vs forward sensitivity for Kp: relative difference {agree:.2e}")
        print(f"\nexample 1, {T:g} s, {method}, rtol {RTOL:g}: plain run {plain_cpu * 1e3:.1f} ms CPU, "
              f"{plain.stats['steps']} steps, {plain.stats['rhs_evals']} rhs")
        # without the torques' records (record_torques=False): the samples' AutoDiff pass runs the task alone
        _, states_cpu, _ = best(lambda: run(T, method=method, record_torques=False), args.repeat)
        print(f"{'p':>3} {'forward [ms]':>13} {'/ plain':>8} {'target':>7} {'p+1 FD runs':>12} {'/ plain':>8} "
              f"{'steps':>6} {'sens rhs':>9} {'no tau: / plain':>16}")
        for p, names in SETS.items():
            _, cpu, r = best(lambda: run(T, sensitivities=names, method=method), args.repeat)
            got = sum(s.shape[2] for s in r.sensitivity.values())
            assert got == p, (p, got)
            _, cpu_states, _ = best(lambda: run(T, sensitivities=names, method=method, record_torques=False),
                                    args.repeat)
            fd_cpu = (p + 1) * plain_cpu
            print(f"{p:>3} {cpu * 1e3:>13.1f} {cpu / plain_cpu:>8.2f} {1 + 0.5 * p:>7.1f} {fd_cpu * 1e3:>12.1f} "
                  f"{fd_cpu / plain_cpu:>8.2f} {r.stats['steps']:>6} {r.stats['sensitivity_rhs_evals']:>9} "
                  f"{cpu_states / states_cpu:>16.2f}")
        print(f"{'p':>3} {'adjoint [ms]':>13} {'/ plain':>8} {'target':>7} {'fwd steps':>10} {'bwd steps':>10} "
              f"{'bwd rhs':>8}")
        for p, names in [*SETS.items(), (27, ARM)]:
            _, cpu, out = best(lambda: adjoint(T, names, method), args.repeat)
            assert sum(len(g) for g in out["gradient"].values()) == p
            b = out["backward"]
            print(f"{p:>3} {cpu * 1e3:>13.1f} {cpu / plain_cpu:>8.2f} {5.0:>7.1f} "
                  f"{out['result'].stats['steps']:>10} {b['steps']:>10} {b['rhs_evals']:>8}")

    print("\nstiff example 1 (Kp = 1e6, Kv = 2e3, BDF, Newton):")
    for exact in (False, True):
        _, cpu, r = best(lambda: run(T, Kp=1e6, Kv=2e3, method="bdf", exact_jacobian=exact), args.repeat)
        s = r.stats
        print(f"  {'exact Jacobian      ' if exact else 'difference quotients'} {cpu * 1e3:8.1f} ms CPU  "
              f"{s['steps']} steps, {s['rhs_evals']} rhs, {s['jacobian_evals']} Jacobians, "
              f"{s['error_test_failures']} error test failures, {s['nonlinear_conv_failures']} conv. failures")


if __name__ == "__main__":
    main()
