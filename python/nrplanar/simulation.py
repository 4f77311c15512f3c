"""One simulation from Python: :func:`simulate` (and :func:`simulate_kinematic`).

The integration itself is the compiled CVODE driver; this layer fills in defaults (zero initial state, the task's
end as t_end), takes the solver options as a :class:`nrplanar.SolverOptions` and/or keywords, returns a
:class:`Result` whose metadata describes the run, and turns the partial result of a failed run into a Result too.
"""

from __future__ import annotations

import inspect
import sys

import numpy as np

from . import _nrplanar, catalog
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


def progress_bar(progress, **bar):
    """A tqdm bar when `progress` asks for one, or by default (None) when stderr is a terminal; None otherwise, and
    None when tqdm is not installed. `bar` goes to tqdm (total, unit, ...)."""
    if progress is None:
        progress = sys.stderr.isatty()
    if not progress:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    return tqdm(**bar)


def _progress_observer(t0: float, t_end: float, progress, user):
    """A bar of simulated time chained before the user's observer; it shows only for runs longer than a second of
    wall time. Returns (observer, bar)."""
    bar = progress_bar(progress, total=round(t_end - t0, 6), unit="s", unit_scale=True, delay=1.0, desc="simulated")
    if bar is None:
        return user, None

    def observer(t, q, x, steps, contact):
        bar.update(round(t - t0, 6) - bar.n)
        return True if user is None else user(t, q, x, steps, contact)

    return observer, bar


def _with_contact(observer):
    """`observer` as the native run calls it, (t, q, x, steps, contact): itself when it takes a fifth argument,
    else a wrapper that leaves the contact out."""
    if observer is None:
        return None
    try:
        inspect.signature(observer).bind(0.0, None, None, 0, None)
        return observer
    except (TypeError, ValueError):  # four parameters, or no signature to inspect (a builtin): the four-argument form
        return lambda t, q, x, steps, contact: observer(t, q, x, steps)


def _settings(cls, given, keywords, t_end=None, task=None):
    """A settings object's fields (SolverOptions, Limits, Collision) from an object or dict `given`, updated by
    `keywords`."""
    merged = {} if given is None else dict(given.to_dict() if isinstance(given, cls) else given)
    merged.update(keywords)
    return merged


def _plant_setting(cls, name: str, given, keywords: dict | None = None):
    """The settings object `cls` (Limits, Collision, Contact, ForceSensor) of simulate()'s argument `name` from an
    object or a dict of its fields, updated by `keywords`; None when neither is given. TypeError names `name`."""
    if given is not None and not isinstance(given, (cls, dict)):
        raise TypeError(f"{name}: expected None, an nrplanar.{cls.__name__} or a dict of its fields, got "
                        f"{describe(given)}")
    if given is None and not keywords:
        return None
    return cls(**_settings(cls, given, keywords or {}))


def solver_options(options=None, t_end=None, task=None, **keywords) -> _nrplanar.SolverOptions:
    """The SolverOptions of a run: `options` (a SolverOptions or a dict) updated by the keywords; t_end from the
    argument, else from `options`, else the end of the task's motion."""
    merged = _settings(_nrplanar.SolverOptions, options, keywords)
    if t_end is not None:
        merged["t_end"] = t_end
    if merged.get("t_end") is None or (isinstance(merged["t_end"], float) and np.isnan(merged["t_end"])):
        duration = getattr(task, "duration", 0.0)
        if not duration > 0:
            raise TypeError("t_end: needed, since the task has no end of its own"
                            if task is not None else "t_end: needed (there is no task whose end it could be)")
        merged["t_end"] = duration
    return _nrplanar.SolverOptions(**merged)


# The settings whose fields simulate() also takes as keywords, by group.
KEYWORD_GROUPS = ("solver", "limits", "collision")


def split_keywords(keywords: dict) -> tuple[dict, dict, dict]:
    """simulate()'s keywords as (SolverOptions fields, Limits fields, Collision fields), by their tables; TypeError
    for the rest."""
    names = [{f.name for f in catalog.entry(g, g).fields} for g in KEYWORD_GROUPS]
    for key in keywords:
        if not any(key in group for group in names):
            listed = "; ".join(f"{catalog.entry(g, g).title} ({', '.join(sorted(group))})"
                               for g, group in zip(KEYWORD_GROUPS, names))
            raise TypeError(f"simulate() got an unexpected keyword argument {key!r}; its options are the fields of "
                            f"{listed}")
    return tuple({k: v for k, v in keywords.items() if k in group} for group in names)


def obstacle_meta(obstacles) -> list:
    """The obstacles as plain dicts, for a Result's metadata (and the viewer)."""
    out = []
    for o in obstacles or ():
        out.append({"kind": o.kind, **o.params} if hasattr(o, "params") else dict(o))
    return out


def run_meta(model, controller, task, kinematic: bool, opts, limits=None, obstacles=None, collision=None,
             contact=None, force_sensor=None) -> dict:
    """What describes a run in its Result's metadata: the arm's parameters, the controller, the task, the options
    and the plant's settings that were given."""
    meta = {"model": model.params(), "controller": describe(controller), "task": describe(task),
            "kinematic": kinematic, "options": opts.to_dict()}
    if limits is not None:
        meta["limits"] = limits.to_dict()
    if obstacles:
        meta["obstacles"] = obstacle_meta(obstacles)
        meta["collision"] = (collision or _nrplanar.Collision()).to_dict()
    if contact is not None:
        meta["contact"] = contact.to_dict()
    if force_sensor is not None:
        meta["force_sensor"] = force_sensor.to_dict()
    return meta


