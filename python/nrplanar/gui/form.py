"""The state of the simulation window apart from its widgets: field values, presets, validation, the run.

Every field holds the string a user types, under a field id made from the catalog's tables:

    arm.n, arm.<v>.<i> for the arm's per-link vectors (link i = 1..n), arm.<key> for the rest (B, m_load, g0)
    initial.<key>                           the fields of nrplanar.schema.INITIAL
    task.kind, task.<kind>.<key>            the fields of the task's C++ table; a list of points is a table,
                                            task.<kind>.<key>.<i>.x / .y (point i = 1..)
    controller.kind, controller.<kind>.<key>, and for the criterion controller.<kind>.criterion.kind and
                                            controller.<kind>.criterion.<key> (the criterion's own fields)
    limits.on, limits.<key>                 whether the run has [limits], and the fields of Limits
    obstacle.<i>.kind, obstacle.<i>.<key>   the [[obstacle]] tables (i = 1..), each its kind's fields; a polygon's
                                            vertices as "x, y; x, y; ..."
    collision.on, collision.<key>           whether the run has [collision], and the fields of Collision
    contact.on, contact.<key>               whether the run has [contact], and the fields of Contact
    force_sensor.on, force_sensor.<key>     whether the run has [force_sensor], and the fields of ForceSensor
    solver.<key>                            the fields of SolverOptions
    playback.speed

:meth:`Form.validate` returns ``{field_id: reason}``: first what does not parse, then what the run-file schema and
the constructors reject, mapped to the field through the error's section, key and index (never its text).
:meth:`Form.build` gives the checked run and the objects to simulate, built once; :meth:`Form.to_run` the run
alone, so that a setup saved from the window is an ordinary run file.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import re

import numpy as np

from .. import arms, build, catalog, runfile, schema

ARM_LINKS = catalog.entry("arm", "links")
# the per-link vectors of the arm (a table with a row per link) and its other fields
LINK_KEYS = tuple(f.name for f in ARM_LINKS.fields if f.type == "joints")
ARM_KEYS = tuple(f.name for f in ARM_LINKS.fields if f.type != "joints")
TASK_KINDS = ("none", *catalog.names("task"))
CONTROLLER_KINDS = tuple(catalog.names("controller"))
CRITERIA = ("none", *catalog.names("criterion"))
SOLVER_FIELDS = catalog.entry("solver", "solver").fields
OBSTACLE_KINDS = tuple(catalog.names("obstacle"))
# the sections a run may have or not (a window flag <section>.on), each one kind's table
SWITCHED = {s: catalog.entry(s, s) for s in schema.OPTIONAL}
EXAMPLES = tuple(runfile.examples())
ARM_PRESETS = ("uniform", *arms.EXAMPLES)
# A whole setup offered beside the embedded examples: a uniform n-R arm drawing a circle.
UNIFORM_RUN = """
[arm]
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
# Round points clicked on the task plane to a millimetre: a click is no more precise than that.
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


def fmt_matrix(B) -> str:
    """A matrix as a number (a multiple of the identity), n numbers (a diagonal) or rows separated by ';'."""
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


def parse_matrix(text: str):
    """A number, n numbers (a diagonal) or matrix rows separated by ';' (as :func:`fmt_matrix` writes)."""
    if ";" in text:
        return [parse_vector(row) for row in text.split(";")]
    values = parse_vector(text)
    return values[0] if len(values) == 1 else values


def parse_value(f: catalog.Field, text: str):
    """The value of field `f` (of the catalog's or the schema's tables) from the text of its entry."""
    text = text.strip()
    if f.type == "number":
        return parse_number(text)
    if f.type == "integer":
        try:
            return int(text)
        except ValueError:
            raise ValueError(f"not a whole number: {text!r}") from None
    if f.type == "flag":
        if text.lower() not in ("true", "false"):
            raise ValueError(f"expected true or false, got {text!r}")
        return text.lower() == "true"
    if f.type in ("point", "joints", "numbers"):
        return parse_vector(text)
    if f.type == "matrix":
        return parse_matrix(text)
    if f.type == "points":
        return [parse_vector(row) for row in text.split(";")]
    if f.type == "obstacles":  # a kind's own obstacles, kept as the run file gave them (JSON tables)
        return json.loads(text)
    return text  # choice, text


