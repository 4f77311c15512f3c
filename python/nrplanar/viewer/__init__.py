"""Interactive pages of runs for a browser or a notebook: one self-contained HTML file each, with no server and no
network (the script, its style and the data are inline; a Content-Security-Policy forbids any fetch).

    r.to_html("run.html")                          # a Result's viewer: play, scrub, zoom, linked plots
    r                                              # the same inline, as the last line of a notebook cell
    nrplanar.viewer.show(arm, q)                   # an arm in a notebook (or .to_html(path))
    nrplanar.viewer.gallery(results)               # several viewers on one page
    nrplanar.viewer.report(results, "study.html")  # a sortable table of runs, each row opens its viewer

The viewer (viewer.js, plain JavaScript drawing SVG) plays the run in the task plane: the arm, drawn from q and
the link lengths, the tip trace, the reference, task points, obstacles and contact forces where the Result has
them; and plots of tau, q, the task error, the tip speed and, where present, the applied torque and saturation,
the contact force and the clearance, with a cursor at the current time. The arrays travel as float32 in base64
(4/3 x 4 bytes a value): a 10 s run of a 5-R arm at 100 Hz makes a page of about 0.1 MB.
"""

from __future__ import annotations

import base64
import html
import json
import math
from importlib import resources

import numpy as np

MAX_SAMPLES = 5000  # more samples than this are thinned to every k-th one (the plots are narrower than that)
IFRAME_HEIGHT = 640  # [px] until the page inside tells its height
# What each obstacle kind needs: field -> "vec2" (a finite [x, y] in m), "+float" (finite, > 0, m) or "polygon"
# (at least three finite [x, y] vertices, m). The drawing of each kind lives in viewer.js.
OBSTACLE_FIELDS = {"circle": {"center": "vec2", "radius": "+float"}, "segment": {"a": "vec2", "b": "vec2"},
                   "polygon": {"vertices": "polygon"}}
LIMIT_KEYS = ("q_min", "q_max", "tau_max")
ALWAYS = ("max |e| [m]", "max |τ| [N m]", "steps", "t [s]")  # study columns shown even where a run lacks them
CSP = "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:"


class Page:
    """A self-contained HTML page: ``to_html(path)`` writes it (and returns the path); in a notebook it shows
    inline, in an iframe whose ``srcdoc`` is the page, so that several live on one notebook page apart."""

    def __init__(self, text: str, title: str = "nrplanar"):
        self.html = text
        self.title = title

    def to_html(self, path) -> str:
        """Write the page to `path` (through a temporary file) and return the path."""
        from ..files import atomic_write

        data = self.html.encode("utf-8")
        return atomic_write(path, lambda f: f.write(data))

    def _repr_html_(self) -> str:
        # grows to the page's height once loaded; IFRAME_HEIGHT until then (or where the front end drops onload)
        fit = "try{this.style.height=(this.contentDocument.body.scrollHeight+32)+'px'}catch(e){}"  # + body margins
        return (f'<iframe srcdoc="{html.escape(self.html, quote=True)}" title="{html.escape(self.title)}" '
                f'style="width:100%;height:{IFRAME_HEIGHT}px;border:0" onload="{fit}"></iframe>')

    def __repr__(self) -> str:
        return f"nrplanar.viewer.Page({self.title!r}, {len(self.html) / 1e3:.0f} kB)"


# The pages ---------------------------------------------------------------------------------------------------------
def page(result, *, model=None, title: str | None = None, points=None, max_samples: int = MAX_SAMPLES) -> Page:
    """The viewer of one Result as a :class:`Page`.

    model        the arm (anything with link lengths ``L`` [m], shape (n,)); default: the Result's meta["model"]
    title        default: the run's name (meta["run"]["output"]["name"]) or "nrplanar run"
    points       task points [m], shape (k, 2), drawn as squares; default: a path task's points from meta["run"]
    max_samples  a longer run shows every k-th sample (and the last), k = ceil(T / max_samples)
    """
    spec = _result_spec(result, model=model, title=title, points=points, max_samples=max_samples)
    return Page(_document(spec["title"], _mount(spec, "nrv-data-0")), spec["title"])


