"""Issue 12's cost of the world from Python: the 7-R scene of bench/sim_obstacles.cpp (examples/obstacles7r.py's arm,
line and circles, 10 s, 1001 samples) through nrplanar.simulate under each controller that keeps it clear, beside
the plain run of the same arm and task in empty space, in one process; with --sim-obstacles the C++ binary runs
too, so that both sides' ratios are printed together.

As in the C++ bench, every measurement sums the runs from 8 starts 1e-13 rad apart: Adams' step sequence on this
loop is chaotic in the last bits, so one start's time is a draw. Every run must reach t_end (a run that stops early
raises); the plant's joint stops lie 0.05 rad beyond SNS's limits (the C++ bench says why). CPU time, best of
--repeat.

    python bench/sim_obstacles.py [--repeat 3] [--sim-obstacles build/bench/bench/sim_obstacles]
"""

import argparse
import json
import subprocess
import time

import numpy as np

import nrplanar as nr

N, T_END, STARTS = 7, 10.0, 8
Q0 = np.array([1.3, -0.35, -0.35, -0.35, -0.35, -0.35, -0.35])
OBSTACLES = [nr.Circle([0.45, 0.99], 0.08), nr.Circle([0.05, 0.58], 0.07)]
ACTIVATION = 0.15  # [m]
GAINS = {"Kp": 400.0, "Kv": 40.0, "null_damping": 2.0}
Q_MIN = np.array([1.0, -1.2, -1.2, -1.2, -1.2, -1.2, -1.2])
Q_MAX = np.array([1.7, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2])


def scene():
    """The arm, its line and the controllers with the world each of their runs has (obstacles, limits)."""
    model = nr.Model.uniform(N, length=0.3, mass=1.0, friction=0.1)
    x0 = nr.kinmodel(model, Q0, np.zeros(N))[0]
    line = nr.LineTask(x0, x0 + np.array([-1.0, 0.0]), T=2.0, t0=0.25)
    clearance = nr.ObstacleClearance(model, obstacles=OBSTACLES, activation=ACTIVATION)
    stops = nr.Limits(q_min=Q_MIN - 0.05, q_max=Q_MAX + 0.05)
    cases = {
        "plain (16), no obstacles": (nr.PseudoinverseControl(model, **GAINS), {}),
        "(16) + clearance criterion": (
            nr.PseudoinverseControl(model, **GAINS, criterion=clearance, criterion_gain=400.0),
            {"obstacles": OBSTACLES}),
        "task priority + clearance task": (
            nr.TaskPriorityControl(model, **GAINS, obstacles=OBSTACLES, activation=ACTIVATION),
            {"obstacles": OBSTACLES}),
        "SNS + criterion, joint limits": (
            nr.SnsControl(model, **GAINS, criterion=clearance, criterion_gain=400.0, q_min=Q_MIN, q_max=Q_MAX,
                          qd_max=np.full(N, 3.0)),
            {"obstacles": OBSTACLES, "limits": stops}),
    }
    return model, line, cases


def measure(model, line, control, world, repeat):
    """Best CPU time [s] of the STARTS runs, their mean steps and the smallest clearance."""
    best, steps, clearance = np.inf, 0.0, np.inf
    for _ in range(repeat):
        start, steps = time.process_time(), 0.0
        for k in range(STARTS):
            q0 = Q0.copy()
            q0[0] += k * 1e-13
            r = nr.simulate(model, control, line, T_END, q0, dt=0.01, progress=False, **world)
            if abs(r.t[-1] - T_END) > 1e-9:
                raise RuntimeError(f"a run stopped at t = {r.t[-1]}")
            steps += r.stats["steps"]
            if r.clearance is not None:
                clearance = min(clearance, float(r.clearance.min()))
        best = min(best, time.process_time() - start)
    return best, steps / STARTS, clearance


def cpp(binary):
    """The C++ bench's CPU times [s] by benchmark name (median of 3 repetitions)."""
    out = subprocess.run([binary, "--benchmark_format=json", "--benchmark_repetitions=3",
                          "--benchmark_report_aggregates_only=true"], check=True, capture_output=True, text=True)
    rows = json.loads(out.stdout)["benchmarks"]
    return {b["run_name"]: b["cpu_time"] * {"ms": 1e-3, "us": 1e-6, "ns": 1e-9}[b["time_unit"]]
            for b in rows if b.get("aggregate_name") == "median"}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=3, help="best of this many measurements (default 3)")
    ap.add_argument("--sim-obstacles", help="the C++ bench binary, to run beside")
    args = ap.parse_args(argv)
    model, line, cases = scene()
    times = {name: measure(model, line, c, world, args.repeat) for name, (c, world) in cases.items()}
    plain = times["plain (16), no obstacles"][0]
    native = cpp(args.sim_obstacles) if args.sim_obstacles else None
    names = ["BM_plain_no_obstacles", "BM_clearance_criterion", "BM_task_priority", "BM_sns_joint_limits"]
    print(f"7-R scene, 10 s, sum of {STARTS} starts; CPU time against the plain run")
    print(f"{'controller':34s} {'Python':>10s} {'ratio':>7s} {'steps':>7s} {'min clearance':>14s}"
          + (f" {'C++':>10s} {'ratio':>7s}" if native else ""))
    for (name, (t, steps, d)), bench in zip(times.items(), names):
        clear = f"{d * 1e3:11.2f}mm" if np.isfinite(d) else f"{'-':>13s}"
        line_ = f"{name:34s} {t * 1e3:8.1f}ms {t / plain:6.2f}x {steps:7.0f} {clear}"
        if native:
            line_ += f" {native[bench] * 1e3:8.1f}ms {native[bench] / native[names[0]]:6.2f}x"
        print(line_)


if __name__ == "__main__":
    main()
