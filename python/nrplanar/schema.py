"""The run-file schema: the sections of a run, checked as a dict, with the defaults filled in; it builds nothing.

    [arm]        preset = "line5r" | "path4r"; or a uniform arm (n, length, mass, friction, m_load, g0); or the
                 arm link by link (L, Lc, m, I, B, m_load, g0)
    [task]       kind = "none" or a task of the catalog, and its parameters
    [controller] kind = a controller of the catalog, and its parameters (criterion = "name" or {kind = ...})
    [initial]    q, qd, x
    [limits]     the fields of Limits: torque saturation, joint stops, velocity limits (no limits when left out)
    [[obstacle]] one table per obstacle: kind = an obstacle of the catalog, and its parameters
    [collision]  the fields of Collision: the links' capsule radius for the obstacles (0 when left out)
    [contact]    the fields of Contact: the obstacles become surfaces to press on (collisions end the run when left
                 out)
    [force_sensor] the fields of ForceSensor: what the controller measures of the tip's contact force (the true
                 force when left out)
    [solver]     the fields of SolverOptions (t_end: the task's end when left out; method: BDF for a run with
                 contact, as nrplanar.simulate chooses)
    [output]     dir, name, formats, figure, animation, fps

The keys of the arm, task, controller, limits, obstacle, collision, contact, force_sensor and solver sections are the fields of the C++
tables (nrplanar.catalog), checked by the same C++ code as the Python keywords; [initial] and [output] are declared
here. A field that takes obstacles (``from_world`` in its table, e.g. ObstacleClearance's) and is left out gets the
run's obstacles when the run is built. A key or value that does not fit raises :class:`RunFileError` naming the
section, the key (and the entry: an [[obstacle]] table by its number), and, with the run file's text at hand, the
line.
"""

from __future__ import annotations

import dataclasses
import math
import re

from . import arms, catalog
from .catalog import Field

SECTIONS = ("arm", "task", "controller", "initial", "limits", "obstacle", "collision", "contact", "force_sensor",
            "solver", "output")
# Sections a run may leave out altogether (None: no limits, line-thin links, no contact, no sensor); [[obstacle]]
# is an array of tables.
OPTIONAL = ("limits", "collision", "contact", "force_sensor")
ARRAYS = ("obstacle",)
INF = math.inf


def _field(name, type, unit, doc, default=None, *, required=False, range=(-INF, INF, False, False), range_text="",
           choices=()):
    return Field(name=name, type=type, unit=unit, doc=doc, range=range, range_text=range_text,
                 choices=tuple(choices), required=required, from_tip=False, default=default)


INITIAL = (
    _field("q", "joints", "rad", "initial joint angles (zeros when left out; with x, the start of the search)"),
    _field("qd", "joints", "rad/s", "initial joint velocities (zeros when left out; dynamic controllers only)"),
    _field("x", "point", "m", "start with the tip here: Newton steps from q move it there"),
)
OUTPUT = (
    _field("dir", "text", "", "folder of the outputs, created if needed", "out"),
    _field("name", "name", "", "base name of the output files (letters, digits, '_', '-', '.'; not starting with "
           "a dot)", "run"),
    _field("formats", "choices", "", "result files to write", ["npz"], choices=("npz", "csv")),
    _field("figure", "flag", "", "write the figure (Fig. 2 layout, or Fig. 3 for a path task)", True),
    _field("animation", "choice", "", "write an animation", "none", choices=("none", "gif", "mp4")),
    _field("fps", "number", "1/s", "frames per second of the animation", 20.0, range=(0.0, INF, True, False),
           range_text="> 0"),
    _field("html", "flag", "", "write the interactive viewer: one self-contained HTML page (NAME.html)", False),
)
NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")


class RunFileError(ValueError):
    """A run that cannot be used: the message names the file, the line, the section and the key.

    ``section`` and ``key`` say where (``key`` None when the error is not about one key), ``index`` the entry of a
    vector when known, ``line`` the line in the file when known, so that a form can mark the field."""

    def __init__(self, message, section=None, key=None, line=None, index=None, inner=None, entry=None):
        super().__init__(message)
        self.section, self.key, self.line, self.index = section, key, line, index
        self.inner = inner  # for a kind inside a field (a controller's criterion): the inner kind's field
        self.entry = entry  # for an array of tables ([[obstacle]]): which table, from 0


