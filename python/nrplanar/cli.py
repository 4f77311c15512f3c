"""The nrplanar command line: simulate run files, print the embedded examples and the catalog, open the window."""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

EPILOG = """examples:
  nrplanar run --example line5r            the paper's Fig. 2: 5-R arm, straight line, control (16)
  nrplanar run --example path4r --out res  the paper's Fig. 3: 4-R arm, splined path, constant path velocity
  nrplanar run --example obstacles7r       a 7-R arm past two circles within joint limits (SNS, clearance)
  nrplanar run --example wipe4r            a 4-R arm wiping a wall at 10 N (hybrid force control, contact)
  nrplanar example line5r > my.toml        start a run file of your own from an embedded one
  nrplanar run my.toml --html              simulate it; results, figure, animation and viewer go to [output] dir
  nrplanar tune --example line5r --cost tracking=1e6 --cost effort=1e-6
                                           tune Kp, Kv of line5r by the run's exact gradient
  nrplanar identify out/run.npz --noise 0.5 the base parameters from a saved run's motion and torques
  nrplanar catalog                         every controller, task and criterion with its parameters
  nrplanar gui                             the simulation window
"""


def _run(args) -> int:
    from . import runfile, study
    from .schema import RunFileError

    if (args.file is None) == (args.example is None):
        raise RunFileError("run: give a run file or --example NAME (one of the two)")
    run = runfile.example(args.example) if args.example else runfile.load(args.file)
    if args.animation is not None:
        run.output["animation"] = args.animation
    if args.no_figure:
        run.output["figure"] = False
    if args.html:
        run.output["html"] = True
    wall = time.perf_counter()
    try:
        result = study.simulate_run(run)
    except BaseException as exc:  # a failure, Ctrl-C: what was computed is kept, beside the outputs
        partial = getattr(exc, "partial_result", None)
        if partial is not None and hasattr(partial, "save") and len(partial.t):
            partial.meta["error"] = f"{type(exc).__name__}: {exc}"
            for path in runfile.write_outputs(run, partial, args.out, partial=True):
                print(f"wrote {path} (the partial result)", file=sys.stderr)
        raise
    wall = time.perf_counter() - wall
    written = runfile.write_outputs(run, result, args.out)
    s = result.stats
    error = np.linalg.norm(result.error, axis=1)
    accuracy = f"max task error {np.max(error):.3g} m" if np.isfinite(error).all() else "no task"
    if result.clearance is not None:
        accuracy += f"; min clearance {np.min(result.clearance):.4g} m"
    if result.contact_force is not None:
        accuracy += f"; contact force up to {np.max(np.linalg.norm(result.contact_force, axis=1)):.4g} N"
    print(f"{run.source}: {result.t[-1]:g} s simulated in {wall * 1e3:.1f} ms ({s['steps']} steps, "
          f"{s['rhs_evals']} right-hand sides); {accuracy}")
    for path in written:
        print(f"wrote {path}")
    return 0


def _terms(items) -> dict:
    """--cost TERM[=WEIGHT] arguments as the weights of nrplanar.gradient's cost."""
    out = {}
    for item in items or ["tracking"]:
        name, _, weight = item.partition("=")
        try:
            out[name] = float(weight) if weight else 1.0
        except ValueError:
            raise ValueError(f"--cost: {item!r} is not TERM or TERM=WEIGHT with a number") from None
    return out


def _tune(args) -> int:
    import os

    from . import runfile
    from .gradient import tune
    from .schema import RunFileError

    if (args.file is None) == (args.example is None):
        raise RunFileError("tune: give a run file or --example NAME (one of the two)")
    run = runfile.example(args.example) if args.example else runfile.load(args.file)
    wall = time.perf_counter()
    t = tune(run, _terms(args.cost), args.wrt, max_iterations=args.max_iterations,
             penalty={k: 1.0 for k in args.wrt} if args.penalty else None, method=args.method,
             criterion=args.criterion)
    wall = time.perf_counter() - wall
    print(f"{run.source}: cost {t.cost_start:.6g} -> {t.cost_tuned:.6g} in {t.optimizer.nit} iterations, "
          f"{t.runs} differentiated runs, {wall:.2f} s ({t.optimizer.message})")
    for k in args.wrt:
        print(f"  {k}: {t.start[k]:.6g} -> {t.tuned[k]:.6g}")
    out = args.out or t.run.output.get("dir") or "."
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, f"{t.run.output.get('name', 'run')}.tuned.toml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(runfile.dumps(t.run))
    print(f"wrote {path}")
    return 0


def _identify(args) -> int:
    import nrplanar

    result = nrplanar.Result.load(args.result)
    model = result.model()
    tau = result.tau if args.torques == "commanded" else result.tau_applied
    if tau is None or tau.shape[1] == 0 or result.qdd.shape[1] == 0:
        raise ValueError(f"{args.result}: no {args.torques} torques or accelerations in this result (a kinematic "
                         "run, or one saved with record_torques=False)")
    if args.noise < 0:
        raise ValueError(f"--noise: the torque noise's standard deviation must be >= 0, got {args.noise}")
    measured = tau + np.random.default_rng(args.seed).normal(0.0, args.noise, tau.shape) if args.noise else tau
    est = nrplanar.identify(model, result.q, result.qd, result.qdd, measured, friction=args.friction)
    truth = nrplanar.base_parameters(model, friction=args.friction)
    print(f"{args.result}: {est.samples} samples, condition {est.condition:.3g}, residual sigma {est.sigma:.3g} N m")
    print(f"{'parameter':12} {'estimate':>14} {'std error':>11} {'model':>14} {'(est-model)/se':>15}")
    for name, th, se, tr in zip(est.names, est.theta, est.std_error, truth):
        z = f"{(th - tr) / se:15.2f}" if se > 0 else f"{'-':>15}"
        print(f"{name:12} {th:14.8g} {se:11.3g} {tr:14.8g} {z}")
    return 0


