"""Run files: a TOML description of one simulation (arm, task, controller, initial state, solver, outputs).

    [arm]        preset = "uniform" | "line5r" | "path4r", or L, Lc, m, I (lists), B, m_load, g0
    [task]       kind = "none" | "point" | "line" | "circle" | "path" and its keys
    [controller] kind = one of CONTROLLERS and its gains
    [initial]    q, qd
    [solver]     method, t_end, dt, rtol, atol, max_step, max_steps, control_period
    [output]     dir, formats, figure, animation, fps

Every key is checked: an unknown key or a bad value raises RunFileError (a ValueError) naming the file, the line,
the key and what is allowed. :func:`dumps` writes a run back in the same form, so files round-trip.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
import tomllib
from importlib import resources
from typing import Any

# Key -> (kind, default). Kinds: float, +float (> 0), 0+float (>= 0), int+, str:<a|b>, bool, vec2, vecn, points,
# friction (number, list or matrix), list:<a|b>.
COMMON = {
    "arm": {"preset": ("str:uniform|line5r|path4r", None), "n": ("int+", None), "length": ("+float", None),
            "mass": ("0+float", None), "friction": ("0+float", None), "L": ("vecn", None), "Lc": ("vecn", None),
            "m": ("vecn", None), "I": ("vecn", None), "B": ("friction", None), "m_load": ("0+float", None),
            "g0": ("float", 9.81)},
    # x: start with the tip there, q then being the seed of a Newton iteration
    "initial": {"q": ("vecn", None), "qd": ("vecn", None), "x": ("vec2", None)},
    "solver": {"method": ("str:adams|bdf", "adams"), "t_end": ("+float", None), "dt": ("+float", 0.01),
               "rtol": ("+float", 1e-8), "atol": ("+float", 1e-10), "max_step": ("0+float", 0.0),
               "max_steps": ("int+", 100000), "control_period": ("0+float", 0.0)},
    "output": {"dir": ("str", "out"), "name": ("str", "run"), "formats": ("list:npz|csv", ["npz"]),
               "figure": ("bool", True), "animation": ("str:none|gif|mp4", "none"), "fps": ("+float", 20.0)},
}
TASKS = {
    "none": {},
    "point": {"position": ("vec2", None)},
    # start defaults to the tip at the initial configuration, so the arm starts on the line
    "line": {"start": ("vec2", None), "end": ("vec2", None), "duration": ("+float", 1.0), "t_start": ("0+float", 0.0)},
    "circle": {"center": ("vec2", None), "radius": ("+float", None), "omega": ("float", 3.141592653589793),
               "phase": ("float", 0.0), "t_start": ("0+float", 0.0)},
    "path": {"points": ("points", None), "velocity": ("+float", 0.5), "ramp": ("+float", 0.2),
             "t_start": ("0+float", 0.0)},
}
TASK_REQUIRED = {"point": ("position",), "line": ("end",), "circle": ("center", "radius"), "path": ("points",)}
_NULL = {"null_damping": ("0+float", 0.0), "criterion": ("str:none|manipulability|condition_number|"
                                                        "dynamic_manipulability|joint_limits", "none"),
         "criterion_gain": ("float", 0.0), "q_min": ("vecn", None), "q_max": ("vecn", None)}
CONTROLLERS = {
    "pd_gravity": {"Kp": ("+float", 100.0), "Kd": ("+float", 20.0), "q_ref": ("vecn", None)},
    "computed_torque": {"Kp": ("+float", 100.0), "Kv": ("+float", 20.0), "q_ref": ("vecn", None)},
    "pseudoinverse": {"Kp": ("+float", 400.0), "Kv": ("+float", 40.0), **_NULL},
    "damped_least_squares": {"Kp": ("+float", 400.0), "Kv": ("+float", 40.0), "epsilon": ("+float", 0.05),
                             "lambda_max": ("+float", 0.1), **_NULL},
    "operational_space": {"Kp": ("+float", 400.0), "Kv": ("+float", 40.0), **_NULL},
    "minimum_torque": {"Kp": ("+float", 400.0), "Kv": ("+float", 40.0), "damping": ("0+float", 0.0)},
    "clik": {"K": ("+float", 20.0), "damping": ("0+float", 0.0),
             **{k: v for k, v in _NULL.items() if k != "null_damping"}},
}
CONTROLLER_REQUIRED = {"pd_gravity": ("q_ref",), "computed_torque": ("q_ref",)}
SECTIONS = ("arm", "task", "controller", "initial", "solver", "output")


class RunFileError(ValueError):
    """A run file that cannot be used: the message names the file, the line, the key and what is allowed.

    ``section`` and ``key`` say where (None when the error is not about one key), so that a form can mark the
    field; ``line`` is the line in the file, when known."""

    def __init__(self, message, section=None, key=None, line=None):
        super().__init__(message)
        self.section, self.key, self.line = section, key, line


@dataclasses.dataclass
class Run:
    """A checked run description; every section is a plain dict with the defaults filled in."""

    arm: dict
    task: dict
    controller: dict
    initial: dict
    solver: dict
    output: dict
    source: str = "<run>"

    def as_dict(self) -> dict:
        return {s: getattr(self, s) for s in SECTIONS}


def _line_of(text: str, section: str | None, key: str | None) -> int | None:
    """Line (1-based) of `key` in `[section]` of the TOML text, or of the section header; None if not found."""
    current, header_line = None, None
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        m = re.match(r"^\[\s*([A-Za-z0-9_.-]+)\s*\]", line)
        if m:
            current = m.group(1)
            if current == section:
                header_line = number
                if key is None:
                    return number
            continue
        if current == section and key is not None and re.match(rf"^{re.escape(key)}\s*=", line):
            return number
    return header_line


class _Checker:
    def __init__(self, text: str, source: str):
        self.text, self.source = text, source

    def fail(self, section, key, message):
        line = _line_of(self.text, section, key)
        where = f"{self.source}:{line}" if line else self.source
        name = f"[{section}] {key}" if key else f"[{section}]"
        raise RunFileError(f"{where}: {name}: {message}", section, key, line)

    def value(self, section, key, kind, v, n):
        def number(x):
            return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)

        if kind in ("float", "+float", "0+float"):
            if not number(v):
                self.fail(section, key, f"expected a finite number, got {v!r}")
            if kind == "+float" and not v > 0:
                self.fail(section, key, f"must be > 0, got {v!r}")
            if kind == "0+float" and not v >= 0:
                self.fail(section, key, f"must be >= 0, got {v!r}")
            return float(v)
        if kind == "int+":
            if not isinstance(v, int) or isinstance(v, bool) or v < 1:
                self.fail(section, key, f"expected a positive integer, got {v!r}")
            return v
        if kind == "bool":
            if not isinstance(v, bool):
                self.fail(section, key, f"expected true or false, got {v!r}")
            return v
        if kind == "str":
            if not isinstance(v, str):
                self.fail(section, key, f"expected a string, got {v!r}")
            return v
        if kind.startswith("str:"):
            allowed = kind[4:].split("|")
            if v not in allowed:
                self.fail(section, key, f"got {v!r}; allowed values: {', '.join(allowed)}")
            return v
        if kind.startswith("list:"):
            allowed = kind[5:].split("|")
            if not isinstance(v, list) or any(x not in allowed for x in v):
                self.fail(section, key, f"expected a list of {', '.join(allowed)}, got {v!r}")
            return v
        if kind in ("vec2", "vecn"):
            size = 2 if kind == "vec2" else n
            if not isinstance(v, list) or not all(number(x) for x in v) or (size is not None and len(v) != size):
                self.fail(section, key, f"expected a list of {size or 'n'} finite numbers, got {v!r}")
            return [float(x) for x in v]
        if kind == "points":
            if (not isinstance(v, list) or len(v) < 2
                    or not all(isinstance(p, list) and len(p) == 2 and all(number(x) for x in p) for p in v)):
                self.fail(section, key, f"expected a list of at least two [x, y] points, got {v!r}")
            return [[float(x) for x in p] for p in v]
        if kind == "friction":
            if number(v):
                return float(v)
            if isinstance(v, list) and len(v) == n and all(number(x) for x in v):
                return [float(x) for x in v]
            if (isinstance(v, list) and len(v) == n
                    and all(isinstance(r, list) and len(r) == n and all(number(x) for x in r) for r in v)):
                return [[float(x) for x in r] for r in v]
            self.fail(section, key, f"expected a number, a list of n = {n} numbers or an n x n matrix, got {v!r}")
        raise AssertionError(kind)

    def section(self, name, given, schema, n, skip=()):
        unknown = [k for k in given if k not in schema and k not in skip]
        if unknown:
            allowed = ", ".join([*skip, *schema])
            self.fail(name, unknown[0], f"unknown key; allowed keys: {allowed}")
        out = {}
        for key, (kind, default) in schema.items():
            if key in given:
                out[key] = self.value(name, key, kind, given[key], n)
            elif default is not None:
                out[key] = default
        return out


def _arm_size(check: _Checker, arm: dict) -> int:
    if "L" in arm:
        if not isinstance(arm["L"], list) or not arm["L"]:
            check.fail("arm", "L", f"expected a non-empty list of link lengths, got {arm['L']!r}")
        return len(arm["L"])
    if arm.get("preset") == "line5r":
        return 5
    if arm.get("preset") == "path4r":
        return 4
    if "n" in arm:
        return check.value("arm", "n", "int+", arm["n"], None)
    check.fail("arm", None, "give either L, Lc, m, I or preset = \"uniform\" with n")


def loads(text: str, source: str = "<run>") -> Run:
    """Parse and check a run file's text; `source` names it in error messages."""
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise RunFileError(f"{source}: not valid TOML: {e}") from None
    check = _Checker(text, source)
    unknown = [k for k in raw if k not in SECTIONS]
    if unknown:
        raise RunFileError(f"{source}:{_line_of(text, unknown[0], None) or '?'}: unknown section [{unknown[0]}]; "
                           f"allowed sections: {', '.join(SECTIONS)}")
    for s in SECTIONS:
        if s in raw and not isinstance(raw[s], dict):
            raise RunFileError(f"{source}: {s} must be a [{s}] table")
    arm_raw = raw.get("arm", {})
    n = _arm_size(check, arm_raw)
    arm = check.section("arm", arm_raw, COMMON["arm"], n)
    if "L" in arm:
        missing = [k for k in ("Lc", "m", "I") if k not in arm]
        if missing:
            check.fail("arm", None, f"L is given, so Lc, m and I are needed too; missing {', '.join(missing)}")
    arm["n"] = n

    task_raw = raw.get("task", {"kind": "none"})
    kind = check.value("task", "kind", "str:" + "|".join(TASKS), task_raw.get("kind", "none"), n)
    task = {"kind": kind, **check.section("task", task_raw, TASKS[kind], n, skip=("kind",))}
    for key in TASK_REQUIRED.get(kind, ()):
        if key not in task:
            check.fail("task", None, f"a {kind} task needs {key}")

    ctrl_raw = raw.get("controller", {"kind": "pseudoinverse"})
    ckind = check.value("controller", "kind", "str:" + "|".join(CONTROLLERS), ctrl_raw.get("kind", "pseudoinverse"),
                        n)
    controller = {"kind": ckind, **check.section("controller", ctrl_raw, CONTROLLERS[ckind], n, skip=("kind",))}
    for key in CONTROLLER_REQUIRED.get(ckind, ()):
        if key not in controller:
            check.fail("controller", None, f"the {ckind} controller needs {key}")
    if controller.get("criterion") == "joint_limits" and not ("q_min" in controller and "q_max" in controller):
        check.fail("controller", "criterion", "joint_limits needs q_min and q_max")
    if ckind not in ("pd_gravity", "computed_torque") and kind == "none":
        check.fail("controller", "kind", f"{ckind} follows a task; give a [task] (kind = point, line, circle, path)")

    initial = check.section("initial", raw.get("initial", {}), COMMON["initial"], n)
    initial.setdefault("q", [0.0] * n)
    initial.setdefault("qd", [0.0] * n)
    solver = check.section("solver", raw.get("solver", {}), COMMON["solver"], n)
    output = check.section("output", raw.get("output", {}), COMMON["output"], n)
    return Run(arm, task, controller, initial, solver, output, source)