def show(model, q, *, obstacles=None, points=None, title: str | None = None) -> Page:
    """Draw the arm `model` at joint angles q [rad], shape (n,), or a sequence of configurations, shape (k, n),
    stepped through with the scrubber; with obstacles (a list of dicts as in meta["obstacles"]) and points [m],
    shape (m, 2). Returns a :class:`Page` (shown inline in a notebook, written by ``to_html(path)``)."""
    L = _lengths(model, "model.L")
    Q = np.asarray(q, dtype=float)
    Q = Q[None, :] if Q.ndim == 1 else Q
    if Q.ndim != 2 or Q.shape[1] != len(L) or not len(Q) or not np.isfinite(Q).all():
        raise ValueError(f"q: expected finite joint angles of shape (n,) or (k, n) with n = {len(L)}, "
                         f"got shape {np.shape(q)}")
    title = title or f"{len(L)}-R arm"
    obstacles, notes = _obstacles(obstacles, "obstacles")
    spec = _spec({"t": np.arange(len(Q), dtype=float), "q": Q}, L, title=title, subtitle=_arm_subtitle(L, Q),
                 notes=notes, obstacles=obstacles, points=_points(points, "points"), frames=True)
    return Page(_document(title, _mount(spec, "nrv-data-0")), title)


def gallery(results, *, titles=None, max_samples: int = MAX_SAMPLES) -> Page:
    """Several Results' viewers on one page (a grid), for instance those of ``simulate_many``. Returns a
    :class:`Page`; `titles` (one per result) name them."""
    results = list(results)
    titles = _titles(titles, len(results))
    specs = [_result_spec(_as_result(r, i), title=titles[i], max_samples=max_samples) for i, r in enumerate(results)]
    body = '<div class="nrv-gallery">' + "".join(_mount(s, f"nrv-data-{i}") for i, s in enumerate(specs)) + "</div>"
    return Page(_document(f"nrplanar: {len(results)} runs", body), f"{len(results)} runs")


def report(results, path, params=None, *, title: str = "nrplanar study", titles=None,
           max_samples: int = MAX_SAMPLES) -> str:
    """Write a study page to `path` and return the path: a table of the runs, one row each, with their parameters
    and metrics (max task error [m], max |tau| [N m], solver steps, simulated time [s], and min clearance [m],
    max contact force [N] and saturated time [%] where the Results have them), sortable by any column (click its
    head); a row opens its run's viewer below the table (the page's address then names it: ``study.html#run-3``).

    results  Results, or exceptions carrying ``partial_result`` (``simulate_many(..., return_exceptions=True)``):
             a failed run's row shows the error and its viewer the partial run
    params   the parameter columns: a list of dicts (one per run) or a dict of column -> list of values; default:
             the entries of each Result's meta["run"] (or meta["controller"], ["task"], ["options"]) that differ
             between the runs
    """
    results = list(results)
    if not results:
        raise ValueError("results: expected at least one Result, got none")
    titles = _titles(titles, len(results))
    runs = [_as_result(r, i) for i, r in enumerate(results)]
    errors = [None if isinstance(r, _result_type()) else f"{type(r).__name__}: {r}" for r in results]
    columns = _param_columns(runs, params)
    metrics = [_metrics(r) for r in runs]
    wanted = [k for k in metrics[0] if k in ALWAYS or any(m[k] is not None for m in metrics)]
    heads = ['<th class="nrv-text">run</th>'] + [f'<th class="nrv-text">{html.escape(k)}</th>' if _texty(v) else
                                                 f"<th>{html.escape(k)}</th>" for k, v in columns.items()]
    heads += [f"<th>{html.escape(k)}</th>" for k in wanted]
    if any(errors):
        heads.append('<th class="nrv-text">status</th>')
    rows, data = [], []
    for i, r in enumerate(runs):
        name = titles[i] or _title(r, f"run {i + 1}")
        spec = _result_spec(r, title=name, max_samples=max_samples)
        data.append(f'<script type="application/json" id="run-{i}">{_json(spec)}</script>')
        cells = [f'<td class="nrv-text">{html.escape(name)}</td>']
        cells += [_cell(v[i]) for v in columns.values()] + [_cell(metrics[i][k]) for k in wanted]
        if any(errors):
            cells.append(f'<td class="nrv-text nrv-failed">{html.escape(errors[i])}</td>' if errors[i]
                         else '<td class="nrv-text">ok</td>')
        rows.append(f'<tr data-run="run-{i}">{"".join(cells)}</tr>')
    body = (f'<div class="nrv-report"><h1>{html.escape(title)}</h1>'
            f'<table class="nrv-table" data-viewer="nrv-report-viewer"><thead><tr>{"".join(heads)}</tr></thead>'
            f'<tbody>{"".join(rows)}</tbody></table><div id="nrv-report-viewer"></div></div>' + "".join(data))
    return Page(_document(title, body), title).to_html(path)