@dataclasses.dataclass
class Run:
    """A checked run: every section a plain dict with the defaults filled in (see the module doc); ``limits`` and
    ``collision``, ``contact`` and ``force_sensor`` None when the run has none, ``obstacle`` a list of dicts (each with its kind). ``n`` is the arm's
    number of joints; ``text`` the run file's text (for line numbers), when it came from one."""

    arm: dict
    task: dict
    controller: dict
    initial: dict
    solver: dict
    output: dict
    n: int
    source: str = "<run>"
    text: str = ""
    limits: dict | None = None
    obstacle: list = dataclasses.field(default_factory=list)
    contact: dict | None = None
    force_sensor: dict | None = None
    collision: dict | None = None

    def as_dict(self) -> dict:
        return {s: getattr(self, s) for s in SECTIONS}


def line_of(text: str, section: str | None, key: str | None, entry: int | None = None) -> int | None:
    """Line (1-based) of `key` in `[section]` of a TOML text (in its `entry`-th table, from 0, for an array of
    tables such as `[[obstacle]]`), or of the section header; None if not found."""
    current, header_line, seen = None, None, -1
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        m = re.match(r"^\[(\[?)\s*([A-Za-z0-9_.-]+)\s*\]", line)
        if m:
            current = m.group(2)
            if current == section:
                seen += 1
                if entry is not None and seen != entry:
                    current = None
                    continue
                header_line = number
                if key is None:
                    return number
            continue
        if current == section and key is not None and re.match(rf"^{re.escape(key)}\s*=", line):
            return number
    return header_line


class Checker:
    """Raises RunFileError for one run, with the file and line."""

    def __init__(self, source: str = "<run>", text: str = "", entry: int | None = None):
        self.source, self.text, self.entry = source, text, entry

    def at(self, entry: int) -> "Checker":
        """The checker of the `entry`-th table (from 0) of an array of tables: its errors name that table."""
        return Checker(self.source, self.text, entry)

    def fail(self, section, key, message, index=None, inner=None):
        line = line_of(self.text, section, key, self.entry) if self.text else None
        where = f"{self.source}:{line}" if line else self.source
        head = f"[{section}]" if self.entry is None else f"[[{section}]] {self.entry + 1}:"
        raise RunFileError(f"{where}: {head} {message}", section, key, line, index, inner, self.entry)

    def unknown(self, section, given, allowed):
        for key in given:
            if key not in allowed:
                self.fail(section, key, f"{key}: unknown key; allowed keys: {', '.join(allowed)}")

    def kind(self, group, section, given, name, n):
        """A C++ kind's parameters, checked by its table; errors mapped to the section and key."""
        e = catalog.entry(group, name)
        self.unknown(section, given, [*(["kind"] if group in ("task", "controller", "obstacle") else []),
                                      *(f.name for f in e.fields)])
        try:
            return catalog.check(group, name, given, n)
        except (TypeError, ValueError) as err:
            key, inner = getattr(err, "field", None), None
            if key is not None and getattr(err, "kind", e.title) != e.title:  # a criterion's own parameter
                key, inner = next((f.name for f in e.fields if f.type == "criterion"), key), key
            message = str(err)
            for prefix in (f"{e.title}: ", f"{e.title}() "):
                if message.startswith(prefix):
                    message = message[len(prefix):]
            self.fail(section, key, message, getattr(err, "index", None), inner)

    def value(self, section, f: Field, v, n):
        """A value of a Python-declared field (see INITIAL and OUTPUT)."""
        def number(x):
            return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)

        def bad(what):
            self.fail(section, f.name, f"{f.name}: expected {what}, got {v!r}")

        if f.type == "number":
            if not number(v):
                bad("a finite number")
            if not f.allows(v):
                self.fail(section, f.name, f"{f.name}: must be {f.range_text}, got {v!r}")
            return float(v)
        if f.type == "flag":
            return v if isinstance(v, bool) else bad("true or false")
        if f.type == "text":
            return v if isinstance(v, str) and v else bad("a non-empty string")
        if f.type == "name":
            return v if isinstance(v, str) and NAME.match(v) else bad(
                "a file name of letters, digits, '_', '-' and '.', not starting with a dot and without a folder")
        if f.type == "choice":
            return v if v in f.choices else self.fail(
                section, f.name, f"{f.name}: got {v!r}; allowed values: {', '.join(f.choices)}")
        if f.type == "choices":
            ok = isinstance(v, list) and all(x in f.choices for x in v) and len(set(v)) == len(v)
            return list(v) if ok else bad(f"a list of distinct values from {', '.join(f.choices)}")
        size = 2 if f.type == "point" else n
        if not (isinstance(v, list) and len(v) == size and all(number(x) for x in v)):
            bad(f"a list of {size} finite numbers")
        return [float(x) for x in v]

    def section(self, name, given, fields, n):
        self.unknown(name, given, [f.name for f in fields])
        out = {}
        for f in fields:
            if f.name in given:
                out[f.name] = self.value(name, f, given[f.name], n)
            elif f.default is not None:
                out[f.name] = list(f.default) if isinstance(f.default, list) else f.default
        return out