def load(path) -> Run:
    """Read and check a run file."""
    with open(path, encoding="utf-8") as f:
        return loads(f.read(), str(path))


def example(name: str) -> Run:
    """One of the embedded runs: 'line5r' (the paper's Fig. 2) or 'path4r' (Fig. 3)."""
    names = sorted(p.name[:-5] for p in resources.files("nrplanar.runs").iterdir() if p.name.endswith(".toml"))
    if name not in names:
        raise RunFileError(f"example: got {name!r}; allowed values: {', '.join(names)}")
    return loads(resources.files("nrplanar.runs").joinpath(name + ".toml").read_text(), f"example {name}")


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {v!r} to TOML")


def dumps(run: Run) -> str:
    """The run as TOML text that :func:`loads` reads back to an equal Run."""
    lines = []
    for s in SECTIONS:
        lines.append(f"[{s}]")
        lines += [f"{k} = {_toml_value(v)}" for k, v in getattr(run, s).items()]
        lines.append("")
    return "\n".join(lines)


# From a checked run to a simulation -----------------------------------------------------------------------------
PRESETS = {
    "uniform": dict(length=1.0, mass=1.0, friction=0.0, m_load=0.0),
    # the paper's Fig. 2 arm: five 0.4 m, 2 kg links, friction 0.1 N m s/rad, a 0.5 kg load
    "line5r": dict(length=0.4, mass=2.0, friction=0.1, m_load=0.5),
    # the paper's Fig. 3 arm: four 0.45 m, 1 kg links
    "path4r": dict(length=0.45, mass=1.0, friction=0.0, m_load=0.0),
}
CONTROLLER_CLASSES = {"pd_gravity": "PdGravityControl", "computed_torque": "ComputedTorqueControl",
                      "pseudoinverse": "PseudoinverseControl", "damped_least_squares": "DampedLeastSquaresControl",
                      "operational_space": "OperationalSpaceControl", "minimum_torque": "MinimumTorqueControl",
                      "clik": "ClikControl"}
