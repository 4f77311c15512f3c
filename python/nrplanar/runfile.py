"""Run files: a TOML description of one simulation, read into a checked :class:`~nrplanar.schema.Run` and
written back (:func:`dumps` round-trips), the embedded examples, and the outputs a run file asks for.

See :mod:`nrplanar.schema` for the sections and keys. ``nrplanar run FILE.toml`` simulates one.
"""

from __future__ import annotations

import math
import os
import tomllib
from importlib import resources
from typing import Any

from .schema import ARRAYS, OPTIONAL, SECTIONS, Run, RunFileError, check_run


def loads(text: str, source: str = "<run>") -> Run:
    """Parse and check a run file's text; `source` names it in error messages."""
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise RunFileError(f"{source}: not valid TOML: {e}") from None
    return check_run(raw, source, text)


def load(path) -> Run:
    """Read and check a run file."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise RunFileError(f"{path}: cannot read the run file: {e.strerror}") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise RunFileError(f"{path}: not a text file in UTF-8 (byte {e.start}: {e.reason})") from None
    return loads(text, str(path))


def examples() -> list:
    """The names of the embedded runs."""
    return sorted(p.name[:-5] for p in resources.files("nrplanar.runs").iterdir() if p.name.endswith(".toml"))


def example_text(name: str) -> str:
    """The text of an embedded run file."""
    if name not in examples():
        raise RunFileError(f"example: got {name!r}; allowed values: {', '.join(examples())}")
    return resources.files("nrplanar.runs").joinpath(name + ".toml").read_text()


def summary(name: str) -> str:
    """What an embedded run is: the first line of its file's comment, up to the colon."""
    first = example_text(name).splitlines()[0].lstrip("# ")
    return first.split(":")[0]


def example(name: str) -> Run:
    """One of the embedded runs (:func:`examples`): 'line5r' (the paper's Fig. 2), 'path4r' (Fig. 3), 'obstacles7r'
    (a 7-R arm past two circles within joint limits), 'wipe4r' (a 4-R arm wiping a wall at 10 N)."""
    return loads(example_text(name), f"example {name}")


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ("nan" if math.isnan(v) else ("inf" if v > 0 else "-inf"))
    if isinstance(v, int):
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items() if x is not None) + "}"
    raise TypeError(f"cannot write {v!r} to TOML")


def dumps(run: Run | dict) -> str:
    """The run as TOML text that :func:`loads` reads back to an equal Run (None values are left out, and so are the
    sections a run does not have: [limits], [contact], the [[obstacle]] tables)."""
    sections = run.as_dict() if isinstance(run, Run) else run
    lines = []
    for s in SECTIONS:
        if s in ARRAYS:
            tables = sections.get(s) or []
        else:
            tables = [sections.get(s, None if s in OPTIONAL else {})]
        for table in filter(lambda t: t is not None, tables):
            lines.append(f"[[{s}]]" if s in ARRAYS else f"[{s}]")
            lines += [f"{k} = {_toml_value(v)}" for k, v in table.items() if v is not None]
            lines.append("")
    return "\n".join(lines)


def write_outputs(run: Run, result, out_dir=None, *, partial: bool = False) -> list:
    """Write what the [output] section asks for (results, the figure and for a run with obstacles, limits or contact
    NAME.world.png (Result.plot_world), the animation) into `out_dir` (default: the
    section's dir); every file goes through a temporary name, so a failure leaves no half-written file. The partial
    result of a failed run is written as NAME.partial.npz (.csv) alone."""
    out = run.output
    folder = os.fspath(out_dir if out_dir is not None else out["dir"])
    base = os.path.join(folder, out["name"])
    if partial:
        return [result.save(f"{base}.partial.{fmt}") for fmt in out["formats"]]
    written = [result.save(f"{base}.{fmt}") for fmt in out["formats"]]
    if out["figure"]:
        import matplotlib

        matplotlib.use("Agg")
        if run.task["kind"] == "path":
            result.plot_trajectory(f"{base}.png", points=run.task["points"])
        else:
            result.plot(f"{base}.png")
        written.append(f"{base}.png")
        if run.obstacle or run.limits is not None or run.contact is not None:  # the world over time beside it
            result.plot_world(f"{base}.world.png")
            written.append(f"{base}.world.png")
    if out["animation"] != "none":
        path = f"{base}.{out['animation']}"
        result.animate(path, fps=out["fps"])
        written.append(path)
    if out["html"]:  # a path task's points come with the result's run
        written.append(result.to_html(f"{base}.html"))
    return written