def check_arm(check: Checker, raw: dict):
    """The [arm] section in one of its three forms, and the number of joints."""
    links, uniform = catalog.entry("arm", "links"), catalog.entry("arm", "uniform")
    link_only = {f.name for f in links.fields} - {f.name for f in uniform.fields}
    uniform_only = {f.name for f in uniform.fields} - {f.name for f in links.fields}
    check.unknown("arm", raw, ["preset", *[f.name for f in uniform.fields],
                               *[f.name for f in links.fields if f.name not in uniform_only]])
    if "preset" in raw:
        for key in raw:
            if key != "preset":
                check.fail("arm", key, f"{key}: a preset arm takes no other key; to change it, give the arm as a "
                                       "uniform arm (n, length, mass, ...) or link by link (L, Lc, m, I, ...)")
        name = raw["preset"]
        if name not in arms.EXAMPLES:
            check.fail("arm", "preset", f"preset: got {name!r}; allowed values: {', '.join(arms.EXAMPLES)}")
        return {"preset": name}, arms.EXAMPLES[name]["n"]
    if link_only & set(raw):
        for key in raw:
            if key in uniform_only:
                check.fail("arm", key, f"{key}: belongs to a uniform arm, but the arm is given link by link "
                                       f"({', '.join(sorted(link_only & set(raw)))}); give one form only")
        arm = check.kind("arm", "arm", raw, "links", -1)
        return arm, len(arm["L"])
    arm = check.kind("arm", "arm", raw, "uniform", -1)
    return arm, arm["n"]


def _placeholders(e: catalog.Entry, given: dict) -> tuple[dict, list]:
    """The task's from_tip points that a run file left out, stood in for by the origin so that the rest can be
    checked; they are filled in from the initial tip when the run is built."""
    missing = [f.name for f in e.fields if f.from_tip and f.name not in given]
    return {**given, **{name: [0.0, 0.0] for name in missing}}, missing


def check_task(check: Checker, raw: dict, n: int) -> dict:
    """The [task] section: its kind and parameters, from_tip points left out as given."""
    raw = dict(raw)
    kind = raw.pop("kind", "none")
    if kind != "none" and kind not in catalog.names("task"):
        check.fail("task", "kind", f"kind: got {kind!r}; allowed values: none, {', '.join(catalog.names('task'))}")
    task = {"kind": kind}
    if kind != "none":
        e = catalog.entry("task", kind)
        given, missing = _placeholders(e, raw)
        task.update({k: v for k, v in check.kind("task", "task", given, kind, n).items() if k not in missing})
    return task


def check_controller(check: Checker, raw: dict, n: int, task_kind: str) -> dict:
    """The [controller] section: its kind and parameters; a controller that follows a task needs one."""
    raw = dict(raw)
    kind = raw.pop("kind", "pseudoinverse")
    if kind not in catalog.names("controller"):
        check.fail("controller", "kind", f"kind: got {kind!r}; allowed values: {', '.join(catalog.names('controller'))}")
    controller = {"kind": kind, **check.kind("controller", "controller", raw, kind, n)}
    _leave_out_world(catalog.entry("controller", kind), raw, controller)
    if catalog.entry("controller", kind).follows_task and task_kind == "none":
        check.fail("controller", "kind", f"kind: {kind} follows a task; give a [task] "
                                         f"(kind = {', '.join(catalog.names('task'))})")
    return controller


def _leave_out_world(e: catalog.Entry, given: dict, checked: dict) -> None:
    """Drop from `checked` the obstacle fields (from_world) that the run left out, also inside a criterion: the run's
    own obstacles fill them when it is built, and the Run stays as written (dumps writes no copy of them)."""
    for f in e.fields:
        if f.from_world and f.name not in given:
            checked.pop(f.name, None)
        elif f.type == "criterion" and isinstance(checked.get(f.name), dict):
            inner = given.get(f.name)
            _leave_out_world(catalog.entry("criterion", checked[f.name]["kind"]),
                             inner if isinstance(inner, dict) else {}, checked[f.name])


