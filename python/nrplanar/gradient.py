"""Exact gradients of whole closed-loop runs and gain tuning with them.

:func:`gradient` returns the cost of a checked run and its gradient by the parameters `wrt`, from one run whatever
their number. The cost is a weighted sum of the terms in :data:`COSTS` (declared once, as the C++ Cost's fields).
With method="forward" the run carries CVODES forward sensitivities and each term is the sampled integral
(trapezoidal rule on the run's output times) or end value of a quantity the run records; its gradient follows from
the recorded sensitivities d[q, qd]/dp, d tau/dp and d(x_ref - x)/dp by the same rule, the exact derivative of the
sampled cost. With method="adjoint" the cost is the continuous integral (to CVODE's tolerances) and its gradient
comes from one backward integration of the adjoint system (sim/adjoint.hpp), cheaper for many parameters.
:func:`tune` minimises such a cost over controller or task parameters with scipy's L-BFGS-B.
"""

from __future__ import annotations

import dataclasses
import math
import os

import numpy as np

from . import _nrplanar, build, catalog, runfile
from .result import Result
from .schema import Run
from .simulation import _convert_partial, run_meta, simulate

# The cost terms by name: what each one weighs and the unit of its weight (the C++ Cost's field table).
COSTS = {f.name: (f.doc, f.unit) for f in catalog.entry("cost", "cost").fields}
METHODS = ("forward", "adjoint")


@dataclasses.dataclass
class Gradient:
    """A run's cost and its gradient: `value` the weighted sum, `terms` each term's unweighted value, `gradient`
    d value / d p by parameter name (each of shape (size,)), and the differentiated run's Result."""

    value: float
    terms: dict
    gradient: dict
    result: Result

    def __repr__(self) -> str:
        grads = ", ".join(f"{k}: {np.array2string(v, precision=4)}" for k, v in self.gradient.items())
        return f"nrplanar.Gradient(value={self.value:.6g}, {grads})"


def weights(cost) -> dict:
    """The cost's weights by term: a term's name stands for weight 1; a mapping gives each term its weight."""
    given = {cost: 1.0} if isinstance(cost, str) else dict(cost)
    if not given:
        raise ValueError("cost: no terms given; the terms are " + ", ".join(COSTS))
    for name, w in given.items():
        if name not in COSTS:
            raise ValueError(f"cost: unknown term {name!r}; the terms are " + ", ".join(COSTS))
        if not (isinstance(w, (int, float)) and math.isfinite(w)):
            raise ValueError(f"cost: the weight of {name!r} must be a finite number, got {w!r}")
    return {k: float(v) for k, v in given.items()}


def _trapezoid(t: np.ndarray) -> np.ndarray:
    """The trapezoidal rule's weights on the sample times t (T,)."""
    w = np.zeros(len(t))
    if len(t) > 1:
        dt = np.diff(t)
        w[:-1] += dt / 2
        w[1:] += dt / 2
    return w


def _user_cost(result: Result, cost, w: np.ndarray) -> tuple:
    """A callable cost l(t, q, qd, tau, error) -> (l (T,), {"q": dl/dq (T, n), "qd": ..., "tau": ..., "error":
    (T, 2)}), integrated by the trapezoidal rule; its gradient by the chain rule through the recorded sensitivities."""
    r = result
    out = cost(r.t, r.q, r.qd, r.tau, r.error)
    if not (isinstance(out, tuple) and len(out) == 2 and isinstance(out[1], dict)):
        raise ValueError("cost: a callable cost must return (l, partials): l of shape (T,) and a dict of its partial "
                         "derivatives by 'q', 'qd', 'tau', 'error'")
    l, partials = np.asarray(out[0], dtype=float), out[1]
    T, n = r.q.shape
    if l.shape != (T,):
        raise ValueError(f"cost: l has shape {l.shape}, expected ({T},), one value per sample")
    state = {"q": lambda d: d[:, :n], "qd": lambda d: d[:, n:]}
    sens = {"q": r.sensitivity, "qd": r.sensitivity, "tau": r.tau_sensitivity, "error": r.error_sensitivity}
    shapes = {"q": (T, n), "qd": (T, n), "tau": (T, n), "error": (T, 2)}
    grad = {name: np.zeros(s.shape[2]) for name, s in r.sensitivity.items()}
    for key, dl in partials.items():
        if key not in sens:
            raise ValueError(f"cost: unknown partial {key!r}; the partials are q, qd, tau, error")
        dl = np.asarray(dl, dtype=float)
        if dl.shape != shapes[key]:
            raise ValueError(f"cost: the partial by {key!r} has shape {dl.shape}, expected {shapes[key]}")
        if not sens[key]:
            raise ValueError(f"cost: the run has no sensitivities of {key!r} (record_torques=False, or no task)")
        for name, s in sens[key].items():
            grad[name] += np.einsum("t,ti,tis->s", w, dl, state.get(key, lambda d: d)(s))
    return float(w @ l), grad


