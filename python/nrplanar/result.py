"""The result of a simulation as a small record of numpy arrays, with plots, an animation and files.

Rows belong to the output times: ``t`` has shape (T,), ``q, qd, qdd, tau`` (T, n), ``x, xd, x_ref, xd_ref, error``
(T, 2). ``stats`` holds the solver's counters and ``meta`` whatever describes the run (the arm's parameters, the
task, the controller); both are saved with the arrays and loaded back.
"""

from __future__ import annotations

import dataclasses
import json
import os

import numpy as np

from .files import atomic_write, temporary_beside

ARRAYS = ("t", "q", "qd", "qdd", "tau", "x", "xd", "x_ref", "xd_ref", "error")
# present only in runs that have them; P = the contact's pairs (elements x obstacles)
OPTIONAL = ("tau_applied", "clearance", "contact_force", "contact_point", "contact_pair_force", "contact_state",
            "contact_energy", "measured_force")
# the sensitivities' dicts, saved as one array per parameter under "<dict>.<name>": (T, 2n, size), (T, n, size)
# and (T, 2, size)
SENSITIVITIES = ("sensitivity", "tau_sensitivity", "error_sensitivity")
# the dicts saved as one array per entry under "<dict>.<name>": the sensitivities and the controller's signals (T,)
DICTS = SENSITIVITIES + ("signals",)
FORMAT = 1  # of the files: the header records every array's shape, so that a load can check what it reads