CRITERIA = {"manipulability": "Manipulability", "condition_number": "ConditionNumber",
            "dynamic_manipulability": "DynamicManipulability"}


def example_arm(name: str):
    """The arm of one of the paper's examples: 'line5r' (Fig. 2: five 0.4 m, 2 kg rods, B = 0.1 N m s/rad, 0.5 kg
    load) or 'path4r' (Fig. 3: four 0.45 m, 1 kg rods)."""
    sizes = {"line5r": 5, "path4r": 4}
    if name not in sizes:
        raise ValueError(f"example_arm: got {name!r}; allowed values: {', '.join(sizes)}")
    return build_model({"preset": name, "n": sizes[name], "g0": 9.81})


def build_model(arm: dict):
    """The nrplanar.Model of an [arm] section."""
    from . import _nrplanar

    if "L" in arm:
        return _nrplanar.Model(arm["L"], arm["Lc"], arm["m"], arm["I"], B=arm.get("B"),
                               m_load=arm.get("m_load", 0.0), g0=arm["g0"])
    params = {**PRESETS[arm.get("preset", "uniform")], **{k: arm[k] for k in PRESETS["uniform"] if k in arm}}
    return _nrplanar.Model.uniform(arm["n"], g0=arm["g0"], **params)


def build_task(task: dict, model, q0):
    """The built-in task of a [task] section (None for kind = "none")."""
    from . import _nrplanar

    kind = task["kind"]
    if kind == "point":
        return _nrplanar.PointTask(task["position"])
    if kind == "line":
        start = task.get("start")
        if start is None:
            start = _nrplanar.kinmodel(model, q0, [0.0] * model.n)[0]
        return _nrplanar.LineTask(start, task["end"], T=task["duration"], t0=task["t_start"])
    if kind == "circle":
        return _nrplanar.CircleTask(task["center"], task["radius"], omega=task["omega"], theta0=task["phase"],
                                    t0=task["t_start"])
    if kind == "path":
        return _nrplanar.SplinePathTask(task["points"], v=task["velocity"], t_ramp=task["ramp"], t0=task["t_start"])
    return None