def _criterion_weights(cost, criterion) -> dict:
    """The weights of a cost with a criterion: a callable cost takes none, and a given criterion's term is reported
    (with weight 0) when the cost does not weigh it."""
    if callable(cost):
        if criterion is not None:
            raise ValueError("criterion: a callable cost takes no criterion; weigh it in a mapping cost "
                             "{'criterion': weight, ...}")
        return {}
    ws = weights(cost)
    if criterion is not None:
        ws.setdefault("criterion", 0.0)
    elif "criterion" in ws:
        raise ValueError("cost: 'criterion' weighs the integral of a criterion w(q); give criterion= (a name such as "
                         "'manipulability', a table {'kind': ...} or a Criterion)")
    return ws


def cost_of(result: Result, cost="tracking", criterion=None) -> Gradient:
    """The cost of a differentiated run (simulate(..., sensitivities=[...])) and its gradient by the parameters it
    was differentiated by; ValueError where the run lacks what a term needs or the cost is not finite. `cost` is a
    term of COSTS, a mapping of terms to weights, or a callable l(t, q, qd, tau, error) -> (l, partials) of the
    arrays of all samples (see _user_cost), whose integral is the cost. `criterion` (a name, a table or a
    Criterion) is the w(q) of the "criterion" term, differentiated by q and by the arm's parameters."""
    if not result.sensitivity:
        raise ValueError("result: the run carries no sensitivities; simulate it with sensitivities=[...]")
    w = _trapezoid(result.t)
    ws = _criterion_weights(cost, criterion)
    if callable(cost):
        value, grad = _user_cost(result, cost, w)
        if not math.isfinite(value) or not all(np.isfinite(g).all() for g in grad.values()):
            raise ValueError(f"cost: the callable's integral or gradient is not finite ({value!r})")
        return Gradient(value, {"user": value}, grad, result)
    terms, grad = {}, {name: np.zeros(s.shape[2]) for name, s in result.sensitivity.items()}
    for term, weight in ws.items():
        if term in ("tracking", "terminal"):
            if not result.error_sensitivity:
                raise ValueError(f"cost: {term!r} needs a task (the run has no task error)")
            e, de = result.error, result.error_sensitivity
            if term == "tracking":
                terms[term] = float(w @ np.sum(e ** 2, axis=1))
                parts = {k: 2 * np.einsum("t,ti,tis->s", w, e, d) for k, d in de.items()}
            else:
                terms[term] = float(np.sum(e[-1] ** 2))
                parts = {k: 2 * e[-1] @ d[-1] for k, d in de.items()}
        elif term == "criterion":  # dw/dp = dw/dq dq/dp + dw/dtheta for the arm's parameters theta
            n = result.q.shape[1]
            wq, dwdq, by_arm = _nrplanar.criterion_derivatives(criterion, result.model(), result.q,
                                                               list(result.sensitivity))
            terms[term] = float(w @ wq)
            parts = {k: np.einsum("t,ti,tis->s", w, dwdq, s[:, :n, :]) + (w @ by_arm[k] if k in by_arm else 0.0)
                     for k, s in result.sensitivity.items()}
        else:  # effort, energy
            if not result.tau_sensitivity:
                raise ValueError(f"cost: {term!r} needs the torques' sensitivities (record_torques=True)")
            tau, dtau = result.tau, result.tau_sensitivity
            if term == "effort":
                terms[term] = float(w @ np.sum(tau ** 2, axis=1))
                parts = {k: 2 * np.einsum("t,ti,tis->s", w, tau, d) for k, d in dtau.items()}
            else:  # each joint's |tau_i qd_i|, whose derivative is sign(tau_i qd_i) d(tau_i qd_i)
                n = tau.shape[1]
                qd, sign = result.qd, np.sign(tau * result.qd)
                terms[term] = float(w @ np.sum(np.abs(tau * qd), axis=1))
                parts = {k: np.einsum("t,ti,tis->s", w, sign * qd, d) +
                         np.einsum("t,ti,tis->s", w, sign * tau, result.sensitivity[k][:, n:, :])
                         for k, d in dtau.items()}
        for k, g in parts.items():
            grad[k] += weight * g
    value = sum(ws[k] * v for k, v in terms.items())
    if not math.isfinite(value) or not all(np.isfinite(g).all() for g in grad.values()):
        raise ValueError(f"cost: not finite ({value!r}; terms {terms}): the run left the range where its cost is "
                         "defined")
    return Gradient(value, terms, grad, result)