def simulate(model, controller, task=None, t_end: float | None = None, q0=None, qd0=None, *, options=None,
             limits=None, obstacles=None, collision=None, contact=None, force_sensor=None, observer=None,
             progress: bool | None = None, kinematic: bool | None = None, cancel=None, sensitivities=None,
             exact_jacobian: bool = False, **keywords) -> Result:
    """Simulate the closed loop from t0 (default 0) to `t_end` [s] and return a :class:`Result`.

    model       nrplanar.Model
    controller  a built-in controller (``PseudoinverseControl(model, Kp=400, Kv=40)``, ...) or a callable
                ``(t, q, qd) -> tau`` [N m]; a kinematic one (``ClikControl``) or a callable ``(t, q) -> qd`` with
                ``kinematic=True`` integrates q alone
    task        None, a built-in task (``LineTask``, ``CircleTask``, ``SplinePathTask``, ``PointTask``) or a
                callable ``t -> (x_r, xd_r, xdd_r)`` [m, m/s, m/s^2]
    t_end       end time [s]; default: where the task's motion ends
    q0, qd0     initial joint angles [rad] and velocities [rad/s], shape (n,); zeros by default
    options     an ``nrplanar.SolverOptions`` (or a dict of its fields)
    limits      an ``nrplanar.Limits`` (or a dict): torque saturation, joint stops, velocity limits
    obstacles   a list of obstacles: a link touching one ends the run with :class:`CollisionError`
    collision   an ``nrplanar.Collision(link_radius=...)`` (or a dict): every link is a capsule of radius
                link_radius [m] for the obstacles (the keyword ``link_radius=`` makes one)
    contact     an ``nrplanar.Contact(stiffness, damping, friction, ...)`` (or a dict): the obstacles become
                surfaces the tip (or every link) presses and slides on instead of ending the run; the Result then
                has contact_force (T, 2) [N], contact_point, contact_pair_force, contact_state, contact_energy;
                without options or a method keyword the run uses BDF (stiff contacts)
    force_sensor  an ``nrplanar.ForceSensor(time_constant, noise, seed)`` (or a dict): what the controller measures
                of the contact force at the tip, a low-pass and (with ``control_period``) noise; the Result's
                measured_force (T, 2) [N] is that reading (without a sensor, the true tip force)
    keywords    any field of SolverOptions (method, rtol, atol, dt, output_times, control_period, ...), of
                Limits (tau_max, q_min, q_max, qd_max, stop, ...) or of Collision (link_radius): the same as giving
                it in `options`, `limits` or `collision`
    observer    ``(t, q, x, steps) -> bool``, called after every output sample; False stops the run. With a fifth
                parameter it also gets ``contact``: None without a contact, else ``(points, forces)``, each (P, 2),
                the pairs' contact points [m] (NaN while apart) and the environment's forces on the arm [N]
    progress    a tqdm bar of simulated time for runs longer than a second; default: on when stderr is a terminal
    cancel      a ``threading.Event``: once set, the run stops within milliseconds (SimulationError, interrupted)
    sensitivities  names of parameters (``["Kp", "m", "q0"]``): the controller's and the task's fields, the arm's
                ``L, Lc, m, I, B, m_load, g0`` (all links; the plant's, the controller keeps its own model) and
                ``q0, qd0``; ``Result.sensitivity[name]`` is then d[q, qd](t)/dp, shape (T, 2n, size), integrated
                by CVODES in its error test (built-in controller and task, no torque limits or stops)
    exact_jacobian  Newton's Jacobian from AutoDiff instead of difference quotients (BDF runs; always with
                sensitivities)

    A controller's own exception propagates as itself, a solver failure as :class:`SimulationError`, a collision
    as :class:`CollisionError`, Ctrl-C as KeyboardInterrupt; all carry ``partial_result``, the Result up to there.
    """
    n = model.n
    q0 = np.zeros(n) if q0 is None else q0
    if kinematic is None:
        kinematic = bool(getattr(controller, "kinematic", False))
    solver_keys, limit_keys, collision_keys = split_keywords(keywords)
    if contact is not None and options is None and "method" not in solver_keys:
        # a contact is a stiff spring: BDF takes about half the steps of Adams at k = 1e4 .. 1e6 N/m (the wiping
        # arm), so a run that leaves the method to us gets BDF; one that names it keeps it
        solver_keys["method"] = "bdf"
    opts = solver_options(options, t_end, task, **solver_keys)
    plant = _plant_setting(_nrplanar.Limits, "limits", limits, limit_keys)
    collision = _plant_setting(_nrplanar.Collision, "collision", collision, collision_keys)
    contact = _plant_setting(_nrplanar.Contact, "contact", contact)
    force_sensor = _plant_setting(_nrplanar.ForceSensor, "force_sensor", force_sensor)
    meta = run_meta(model, controller, task, kinematic, opts, plant, obstacles, collision, contact, force_sensor)
    chained, bar = _progress_observer(opts.t0, opts.t_end, progress, _with_contact(observer))
    world = None if not obstacles else list(obstacles)
    try:
        if kinematic:
            if qd0 is not None:
                raise TypeError("qd0: the controller is kinematic (its state is q alone); leave qd0 out")
            if sensitivities or exact_jacobian:
                raise TypeError("sensitivities, exact_jacobian: only for dynamic runs")
            native = _nrplanar.simulate_kinematic(model, controller, task, q0, opts, chained, plant, world, collision,
                                                  cancel, contact, force_sensor)
        else:
            native = _nrplanar.simulate(model, controller, task, q0, np.zeros(n) if qd0 is None else qd0, opts,
                                        chained, plant, world, collision, cancel, contact,
                                        sensitivities=list(sensitivities or ()), exact_jacobian=exact_jacobian,
                                        force_sensor=force_sensor)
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
