"""The state of the simulation window apart from its widgets: field values, presets, validation, run files.

Every field holds the string a user types, under a field id:

    arm.n, arm.L.<i>, arm.Lc.<i>, arm.m.<i>, arm.I.<i> (link i = 1..n), arm.friction, arm.m_load, arm.g0
    initial.q, initial.qd, initial.x
    task.kind, task.<kind>.<key>, task.path.points.<i>.x / .y (point i = 1..)
    controller.kind, controller.<kind>.<key>
    solver.<key>, playback.speed

:meth:`Form.validate` returns ``{field_id: reason}``: first what does not parse, then what the run file checks
(:mod:`nrplanar.runfile`) and the model, task and controller constructors reject, mapped back to the field.
:meth:`Form.to_run` builds the same :class:`~nrplanar.runfile.Run` as the command line reads, so a setup saved
from the window is an ordinary run file.
"""

from __future__ import annotations

import copy
import math
import re

import numpy as np

from .. import runfile
from ..result import model_meta

LINK_KEYS = ("L", "Lc", "m", "I")
TASK_KINDS = tuple(runfile.TASKS)
CONTROLLER_KINDS = tuple(runfile.CONTROLLERS)
SOLVER_KEYS = tuple(runfile.COMMON["solver"])
EXAMPLES = ("line5r", "path4r")
ARM_PRESETS = tuple(runfile.PRESETS)
# Whole setups offered beside the embedded examples: a uniform n-R arm drawing a circle.
UNIFORM_RUN = """
[arm]
preset = "uniform"
n = {n}
[task]
kind = "circle"
center = [{cx}, 0.5]
radius = 0.4
omega = 1.5707963267948966
[controller]
kind = "pseudoinverse"
null_damping = 2.0
[initial]
x = [{x0}, 0.5]
q = {q}
[solver]
t_end = 4.0
dt = 0.01
[output]
name = "uniform{n}r"
"""
# Round path points clicked on the task plane to a millimetre: a click is no more precise than that.
CLICK_DIGITS = 3
DEFAULT_SPEED = "1.0"
GENERAL = "run"  # the id of an error that belongs to no single field


def fmt(x) -> str:
    """A number as the shortest string that reads back to the same float (so a form round-trips exactly)."""
    x = float(x)
    return str(int(x)) + ".0" if x.is_integer() and abs(x) < 1e15 else repr(x)


def fmt_vector(v) -> str:
    """Numbers as the field of a vector: "1.4, -0.5"."""
    return ", ".join(fmt(x) for x in v)


def fmt_friction(B) -> str:
    """A friction matrix as a number (a multiple of the identity), n numbers (diagonal) or rows of a matrix."""
    B = np.asarray(B, dtype=float)
    if B.ndim < 2:
        return fmt(B) if B.ndim == 0 else fmt_vector(B)
    diagonal = np.diag(B)
    if np.array_equal(B, np.diag(diagonal)):
        return fmt(diagonal[0]) if np.all(diagonal == diagonal[0]) else fmt_vector(diagonal)
    return "; ".join(fmt_vector(row) for row in B)


def parse_number(text: str) -> float:
    """A finite number from a field; ValueError with the reason otherwise."""
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"not a number: {text.strip()!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"not a finite number: {text.strip()!r}")
    return value


def parse_vector(text: str) -> list:
    """Numbers separated by commas or spaces, with or without brackets: "1.4, -0.5" or "[1.4 -0.5]"."""
    items = [s for s in re.split(r"[,\s]+", text.strip().strip("[]")) if s]
    if not items:
        raise ValueError("expected numbers separated by commas")
    return [parse_number(s) for s in items]


def parse_friction(text: str):
    """A number, n numbers (a diagonal) or matrix rows separated by ';' (as :func:`fmt_friction` writes)."""
    if ";" in text:
        return [parse_vector(row) for row in text.split(";")]
    values = parse_vector(text)
    return values[0] if len(values) == 1 else values