# The data of a page -----------------------------------------------------------------------------------------------
def _result_type():
    from ..result import Result

    return Result


def _as_result(item, i):
    """A Result, or the partial Result of a failed run's exception."""
    Result = _result_type()
    if isinstance(item, Result):
        return item
    partial = getattr(item, "partial_result", None)
    if isinstance(item, BaseException) and isinstance(partial, Result):
        return partial
    raise TypeError(f"results[{i}]: expected a nrplanar.Result or an exception carrying partial_result, "
                    f"got {type(item).__name__}")


def _result_spec(result, *, model=None, title=None, points=None, max_samples=MAX_SAMPLES) -> dict:
    meta = result.meta or {}
    if model is None and not isinstance(meta.get("model"), dict):
        raise ValueError("this result carries no model in its metadata (meta['model']); pass model=")
    L = _lengths(model, "model.L") if model is not None else _lengths(meta["model"], 'meta["model"]["L"]')
    if not (isinstance(max_samples, int) and max_samples >= 2):
        raise ValueError(f"max_samples: must be an integer >= 2, got {max_samples!r}")
    t = np.asarray(result.t, dtype=float)
    if t.ndim != 1 or not len(t):
        raise ValueError(f"result.t: expected a non-empty array of shape (T,), got shape {t.shape}")
    T, n = len(t), len(L)
    arrays = {"t": t, "q": _array(result, "q", (T, n))}
    for name, shape in (("tau", (T, n)), ("x", (T, 2)), ("x_ref", (T, 2)), ("error", (T, 2)), ("xd", (T, 2)),
                        ("tau_applied", (T, n)), ("clearance", (T,)), ("contact_force", (T, 2))):
        a = getattr(result, name, None)
        if a is not None and np.size(a):  # a kinematic run's tau has no columns
            arrays[name] = _array(result, name, shape)
    if "xd" in arrays:
        arrays["speed"] = np.linalg.norm(arrays.pop("xd"), axis=1)
    stride = math.ceil(T / max_samples)
    notes = []
    if stride > 1:
        picks = np.unique(np.r_[np.arange(0, T, stride), T - 1])
        arrays = {k: a[picks] for k, a in arrays.items()}
        notes.append(f"showing {len(picks)} of {T} samples (one in {stride})")
    obstacles, more = _obstacles(meta.get("obstacles"), 'meta["obstacles"]')
    run = meta.get("run") if isinstance(meta.get("run"), dict) else {}
    if points is None:
        points = (run.get("task") or {}).get("points")
    return _spec(arrays, L, title=title or _title(result, "nrplanar run"), subtitle=_subtitle(result, L),
                 notes=notes + more, obstacles=obstacles, points=_points(points, "points"),
                 limits=_limits(meta.get("limits"), n))


def _spec(arrays: dict, L, *, title, subtitle, notes=(), obstacles=(), points=None, limits=None, frames=False):
    """The page's JSON: link lengths, the arrays as one little-endian float32 buffer in base64 (series[name] =
    [offset, rows, cols] in floats) and what is drawn besides."""
    series, parts, offset = {}, [], 0
    for name, a in arrays.items():
        a = np.asarray(a, dtype="<f4")
        rows, cols = a.shape[0], (a.shape[1] if a.ndim == 2 else 1)
        series[name] = [offset, rows, cols]
        parts.append(a.tobytes())
        offset += a.size
    return {"title": title, "subtitle": subtitle, "notes": list(notes), "L": [float(v) for v in L],
            "data": base64.b64encode(b"".join(parts)).decode("ascii"), "series": series,
            "obstacles": list(obstacles), "points": points or [], "limits": limits or {}, "frames": frames}


def _array(result, name, shape):
    a = np.asarray(getattr(result, name), dtype=float)
    if a.shape != shape:
        raise ValueError(f"result.{name}: expected shape {shape}, got {a.shape}")
    return a


def _lengths(model, name):
    L = model.get("L") if isinstance(model, dict) else getattr(model, "L", None)
    L = np.asarray(L if L is not None else [], dtype=float).ravel()
    if not len(L) or not np.isfinite(L).all() or (L <= 0).any():
        raise ValueError(f"{name}: expected link lengths > 0 [m], got {L.tolist()}")
    return L