def build_controller(controller: dict, model):
    """The built-in controller of a [controller] section."""
    from . import _nrplanar

    keys = {k: v for k, v in controller.items() if k not in ("kind", "criterion", "q_min", "q_max")}
    criterion = controller.get("criterion", "none")
    if criterion == "joint_limits":
        keys["criterion"] = _nrplanar.JointLimitDistance(controller["q_min"], controller["q_max"])
    elif criterion != "none":
        keys["criterion"] = getattr(_nrplanar, CRITERIA[criterion])(model)
    return getattr(_nrplanar, CONTROLLER_CLASSES[controller["kind"]])(model, **keys)


def initial_configuration(model, initial: dict):
    """q of the [initial] section; with x given, Newton steps from q move the tip onto x (to 1e-13 m)."""
    import numpy as np

    from . import _nrplanar

    q = np.array(initial["q"], dtype=float)
    if "x" not in initial:
        return q
    target = np.array(initial["x"])
    for _ in range(100):
        x, J, _ = _nrplanar.kinmodel(model, q, np.zeros(model.n))
        if np.linalg.norm(target - x) < 1e-13:
            return q
        q = q + np.linalg.pinv(J) @ (target - x)
    raise RunFileError(f"[initial] x: the arm cannot reach {initial['x']} from q = {initial['q']}")