def check_obstacles(check: Checker, raw, n: int) -> list:
    """The [[obstacle]] tables: each its kind and that kind's parameters."""
    if not isinstance(raw, list) or not all(isinstance(o, dict) for o in raw):
        check.fail("obstacle", None, "expected tables [[obstacle]] (one per obstacle, each with its kind)")
    out = []
    for i, given in enumerate(raw):
        at = check.at(i)
        given = dict(given)
        if "kind" not in given:
            at.fail("obstacle", None, f"kind: needed; allowed values: {', '.join(catalog.names('obstacle'))}")
        kind = given.pop("kind")
        if kind not in catalog.names("obstacle"):
            at.fail("obstacle", "kind", f"kind: got {kind!r}; allowed values: {', '.join(catalog.names('obstacle'))}")
        out.append({"kind": kind, **at.kind("obstacle", "obstacle", given, kind, n)})
    return out


def check_initial(check: Checker, raw: dict, n: int, kinematic: bool) -> dict:
    """The [initial] section: q (zeros by default), qd (zeros; not for a kinematic controller), x."""
    initial = check.section("initial", raw, INITIAL, n)
    if kinematic and "qd" in initial:
        check.fail("initial", "qd", "qd: the controller is kinematic (its state is q alone); leave qd out")
    initial.setdefault("q", [0.0] * n)
    if not kinematic:
        initial.setdefault("qd", [0.0] * n)
    return initial


# The one field of SolverOptions that a run may leave out: the run then lasts as long as its task's motion.
TASK_END = "t_end"


def check_solver(check: Checker, raw: dict, n: int, contact: bool = False) -> dict:
    """The [solver] section: the fields of SolverOptions, t_end left out meaning the task's end; a run with contact
    that leaves the method out gets BDF, as nrplanar.simulate gives it (a contact is a stiff spring)."""
    raw = dict(raw)
    if contact and "method" not in raw:
        raw["method"] = "bdf"
    no_end = TASK_END not in raw
    if no_end:  # the task's end, found when the run is built: check the rest against a stand-in
        times = raw.get("output_times") or [0.0]
        numbers = [x for x in [raw.get("t0", 0.0), *times] if isinstance(x, (int, float)) and not isinstance(x, bool)]
        raw[TASK_END] = (max(numbers) if numbers else 0.0) + 1.0
    solver = check.kind("solver", "solver", raw, "solver", n)
    if no_end:
        del solver[TASK_END]
    return solver


def check_run(raw: dict, source: str = "<run>", text: str = "") -> Run:
    """A run's sections (a dict as TOML reads it) checked; `source` and `text` name the file and give the lines."""
    check = Checker(source, text)
    for s in raw:
        if s not in SECTIONS:
            raise RunFileError(f"{source}:{line_of(text, s, None) or '?'}: unknown section [{s}]; allowed "
                               f"sections: {', '.join(SECTIONS)}", s)
        if s in ARRAYS and not isinstance(raw[s], list):
            raise RunFileError(f"{source}:{line_of(text, s, None) or '?'}: {s} must be tables [[{s}]], one per "
                               f"{s}", s)
        if s not in ARRAYS and not isinstance(raw[s], dict):
            raise RunFileError(f"{source}: {s} must be a [{s}] table", s)
    arm, n = check_arm(check, raw.get("arm", {}))
    task = check_task(check, raw.get("task", {"kind": "none"}), n)
    controller = check_controller(check, raw.get("controller", {}), n, task["kind"])
    kinematic = catalog.entry("controller", controller["kind"]).kinematic
    initial = check_initial(check, raw.get("initial", {}), n, kinematic)
    limits = None if "limits" not in raw else check.kind("limits", "limits", raw["limits"], "limits", n)
    obstacle = check_obstacles(check, raw.get("obstacle", []), n)
    contact = None if "contact" not in raw else check.kind("contact", "contact", raw["contact"], "contact", n)
    sensor = None if "force_sensor" not in raw else check.kind("force_sensor", "force_sensor", raw["force_sensor"],
                                                                "force_sensor", n)
    solver = check_solver(check, raw.get("solver", {}), n, contact is not None)
    output = check.section("output", raw.get("output", {}), OUTPUT, n)
    collision = None if "collision" not in raw else check.kind("collision", "collision", raw["collision"],
                                                                "collision", n)
    return Run(arm, task, controller, initial, solver, output, n, source, text, limits, obstacle, contact, sensor,
               collision)
