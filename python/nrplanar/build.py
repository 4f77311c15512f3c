"""From a checked run (:class:`nrplanar.schema.Run`) to the objects of a simulation: the arm, the initial state,
the task, the controller and the solver options, each built once from the checked values.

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
    return catalog.build("task", e.name, None, params)


def controller(section: dict, arm_model):
    """The built-in controller of a [controller] section."""
    return catalog.build("controller", section["kind"], arm_model, {k: v for k, v in section.items() if k != "kind"})


def objects(run: Run) -> Objects:
    """The arm, initial state, task, controller and options of a checked run."""
    check = Checker(run.source, run.text)
    arm_model = model(run.arm)
    q0 = initial_configuration(arm_model, run.initial, check)
    the_task = task(run.task, arm_model, q0)
    the_controller = controller(run.controller, arm_model)
    try:
        options = solver_options(run.solver, None, the_task)
    except TypeError as e:  # no t_end and a task without an end
        check.fail("solver", "t_end", str(e))
    qd0 = None if the_controller.kinematic else np.array(run.initial["qd"], dtype=float)
    return Objects(arm_model, q0, qd0, the_task, the_controller, options)
