"""From a checked run (:class:`nrplanar.schema.Run`) to the objects of a simulation: the arm, the initial state,
the task, the controller, the limits, obstacles and contact, and the solver options, each built once from the
checked values.

Errors of the constructors (a point the arm cannot reach, a task without an end and no t_end) are raised as
:class:`~nrplanar.schema.RunFileError` naming the section, the key and the line.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from . import _nrplanar, arms, catalog
from .schema import Checker, Run
from .simulation import solver_options


@dataclasses.dataclass
class Objects:
    """Everything nrplanar.simulate needs for one run."""

    model: object
    q0: np.ndarray
    qd0: np.ndarray | None  # None for a kinematic controller
    task: object
    controller: object
    options: object  # SolverOptions
    limits: object = None  # Limits, or None: no limits
    obstacles: list = dataclasses.field(default_factory=list)  # native obstacles (Circle, Segment, Polygon)
    contact: object = None  # Contact, or None: an obstacle touched ends the run
    force_sensor: object = None  # ForceSensor, or None: the controller measures the true tip force
    collision: object = None  # Collision, or None: line-thin links

    @property
    def kinematic(self) -> bool:
        return bool(self.controller.kinematic)


def model(arm: dict):
    """The nrplanar.Model of an [arm] section."""
    if "preset" in arm:
        return arms.example_arm(arm["preset"])
    return catalog.build("arm", "links" if "L" in arm else "uniform", None, arm)


def initial_configuration(arm_model, initial: dict, check: Checker | None = None):
    """q of the [initial] section; with x given, Newton steps from q move the tip onto x (to 1e-13 m)."""
    q = np.array(initial["q"], dtype=float)
    if "x" not in initial:
        return q
    target = np.array(initial["x"])
    zero = np.zeros(arm_model.n)
    for _ in range(100):
        x, J, _ = _nrplanar.kinmodel(arm_model, q, zero)
        if np.linalg.norm(target - x) < 1e-13:
            return q
        q = q + np.linalg.pinv(J) @ (target - x)
    (check or Checker()).fail("initial", "x", f"x: the arm cannot reach {initial['x']} from q = {initial['q']}")


def task(section: dict, arm_model, q0):
    """The built-in task of a [task] section (None for kind = "none"); from_tip points left out start at the
    tip of the initial configuration."""
    if section["kind"] == "none":
        return None
    e = catalog.entry("task", section["kind"])
    params = {k: v for k, v in section.items() if k != "kind"}
    tip = _nrplanar.kinmodel(arm_model, q0, np.zeros(arm_model.n))[0]
    for f in e.fields:
        if f.from_tip and f.name not in params:
            params[f.name] = tip.tolist()
    return catalog.build("task", e.name, None, params).bound(arm_model, q0)


def with_world(e: catalog.Entry, params: dict, world: list) -> dict:
    """`params` of kind `e` with the obstacle fields (from_world) it leaves out set to the run's obstacles `world`
    (plain dicts), also inside a criterion given by name or as a table."""
    out = dict(params)
    for f in e.fields:
        if f.from_world and f.name not in out:
            out[f.name] = [dict(o) for o in world]
        elif f.type == "criterion" and out.get(f.name) is not None:
            inner = {"kind": out[f.name]} if isinstance(out[f.name], str) else dict(out[f.name])
            out[f.name] = {"kind": inner["kind"], **with_world(catalog.entry("criterion", inner["kind"]),
                                                               {k: v for k, v in inner.items() if k != "kind"},
                                                               world)}
    return out


def controller(section: dict, arm_model, world: list = ()):
    """The built-in controller of a [controller] section; its obstacle fields left out get `world`, the run's
    [[obstacle]] tables."""
    e = catalog.entry("controller", section["kind"])
    return catalog.build("controller", e.name, arm_model,
                         with_world(e, {k: v for k, v in section.items() if k != "kind"}, list(world)))


def obstacle(table: dict):
    """The native obstacle of one [[obstacle]] table."""
    return catalog.build("obstacle", table["kind"], None, {k: v for k, v in table.items() if k != "kind"})


def objects(run: Run) -> Objects:
    """The arm, initial state, task, controller and options of a checked run."""
    check = Checker(run.source, run.text)
    arm_model = model(run.arm)
    q0 = initial_configuration(arm_model, run.initial, check)
    the_task = task(run.task, arm_model, q0)
    the_controller = controller(run.controller, arm_model, run.obstacle)
    try:
        options = solver_options(run.solver, None, the_task)
    except TypeError as e:  # no t_end and a task without an end
        check.fail("solver", "t_end", str(e))
    qd0 = None if the_controller.kinematic else np.array(run.initial["qd"], dtype=float)
    limits = None if run.limits is None else catalog.build("limits", "limits", None, run.limits)
    contact = None if run.contact is None else catalog.build("contact", "contact", None, run.contact)
    sensor = None if run.force_sensor is None else catalog.build("force_sensor", "force_sensor", None,
                                                                 run.force_sensor)
    collision = None if run.collision is None else catalog.build("collision", "collision", None, run.collision)
    return Objects(arm_model, q0, qd0, the_task, the_controller, options, limits,
                   [obstacle(o) for o in run.obstacle], contact, sensor, collision)