@dataclasses.dataclass
class Result:
    """A simulated run: arrays at the output times, solver statistics and metadata (see the module doc)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    x: np.ndarray
    xd: np.ndarray
    x_ref: np.ndarray
    xd_ref: np.ndarray
    error: np.ndarray
    stats: dict = dataclasses.field(default_factory=dict)
    meta: dict = dataclasses.field(default_factory=dict)
    # optional, from the limits and contact issues: torques after saturation (T, n) [N m], the smallest obstacle
    # distance (T,) [m], the contact force (T, 2) [N]; each pair's point (T, 2P) [m] (NaN while apart), force
    # (T, 2P) [N] and state (T, P: 0 apart, 1 stick, 2 slip); the contact's work on the arm, normal and friction,
    # the energy it dissipated (integrals from t0) and the energy it stores (T, 4) [J]; the tip force the controller
    # was given, the true one or the force sensor's reading (T, 2) [N]; None when the run has none
    tau_applied: np.ndarray | None = None
    clearance: np.ndarray | None = None
    contact_force: np.ndarray | None = None
    contact_point: np.ndarray | None = None
    contact_pair_force: np.ndarray | None = None
    contact_state: np.ndarray | None = None
    contact_energy: np.ndarray | None = None
    measured_force: np.ndarray | None = None
    # what happened on the way, in time order: dicts with time [s], kind, index, other, value (see SimulationResult)
    events: list = dataclasses.field(default_factory=list)
    # forward sensitivities by parameter name (simulate(sensitivities=...)), each (T, 2n, size): d[q, qd](t)/dp;
    # beside them the commanded torques', each (T, n, size): d tau(t)/dp (empty with record_torques=False), and
    # the task error's, each (T, 2, size): d(x_ref - x)(t)/dp (empty without a task)
    sensitivity: dict = dataclasses.field(default_factory=dict)
    tau_sensitivity: dict = dataclasses.field(default_factory=dict)
    error_sensitivity: dict = dataclasses.field(default_factory=dict)
    # what a built-in controller reports after each call, by name, each (T,): SnsControl's task scale "scale" and
    # its "saturated" rows (empty for controllers without signals, Python controllers, record_torques=False)
    signals: dict = dataclasses.field(default_factory=dict)

    @classmethod
    def from_native(cls, native, meta: dict | None = None) -> "Result":
        """Copy the arrays out of the compiled module's result (any object with the same attribute names): the
        native record hands out views of its memory, so this is the only copy on the way to Python."""
        arrays = {k: np.array(getattr(native, k), dtype=float, order="C") for k in ARRAYS}
        for k in OPTIONAL:  # present where the run has them: limits, obstacles, contacts
            a = getattr(native, k, None)
            if a is not None and np.asarray(a).size:
                arrays[k] = np.array(a, dtype=float, order="C")
        stats = native.stats if isinstance(native.stats, dict) else {
            k: getattr(native.stats, k) for k in dir(native.stats) if not k.startswith("_")}
        return cls(**arrays, stats=dict(stats), meta=dict(meta or {}), events=list(getattr(native, "events", [])),
                   sensitivity=dict(getattr(native, "sensitivity", {})),
                   tau_sensitivity=dict(getattr(native, "tau_sensitivity", {})),
                   error_sensitivity=dict(getattr(native, "error_sensitivity", {})),
                   signals=dict(getattr(native, "signals", {})))

    @property
    def n(self) -> int:
        """number of joints"""
        return self.q.shape[1]

    def __len__(self) -> int:
        return len(self.t)

    def __repr__(self) -> str:
        span = f"t = {self.t[0]:g} .. {self.t[-1]:g} s" if len(self.t) else "empty"
        err = np.nanmax(np.linalg.norm(self.error, axis=1)) if len(self.t) and np.isfinite(self.error).any() else None
        tail = f", max |error| = {err:.3g} m" if err is not None else ""
        return f"nrplanar.Result({len(self)} samples, n={self.n}, {span}{tail}, steps={self.stats.get('steps', '?')})"

    def model(self):
        """The arm that was simulated, rebuilt from the metadata."""
        from ._nrplanar import Model

        if "model" not in self.meta:
            raise ValueError("this result carries no model in its metadata")
        return Model(**self.meta["model"])

    # files -------------------------------------------------------------------------------------------------
    def arrays(self) -> dict:
        """The arrays of the record by name, the optional ones only where present."""
        out = {k: np.asarray(getattr(self, k)) for k in ARRAYS}
        out.update({k: np.asarray(getattr(self, k)) for k in OPTIONAL if getattr(self, k) is not None})
        return out

    def save(self, path) -> str:
        """Save to ``.npz`` (arrays, stats and meta) or ``.csv`` (one row per sample, meta in a '#' header); the
        header records the shape of every array, which :meth:`load` checks."""
        path = os.fspath(path)
        arrays = self.arrays()
        arrays.update({f"{d}.{name}": np.asarray(a) for d in DICTS for name, a in getattr(self, d).items()})
        header = {"format": FORMAT, "stats": self.stats, "meta": self.meta, "events": self.events,
                  "shapes": {k: list(a.shape) for k, a in arrays.items()}}
        if path.endswith(".npz"):
            return atomic_write(path, lambda f: np.savez(f, header=np.array(json.dumps(header)), **arrays))
        if path.endswith(".csv"):
            names = _column_names(header["shapes"])
            columns = [a.reshape(len(self.t), int(np.prod(a.shape[1:]))) for a in arrays.values()]
            table = np.column_stack(columns) if len(self.t) else np.zeros((0, len(names)))
            text = "# " + json.dumps(header) + "\n" + ",".join(names)
            return atomic_write(path, lambda f: np.savetxt(f, table, delimiter=",", header=text, comments="",
                                                            fmt="%.17g"))
        raise ValueError(f"path: expected a .npz or .csv file name, got {path!r}")

    @classmethod
    def load(cls, path) -> "Result":
        """Load a result written by :meth:`save`; ValueError naming the file and what does not add up (a missing or
        extra column, a row count or a shape that differs from the header's) for a damaged or edited file."""
        path = os.fspath(path)
        if not (path.endswith(".npz") or path.endswith(".csv")):
            raise ValueError(f"path: expected a .npz or .csv file name, got {path!r}")

        def bad(why):
            raise ValueError(f"{path}: not a result nrplanar can read: {why}")

        if path.endswith(".npz"):
            with np.load(path) as f:
                if "header" not in f.files:
                    bad("no header")
                header = _checked_header(json.loads(str(f["header"])), bad)
                arrays = {}
                for k, shape in header["shapes"].items():
                    if k not in f.files:
                        bad(f"the array {k} is missing")
                    if list(f[k].shape) != shape:
                        bad(f"{k} has shape {f[k].shape}, the header says {tuple(shape)}")
                    arrays[k] = f[k]
        else:
            with open(path, encoding="utf-8") as f:
                first, second = f.readline(), f.readline()
                if not first.startswith("# "):
                    bad("the first line is not the '#' header")
                try:
                    raw = json.loads(first[2:])
                except json.JSONDecodeError as e:
                    bad(f"the header is not JSON ({e.msg})")
                header = _checked_header(raw, bad)
                names = second.strip().split(",")
                expected = _column_names(header["shapes"])
                if names != expected:
                    bad(f"the columns are {', '.join(names[:6])}{' ...' if len(names) > 6 else ''}; the header's "
                        f"arrays give {', '.join(expected[:6])}{' ...' if len(expected) > 6 else ''}")
                rows = [line for line in f if line.strip()]
            try:
                table = np.loadtxt(rows, delimiter=",", ndmin=2) if rows else np.zeros((0, len(names)))
            except ValueError as e:
                bad(f"a row does not read as {len(names)} numbers ({e})")
            T = header["shapes"]["t"][0]
            if table.shape != (T, len(names)):
                bad(f"{table.shape[0]} rows of {table.shape[1]} columns, the header says {T} rows of {len(names)} "
                    "(a file cut short or edited?)")
            arrays, col = {}, 0
            for k, shape in header["shapes"].items():
                width = int(np.prod(shape[1:])) if len(shape) > 1 else 1
                arrays[k] = table[:, col:col + width].reshape(shape)
                col += width
        dicts = {d: {k.split(".", 1)[1]: arrays.pop(k) for k in list(arrays) if k.startswith(d + ".")} for d in DICTS}
        return cls(**arrays, stats=header["stats"], meta=header["meta"], events=header.get("events", []), **dicts)

    # pictures ----------------------------------------------------------------------------------------------
    def _layout(self, model, snapshots: int):
        """The two figures' common layout: the motion in the x-y plane on the left (arm snapshots and the tip path),
        two plots over t on the right. Returns (figure, plane, upper, lower)."""
        from matplotlib.figure import Figure

        from . import plot as draw

        fig = Figure(figsize=(11, 5), layout="constrained")
        grid = fig.add_gridspec(2, 2, width_ratios=[1.1, 1])
        plane = fig.add_subplot(grid[:, 0])
        draw.obstacles(self.meta.get("obstacles"), plane)
        draw.snapshots(model or self.model(), self.q, plane, count=snapshots)
        upper = fig.add_subplot(grid[0, 1])
        lower = fig.add_subplot(grid[1, 1], sharex=upper)
        lower.set_xlabel("t [s]")
        return fig, plane, upper, lower

    @staticmethod
    def _written(fig, path):
        if path is not None:
            atomic_write(path, lambda f: fig.savefig(f, format=os.path.splitext(os.fspath(path))[1][1:], dpi=110))
        return fig

    def plot(self, path=None, *, snapshots: int = 8, model=None):
        """The paper's Fig. 2 layout: motion in the x-y plane (arm snapshots, tip path, reference path), joint
        torques tau(t) and the task error. Returns the Figure; writes it to `path` if given (no window opens)."""
        fig, ax, ax_tau, ax_err = self._layout(model, snapshots)
        if np.isfinite(self.x_ref).all():
            ax.plot(self.x_ref[:, 0], self.x_ref[:, 1], "--", color="k", linewidth=1, label="reference")
        ax.legend(loc="best", fontsize="small")
        ax.set_title("motion in the x-y plane")
        ax_tau.set_ylabel("tau [N m]")
        if self.tau.shape[1]:
            ax_tau.plot(self.t, self.tau)
            ax_tau.legend([f"tau{i + 1}" for i in range(self.n)], fontsize="x-small", ncol=min(self.n, 5))
            ax_tau.set_title("control signals")
        else:  # a kinematic run, or a dynamic one with record_torques=False
            ax_tau.set_title("control signals (not recorded)")
        ax_err.plot(self.t, self.error * 1e3)
        ax_err.set_ylabel("task error [mm]")
        ax_err.legend(["e_x", "e_y"], fontsize="x-small")
        return self._written(fig, path)

    def plot_trajectory(self, path=None, *, points=None, snapshots: int = 10, model=None):
        """The paper's Fig. 3 layout for trajectory generation: the path with arm snapshots (and the given via
        `points`), the joint trajectories q(t) and the path velocity |xd|(t). Returns the Figure."""
        fig, ax, ax_q, ax_v = self._layout(model, snapshots)
        if points is not None:
            P = np.asarray(points, dtype=float)
            ax.plot(P[:, 0], P[:, 1], "s", color="k", markersize=5, label="path points")
        ax.legend(loc="best", fontsize="small")
        ax.set_title("path in the x-y plane")
        ax_q.plot(self.t, self.q)
        ax_q.set_ylabel("q [rad]")
        ax_q.legend([f"q{i + 1}" for i in range(self.n)], fontsize="x-small", ncol=min(self.n, 5))
        ax_q.set_title("joint trajectories")
        ax_v.plot(self.t, np.linalg.norm(self.xd, axis=1))
        ax_v.set_ylabel("path velocity [m/s]")
        return self._written(fig, path)

    def plot_world(self, path=None, *, activation: float | None = None):
        """The run's world over time, one panel for each part the run has: the clearance (with obstacles), torque
        saturation (commanded and applied tau with +-tau_max) and the joint stops (with limits), the contact's normal
        and friction forces (with contact); see :mod:`nrplanar.plot`. Returns the Figure; writes it to `path`."""
        from matplotlib.figure import Figure

        from . import plot as draw

        panels = []
        if self.clearance is not None:
            panels.append(lambda ax: draw.clearance(self, ax, activation=activation))
        if self.meta.get("limits") is not None:
            panels += [lambda ax: draw.saturation(self, ax), lambda ax: draw.joint_limits(self, ax)]
        if self.contact_force is not None:
            panels.append(lambda ax: draw.contact_forces(self, ax))
        if not panels:
            raise ValueError("the run has no obstacles, limits or contact to plot")
        fig = Figure(figsize=(6, 2.4 * len(panels)), layout="constrained")
        axes = fig.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
        for ax, panel in zip(axes, panels):
            panel(ax)
        for ax in axes[:-1]:
            ax.set_xlabel("")
        return self._written(fig, path)

    def to_html(self, path, **options) -> str:
        """Write the interactive viewer of this run to `path`, one self-contained HTML file (no server, no network):
        the arm in the task plane with play/pause, scrubber, speed, zoom (wheel) and pan (drag), and plots of tau,
        q and the task error linked to it. Returns the path; `options` as :func:`nrplanar.viewer.page`."""
        from . import viewer

        return viewer.page(self, **options).to_html(path)

    def _repr_html_(self):
        """The same viewer inline in a notebook (None, so the text repr shows, for a result without its model)."""
        from . import viewer

        return viewer.page(self)._repr_html_() if "model" in self.meta else None

    def animate(self, path, *, fps: int = 20, speed: float = 1.0, model=None, dpi: int = 80) -> int:
        """Write the motion as a GIF (pillow) or MP4 (ffmpeg, if installed) at `fps` frames per second of video,
        `speed` times real time. Headless and non-blocking; returns the number of frames written."""
        import matplotlib.animation
        from matplotlib.animation import FFMpegWriter, PillowWriter
        from matplotlib.figure import Figure

        from ._nrplanar import joint_positions

        path = os.fspath(path)
        if fps <= 0 or speed <= 0:
            raise ValueError(f"fps and speed must be > 0, got fps={fps}, speed={speed}")
        if not (path.endswith(".gif") or path.endswith(".mp4")):
            raise ValueError(f"path: expected a .gif or .mp4 file name, got {path!r}")
        model = model or self.model()
        frame_times = np.arange(self.t[0], self.t[-1] + 1e-12, speed / fps)
        frames = np.searchsorted(self.t, frame_times).clip(0, len(self.t) - 1)
        P = joint_positions(model, self.q[frames])
        reach = float(np.sum(model.L)) * 1.1
        fig = Figure(figsize=(5, 5))
        ax = fig.add_subplot()
        ax.set_xlim(-reach, reach)
        ax.set_ylim(-reach, reach)
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        if np.isfinite(self.x_ref).all():
            ax.plot(self.x_ref[:, 0], self.x_ref[:, 1], "--", color="0.5", linewidth=1)
        (links,) = ax.plot([], [], "-o", color="C0", linewidth=3, markersize=5)
        (trace,) = ax.plot([], [], "-", color="C3", linewidth=1)
        label = ax.text(0.02, 0.96, "", transform=ax.transAxes, va="top")
        if path.endswith(".mp4") and not matplotlib.animation.writers.is_available("ffmpeg"):
            raise RuntimeError(f"{path}: writing an MP4 needs ffmpeg, which is not installed (Debian: apt-get "
                               "install ffmpeg); write a .gif instead")
        writer = PillowWriter(fps=fps) if path.endswith(".gif") else FFMpegWriter(fps=fps)
        with temporary_beside(path) as tmp, writer.saving(fig, tmp, dpi):
            for j, i in enumerate(frames):
                links.set_data(P[j, 0], P[j, 1])
                trace.set_data(P[: j + 1, 0, -1], P[: j + 1, 1, -1])
                label.set_text(f"t = {self.t[i]:.2f} s")
                writer.grab_frame()
        return len(frames)


def _column_names(shapes: dict) -> list:
    """The CSV's columns for arrays of these shapes: t, then q1 .. qn for joint arrays, x_x, x_y for plane ones."""
    names = []
    for k, shape in shapes.items():
        if len(shape) == 1:
            names.append(k)
        elif k in ("x", "xd", "x_ref", "xd_ref", "error", "contact_force", "measured_force"):
            names += [f"{k}_x", f"{k}_y"]
        elif len(shape) == 3:  # a sensitivity: component i, parameter entry j
            names += [f"{k}_{i + 1}_{j + 1}" for i in range(shape[1]) for j in range(shape[2])]
        else:
            names += [f"{k}{i + 1}" for i in range(shape[1])]
    return names


def _checked_header(header, bad) -> dict:
    """The header of a result file, checked: its format, and arrays whose shapes fit one run."""
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        bad(f"format {header.get('format') if isinstance(header, dict) else None!r}, expected {FORMAT} (written by "
            "another version?)")
    shapes = header.get("shapes")
    if not isinstance(shapes, dict) or any(k not in shapes for k in ARRAYS):
        bad("the header lists no shapes for the arrays")
    if len(shapes["t"]) != 1 or len(shapes["q"]) != 2:
        bad("t and q have the wrong number of dimensions")
    T, n = shapes["t"][0], shapes["q"][1]
    P = shapes.get("contact_state", [T, 0])[1] if len(shapes.get("contact_state", [T, 0])) == 2 else -1
    expected = {"q": [T, n], "qd": [T, n], "tau_applied": [T, n], "clearance": [T], "contact_force": [T, 2],
                "contact_point": [T, 2 * P], "contact_pair_force": [T, 2 * P], "contact_state": [T, P],
                "contact_energy": [T, 4], "measured_force": [T, 2],
                **{k: [T, 2] for k in ("x", "xd", "x_ref", "xd_ref", "error")}}
    names = {d: [k.split(".", 1)[1] for k in shapes if k.startswith(d + ".")] for d in SENSITIVITIES}
    for d in SENSITIVITIES[1:]:
        if names[d] and names[d] != names["sensitivity"]:
            bad(f"{d} has the parameters {names[d]}, sensitivity {names['sensitivity']}")
    rows_of = {"sensitivity": 2 * n, "tau_sensitivity": n, "error_sensitivity": 2}
    for k, shape in shapes.items():
        if k.startswith("signals."):
            if shape != [T]:
                bad(f"{k} has shape {tuple(shape)}, expected ({T},)")
            continue
        if k.split(".", 1)[0] in SENSITIVITIES and "." in k:
            rows = rows_of[k.split(".", 1)[0]]
            if len(shape) != 3 or shape[:2] != [T, rows] or shape[2] < 1:
                bad(f"{k} has shape {tuple(shape)}, expected ({T}, {rows}, size >= 1)")
            continue
        if k not in ARRAYS + OPTIONAL:
            bad(f"unknown array {k!r}")
        if k in ("qdd", "tau"):
            if shape not in ([T, n], [T, 0]):
                bad(f"{k} has shape {tuple(shape)}, expected ({T}, {n}) or ({T}, 0) for a kinematic run")
        elif k != "t" and shape != expected[k]:
            bad(f"{k} has shape {tuple(shape)}, expected {tuple(expected[k])}")
    return header
