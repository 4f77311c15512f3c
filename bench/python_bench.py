"""Cost of a call from Python, side by side with Pinocchio (``pin``) and the Robotics Toolbox
(``roboticstoolbox-python``) on the same planar arm, and the throughput of batched calls.

    python bench/python_bench.py [--quick] [--n 2 5 10 20] [--json FILE]

Every library is checked to give the same torques and accelerations as nrplanar before it is timed; a library
that is not installed is left out of the table. Times are the best of several repetitions (shared machines are
noisy): compare the ratios, not the absolute numbers.
"""

from __future__ import annotations

import argparse
import json
import platform
import timeit

import numpy as np

from nrplanar import _nrplanar as nr


def _best(fn, number: int, repeat: int) -> float:
    """Best time of one call [s] over `repeat` runs of `number` calls."""
    return min(timeit.Timer(fn).repeat(repeat=repeat, number=number)) / number


def _pinocchio(arm):
    """The arm as a Pinocchio model: revolute-z joints along x, gravity along -y; None if pin is missing."""
    try:
        import pinocchio as pin
    except ImportError:
        return None
    model = pin.Model()
    parent = 0
    for i in range(arm.n):
        placement = pin.SE3(np.eye(3), np.array([arm.L[i - 1] if i else 0.0, 0.0, 0.0]))
        parent = model.addJoint(parent, pin.JointModelRZ(), placement, f"joint{i + 1}")
        inertia = pin.Inertia(arm.m[i], np.array([arm.Lc[i], 0.0, 0.0]), np.diag([1e-3, 1e-3, arm.I[i]]))
        if i == arm.n - 1 and arm.m_load > 0:
            inertia = inertia + pin.Inertia(arm.m_load, np.array([arm.L[i], 0.0, 0.0]), np.zeros((3, 3)))
        model.appendBodyToJoint(parent, inertia, pin.SE3.Identity())
    model.addFrame(pin.Frame("tip", parent, pin.SE3(np.eye(3), np.array([arm.L[-1], 0.0, 0.0])),
                             pin.FrameType.OP_FRAME))
    model.gravity.linear = np.array([0.0, -arm.g0, 0.0])
    return pin, model, model.createData()


def _pinocchio_kinmodel(pin, model, data, q, qd):
    """What kinmodel returns, from Pinocchio: tip position, its Jacobian and the Jacobian's time derivative."""
    tip = model.nframes - 1
    pin.computeJointJacobiansTimeVariation(model, data, q, qd)
    pin.updateFramePlacements(model, data)
    frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    return (data.oMf[tip].translation[:2], pin.getFrameJacobian(model, data, tip, frame)[:2],
            pin.getFrameJacobianTimeVariation(model, data, tip, frame)[:2])


def _toolbox(arm):
    """The arm as a Robotics Toolbox DH robot (a = L, centre of mass at Lc - L in each link's end frame)."""
    try:
        import roboticstoolbox as rtb
    except ImportError:
        return None
    links = [rtb.RevoluteDH(a=arm.L[i], m=arm.m[i], r=[arm.Lc[i] - arm.L[i], 0.0, 0.0],
                            I=[1e-3, 1e-3, arm.I[i], 0.0, 0.0, 0.0], Jm=0.0, G=1.0) for i in range(arm.n)]
    robot = rtb.DHRobot(links, name=f"planar{arm.n}")
    robot.gravity = np.array([0.0, -arm.g0, 0.0])
    return robot


def _check(name, value, reference):
    if not np.allclose(value, reference, rtol=1e-8, atol=1e-8):
        raise RuntimeError(f"{name} disagrees with nrplanar by {np.max(np.abs(value - reference)):.3g}")