def as_run(run) -> Run:
    """A checked run from a Run, a run file's path, or the name of an embedded example."""
    if isinstance(run, Run):
        return run
    if isinstance(run, (str, os.PathLike)):
        if os.path.exists(run) or os.fspath(run).endswith(".toml"):
            return runfile.load(run)
        if run in runfile.examples():
            return runfile.example(run)
        raise ValueError(f"run: {run!r} is neither a run file nor an embedded example ({', '.join(runfile.examples())})")
    raise TypeError(f"run: expected a Run, a run file or an example name, got {type(run).__name__}")


def _point_integrand(cost, n: int):
    """A callable cost over all samples as the adjoint's integrand at one instant: called with arrays of one sample,
    its l (1,) and partials (1, n) / (1, 2) returned as (l, dl/dq, dl/dqd, dl/dtau, dl/de)."""
    shapes = {"q": n, "qd": n, "tau": n, "error": 2}

    def point(t, q, qd, tau, e):
        out = cost(np.array([t]), q[None], qd[None], tau[None], e[None])
        if not (isinstance(out, tuple) and len(out) == 2 and isinstance(out[1], dict)):
            raise ValueError("cost: a callable cost must return (l, partials): l of shape (T,) and a dict of its "
                             "partial derivatives by 'q', 'qd', 'tau', 'error'")
        for key in out[1]:
            if key not in shapes:
                raise ValueError(f"cost: unknown partial {key!r}; the partials are q, qd, tau, error")
        l = np.asarray(out[0], dtype=float).reshape(-1)
        if l.shape != (1,):
            raise ValueError(f"cost: l has {l.size} values for one sample, expected 1")
        parts = [np.asarray(out[1].get(k, np.zeros((1, m))), dtype=float).reshape(-1) for k, m in shapes.items()]
        return (float(l[0]), *parts)
    return point


def _adjoint(o, cost, wrt, criterion) -> Gradient:
    """The adjoint route of :func:`gradient` on built objects."""
    weights_ = _criterion_weights(cost, criterion)
    integrand = _point_integrand(cost, o.model.n) if callable(cost) else None
    meta = run_meta(o.model, o.controller, o.task, False, o.options, obstacles=o.obstacles)
    try:
        out = _nrplanar.adjoint_gradient(o.model, o.controller, o.task, o.q0, o.qd0, o.options, list(wrt),
                                         _nrplanar.Cost(**weights_), integrand, criterion,
                                         obstacles=o.obstacles or None)
    except BaseException as exc:  # the forward run so far rides on the exception, as simulate's does
        _convert_partial(exc, meta)
        raise
    result = Result.from_native(out["result"], meta)
    result.meta["adjoint"] = out["backward"]
    return Gradient(out["value"], out["terms"], out["gradient"], result)


def gradient(run, cost="tracking", wrt=("Kp", "Kv"), *, method: str = METHODS[0], criterion=None) -> Gradient:
    """The cost of a run and its exact gradient with respect to the parameters `wrt`, from one run.

    run   a checked run (:class:`nrplanar.schema.Run`), a run file's path or an embedded example's name
    cost  a term of :data:`COSTS` (tracking, effort, energy, criterion, terminal), a mapping of terms to weights, or
          a callable l(t, q, qd, tau, error) -> (l, {"q": dl/dq, "qd": ..., "tau": ..., "error": ...}) over all the
          samples (arrays (T,), (T, n), (T, 2)): the cost is the integral of l, its gradient exact through the chain
          rule
    wrt   parameter names as :func:`nrplanar.simulate` takes them for sensitivities: the controller's and the
          task's fields (Kp, Kv, null_damping, x1, T, ...), the arm's L, Lc, m, I, B, m_load, g0 (per-link names
          mean all the links), q0, qd0
    method "forward": forward sensitivities, the cost the sampled integral (trapezoidal rule on the output times);
          "adjoint": one backward integration of the adjoint system, the cost the continuous integral (cheaper
          for many parameters; a callable cost is then called at every backward step with one sample)
    criterion the w(q) whose integral the "criterion" term weighs (any sign: negative climbs w): a built-in
          criterion's name ("manipulability", ...), a table {"kind": ..., ...} or a Criterion; its derivatives by q
          and by the arm's parameters are exact on both routes (obstacle_clearance is not differentiable yet)
    """
    if method not in METHODS:
        raise ValueError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    checked = as_run(run)
    o = build.objects(checked)
    if o.kinematic:
        raise ValueError("run: a kinematic controller has no sensitivities; gradients need a dynamic run")
    if method == "adjoint":
        g = _adjoint(o, cost, wrt, criterion)
        g.result.meta["run"] = checked.as_dict()
        return g
    result = simulate(o.model, o.controller, o.task, None, o.q0, o.qd0, options=o.options,
                      obstacles=o.obstacles or None, sensitivities=list(wrt), progress=False)
    result.meta["run"] = checked.as_dict()
    return cost_of(result, cost, criterion)