def parse_value(kind: str, text: str):
    """The value of a run-file key of schema `kind` (see :mod:`nrplanar.runfile`) from the text of a field."""
    text = text.strip()
    if kind in ("float", "+float", "0+float"):
        return parse_number(text)
    if kind == "int+":
        try:
            return int(text)
        except ValueError:
            raise ValueError(f"not a whole number: {text!r}") from None
    if kind in ("vec2", "vecn"):
        return parse_vector(text)
    if kind == "friction":
        return parse_friction(text)
    if kind.startswith("str"):
        return text
    raise AssertionError(kind)


def value_text(value) -> str:
    """The field string of a run-file value."""
    if isinstance(value, str):
        return value
    if isinstance(value, int) and not isinstance(value, bool):
        return str(value)
    if isinstance(value, list):
        return fmt_vector(value)
    return fmt(value)


class Form:
    """The window's state as field strings; build with :meth:`from_run` or :meth:`example`."""

    def __init__(self):
        self.values: dict[str, str] = {}
        self.n = 0
        self.points: list[list[str]] = []
        # The arm section the table was filled from (a preset): written back as such while the table still
        # holds exactly that arm, so an example read into the form writes out as the same run.
        self.arm_preset: dict | None = None
        self.output: dict = {key: copy.deepcopy(default) for key, (k, default) in runfile.COMMON["output"].items()}
        for kind, schema in runfile.TASKS.items():
            for key, (k, default) in schema.items():
                self.values[f"task.{kind}.{key}"] = "" if default is None else value_text(default)
        for kind, schema in runfile.CONTROLLERS.items():
            for key, (k, default) in schema.items():
                self.values[f"controller.{kind}.{key}"] = "" if default is None else value_text(default)
        for key, (k, default) in runfile.COMMON["solver"].items():
            self.values[f"solver.{key}"] = "" if default is None else value_text(default)
        self.values.update({"task.kind": "none", "controller.kind": "pseudoinverse", "initial.q": "",
                            "initial.qd": "", "initial.x": "", "playback.speed": DEFAULT_SPEED})

    # presets and run files ----------------------------------------------------------------------------------
    @classmethod
    def example(cls, name: str) -> "Form":
        """A form holding a whole setup: an embedded example ("line5r", "path4r") or "uniform" (a uniform 3-R
        arm drawing a circle)."""
        form = cls()
        form.from_run(uniform_run(3) if name == "uniform" else runfile.example(name))
        return form

    def from_run(self, run: runfile.Run) -> None:
        """Fill every field from a checked run (the playback speed is kept: it is not part of a run file)."""
        self._fill_arm({k: v for k, v in run.arm.items() if k != "g0"} if "preset" in run.arm else None,
                       runfile.build_model(run.arm))
        initial = run.initial
        self.values["initial.q"] = fmt_vector(initial["q"])
        self.values["initial.qd"] = fmt_vector(initial["qd"])
        self.values["initial.x"] = fmt_vector(initial["x"]) if "x" in initial else ""
        kind = run.task["kind"]
        self.values["task.kind"] = kind
        for key, value in run.task.items():
            if key == "points":
                self.points = [[fmt(x), fmt(y)] for x, y in value]
            elif key != "kind":
                self.values[f"task.{kind}.{key}"] = value_text(value)
        for key in runfile.TASKS[kind]:
            if key not in run.task and key != "points":
                self.values[f"task.{kind}.{key}"] = ""
        ckind = run.controller["kind"]
        self.values["controller.kind"] = ckind
        for key in runfile.CONTROLLERS[ckind]:
            self.values[f"controller.{ckind}.{key}"] = value_text(run.controller[key]) if key in run.controller \
                else ""
        for key in SOLVER_KEYS:
            self.values[f"solver.{key}"] = value_text(run.solver[key]) if key in run.solver else ""
        self.output = copy.deepcopy(run.output)

    def apply_arm_preset(self, name: str, *, n: int | None = None) -> None:
        """Put a preset arm (runfile.PRESETS: "uniform" with n links, "line5r", "path4r") into the table."""
        arm = {"preset": name, **({"n": n or self.n or 3} if name == "uniform" else {})}
        self._fill_arm(arm, _arm_model(arm))

    def _fill_arm(self, preset: dict | None, model) -> None:
        meta = model_meta(model)
        self.arm_preset = copy.deepcopy(preset)
        old_n, self.n = self.n, model.n
        for key in list(self.values):
            if re.match(r"arm\.(L|Lc|m|I)\.\d+$", key):
                del self.values[key]
        for key in LINK_KEYS:
            for i, v in enumerate(meta[key], 1):
                self.values[f"arm.{key}.{i}"] = fmt(v)
        self.values["arm.n"] = str(model.n)
        self.values["arm.friction"] = fmt_friction(meta["B"])
        self.values["arm.m_load"] = fmt(meta["m_load"])
        self.values["arm.g0"] = fmt(meta["g0"])
        if old_n != model.n:
            self._resize_vectors(old_n)

    def set_n(self, n: int) -> None:
        """Give the arm n links: new links copy the last one, joint vectors are padded with zeros or cut."""
        if n < 1:
            raise ValueError(f"n must be >= 1, got {n}")
        old_n = self.n
        for key in LINK_KEYS:
            for i in range(old_n + 1, n + 1):
                self.values[f"arm.{key}.{i}"] = self.values.get(f"arm.{key}.{old_n}", "1.0")
            for i in range(n + 1, old_n + 1):
                del self.values[f"arm.{key}.{i}"]
        self.n = n
        self.values["arm.n"] = str(n)
        self._resize_vectors(old_n)

    def _resize_vectors(self, old_n: int) -> None:
        """Joint-space vectors (q0, qd0, q_ref, joint limits) follow n, as far as they parse."""
        ids = ["initial.q", "initial.qd"] + [f"controller.{kind}.{key}" for kind, schema in runfile.CONTROLLERS.items()
                                             for key, (k, _) in schema.items() if k == "vecn"]
        for field in ids:
            text = self.values.get(field, "")
            try:
                v = parse_vector(text) if text.strip() else None
            except ValueError:
                continue
            if v is not None and len(v) == old_n:
                self.values[field] = fmt_vector((v + [0.0] * self.n)[: self.n])
        if friction := self.values.get("arm.friction"):
            try:
                B = parse_friction(friction)
            except ValueError:
                return
            if isinstance(B, list) and not isinstance(B[0], list):
                self.values["arm.friction"] = fmt_vector((B + [B[-1]] * self.n)[: self.n])

    # path points ----------------------------------------------------------------------------------------------
    def add_point(self, x, y) -> int:
        """Append a path point (numbers or strings); returns its index (1-based, as in the field ids)."""
        self.points.append([v if isinstance(v, str) else fmt(round(float(v), CLICK_DIGITS)) for v in (x, y)])
        return len(self.points)

    def remove_point(self, index: int) -> None:
        """Remove path point `index` (1-based)."""
        del self.points[index - 1]

    def click(self, x: float, y: float) -> str:
        """A click on the task plane at (x, y) [m]: adds a path point (path task), or moves the point, the line's
        end or the circle's centre. Returns the id of the field that changed."""
        kind = self.values["task.kind"]
        if kind == "path":
            return f"task.path.points.{self.add_point(x, y)}"
        key = {"point": "position", "line": "end", "circle": "center"}.get(kind)
        if key is None:
            raise ValueError("this task has nothing to place: choose point, line, circle or path")
        field = f"task.{kind}.{key}"
        self.values[field] = fmt_vector([round(float(v), CLICK_DIGITS) for v in (x, y)])
        return field

    # checking and building the run ------------------------------------------------------------------------------
    def _parse(self):
        """The run's sections as a raw dict from the field strings, and {field_id: reason} for what fails."""
        errors, raw = {}, {s: {} for s in ("arm", "task", "controller", "initial", "solver")}

        def take(field, kind, required, text=None):
            text = self.values.get(field, "") if text is None else text
            if not text.strip():
                if required:
                    errors[field] = "a value is needed"
                return None
            try:
                return parse_value(kind, text)
            except ValueError as e:
                errors[field] = str(e)
                return None

        arm = raw["arm"]
        for key in LINK_KEYS:
            arm[key] = [take(f"arm.{key}.{i}", "float", True) for i in range(1, self.n + 1)]
        arm["B"] = take("arm.friction", "friction", True)
        arm["m_load"] = take("arm.m_load", "0+float", True)
        arm["g0"] = take("arm.g0", "float", True)
        for key in ("q", "qd", "x"):
            if (v := take(f"initial.{key}", "vecn", key == "q")) is not None:
                raw["initial"][key] = v
        kind = self.values["task.kind"]
        raw["task"]["kind"] = kind
        for key, (k, default) in runfile.TASKS[kind].items():
            if key == "points":
                raw["task"]["points"] = [[take(f"task.path.points.{i}.{c}", "float", True, text)
                                          for c, text in zip("xy", point)]
                                         for i, point in enumerate(self.points, 1)]
                if len(self.points) < 2:
                    errors["task.path.points"] = "a path needs at least two points"
                continue
            required = default is not None or key in runfile.TASK_REQUIRED.get(kind, ())
            if (v := take(f"task.{kind}.{key}", k, required)) is not None:
                raw["task"][key] = v
        ckind = self.values["controller.kind"]
        raw["controller"]["kind"] = ckind
        for key, (k, default) in runfile.CONTROLLERS[ckind].items():
            required = default is not None or key in runfile.CONTROLLER_REQUIRED.get(ckind, ())
            if (v := take(f"controller.{ckind}.{key}", k, required)) is not None:
                raw["controller"][key] = v
        for key, (k, default) in runfile.COMMON["solver"].items():
            if (v := take(f"solver.{key}", k, default is not None)) is not None:
                raw["solver"][key] = v
        return raw, errors

    def _sections(self, raw: dict) -> dict:
        """The sections to write: the arm as its preset while the table holds exactly the preset's arm."""
        sections = {**copy.deepcopy(raw), "output": copy.deepcopy(self.output)}
        if self.arm_preset is not None:
            preset = {**self.arm_preset, "g0": raw["arm"]["g0"]}
            try:
                same = model_meta(_arm_model(preset)) == model_meta(_arm_model(raw["arm"]))
            except (ValueError, TypeError):
                same = False
            if same:
                sections["arm"] = preset
        return sections

    def _check(self, sections: dict) -> runfile.Run:
        """The Run of the sections, checked by runfile and by building the model, task and controller; raises
        FieldError naming the field."""
        kind, ckind = sections["task"]["kind"], sections["controller"]["kind"]
        try:
            run = runfile.loads(_toml(sections), "form")
        except runfile.RunFileError as e:
            raise FieldError(self._field_of(e.section, e.key, kind, ckind), _reason(e)) from None
        try:
            model = runfile.build_model(run.arm)
        except (ValueError, TypeError) as e:
            raise FieldError(*_arm_field(str(e))) from None
        try:
            q0 = runfile.initial_configuration(model, run.initial)
        except runfile.RunFileError as e:
            raise FieldError("initial.x", _reason(e)) from None
        try:
            task = runfile.build_task(run.task, model, q0)
        except (ValueError, TypeError) as e:
            field = "task.path.points" if kind == "path" else f"task.{kind}.{_first_key(str(e), runfile.TASKS[kind])}"
            raise FieldError(field, str(e)) from None
        try:
            runfile.build_controller(run.controller, model)
        except (ValueError, TypeError) as e:
            key = _first_key(str(e), runfile.CONTROLLERS[ckind])
            raise FieldError(f"controller.{ckind}.{key}" if key else "controller.kind", str(e)) from None
        if "t_end" not in run.solver and (task is None or not task.duration > 0):
            raise FieldError("solver.t_end", "needed, since the task has no end of its own")
        return run

    @staticmethod
    def _field_of(section, key, kind, ckind) -> str:
        if section == "arm":
            if key in LINK_KEYS:
                return f"arm.{key}.1"
            return {"B": "arm.friction", "m_load": "arm.m_load", "g0": "arm.g0"}.get(key, "arm.n")
        if section == "task":
            return f"task.{kind}.{key}" if key and key != "kind" else "task.kind"
        if section == "controller":
            return f"controller.{ckind}.{key}" if key and key != "kind" else "controller.kind"
        if section in ("initial", "solver") and key:
            return f"{section}.{key}"
        return GENERAL

    def validate(self) -> dict:
        """{field_id: reason} of what blocks a run: parse errors of each field, else the first semantic one."""
        raw, errors = self._parse()
        try:
            speed = parse_number(self.values.get("playback.speed", ""))
            if not speed > 0:
                errors["playback.speed"] = f"must be > 0, got {speed!r}"
        except ValueError as e:
            errors["playback.speed"] = str(e)
        if any(not k.startswith("playback.") for k in errors):
            return errors
        try:
            self._check(self._sections(raw))
        except FieldError as e:
            errors[e.field] = e.reason
        return errors

    def to_run(self) -> runfile.Run:
        """The checked run of the form; raises FieldError (a ValueError naming the field) if something is wrong."""
        raw, errors = self._parse()
        if errors:
            field, reason = next(iter(errors.items()))
            raise FieldError(field, reason)
        return self._check(self._sections(raw))

    def dumps(self) -> str:
        """The setup as run-file text (what Save writes; :func:`nrplanar.runfile.load` reads it)."""
        return runfile.dumps(self.to_run())

    @property
    def speed(self) -> float:
        """Playback speed: simulated seconds per wall-clock second."""
        return parse_number(self.values["playback.speed"])

    def preview(self):
        """(model, q0, task) of the form for drawing, as far as they build; None for what does not."""
        raw, _ = self._parse()
        model = q0 = task = None
        sections = self._sections(raw)
        try:
            run = runfile.loads(_toml({"arm": sections["arm"], "initial": raw["initial"], "task": _PLACEHOLDER}))
            model = runfile.build_model(run.arm)
            q0 = runfile.initial_configuration(model, run.initial)
            if raw["task"]["kind"] != "none":
                task = runfile.build_task(runfile.loads(_toml({"arm": sections["arm"], "task": raw["task"]})).task,
                                          model, q0)
        except (ValueError, TypeError):
            pass
        return model, q0, task