def _points(points, name):
    if points is None:
        return None
    P = np.asarray(points, dtype=float)
    if P.ndim != 2 or P.shape[1] != 2 or not np.isfinite(P).all():
        raise ValueError(f"{name}: expected finite [x, y] points of shape (k, 2), got shape {P.shape}")
    return P.tolist()


def _obstacles(obstacles, name):
    """The obstacles checked field by field, and a note for each kind that the viewer cannot draw."""
    if obstacles is None:
        return [], []
    if not isinstance(obstacles, (list, tuple)):
        raise ValueError(f"{name}: expected a list of obstacle dicts, got {type(obstacles).__name__}")
    out, skipped = [], []
    for i, o in enumerate(obstacles):
        where = f"{name}[{i}]"
        if not isinstance(o, dict) or "kind" not in o:
            raise ValueError(f"{where}: expected a dict with a 'kind', got {o!r}")
        fields = OBSTACLE_FIELDS.get(o["kind"])
        if fields is None:
            skipped.append(str(o["kind"]))
            continue
        clean = {"kind": o["kind"]}
        for key, kind in fields.items():
            v = o.get(key)
            a = np.asarray(v if v is not None else np.nan, dtype=float)
            good = {"vec2": a.shape == (2,), "+float": a.shape == () and a > 0,
                    "polygon": a.ndim == 2 and a.shape[1:] == (2,) and len(a) >= 3}[kind] and np.isfinite(a).all()
            if not good:
                need = {"vec2": "a finite [x, y] in m", "+float": "a finite number > 0 [m]",
                        "polygon": "at least three finite [x, y] vertices in m"}[kind]
                raise ValueError(f'{where}["{key}"]: expected {need}, got {v!r}')
            clean[key] = a.tolist()
        out.append(clean)
    notes = [f"not drawn: obstacles of kind {', '.join(sorted(set(skipped)))} (this viewer draws "
             f"{', '.join(OBSTACLE_FIELDS)})"] if skipped else []
    return out, notes


def _limits(limits, n):
    """meta["limits"] with each present entry of length n; infinite bounds go as null (not drawn)."""
    if limits is None:
        return {}
    if not isinstance(limits, dict):
        raise ValueError(f'meta["limits"]: expected a dict with {", ".join(LIMIT_KEYS)}, got {limits!r}')
    out = {}
    for key in LIMIT_KEYS:
        v = limits.get(key)
        if v is None:
            continue
        values = list(v) if isinstance(v, (list, tuple, np.ndarray)) else []
        a = np.array([np.inf if x is None else x for x in values], dtype=float)
        if len(values) != n or np.isnan(a).any():
            raise ValueError(f'meta["limits"]["{key}"]: expected {n} numbers or None (one per joint), got {v!r}')
        out[key] = [float(x) if np.isfinite(x) else None for x in a]
    return out


def _title(result, default):
    run = (result.meta or {}).get("run")
    name = ((run or {}).get("output") or {}).get("name") if isinstance(run, dict) else None
    return str(name or (result.meta or {}).get("name") or default)


def _titles(titles, count):
    if titles is None:
        return [None] * count
    titles = [None if t is None else str(t) for t in titles]
    if len(titles) != count:
        raise ValueError(f"titles: expected {count} titles (one per result), got {len(titles)}")
    return titles


def _subtitle(result, L):
    t, meta = np.asarray(result.t, dtype=float), result.meta or {}
    parts = [f"n = {len(L)}", f"{len(t)} samples, t = {t[0]:g} … {t[-1]:g} s"]
    run = meta.get("run") if isinstance(meta.get("run"), dict) else {}
    task, kind = (run.get("task") or {}).get("kind"), (run.get("controller") or {}).get("kind")
    controller = f"{kind} control" if kind else str(meta.get("controller", "")).split("(")[0].replace("nrplanar.", "")
    if controller:
        parts.append(controller + (f", {task} task" if task else ""))
    m = _metrics(result)
    if m["max |e| [m]"] is not None:
        parts.append(f"max |e| {m['max |e| [m]']:.3g} m")
    if m["steps"] is not None:
        parts.append(f"{m['steps']} steps")
    return " · ".join(parts)


def _arm_subtitle(L, Q):
    return f"L = {', '.join(f'{v:g}' for v in L)} m" + (f" · {len(Q)} configurations" if len(Q) > 1 else "")