def value_text(value) -> str:
    """The field string of a run-file value."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return value
    if isinstance(value, int):
        return str(value)
    if isinstance(value, (list, tuple)) and value and isinstance(value[0], dict):  # obstacle tables
        return json.dumps(value)
    if isinstance(value, (list, tuple)):
        return fmt_matrix(value) if value and isinstance(value[0], (list, tuple)) else fmt_vector(value)
    return fmt(value)


def _default_text(f: catalog.Field) -> str:
    return "" if f.default is None or f.default == [] else value_text(f.default)


def _points_field(kind: str):
    """The task's list of points (a table in the form), if it has one."""
    if kind == "none":
        return None
    return next((f for f in catalog.entry("task", kind).fields if f.type == "points"), None)


def _click_field(kind: str):
    """What a click on the task plane places: the task's first required point a run cannot take from the tip."""
    if kind == "none":
        return None
    return next((f for f in catalog.entry("task", kind).fields if f.type == "point" and f.required and not f.from_tip),
                None)


def _needed(f: catalog.Field) -> bool:
    """An empty entry is an error for a field that is required or has a value as its default; it leaves out a
    field whose default is "not given" (an optional vector)."""
    return f.required or f.default not in (None, [])


def _criterion_entry(name: str):
    return None if name == "none" else catalog.entry("criterion", name)


