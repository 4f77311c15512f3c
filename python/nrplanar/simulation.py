"""One simulation from Python: :func:`simulate` (and :func:`simulate_kinematic`).

The integration itself is the compiled CVODE driver; this layer fills in defaults (zero initial state, the task's
end as t_end), takes the solver options as a :class:`nrplanar.SolverOptions` and/or keywords, returns a
:class:`Result` whose metadata describes the run, and turns the partial result of a failed run into a Result too.
"""

from __future__ import annotations

import sys

import numpy as np

from . import _nrplanar
from .result import Result


def describe(obj):
    """What a controller or task was, for a Result's metadata: the kind and parameters of a built-in one, the
    name of a Python callable, None for None."""
    if obj is None:
        return None
    if isinstance(obj, (_nrplanar.Controller, _nrplanar.Task)):
        return {"kind": obj.kind, **obj.params}
    return {"kind": "python", "name": getattr(obj, "__qualname__", type(obj).__name__)}


def _convert_partial(exc: BaseException, meta: dict) -> None:
    partial = getattr(exc, "partial_result", None)
    if isinstance(partial, _nrplanar.SimulationResult):
        exc.partial_result = Result.from_native(partial, meta)


def _progress_observer(t0: float, t_end: float, progress, user):
    """A tqdm bar of simulated time chained before the user's observer, when `progress` asks for one (default:
    stderr is a terminal); the bar appears only for runs that last longer than a second of wall time.
    Returns (observer, bar)."""
    if progress is None:
        progress = sys.stderr.isatty()
    if not progress:
        return user, None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return user, None
    bar = tqdm(total=round(t_end - t0, 6), unit="s", unit_scale=True, delay=1.0, desc="simulated")

    def observer(t, q, x, steps):
        bar.update(round(t - t0, 6) - bar.n)
        return True if user is None else user(t, q, x, steps)

    return observer, bar


def solver_options(options=None, t_end=None, task=None, **keywords) -> _nrplanar.SolverOptions:
    """The SolverOptions of a run: `options` (a SolverOptions or a dict) updated by the keywords; t_end from the
    argument, else from `options`, else the end of the task's motion."""
    merged = {} if options is None else dict(options.to_dict() if isinstance(options, _nrplanar.SolverOptions)
                                             else options)
    merged.update(keywords)
    if t_end is not None:
        merged["t_end"] = t_end
    if merged.get("t_end") is None or (isinstance(merged["t_end"], float) and np.isnan(merged["t_end"])):
        duration = getattr(task, "duration", 0.0)
        if not duration > 0:
            raise TypeError("t_end: needed, since the task has no end of its own"
                            if task is not None else "t_end: needed (there is no task whose end it could be)")
        merged["t_end"] = duration
    return _nrplanar.SolverOptions(**merged)


def simulate(model, controller, task=None, t_end: float | None = None, q0=None, qd0=None, *, options=None,
             observer=None, progress: bool | None = None, kinematic: bool | None = None, **option_keywords) -> Result:
    """Simulate the closed loop from t0 (default 0) to `t_end` [s] and return a :class:`Result`.

    model       nrplanar.Model
    controller  a built-in controller (``PseudoinverseControl(model, Kp=400, Kv=40)``, ...) or a callable
                ``(t, q, qd) -> tau`` [N m]; a kinematic one (``ClikControl``) or a callable ``(t, q) -> qd`` with
                ``kinematic=True`` integrates q alone
    task        None, a built-in task (``LineTask``, ``CircleTask``, ``SplinePathTask``, ``PointTask``) or a
                callable ``t -> (x_r, xd_r, xdd_r)`` [m, m/s, m/s^2]
    t_end       end time [s]; default: where the task's motion ends
    q0, qd0     initial joint angles [rad] and velocities [rad/s], shape (n,); zeros by default
    options     an ``nrplanar.SolverOptions`` (or a dict of its fields); any of its fields may also be given as
                keywords here (method, t0, rtol, atol, max_step, dt, output_times, max_steps, control_period)
    observer    ``(t, q, x, steps) -> bool``, called after every output sample; False stops the run
    progress    a tqdm bar of simulated time for runs longer than a second; default: on when stderr is a terminal

    A controller's own exception propagates as itself, and a solver failure as :class:`SimulationError`; both
    carry ``partial_result``, the Result up to the failure.
    """
    n = model.n
    q0 = np.zeros(n) if q0 is None else q0
    if kinematic is None:
        kinematic = bool(getattr(controller, "kinematic", False))
    opts = solver_options(options, t_end, task, **option_keywords)
    meta = {"model": model.params(), "controller": describe(controller), "task": describe(task),
            "kinematic": kinematic, "options": opts.to_dict()}
    chained, bar = _progress_observer(opts.t0, opts.t_end, progress, observer)
    try:
        if kinematic:
            if qd0 is not None:
                raise TypeError("qd0: the controller is kinematic (its state is q alone); leave qd0 out")
            native = _nrplanar.simulate_kinematic(model, controller, task, q0, opts, chained)
        else:
            native = _nrplanar.simulate(model, controller, task, q0, np.zeros(n) if qd0 is None else qd0, opts,
                                        chained)
    except BaseException as exc:  # KeyboardInterrupt too: whatever stopped the run carries the Result so far
        _convert_partial(exc, meta)
        raise
    finally:
        if bar is not None:
            bar.close()
    return Result.from_native(native, meta)


def simulate_kinematic(model, controller, task=None, t_end: float | None = None, q0=None, **keywords) -> Result:
    """Kinematic closed-loop simulation, state q only: :func:`simulate` with ``kinematic=True``.

    controller: ``ClikControl`` (qd = J^+ (xd_r + K e) + (I - J^+ J) z) or a callable ``(t, q) -> qd`` [rad/s]."""
    return simulate(model, controller, task, t_end, q0, kinematic=True, **keywords)