def simulate_run(run: Run, observer=None, progress=None):
    """Build the arm, task and controller of a run and simulate it; returns a Result whose metadata holds the run.

    Without t_end the run lasts as long as the task's motion. A kinematic controller (clik) integrates q only.
    `observer` and `progress` are passed on to :func:`nrplanar.simulate` (live displays, Pause and Stop; a bar)."""
    from .simulation import simulate

    model = build_model(run.arm)
    q0 = initial_configuration(model, run.initial)
    task = build_task(run.task, model, q0)
    controller = build_controller(run.controller, model)
    s = run.solver
    t_end = s.get("t_end") or (task.duration if task is not None else 0.0)
    if not t_end > 0:
        raise RunFileError(f"{run.source}: [solver] t_end: needed, since the task has no end of its own")
    options = {k: s[k] for k in ("method", "rtol", "atol", "dt", "max_step", "max_steps", "control_period")}
    kinematic = controller.kinematic
    result = simulate(model, controller, task, t_end, q0, None if kinematic else run.initial["qd"], observer=observer,
                      progress=progress, **options)
    result.meta["run"] = run.as_dict()
    return result


def write_outputs(run: Run, result, out_dir=None) -> list:
    """Write what the [output] section asks for (results, the figure, the animation) into `out_dir` (default: the
    section's dir); every file goes through a temporary name, so a failure leaves no half-written file."""
    out = run.output
    folder = os.fspath(out_dir if out_dir is not None else out["dir"])
    base = os.path.join(folder, out["name"])
    written = [result.save(f"{base}.{fmt}") for fmt in out["formats"]]
    if out["figure"]:
        import matplotlib

        matplotlib.use("Agg")
        if run.task["kind"] == "path":
            result.plot_trajectory(f"{base}.png", points=run.task["points"])
        else:
            result.plot(f"{base}.png")
        written.append(f"{base}.png")
    if out["animation"] != "none":
        path = f"{base}.{out['animation']}"
        result.animate(path, fps=out["fps"])
        written.append(path)
    return written