def _tunable(run: Run, name: str) -> tuple:
    """The section (controller or task) holding the scalar parameter `name`, and its catalog field."""
    for section in ("controller", "task"):
        params = getattr(run, section)
        if name in params:
            if not isinstance(params[name], (int, float)) or isinstance(params[name], bool):
                raise ValueError(f"wrt: {name!r} of the [{section}] section is not a number; tune takes scalar "
                                 "parameters")
            return section, catalog.entry(section, params["kind"]).field(name)
    raise ValueError(f"wrt: the run has no controller or task parameter {name!r} (controller: "
                     f"{', '.join(k for k in run.controller if k != 'kind')})")


@dataclasses.dataclass
class Tuning:
    """The outcome of :func:`tune`: the tuned run, the parameters before and after, the costs, scipy's result,
    and the number of differentiated runs it took."""

    run: Run
    start: dict
    tuned: dict
    cost_start: float
    cost_tuned: float
    runs: int
    optimizer: object


def tune(run, cost="tracking", wrt=("Kp", "Kv"), *, max_iterations: int = 50, penalty=None,
         method: str = METHODS[0], criterion=None) -> Tuning:
    """Minimise the cost of a run over scalar controller or task parameters `wrt` with scipy's L-BFGS-B and the
    exact gradient of :func:`gradient` by `method` (one differentiated run per evaluation). Each parameter keeps
    within its catalog range; the optimiser sees it relative to its start value. `penalty` (a mapping name -> weight) adds
    weight (p / p_start)^2 per parameter, so that the tuned gains stay moderate where the cost alone would drive them
    up. `criterion` is the w(q) of the cost's "criterion" term, as for :func:`gradient`. Needs scipy."""
    try:
        from scipy.optimize import minimize
    except ImportError as e:  # an optional dependency: only tuning needs it
        raise RuntimeError("tune needs scipy (pip install scipy)") from e
    checked = as_run(run)
    places = {name: _tunable(checked, name) for name in wrt}
    p0 = np.array([float(getattr(checked, places[k][0])[k]) for k in wrt])
    if np.any(p0 == 0):
        raise ValueError(f"wrt: tune scales each parameter by its start value; {wrt[int(np.argmin(np.abs(p0)))]!r} "
                         "starts at 0")
    penalty = {k: float(v) for k, v in (penalty or {}).items()}
    for k in penalty:
        if k not in wrt:
            raise ValueError(f"penalty: {k!r} is not among wrt ({', '.join(wrt)})")
    bounds = []
    for k, p in zip(wrt, p0):
        lo, hi, lo_open, hi_open = places[k][1].range
        eps = 1e-9 * abs(p)
        lo = None if not math.isfinite(lo) else (lo + eps if lo_open else lo) / p
        hi = None if not math.isfinite(hi) else (hi - eps if hi_open else hi) / p
        bounds.append((lo, hi) if p > 0 else (None if hi is None else hi, None if lo is None else lo))
    counter = {"runs": 0}

    def with_values(z) -> Run:
        values = dict(zip(wrt, z * p0))
        sections = {s: dict(getattr(checked, s)) for s in ("controller", "task")}
        for k, v in values.items():
            sections[places[k][0]][k] = float(v)
        return dataclasses.replace(checked, **sections)

    def objective(z):
        counter["runs"] += 1
        g = gradient(with_values(z), cost, wrt, method=method, criterion=criterion)
        value = g.value + sum(penalty.get(k, 0.0) * zk ** 2 for k, zk in zip(wrt, z))
        grad = np.array([g.gradient[k][0] * p + 2 * penalty.get(k, 0.0) * zk for k, p, zk in zip(wrt, p0, z)])
        return value, grad

    start_value = objective(np.ones(len(wrt)))[0]
    opt = minimize(objective, np.ones(len(wrt)), jac=True, method="L-BFGS-B", bounds=bounds,
                   options={"maxiter": max_iterations})
    if not np.all(np.isfinite(opt.x)):
        raise RuntimeError(f"tune: the optimiser ended at non-finite parameters ({opt.message})")
    tuned = with_values(opt.x)
    return Tuning(tuned, dict(zip(wrt, p0.tolist())), dict(zip(wrt, (opt.x * p0).tolist())), float(start_value),
                  float(opt.fun), counter["runs"], opt)
