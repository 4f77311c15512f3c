"""Simulations from Python: one run (:func:`simulate`), many in parallel (:func:`simulate_many`), and run files.

The integration itself is the compiled CVODE driver; this layer fills in defaults, returns :class:`Result`
records with metadata, turns the partial result of a failed run into a Result too, and spreads studies over a
thread pool or any ``concurrent.futures.Executor`` (a process pool, Dask's or Ray's).
"""

from __future__ import annotations

import concurrent.futures
import os
import sys

import numpy as np

from . import _nrplanar
from .result import Result, model_meta


def _describe(obj) -> str:
    return repr(obj) if isinstance(obj, (_nrplanar.Controller, _nrplanar.Task)) else getattr(
        obj, "__qualname__", type(obj).__name__)


def _convert_partial(exc: BaseException, meta: dict) -> None:
    partial = getattr(exc, "partial_result", None)
    if isinstance(partial, _nrplanar.SimulationResult):
        exc.partial_result = Result.from_native(partial, meta)


def _with_progress(options: dict, t_end: float, progress):
    """Chain a tqdm bar of simulated time into the observer, when `progress` asks for one (default: stderr is a
    terminal). The bar appears only for runs that last longer than a second of wall time. Returns the bar or None."""
    if progress is None:
        progress = sys.stderr.isatty()
    if not progress:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    t0 = options.get("t0", 0.0)
    bar = tqdm(total=round(t_end - t0, 6), unit="s", unit_scale=True, delay=1.0, desc="simulated")
    user = options.get("observer")

    def observer(t, q, x, steps):
        bar.update(round(t - t0, 6) - bar.n)
        return True if user is None else user(t, q, x, steps)

    options["observer"] = observer
    return bar


def simulate(model, controller, task=None, t_end: float = 1.0, q0=None, qd0=None, *,
             kinematic: bool | None = None, progress: bool | None = None, **options) -> Result:
    """Simulate the closed loop from t0 (default 0) to `t_end` [s] and return a :class:`Result`.

    model       nrplanar.Model
    controller  a built-in controller (``PseudoinverseControl(model, Kp=400, Kv=40)``, ...) or a callable
                ``(t, q, qd) -> tau`` [N m]; ``ClikControl`` or a callable ``(t, q) -> qd`` with ``kinematic=True``
    task        None, a built-in task (``LineTask``, ``CircleTask``, ``SplinePathTask``, ``PointTask``) or a
                callable ``t -> (x_r, xd_r, xdd_r)`` [m, m/s, m/s^2]
    q0, qd0     initial joint angles [rad] and velocities [rad/s], shape (n,); zeros by default
    options     method ('adams' | 'bdf'), rtol, atol, dt (output interval [s]), output_times, max_step,
                max_steps, control_period ([s], > 0 for a sampled controller with zero-order hold), t0,
                observer (``(t, q, x, steps) -> bool``, after every output sample; False stops the run)
    progress    a tqdm bar of simulated time for runs longer than a second; default: on when stderr is a terminal

    A controller's own exception propagates as itself, and a solver failure as :class:`SimulationError`; both
    carry ``partial_result``, the Result up to the failure.
    """
    n = model.n
    q0 = np.zeros(n) if q0 is None else np.asarray(q0, dtype=float)
    if kinematic is None:
        kinematic = getattr(controller, "kinematic", False)
    meta = {"model": model_meta(model), "controller": _describe(controller), "task": _describe(task),
            "kinematic": bool(kinematic), "options": {k: v for k, v in options.items() if k not in ("output_times", "observer")}}
    bar = _with_progress(options, t_end, progress)
    try:
        if kinematic:
            if qd0 is not None:
                raise TypeError(f"qd0: {_describe(controller)} is kinematic (its state is q alone); leave qd0 out")
            native = _nrplanar.simulate_kinematic(model, controller, task, t_end, q0, **options)
        else:
            qd0 = np.zeros(n) if qd0 is None else np.asarray(qd0, dtype=float)
            native = _nrplanar.simulate(model, controller, task, t_end, q0, qd0, **options)
    except Exception as exc:
        _convert_partial(exc, meta)
        raise
    finally:
        if bar is not None:
            bar.close()
    return Result.from_native(native, meta)


def _progress(total: int, progress):
    """A tqdm bar when asked for, or by default when stderr is a terminal; None otherwise."""
    if progress is None:
        progress = sys.stderr.isatty()
    if not progress:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    return tqdm(total=total, unit="run")


def run_one(run):
    """Simulate one study item: a :class:`nrplanar.runfile.Run` or a dict of :func:`simulate` arguments.

    A module-level function, so that process pools and cluster executors can send it to their workers."""
    from .runfile import Run, simulate_run

    if isinstance(run, Run):
        return simulate_run(run, progress=False)
    return simulate(**{"progress": False, **run})


def simulate_many(runs, *, workers: int | None = None, executor: concurrent.futures.Executor | None = None,
                  progress: bool | None = None, return_exceptions: bool = False) -> list:
    """Simulate many runs in parallel and return their Results in the order given.

    runs        an iterable of dicts of :func:`simulate` arguments, or of :class:`nrplanar.runfile.Run` (these
                are plain data, so they also travel to process pools and cluster executors)
    workers     threads of the default pool (default: the number of CPUs); built-in controllers release the GIL,
                so threads run in parallel
    executor    any ``concurrent.futures.Executor`` to use instead (ProcessPoolExecutor, Dask's
                ``client.get_executor()``, ...); it is not shut down here
    progress    a tqdm progress bar; default: on when stderr is a terminal
    return_exceptions  put a failed run's exception in its place instead of raising the first one
    """
    runs = list(runs)
    own = executor is None
    pool = concurrent.futures.ThreadPoolExecutor(max_workers=workers or os.cpu_count()) if own else executor
    bar = _progress(len(runs), progress)
    try:
        futures = [pool.submit(run_one, r) for r in runs]
        index = {f: i for i, f in enumerate(futures)}
        results: list = [None] * len(runs)
        for f in concurrent.futures.as_completed(futures):
            i = index[f]
            try:
                results[i] = f.result()
            except Exception as exc:
                if not return_exceptions:
                    for other in futures:
                        other.cancel()
                    raise
                results[i] = exc
            if bar is not None:
                bar.update()
        return results
    finally:
        if bar is not None:
            bar.close()
        if own:
            pool.shutdown(wait=True, cancel_futures=True)


def simulate_kinematic(model, controller, task=None, t_end: float = 1.0, q0=None, **options) -> Result:
    """Kinematic closed-loop simulation, state q only: :func:`simulate` with ``kinematic=True``.

    controller: ``ClikControl`` (qd = J^+ (xd_r + K e) + (I - J^+ J) z) or a callable ``(t, q) -> qd`` [rad/s]."""
    return simulate(model, controller, task, t_end, q0, kinematic=True, **options)