def _metrics(result) -> dict:
    """A run's numbers for the study table; None where the run has no such quantity."""
    def peak(a, reduce=np.nanmax):
        a = None if a is None else np.asarray(a, dtype=float)
        return float(reduce(a)) if a is not None and a.size and np.isfinite(a).any() else None

    error = np.asarray(result.error, dtype=float)
    tau = getattr(result, "tau_applied", None)
    tau = result.tau if tau is None else tau
    applied, force = getattr(result, "tau_applied", None), getattr(result, "contact_force", None)
    saturated = None
    if applied is not None and np.size(result.tau):
        differs = np.abs(np.asarray(applied) - result.tau) > 1e-9 * (1 + np.abs(result.tau))
        saturated = 100.0 * float(np.mean(differs.any(axis=1)))
    steps = (result.stats or {}).get("steps")
    return {"max |e| [m]": peak(np.linalg.norm(error, axis=1) if error.size else None),
            "max |τ| [N m]": peak(np.abs(np.asarray(tau, dtype=float)) if np.size(tau) else None),
            "steps": int(steps) if steps is not None else None,
            "t [s]": float(result.t[-1]) if len(result.t) else None,
            "min clearance [m]": peak(getattr(result, "clearance", None), np.nanmin),
            "max |F| [N]": peak(np.linalg.norm(force, axis=1) if force is not None and np.size(force) else None),
            "saturated [%]": saturated}


def _flat(d, prefix=""):
    """Nested dicts as {"a.b": scalar or short list as text}."""
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flat(v, key + "."))
        elif v is None or isinstance(v, (bool, int, float, str, np.number)):
            out[key] = v.item() if isinstance(v, np.number) else v
        elif isinstance(v, (list, tuple, np.ndarray)):
            out[key] = json.dumps(np.asarray(v).tolist()) if np.size(v) <= 8 else f"[{np.size(v)} values]"
    return out


def _param_columns(runs, params) -> dict:
    count = len(runs)
    if params is None:
        flat = []
        for r in runs:
            meta = r.meta or {}
            if isinstance(meta.get("run"), dict):
                flat.append(_flat({k: v for k, v in meta["run"].items() if k != "output"}))
            else:
                flat.append(_flat({k: meta[k] for k in ("model", "controller", "task", "options") if k in meta}))
        keys = list(dict.fromkeys(k for f in flat for k in f))
        return {k: [f.get(k) for f in flat] for k in keys if len({json.dumps(f.get(k)) for f in flat}) > 1}
    if isinstance(params, dict):
        bad = [k for k, v in params.items() if len(v) != count]
        if bad:
            raise ValueError(f"params[{bad[0]!r}]: expected {count} values (one per result), got {len(params[bad[0]])}")
        return {str(k): list(v) for k, v in params.items()}
    params = list(params)
    if len(params) != count or not all(isinstance(p, dict) for p in params):
        raise ValueError(f"params: expected {count} dicts (one per result) or a dict of columns, got {len(params)} "
                         "items")
    keys = list(dict.fromkeys(k for p in params for k in p))
    return {str(k): [p.get(k) for p in params] for k in keys}


def _texty(values):
    return any(isinstance(v, str) for v in values)


def _cell(v):
    if isinstance(v, bool) or v is None or isinstance(v, str):
        text = "–" if v is None else str(v)
        return f'<td class="nrv-text">{html.escape(text)}</td>' if isinstance(v, str) else f"<td>{text}</td>"
    v = float(v)
    if not math.isfinite(v):
        return f'<td data-value="">{v}</td>'
    text = f"{int(v)}" if v.is_integer() and abs(v) < 1e15 else f"{v:.4g}"
    return f'<td data-value="{v!r}">{text}</td>'


# HTML -------------------------------------------------------------------------------------------------------------
def _asset(name: str) -> str:
    return resources.files(__name__).joinpath(name).read_text(encoding="utf-8")


def _json(spec) -> str:
    """JSON safe inside <script>: '<' escaped, so no '</script>' can end it early."""
    return json.dumps(spec, separators=(",", ":"), allow_nan=False, ensure_ascii=False).replace("<", "\\u003c")


def _mount(spec, ident) -> str:
    return f'<div data-nrv="{ident}"></div><script type="application/json" id="{ident}">{_json(spec)}</script>'


def _document(title: str, body: str) -> str:
    return ('<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f'<meta http-equiv="Content-Security-Policy" content="{CSP}">'
            '<meta name="viewport" content="width=device-width, initial-scale=1">'
            f'<title>{html.escape(title)}</title><link rel="icon" href="data:,">'
            f"<style>{_asset('viewer.css')}</style></head>\n<body>{body}\n<script>{_asset('viewer.js')}</script>"
            "</body></html>\n")
