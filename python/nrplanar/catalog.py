"""The catalog: every controller, task, criterion, obstacle and option set, read from the tables declared next to its
C++ code.

Each kind is a parameter struct with a field table (name, unit, meaning, allowed range, default) in the C++ headers;
the compiled module exports the tables, and this module turns them into what the rest of the package uses:

- :func:`entries` / :func:`entry`: the tables as :class:`Entry` and :class:`Field` records (for the run-file
  schema, the window's fields, the command line's choices, the README's table);
- :func:`factory`: the Python constructor of a kind, with a real signature (one keyword per field, the defaults of
  the C++ struct) and a docstring with units, made once per kind at import (the public ``nrplanar.LineTask``,
  ``nrplanar.PseudoinverseControl``, ``nrplanar.Circle``, ...; see :mod:`nrplanar.kinds`);
- :func:`markdown` and :func:`stub`: the README's table and the type stubs of the factories, generated.

``nrplanar catalog --markdown`` prints the table; ``nrplanar catalog --stub`` the stub file.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
import typing

from . import _nrplanar

# The groups of kinds in the order the module registers them (arm, controller, task, ..., contact, force_sensor).
GROUPS = tuple(dict.fromkeys(d["group"] for d in _nrplanar._catalog()))
# What the kinds of a group are built for: the arm is the first argument of a controller or a criterion.
NEEDS_MODEL = ("controller", "criterion")
# Python types of the catalog's value types, for signatures and stubs.
ANNOTATIONS = {"number": "float", "integer": "int", "flag": "bool", "choice": "str", "point": "ArrayLike",
               "joints": "ArrayLike", "points": "ArrayLike", "matrix": "ArrayLike", "numbers": "ArrayLike",
               "criterion": "Criterion | str | dict | None", "obstacles": "list[Obstacle | dict]",
               "task": "Task | dict | None"}


@dataclasses.dataclass(frozen=True)
class Field:
    """One row of a kind's table."""

    name: str
    type: str  # number, integer, flag, choice, point, joints, points, matrix, numbers, criterion, obstacles, task
    unit: str
    doc: str
    range: tuple  # (lo, hi, lo_open, hi_open)
    range_text: str  # "> 0", ">= 0", "in (0, 1)", "" for any finite value
    choices: tuple
    required: bool
    from_tip: bool  # a point a run file may leave out: the task's point at the initial configuration
    default: object
    from_world: bool = False  # obstacles a run file fills with the run's own obstacles when it leaves them out

    @property
    def label(self) -> str:
        """"radius [m]": the name with its unit, as a form shows it."""
        return f"{self.name} [{self.unit}]" if self.unit else self.name

    def allows(self, value: float) -> bool:
        """True when the number `value` lies in the field's range (and is finite)."""
        lo, hi, lo_open, hi_open = self.range
        return math.isfinite(value) and (value > lo if lo_open else value >= lo) and (
            value < hi if hi_open else value <= hi)


class Signal(typing.NamedTuple):
    """What a controller reports after each call (its C++ signals() table), recorded in Result.signals."""

    name: str
    unit: str
    doc: str


@dataclasses.dataclass(frozen=True)
class Entry:
    """A kind: its group ("controller", ...), run-file name, class name, summary and fields; a controller also
    says whether it tracks a task and whether it is kinematic (its output qd)."""

    group: str
    name: str
    title: str
    summary: str
    fields: tuple
    follows_task: bool = False
    kinematic: bool = False
    signals: tuple = ()  # a controller's reports after each call (Result.signals): Signal rows

    def field(self, name: str) -> Field:
        for f in self.fields:
            if f.name == name:
                return f
        raise KeyError(f"{self.title} has no parameter {name!r}; its parameters: "
                       f"{', '.join(f.name for f in self.fields)}")

    @property
    def defaults(self) -> dict:
        """The defaults of the fields that have one."""
        return {f.name: f.default for f in self.fields if not f.required}