class Form:
    """The window's state as field strings; build with :meth:`from_run` or :meth:`example`."""

    def __init__(self):
        self.values: dict[str, str] = {}
        self.n = 0
        self.points: list[list[str]] = []
        # The arm section the table was filled from (a preset or a uniform arm): written back as such while the
        # table still holds exactly that arm, so that an example read into the form writes out as the same run.
        self.arm_preset: dict | None = None
        self.output: dict = {f.name: copy.deepcopy(f.default) for f in schema.OUTPUT}
        for kind in TASK_KINDS[1:]:
            for f in catalog.entry("task", kind).fields:
                if f.type != "points":
                    self.values[f"task.{kind}.{f.name}"] = _default_text(f)
        for kind in CONTROLLER_KINDS:
            for f in catalog.entry("controller", kind).fields:
                if f.type == "criterion":
                    self.values[f"controller.{kind}.criterion.kind"] = "none"
                    for name in CRITERIA[1:]:
                        for g in catalog.entry("criterion", name).fields:
                            self.values[f"controller.{kind}.criterion.{g.name}"] = _default_text(g)
                else:
                    self.values[f"controller.{kind}.{f.name}"] = _default_text(f)
        for f in SOLVER_FIELDS:
            self.values[f"solver.{f.name}"] = _default_text(f)
        for section, e in SWITCHED.items():
            self.values[f"{section}.on"] = "false"
            for f in e.fields:
                self.values[f"{section}.{f.name}"] = _default_text(f)
        self.obstacles = 0  # obstacle.1 .. obstacle.<obstacles>
        for f in schema.INITIAL:
            self.values[f"initial.{f.name}"] = ""
        self.values.update({"task.kind": "none", "controller.kind": "pseudoinverse", "playback.speed": DEFAULT_SPEED})

    # presets and run files ----------------------------------------------------------------------------------
    @classmethod
    def example(cls, name: str) -> "Form":
        """A form holding a whole setup: an embedded example ("line5r", "path4r") or "uniform" (a uniform 3-R
        arm drawing a circle)."""
        form = cls()
        form.from_run(uniform_run(3) if name == "uniform" else runfile.example(name))
        return form

    def from_run(self, run: schema.Run) -> None:
        """Fill every field from a checked run (the playback speed is kept: it is not part of a run file)."""
        self._fill_arm(run.arm if "L" not in run.arm else None, build.model(run.arm))
        for f in schema.INITIAL:
            self.values[f"initial.{f.name}"] = value_text(run.initial[f.name]) if f.name in run.initial else ""
        kind = run.task["kind"]
        self.values["task.kind"] = kind
        if kind != "none":
            for f in catalog.entry("task", kind).fields:
                value = run.task.get(f.name)
                if f.type == "points":
                    self.points = [[fmt(x), fmt(y)] for x, y in value]
                else:
                    self.values[f"task.{kind}.{f.name}"] = "" if value is None else value_text(value)
        ckind = run.controller["kind"]
        self.values["controller.kind"] = ckind
        for f in catalog.entry("controller", ckind).fields:
            value = run.controller.get(f.name)
            if f.type == "criterion":
                spec = {"kind": "none"} if value is None else ({"kind": value} if isinstance(value, str) else value)
                self.values[f"controller.{ckind}.criterion.kind"] = spec["kind"]
                for key, v in spec.items():
                    if key != "kind":
                        self.values[f"controller.{ckind}.criterion.{key}"] = value_text(v)
            else:
                self.values[f"controller.{ckind}.{f.name}"] = "" if value is None else value_text(value)
        for f in SOLVER_FIELDS:
            value = run.solver.get(f.name)
            self.values[f"solver.{f.name}"] = "" if value is None or value == [] else value_text(value)
        for section, e in SWITCHED.items():
            given = getattr(run, section)
            self.values[f"{section}.on"] = value_text(given is not None)
            for f in e.fields:
                value = (given or {}).get(f.name, f.default)
                self.values[f"{section}.{f.name}"] = "" if value is None or value == [] else value_text(value)
        while self.obstacles:
            self.remove_obstacle(self.obstacles)
        for table in run.obstacle:
            self.add_obstacle(table["kind"], {k: v for k, v in table.items() if k != "kind"})
        self.output = copy.deepcopy(run.output)

    def apply_arm_preset(self, name: str, *, n: int | None = None) -> None:
        """Put a preset arm ("uniform" with n links, or an example arm) into the table."""
        arm = {"n": n or self.n or 3} if name == "uniform" else {"preset": name}
        self._fill_arm(arm, build.model(arm))

    def _fill_arm(self, preset: dict | None, model) -> None:
        params = model.params()
        self.arm_preset = copy.deepcopy(preset)
        old_n, self.n = self.n, model.n
        for key in list(self.values):
            if re.match(rf"arm\.({'|'.join(LINK_KEYS)})\.\d+$", key):
                del self.values[key]
        for key in LINK_KEYS:
            for i, v in enumerate(params[key], 1):
                self.values[f"arm.{key}.{i}"] = fmt(v)
        self.values["arm.n"] = str(model.n)
        for key in ARM_KEYS:
            self.values[f"arm.{key}"] = value_text(params[key])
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

    def _joint_fields(self):
        """The ids of every field that holds one number per joint."""
        ids = [f"initial.{f.name}" for f in schema.INITIAL if f.type == "joints"]
        for kind in CONTROLLER_KINDS:
            for f in catalog.entry("controller", kind).fields:
                if f.type == "joints":
                    ids.append(f"controller.{kind}.{f.name}")
                if f.type == "criterion":
                    ids += [f"controller.{kind}.criterion.{g.name}" for name in CRITERIA[1:]
                            for g in catalog.entry("criterion", name).fields if g.type == "joints"]
        return ids

    def _resize_vectors(self, old_n: int) -> None:
        """Joint-space vectors (q0, qd0, q_ref, joint limits) follow n, as far as they parse."""
        for field in self._joint_fields():
            text = self.values.get(field, "")
            try:
                v = parse_vector(text) if text.strip() else None
            except ValueError:
                continue
            if v is not None and len(v) == old_n:
                self.values[field] = fmt_vector((v + [0.0] * self.n)[: self.n])
        try:
            B = parse_matrix(self.values.get("arm.B", ""))
        except ValueError:
            return
        if isinstance(B, list) and not isinstance(B[0], list):
            self.values["arm.B"] = fmt_vector((B + [B[-1]] * self.n)[: self.n])

    # path points ----------------------------------------------------------------------------------------------
    def add_point(self, x, y) -> int:
        """Append a point to the task's list (numbers or strings); returns its index (1-based, as in the ids)."""
        self.points.append([v if isinstance(v, str) else fmt(round(float(v), CLICK_DIGITS)) for v in (x, y)])
        return len(self.points)

    def remove_point(self, index: int) -> None:
        """Remove point `index` (1-based)."""
        del self.points[index - 1]

    def click(self, x: float, y: float) -> str:
        """A click on the task plane at (x, y) [m]: adds a point to the task's list, or moves the point the task
        needs (the point, the line's end, the circle's centre). Returns the id of the field that changed."""
        kind = self.values["task.kind"]
        if (points := _points_field(kind)) is not None:
            return f"task.{kind}.{points.name}.{self.add_point(x, y)}"
        f = _click_field(kind)
        if f is None:
            raise ValueError("this task has nothing to place: choose a task with a point or a list of points")
        field = f"task.{kind}.{f.name}"
        self.values[field] = fmt_vector([round(float(v), CLICK_DIGITS) for v in (x, y)])
        return field

    # obstacles ------------------------------------------------------------------------------------------------
    def add_obstacle(self, kind: str, params: dict) -> int:
        """Append an obstacle of `kind` with its parameters (numbers, or field strings); returns its index (1-based,
        as in the ids obstacle.<i>.<key>)."""
        if kind not in OBSTACLE_KINDS:
            raise ValueError(f"kind: got {kind!r}; allowed values: {', '.join(OBSTACLE_KINDS)}")
        self.obstacles += 1
        self.values[f"obstacle.{self.obstacles}.kind"] = kind
        for f in catalog.entry("obstacle", kind).fields:
            value = params.get(f.name, f.default)
            self.values[f"obstacle.{self.obstacles}.{f.name}"] = (
                value if isinstance(value, str) else "" if value is None else value_text(value))
        return self.obstacles

    def remove_obstacle(self, index: int) -> None:
        """Remove obstacle `index` (1-based); the ones after it move up."""
        tables = [self.obstacle_fields(i) for i in range(1, self.obstacles + 1) if i != index]
        for key in [k for k in self.values if k.startswith("obstacle.")]:
            del self.values[key]
        self.obstacles = 0
        for table in tables:
            self.add_obstacle(table.pop("kind"), table)

    def obstacle_fields(self, index: int) -> dict:
        """The field strings of obstacle `index` (1-based), by key, with its kind."""
        head = f"obstacle.{index}."
        return {k[len(head):]: v for k, v in self.values.items() if k.startswith(head)}

    def obstacle_points(self, index: int) -> dict:
        """The point-valued parameters of obstacle `index` (the circle's centre, a segment's ends, the polygon's
        vertices) as arrays of shape (k, 2) [m], as far as they parse (a key that does not is left out)."""
        kind = self.values[f"obstacle.{index}.kind"]
        out = {}
        for f in catalog.entry("obstacle", kind).fields:
            if f.type in ("point", "points"):
                try:
                    out[f.name] = np.atleast_2d(np.array(parse_value(f, self.values[f"obstacle.{index}.{f.name}"])))
                except ValueError:
                    pass
        return out

    def move_obstacle(self, index: int, dx: float, dy: float) -> None:
        """Translate obstacle `index` by (dx, dy) [m]: every point-valued parameter moves, rounded to a millimetre
        like a click."""
        for key, P in self.obstacle_points(index).items():
            f = catalog.entry("obstacle", self.values[f"obstacle.{index}.kind"]).field(key)
            moved = np.round(P + [dx, dy], CLICK_DIGITS)
            self.values[f"obstacle.{index}.{key}"] = value_text(moved.tolist() if f.type == "points"
                                                                else moved[0].tolist())

    def obstacle_at(self, x: float, y: float, tolerance: float) -> int | None:
        """The obstacle whose outline or inside is within `tolerance` [m] of (x, y) (the last drawn first), or None."""
        for index in range(self.obstacles, 0, -1):
            errors: dict = {}
            table = self.obstacle_table(index, errors)
            try:
                if not errors and _distance_to(table, np.array([x, y])) <= tolerance:
                    return index
            except (ValueError, TypeError):  # an obstacle that does not build cannot be hit
                continue
        return None

    def obstacle_table(self, index: int, errors: dict) -> dict:
        """Obstacle `index` (1-based) as a run's [[obstacle]] table, as far as its fields parse; what does not is
        left out and put into `errors` ({field_id: reason})."""
        kind = self.values.get(f"obstacle.{index}.kind", "")
        table = {"kind": kind}
        if kind in OBSTACLE_KINDS:
            for f in catalog.entry("obstacle", kind).fields:
                field = f"obstacle.{index}.{f.name}"
                text = self.values.get(field, "")
                if not text.strip():
                    if _needed(f):
                        errors[field] = "a value is needed"
                    continue
                try:
                    table[f.name] = parse_value(f, text)
                except ValueError as e:
                    errors[field] = str(e)
        return table

    # checking and building the run ------------------------------------------------------------------------------
    def _parse(self):
        """The run's sections as a raw dict from the field strings, and {field_id: reason} for what fails."""
        errors, raw = {}, {s: {} for s in ("arm", "task", "controller", "initial", "solver")}

        def take(field, f: catalog.Field, required, text=None):
            text = self.values.get(field, "") if text is None else text
            if not text.strip():
                if required:
                    errors[field] = "a value is needed"
                return None
            try:
                return parse_value(f, text)
            except ValueError as e:
                errors[field] = str(e)
                return None

        for f in ARM_LINKS.fields:
            if f.type == "joints":
                raw["arm"][f.name] = [take(f"arm.{f.name}.{i}", dataclasses.replace(f, type="number"),
                                           True) for i in range(1, self.n + 1)]
            elif (v := take(f"arm.{f.name}", f, _needed(f))) is not None:
                raw["arm"][f.name] = v
        for f in schema.INITIAL:
            if (v := take(f"initial.{f.name}", f, False)) is not None:
                raw["initial"][f.name] = v
        kind = self.values["task.kind"]
        raw["task"]["kind"] = kind
        if kind != "none":
            for f in catalog.entry("task", kind).fields:
                if f.type == "points":
                    number = dataclasses.replace(f, type="number")
                    raw["task"][f.name] = [[take(f"task.{kind}.{f.name}.{i}.{c}", number, True, text)
                                            for c, text in zip("xy", point)]
                                           for i, point in enumerate(self.points, 1)]
                elif (v := take(f"task.{kind}.{f.name}", f, _needed(f) and not f.from_tip)) is not None:
                    raw["task"][f.name] = v
        ckind = self.values["controller.kind"]
        raw["controller"]["kind"] = ckind
        for f in catalog.entry("controller", ckind).fields:
            if f.type == "criterion":
                name = self.values.get(f"controller.{ckind}.criterion.kind", "none")
                spec = {"kind": name}
                if (e := _criterion_entry(name)) is not None:
                    for g in e.fields:
                        if (v := take(f"controller.{ckind}.criterion.{g.name}", g, _needed(g))) is not None:
                            spec[g.name] = v
                raw["controller"][f.name] = spec
            elif (v := take(f"controller.{ckind}.{f.name}", f, _needed(f))) is not None:
                raw["controller"][f.name] = v
        for f in SOLVER_FIELDS:
            if (v := take(f"solver.{f.name}", f, _needed(f) and f.name != schema.TASK_END)) is not None:
                raw["solver"][f.name] = v
        for section, e in SWITCHED.items():
            if self.values.get(f"{section}.on") == "true":
                raw[section] = {}
                for f in e.fields:
                    if (v := take(f"{section}.{f.name}", f, _needed(f))) is not None:
                        raw[section][f.name] = v
        raw["obstacle"] = [self.obstacle_table(i, errors) for i in range(1, self.obstacles + 1)]
        return raw, errors

    def _sections(self, raw: dict) -> dict:
        """The sections to check: the arm as it was given (a preset, a uniform arm) while the table holds exactly
        that arm."""
        sections = {**copy.deepcopy(raw), "output": copy.deepcopy(self.output)}
        if self.arm_preset is not None:
            try:
                table = schema.check_arm(schema.Checker("form"), raw["arm"])[0]
                same = build.model(self.arm_preset).params() == build.model(table).params()
            except (ValueError, TypeError):
                same = False
            if same:
                sections["arm"] = copy.deepcopy(self.arm_preset)
        return sections

    def _field_of(self, e: schema.RunFileError) -> str:
        """The field id of a run-file error, from its section, key and index."""
        section, key, index = e.section, e.key, e.index
        kind, ckind = self.values["task.kind"], self.values["controller.kind"]
        if section == "arm":
            if key in LINK_KEYS:
                return f"arm.{key}.{(index or 0) + 1}"
            return f"arm.{key}" if key in ARM_KEYS else "arm.n"
        if section == "task":
            if key is None or key == "kind":
                return "task.kind"
            points = _points_field(kind)
            if points is not None and key == points.name:
                return f"task.{kind}.{key}.{index + 1}.x" if index is not None else f"task.{kind}.{key}"
            return f"task.{kind}.{key}"
        if section == "controller":
            if key is None or key == "kind":
                return "controller.kind"
            field = next((f for f in catalog.entry("controller", ckind).fields if f.name == key), None)
            if field is not None and field.type == "criterion":
                entry = _criterion_entry(self.values.get(f"controller.{ckind}.criterion.kind", "none"))
                if entry is not None and e.inner in [g.name for g in entry.fields]:
                    return f"controller.{ckind}.criterion.{e.inner}"
                return f"controller.{ckind}.criterion.kind"
            return f"controller.{ckind}.{key}"
        if section == "obstacle" and e.entry is not None:
            return f"obstacle.{e.entry + 1}.{key or 'kind'}"
        if section in ("initial", "solver", *SWITCHED) and key:
            return f"{section}.{key}"
        return GENERAL

    def _check(self, sections: dict):
        """(run, objects) of the sections: checked by the schema, then built; FieldError names the field."""
        try:
            run = schema.check_run(sections, "form")
            return run, build.objects(run)
        except schema.RunFileError as e:
            raise FieldError(self._field_of(e), _reason(e)) from None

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

    def build(self):
        """(run, objects): the checked run of the form and what to simulate, built once from the parsed fields;
        raises FieldError (a ValueError naming the field) if something is wrong."""
        raw, errors = self._parse()
        if errors:
            field, reason = next(iter(errors.items()))
            raise FieldError(field, reason)
        return self._check(self._sections(raw))

    def to_run(self) -> schema.Run:
        """The checked run of the form (see :meth:`build`)."""
        return self.build()[0]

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
        check = schema.Checker("form")
        model = q0 = task = None
        try:
            arm, n = schema.check_arm(check, self._sections(raw)["arm"])
            model = build.model(arm)
            q0 = build.initial_configuration(model, {"q": [0.0] * n,
                                                     **check.section("initial", raw["initial"], schema.INITIAL, n)})
            task = build.task(schema.check_task(check, raw["task"], n), model, q0)
        except (ValueError, TypeError):
            pass
        return model, q0, task


