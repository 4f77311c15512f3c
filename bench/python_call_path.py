#!/usr/bin/env python3
"""Where the time of one Python call of nrplanar.rnea and nrplanar.aba goes, beside pin.rnea and pin.aba (when the
pip package pin is installed), by timing variants of the same call:

    PYTHONPATH=build/dev/python python bench/python_call_path.py [--n 2 5 10 20] [--md FILE]

- call:        rnea(arm, q, qd, qdd) with float64 arrays, the normal call;
- lists:       the same with Python lists, which numpy must convert (the arrays' path skips that);
- batch of 1:  arrays of shape (1, n): the batch path, which releases the GIL and builds a Data per call;
- per state:   a batch of 2000 states divided by 2000: the C++ work per state, without the call's overhead;
- floor:       arm.n, a pybind11 call that does nothing (dispatch, argument and result conversion);
- new array:   numpy.empty(n), what making the result costs at least.
Times are the best of several repetitions in ns (shared machines are noisy: compare within a row).
"""
import argparse
import platform
import timeit

import numpy as np

import nrplanar


REPEAT = 25


def best(fn, number):
    return min(timeit.Timer(fn).repeat(repeat=REPEAT, number=number)) / number * 1e9


def pinocchio_arm(arm):
    """The arm in Pinocchio (revolute z joints along x, gravity -y), or None without pin."""
    try:
        from python_bench import _pinocchio  # bench/python_bench.py, beside this file
    except ImportError:
        return None
    return _pinocchio(arm)


def rows(sizes, number):
    out = []
    for n in sizes:
        arm = nrplanar.Model.uniform(n, length=0.4, mass=1.5)
        rng = np.random.default_rng(n)
        q, qd, qdd = (rng.uniform(-1, 1, n) for _ in range(3))
        tau = nrplanar.rnea(arm, q, qd, qdd)
        ql, qdl, qddl, taul = (v.tolist() for v in (q, qd, qdd, tau))
        Q, Qd, Qdd, T = (rng.uniform(-1, 1, (2000, n)) for _ in range(4))
        pin = pinocchio_arm(arm)
        for algo, fn, second in (("rnea", nrplanar.rnea, qdd), ("aba", nrplanar.aba, tau)):
            secondl = qddl if algo == "rnea" else taul
            third = Qdd if algo == "rnea" else T
            r = {"n": n, "algorithm": algo,
                 "call": best(lambda: fn(arm, q, qd, second), number),
                 "lists": best(lambda: fn(arm, ql, qdl, secondl), number),
                 "batch of 1": best(lambda: fn(arm, q[None], qd[None], second[None]), number),
                 "per state": best(lambda: fn(arm, Q, Qd, third), 5) / len(Q),
                 "floor": best(lambda: arm.n, number),
                 "new array": best(lambda: np.empty(n), number)}
            if pin is not None:
                pinm, model, data = pin
                pfn = pinm.rnea if algo == "rnea" else pinm.aba
                if not np.allclose(pfn(model, data, q, qd, second), fn(arm, q, qd, second), rtol=1e-8, atol=1e-8):
                    raise SystemExit(f"pinocchio {algo} disagrees with nrplanar")
                r["pinocchio"] = best(lambda: pfn(model, data, q, qd, second), number)
                r["ratio"] = r["call"] / r["pinocchio"]
            out.append(r)
    return out


def markdown(table):
    keys = [k for k in table[0] if k not in ("n", "algorithm")]
    lines = ["| n | call | " + " | ".join(f"{k} [ns]" if k != "ratio" else "nrplanar / pinocchio" for k in keys) + " |",
             "|---:|---|" + "---:|" * len(keys)]
    for r in table:
        cells = [f"{r[k]:.2f}" if k == "ratio" else f"{r[k]:.0f}" for k in keys]
        lines.append(f"| {r['n']} | {r['algorithm']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, nargs="+", default=[2, 5, 10, 20])
    ap.add_argument("--number", type=int, default=4000, help="calls per repetition")
    ap.add_argument("--repeat", type=int, default=25, help="repetitions (the best is kept)")
    ap.add_argument("--md", help="also write the table to this file")
    args = ap.parse_args()
    global REPEAT
    REPEAT = args.repeat
    md = (f"Python {platform.python_version()}, numpy {np.__version__}, nrplanar from {nrplanar.__file__}\n\n"
          + markdown(rows(args.n, args.number)))
    print(md)
    if args.md:
        with open(args.md, "w") as f:
            f.write(md + "\n")


if __name__ == "__main__":
    main()