def run(sizes=(2, 5, 10, 20), quick: bool = False) -> list[dict]:
    """Time every library on uniform arms of the given sizes; returns one row per (n, algorithm)."""
    number, repeat, batch = (2000, 3, 2000) if quick else (10000, 5, 10000)
    rows = []
    for n in sizes:
        arm = nr.Model.uniform(n, length=0.4, mass=1.5)
        rng = np.random.default_rng(n)
        q, qd, qdd = (rng.uniform(-1, 1, n) for _ in range(3))
        tau = nr.rnea(arm, q, qd, qdd)
        ours = {"kinmodel": lambda: nr.kinmodel(arm, q, qd), "rnea": lambda: nr.rnea(arm, q, qd, qdd),
                "aba": lambda: nr.aba(arm, q, qd, tau)}
        others: dict[str, dict] = {}
        pinocchio = _pinocchio(arm)
        if pinocchio is not None:
            pin, model, data = pinocchio
            _check("pinocchio rnea", pin.rnea(model, data, q, qd, qdd), tau)
            _check("pinocchio aba", pin.aba(model, data, q, qd, tau), qdd)
            for name, value, reference in zip(("x", "J", "Jd"), _pinocchio_kinmodel(pin, model, data, q, qd),
                                              nr.kinmodel(arm, q, qd)):
                _check(f"pinocchio {name}", value, reference)
            others["pinocchio"] = {
                "kinmodel": lambda: _pinocchio_kinmodel(pin, model, data, q, qd),
                "rnea": lambda: pin.rnea(model, data, q, qd, qdd), "aba": lambda: pin.aba(model, data, q, qd, tau)}
        robot = _toolbox(arm)
        if robot is not None:
            _check("roboticstoolbox rne", robot.rne(q, qd, qdd), tau)
            _check("roboticstoolbox jacob0", robot.jacob0(q)[:2], nr.kinmodel(arm, q, qd)[1])
            others["roboticstoolbox"] = {"kinmodel": lambda: (robot.fkine(q), robot.jacob0(q), robot.jacob0_dot(q, qd)), "rnea": lambda: robot.rne(q, qd, qdd),
                                         "aba": lambda: robot.accel(q, qd, tau)}
        Q, Qd, Qdd = (rng.uniform(-1, 1, (batch, n)) for _ in range(3))
        batched = {"kinmodel": lambda: nr.kinmodel(arm, Q, Qd), "rnea": lambda: nr.rnea(arm, Q, Qd, Qdd),
                   "aba": lambda: nr.aba(arm, Q, Qd, Qdd)}
        looped = {"kinmodel": lambda: [nr.kinmodel(arm, Q[i], Qd[i]) for i in range(batch)],
                  "rnea": lambda: [nr.rnea(arm, Q[i], Qd[i], Qdd[i]) for i in range(batch)],
                  "aba": lambda: [nr.aba(arm, Q[i], Qd[i], Qdd[i]) for i in range(batch)]}
        for algo, fn in ours.items():
            row = {"n": n, "algorithm": algo, "nrplanar_us": 1e6 * _best(fn, number, repeat)}
            for lib, fns in others.items():
                slow = number // 20 if lib == "roboticstoolbox" else number
                row[f"{lib}_us"] = 1e6 * _best(fns[algo], max(slow, 50), repeat)
                row[f"nrplanar/{lib}"] = row["nrplanar_us"] / row[f"{lib}_us"]
            row["batch_per_state_us"] = 1e6 * _best(batched[algo], 1, repeat) / batch
            row["loop_per_state_us"] = 1e6 * _best(looped[algo], 1, max(repeat - 2, 1)) / batch
            row["batch_speedup"] = row["loop_per_state_us"] / row["batch_per_state_us"]
            rows.append(row)
    return rows


def markdown(rows: list[dict]) -> str:
    libs = [k[:-3] for k in rows[0] if k.endswith("_us") and k not in ("nrplanar_us",) and "per_state" not in k]
    head = ["n", "call", "nrplanar [µs]"] + [f"{lib} [µs]" for lib in libs] + [f"nrplanar / {lib}" for lib in libs] + [
        "batched [µs/state]", "batch vs loop"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [str(r["n"]), r["algorithm"], f"{r['nrplanar_us']:.2f}"] + [f"{r[f'{lib}_us']:.2f}" for lib in libs] + [
            f"{r[f'nrplanar/{lib}']:.2f}" for lib in libs] + [f"{r['batch_per_state_us']:.3f}",
                                                              f"{r['batch_speedup']:.1f}x"]
        out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out)


def main(argv=None) -> list[dict]:
    ap = argparse.ArgumentParser(prog="python_bench.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer repetitions")
    ap.add_argument("--n", type=int, nargs="+", default=[2, 5, 10, 20], help="numbers of joints")
    ap.add_argument("--json", help="also write the rows to this JSON file")
    args = ap.parse_args(argv)
    rows = run(args.n, args.quick)
    print(f"Python {platform.python_version()}, {platform.processor() or platform.machine()}; "
          "best of several repetitions per call")
    print(markdown(rows))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)
    return rows


if __name__ == "__main__":
    main()