def _load() -> tuple:
    out = []
    for e in _nrplanar._catalog():
        fields = tuple(Field(name=f["name"], type=f["type"], unit=f["unit"], doc=f["doc"], range=tuple(f["range"]),
                             range_text=f["range_text"], choices=tuple(f["choices"]), required=f["required"],
                             from_tip=f["from_tip"], default=f["default"], from_world=f["from_world"])
                       for f in e["fields"])
        out.append(Entry(e["group"], e["name"], e["title"], e["summary"], fields, e["follows_task"], e["kinematic"],
                         tuple(Signal(g["name"], g["unit"], g["doc"]) for g in e["signals"])))
    return tuple(out)


ENTRIES = _load()


def entries(group: str) -> list:
    """The kinds of a group, in declaration order."""
    if group not in GROUPS:
        raise ValueError(f"group: got {group!r}; allowed values: {', '.join(GROUPS)}")
    return [e for e in ENTRIES if e.group == group]


def entry(group: str, name: str) -> Entry:
    """One kind by its run-file name; ValueError listing the allowed names otherwise."""
    for e in entries(group):
        if e.name == name:
            return e
    raise ValueError(f"unknown {group} {name!r}; allowed values: {', '.join(e.name for e in entries(group))}")


def names(group: str) -> list:
    """The run-file names of a group's kinds."""
    return [e.name for e in entries(group)]


def by_title(title: str) -> Entry:
    """A kind by its class name ("LineTask")."""
    for e in ENTRIES:
        if e.title == title:
            return e
    raise ValueError(f"no kind is called {title!r}")


def check(group: str, name: str, params: dict, n: int = -1) -> dict:
    """A kind's parameters checked for an arm of n joints (-1: unknown) without building anything; returns them
    with the defaults filled in. Raises :class:`nrplanar.ParameterError` (or TypeError) with ``.field``."""
    return _nrplanar._check(group, name, n, params)


def build(group: str, name: str, model, params: dict):
    """A kind's native object from its parameters."""
    return _nrplanar._build(group, name, model, params)


# factories ----------------------------------------------------------------------------------------------------
def _signature(e: Entry) -> inspect.Signature:
    params = []
    if e.group in NEEDS_MODEL:
        params.append(inspect.Parameter("model", inspect.Parameter.POSITIONAL_OR_KEYWORD, annotation="Model"))
    kind = inspect.Parameter.POSITIONAL_OR_KEYWORD
    seen_default = False
    for f in e.fields:
        if f.required and seen_default:
            kind = inspect.Parameter.KEYWORD_ONLY  # a required field after an optional one: keyword only
        seen_default = seen_default or not f.required
        default = inspect.Parameter.empty if f.required else f.default
        params.append(inspect.Parameter(f.name, kind, default=default, annotation=ANNOTATIONS[f.type]))
    return inspect.Signature(params)


def docstring(e: Entry) -> str:
    """A kind's docstring: its summary, then one line per parameter with unit, range and default."""
    lines = [e.summary, ""]
    if e.group in NEEDS_MODEL:
        lines.append("model : Model\n    the arm")
    for f in e.fields:
        head = f"{f.name} : {f.type}"
        if f.unit:
            head += f" [{f.unit}]"
        if f.range_text:
            head += f", {f.range_text}"
        if f.choices:
            head += f", one of {', '.join(f.choices)}"
        head += ", required" if f.required else f", default {f.default!r}"
        lines.append(head + "\n    " + f.doc)
    if e.signals:
        lines += ["", "Reports after each call (Result.signals):"]
        lines += [g.name + (f" [{g.unit}]" if g.unit else "") + f"\n    {g.doc}" for g in e.signals]
    return "\n".join(lines)


def factory(e: Entry):
    """The Python constructor of kind `e`: keywords checked by the C++ table, the native object returned."""
    sig = _signature(e)

    def make(*args, **kwargs):
        bound = sig.bind(*args, **kwargs)
        given = dict(bound.arguments)
        model = given.pop("model", None)
        return _nrplanar._build(e.group, e.name, model, given)

    make.__signature__ = sig
    make.__name__ = make.__qualname__ = e.title
    make.__module__ = "nrplanar"
    make.__doc__ = docstring(e)
    return make