def _example(args) -> int:
    from . import runfile

    sys.stdout.write(runfile.example_text(args.name))
    return 0


def _catalog(args) -> int:
    from . import catalog

    if args.stub:
        sys.stdout.write(catalog.stub())
    elif args.module_stub:
        sys.stdout.write(catalog.typed_module_stub(sys.stdin.read()))
    elif args.markdown:
        sys.stdout.write(catalog.markdown())
    else:
        for e in catalog.ENTRIES:
            print(f"{e.group:10} {e.name:22} {e.title:26} " + ", ".join(f.name for f in e.fields))
    return 0



def _gui(args) -> int:
    from .gui import main

    return main([args.file] if args.file else [])


def main(argv=None) -> int:
    from .runfile import examples

    parser = argparse.ArgumentParser(prog="nrplanar", description="Simulation of n-R planar manipulators.",
                                     epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("run", help="simulate a run file (TOML) and write its results, figure and animation")
    p.add_argument("file", nargs="?", help="the run file")
    p.add_argument("--example", choices=examples(), help="an embedded run instead of a file")
    p.add_argument("--out", help="output folder (default: the run file's [output] dir)")
    p.add_argument("--animation", choices=["none", "gif", "mp4"], help="override [output] animation")
    p.add_argument("--no-figure", action="store_true", help="skip the figure")
    p.add_argument("--html", action="store_true", help="also write the interactive viewer (NAME.html)")
    p.set_defaults(func=_run)
    p = sub.add_parser("example", help="print an embedded run file")
    p.add_argument("name", choices=examples())
    p.set_defaults(func=_example)
    p = sub.add_parser("tune", help="tune controller or task parameters of a run by its exact gradient (L-BFGS-B)")
    p.add_argument("file", nargs="?", help="the run file")
    p.add_argument("--example", choices=examples(), help="an embedded run instead of a file")
    p.add_argument("--wrt", nargs="+", default=["Kp", "Kv"], help="the scalar parameters to tune (default: Kp Kv)")
    from . import catalog
    from .gradient import COSTS, METHODS

    p.add_argument("--cost", action="append", metavar="TERM[=WEIGHT]",
                   help=f"a cost term and its weight, repeatable: {', '.join(COSTS)} (default: tracking)")
    p.add_argument("--criterion", choices=[e.name for e in catalog.ENTRIES if e.group == "criterion"],
                   help="the w(q) that --cost criterion=WEIGHT integrates (a negative weight climbs it)")
    p.add_argument("--method", choices=METHODS, default=METHODS[0],
                   help="the gradient's route: forward sensitivities (the sampled cost) or the adjoint (the "
                        f"continuous cost; cheaper for many parameters) (default: {METHODS[0]})")
    p.add_argument("--penalty", action="store_true",
                   help="add (p / p_start)^2 for each parameter, so that the gains stay moderate")
    p.add_argument("--max-iterations", type=int, default=50, help="L-BFGS-B's iteration limit (default: 50)")
    p.add_argument("--out", help="folder for NAME.tuned.toml (default: the run file's [output] dir)")
    p.set_defaults(func=_tune)
    p = sub.add_parser("identify", help="least-squares base parameters from a saved run (npz/csv) beside its model's")
    p.add_argument("result", help="a result file written by nrplanar run or Result.save")
    p.add_argument("--noise", type=float, default=0.0, help="Gaussian torque noise to add first [N m] (default: 0)")
    p.add_argument("--seed", type=int, default=1, help="the noise's seed (default: 1)")
    p.add_argument("--friction", choices=["none", "diagonal", "full"],
                   help="the friction parameters to identify (default: those of the run's model)")
    p.add_argument("--torques", choices=["commanded", "applied"], default="commanded",
                   help="which recorded torques are the measurement (default: commanded)")
    p.set_defaults(func=_identify)
    p = sub.add_parser("catalog", help="list the controllers, tasks, criteria and options with their parameters")
    group = p.add_mutually_exclusive_group()
    group.add_argument("--markdown", action="store_true", help="as the README's table")
    group.add_argument("--stub", action="store_true", help="as the type stub of nrplanar.kinds")
    group.add_argument("--module-stub", action="store_true",
                       help="the compiled module's stub read from stdin, with the typed keywords of Model, "
                            "Model.uniform and SolverOptions")
    p.set_defaults(func=_catalog)
    p = sub.add_parser("gui", help="open the simulation window")
    p.add_argument("file", nargs="?", help="a run file to load")
    p.set_defaults(func=_gui)
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except KeyboardInterrupt:
        print("nrplanar: interrupted", file=sys.stderr)
        return 130
    except (ValueError, RuntimeError, OSError) as e:
        print(f"nrplanar: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
