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
import re
import tomllib
from importlib import resources
from typing import Any

# Key -> (kind, default). Kinds: float, +float (> 0), 0+float (>= 0), int+, str:<a|b>, bool, vec2, vecn, points,
# friction (number, list or matrix), list:<a|b>.
COMMON = {
    "arm": {"preset": ("str:uniform|line5r|path4r", None), "n": ("int+", None), "length": ("+float", 1.0),
            "mass": ("0+float", 1.0), "friction": ("0+float", 0.0), "L": ("vecn", None), "Lc": ("vecn", None),
            "m": ("vecn", None), "I": ("vecn", None), "B": ("friction", None), "m_load": ("0+float", 0.0),
            "g0": ("float", 9.81)},
    "initial": {"q": ("vecn", None), "qd": ("vecn", None)},
    "solver": {"method": ("str:adams|bdf", "adams"), "t_end": ("+float", 2.0), "dt": ("+float", 0.01),
               "rtol": ("+float", 1e-8), "atol": ("+float", 1e-10), "max_step": ("0+float", 0.0),
               "max_steps": ("int+", 100000), "control_period": ("0+float", 0.0)},
    "output": {"dir": ("str", "out"), "name": ("str", "run"), "formats": ("list:npz|csv", ["npz"]),
               "figure": ("bool", True), "animation": ("str:none|gif|mp4", "none"), "fps": ("+float", 20.0)},
}
TASKS = {
    "none": {},
    "point": {"position": ("vec2", None)},
    "line": {"start": ("vec2", None), "end": ("vec2", None), "duration": ("+float", 1.0), "t_start": ("float", 0.0)},
    "circle": {"center": ("vec2", None), "radius": ("+float", None), "period": ("+float", 2.0),
               "phase": ("float", 0.0)},
    "path": {"points": ("points", None), "velocity": ("+float", 0.5), "ramp": ("0+float", 0.2)},
}
CONTROLLERS = {
    "pd_gravity": {"Kp": ("+float", 100.0), "Kd": ("+float", 20.0), "q_ref": ("vecn", None)},
    "computed_torque": {"Kp": ("+float", 100.0), "Kd": ("+float", 20.0), "q_ref": ("vecn", None)},
    "pseudoinverse": {"Kp": ("+float", 400.0), "Kv": ("+float", 40.0), "null_damping": ("0+float", 0.0)},
    "damped_least_squares": {"Kp": ("+float", 400.0), "Kv": ("+float", 40.0), "damping": ("+float", 0.05),
                             "null_damping": ("0+float", 0.0)},
    "operational_space": {"Kp": ("+float", 400.0), "Kv": ("+float", 40.0), "null_damping": ("0+float", 0.0)},
    "minimum_torque": {"Kp": ("+float", 400.0), "Kv": ("+float", 40.0)},
    "clik": {"K": ("+float", 50.0), "null_damping": ("0+float", 0.0)},
}
SECTIONS = ("arm", "task", "controller", "initial", "solver", "output")


class RunFileError(ValueError):
    """A run file that cannot be used: the message names the file, the line, the key and what is allowed."""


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
        raise RunFileError(f"{where}: {name}: {message}")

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
    for key, (_, default) in TASKS[kind].items():
        if default is None and key not in task:
            check.fail("task", None, f"a {kind} task needs {key}")

    ctrl_raw = raw.get("controller", {"kind": "pseudoinverse"})
    ckind = check.value("controller", "kind", "str:" + "|".join(CONTROLLERS), ctrl_raw.get("kind", "pseudoinverse"),
                        n)
    controller = {"kind": ckind, **check.section("controller", ctrl_raw, CONTROLLERS[ckind], n, skip=("kind",))}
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