# generated documents --------------------------------------------------------------------------------------------
def markdown() -> str:
    """The README's table of controllers, tasks, criteria, obstacles and solver options: kind, run-file name,
    parameters."""
    rows = ["| kind | run file `kind =` | parameters (unit, default) |", "|---|---|---|"]
    for group in ("controller", "task", "criterion", "obstacle", "solver", "limits", "contact"):
        for e in entries(group):
            params = ", ".join(
                f"`{f.name}`" + (f" [{f.unit}]" if f.unit else "") + ("" if f.required else f" = {_short(f.default)}")
                for f in e.fields) or "none"
            if e.signals:
                params += "; reports " + ", ".join(f"`{g.name}`" for g in e.signals)
            rows.append(f"| {group}: `{e.title}` | `{e.name}` | {params} |")
    return "\n".join(rows) + "\n"


def _short(v) -> str:
    if v is None:
        return "none"
    if isinstance(v, float):
        return f"{v:g}"
    if isinstance(v, list) and not v:
        return "[]"
    return repr(v)


def _arguments(e: Entry, first: list, array: str = "ArrayLike") -> str:
    """The typed argument list of kind `e`'s constructor for a stub, after the arguments `first`; `array` is the
    name of numpy's ArrayLike where the stub imports it."""
    args = list(first)
    for p in _signature(e).parameters.values():
        if p.name == "model":
            continue
        if p.kind == inspect.Parameter.KEYWORD_ONLY and "*" not in args:
            args.append("*")
        text = f"{p.name}: {p.annotation.replace('ArrayLike', array)}"
        if p.default is not inspect.Parameter.empty:
            text += f" = {p.default!r}"
        args.append(text)
    return ", ".join(args)


def stub() -> str:
    """The type stub of :mod:`nrplanar.kinds`: every factory with its typed keywords."""
    out = ['"""Generated by `nrplanar catalog --stub` from the C++ tables; do not edit."""',
           "from numpy.typing import ArrayLike", "",
           "from ._nrplanar import Controller, Criterion, Model, Obstacle, SolverOptions, Task", ""]
    titles = []
    factories = {"controller": "Controller", "task": "Task", "criterion": "Criterion", "obstacle": "Obstacle"}
    for e in ENTRIES:
        if e.group not in factories:
            continue  # the settings (Model, SolverOptions, Limits, ...) are classes of the compiled module
        titles.append(e.title)
        returns = factories[e.group]
        first = ["model: Model"] if e.group in NEEDS_MODEL else []
        out.append(f"def {e.title}({_arguments(e, first)}) -> {returns}: ...")
    out += ["", f"__all__ = {titles!r}", ""]
    return "\n".join(out)


def typed_module_stub(text: str) -> str:
    """The compiled module's stub (as pybind11-stubgen writes it) with the catalog's typed keywords in place of
    the generic ``*args, **kwargs`` of Model, Model.uniform and the settings' classes (SolverOptions, Limits,
    Collision, Cost, Contact, ForceSensor)."""
    arm, uniform = entry("arm", "links"), entry("arm", "uniform")
    array = "numpy.typing.ArrayLike"
    text = text.replace("def __init__(self, *args, **kwargs) -> None:",
                        f"def __init__({_arguments(arm, ['self'], array)}) -> None:", 1)
    text = text.replace("def uniform(*args, **kwargs) -> Model:",
                        f"def uniform({_arguments(uniform, [], array)}) -> Model:", 1)
    # their classes' constructors: keywords only, or (Contact) the fields in order too
    for e, generic, first in ((entry("solver", "solver"), "**kwargs", ["self", "*"]),
                              (entry("limits", "limits"), "**kwargs", ["self", "*"]),
                              (entry("collision", "collision"), "**kwargs", ["self", "*"]),
                              (entry("cost", "cost"), "**kwargs", ["self", "*"]),
                              (entry("contact", "contact"), "*args, **kwargs", ["self"]),
                              (entry("force_sensor", "force_sensor"), "**kwargs", ["self", "*"])):
        head = f"class {e.title}:"
        start = text.index(head)
        old = f"def __init__(self, {generic}) -> None:"
        at = text.index(old, start)
        text = text[:at] + f"def __init__({_arguments(e, first, array)}) -> None:" + text[at + len(old):]
    return text