def field_info(field: str) -> catalog.Field | None:
    """The table row behind a field id (its unit, meaning and choices), None for the window's own fields."""
    parts = field.split(".")
    if parts[0] == "arm":
        return ARM_LINKS.field(parts[1]) if len(parts) > 1 and parts[1] in (*LINK_KEYS, *ARM_KEYS) else None
    if parts[0] == "initial":
        return next((f for f in schema.INITIAL if f.name == parts[1]), None)
    if parts[0] == "solver":
        return next((f for f in SOLVER_FIELDS if f.name == parts[1]), None)
    if parts[0] in SWITCHED and len(parts) == 2 and parts[1] != "on":
        return SWITCHED[parts[0]].field(parts[1])
    if parts[0] == "obstacle" and len(parts) == 3 and parts[2] != "kind":
        return next((f for name in OBSTACLE_KINDS for f in catalog.entry("obstacle", name).fields
                     if f.name == parts[2]), None)
    if parts[0] == "task" and len(parts) >= 3:
        return catalog.entry("task", parts[1]).field(parts[2])
    if parts[0] == "controller" and len(parts) >= 3:
        if parts[2] == "criterion" and len(parts) == 4:
            if parts[3] == "kind":
                return catalog.entry("controller", parts[1]).field("criterion")
            return next((g for name in CRITERIA[1:] for g in catalog.entry("criterion", name).fields
                         if g.name == parts[3]), None)
        return catalog.entry("controller", parts[1]).field(parts[2])
    return None