class FieldError(ValueError):
    """A form that cannot make a run: `field` is the field id, `reason` what is wrong with it."""

    def __init__(self, field: str, reason: str):
        super().__init__(f"{field}: {reason}")
        self.field, self.reason = field, reason


def uniform_run(n: int) -> runfile.Run:
    """A uniform n-R arm (1 m, 1 kg links) drawing a circle in front of it under the pseudoinverse control."""
    cx = 0.6 * n
    q = [0.9] + [-0.9 / max(n - 1, 1)] * (n - 1) if n > 1 else [0.4]
    return runfile.loads(UNIFORM_RUN.format(n=n, cx=fmt(cx), x0=fmt(cx + 0.4), q=f"[{fmt_vector(q)}]"),
                         f"uniform {n}-R")


# A stand-in task for checking an arm alone: a run file without a task needs a joint-space controller.
_PLACEHOLDER = {"kind": "point", "position": [0.0, 0.0]}


def _arm_model(arm: dict):
    """The Model of an [arm] section, checked by runfile."""
    return runfile.build_model(runfile.loads(_toml({"arm": arm, "task": _PLACEHOLDER}), "form").arm)


def _toml(sections: dict) -> str:
    """Run-file text of raw sections (runfile.dumps writes any dict of plain values)."""
    full = {s: sections.get(s, {}) for s in runfile.SECTIONS}
    return runfile.dumps(runfile.Run(**full))


def _reason(e: runfile.RunFileError) -> str:
    """The message of a RunFileError without the file, line and key in front of it."""
    name = f"[{e.section}] {e.key}" if e.key else f"[{e.section}]"
    text = str(e)
    return text.split(f"{name}: ", 1)[1] if f"{name}: " in text else text


def _arm_field(message: str):
    """The field of a Model constructor's error, such as "L[2]: must be > 0" or "B[1,0]: B must be symmetric"."""
    m = re.match(r"\s*(\w+)\[(\d+)", message)
    if m and m.group(1) in LINK_KEYS:
        return f"arm.{m.group(1)}.{int(m.group(2)) + 1}", message.split(": ", 1)[-1]
    if m and m.group(1) == "B":
        return "arm.friction", message.split(": ", 1)[-1]
    return "arm.friction" if message.startswith("B") else "arm.n", message


def _first_key(message: str, schema: dict) -> str | None:
    """The schema key a constructor's error message starts with, if any."""
    m = re.match(r"\s*(\w+)", message)
    return m.group(1) if m and m.group(1) in schema else None