def describe(field: str) -> str:
    """A field id as the user sees it: "arm.L.2" -> "L (link 2)", "task.line.x1" -> "x1 (line)"."""
    parts = field.split(".")
    if len(parts) == 3 and parts[0] == "arm" and parts[2].isdigit():
        return f"{parts[1]} (link {parts[2]})"
    if len(parts) >= 4 and parts[0] == "task" and parts[3].isdigit():
        return f"{parts[2]}: point {parts[3]}" + (f" {parts[4]}" if len(parts) > 4 else "")
    if parts[0] == "obstacle" and len(parts) == 3:
        return f"{parts[2]} (obstacle {parts[1]})"
    if parts[0] == "controller" and len(parts) == 4:
        return "criterion" if parts[3] == "kind" else f"{parts[3]} (criterion)"
    return parts[-1] + ("" if len(parts) < 3 else f" ({parts[1]})")


class FieldError(ValueError):
    """A form that cannot make a run: `field` is the field id, `reason` what is wrong with it."""

    def __init__(self, field: str, reason: str):
        super().__init__(f"{field}: {reason}")
        self.field, self.reason = field, reason


def _distance_to(table: dict, p) -> float:
    """Distance [m] from the point p to the obstacle of a checked table (<= 0 inside), by nrplanar.clearance's exact
    link-obstacle distance: the obstacle moved by -p against a one-link arm 1 nm long, i.e. the point at the base."""
    from .. import _nrplanar

    moved = {"kind": table["kind"]}
    for f in catalog.entry("obstacle", table["kind"]).fields:
        v = table[f.name]
        moved[f.name] = (np.asarray(v, dtype=float) - p).tolist() if f.type in ("point", "points") else v
    probe = _nrplanar.Model.uniform(1, length=1e-9)
    return float(_nrplanar.clearance(probe, np.zeros(1), [moved], 0.0)[0])


def uniform_run(n: int) -> schema.Run:
    """A uniform n-R arm (1 m, 1 kg links) drawing a circle in front of it under the pseudoinverse control."""
    cx = 0.6 * n
    q = [0.9] + [-0.9 / max(n - 1, 1)] * (n - 1) if n > 1 else [0.4]
    return runfile.loads(UNIFORM_RUN.format(n=n, cx=fmt(cx), x0=fmt(cx + 0.4), q=f"[{fmt_vector(q)}]"),
                         f"uniform {n}-R")


def _reason(e: schema.RunFileError) -> str:
    """The message of a RunFileError without the file, line and section in front of it."""
    text = str(e)
    head = f"[{e.section}] " if e.entry is None else f"[[{e.section}]] {e.entry + 1}: "
    return text.split(head, 1)[1] if head in text else text
