"""The result of a simulation as a small record of numpy arrays, with plots, an animation and files.

Rows belong to the output times: ``t`` has shape (T,), ``q, qd, qdd, tau`` (T, n), ``x, xd, x_ref, xd_ref, error``
(T, 2). ``stats`` holds the solver's counters and ``meta`` whatever describes the run (the arm's parameters, the
task, the controller); both are saved with the arrays and loaded back.
"""

from __future__ import annotations

import dataclasses
import json
import os
import tempfile
import numpy as np

ARRAYS = ("t", "q", "qd", "qdd", "tau", "x", "xd", "x_ref", "xd_ref", "error")


def _atomic_write(path, write):
    """Write through a temporary file in the same folder, then rename: a failure leaves no half-written file."""
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".tmp-", suffix=os.path.splitext(path)[1])
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
    return path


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
    # distance (T,) [m], the contact force (T, 2) [N]; None when the run has none
    tau_applied: np.ndarray | None = None
    clearance: np.ndarray | None = None
    contact_force: np.ndarray | None = None

    @classmethod
    def from_native(cls, native, meta: dict | None = None) -> "Result":
        """Copy the arrays out of the compiled module's result (any object with the same attribute names): the
        native record hands out views of its memory, so this is the only copy on the way to Python."""
        arrays = {k: np.array(getattr(native, k), dtype=float, order="C") for k in ARRAYS}
        stats = native.stats if isinstance(native.stats, dict) else {
            k: getattr(native.stats, k) for k in dir(native.stats) if not k.startswith("_")}
        return cls(**arrays, stats=dict(stats), meta=dict(meta or {}))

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
    def save(self, path) -> str:
        """Save to ``.npz`` (arrays, stats and meta) or ``.csv`` (one row per sample, meta in a '#' header)."""
        path = os.fspath(path)
        if path.endswith(".npz"):
            header = json.dumps({"stats": self.stats, "meta": self.meta})
            return _atomic_write(path, lambda f: np.savez(f, header=np.array(header),
                                                          **{k: getattr(self, k) for k in ARRAYS}))
        if path.endswith(".csv"):
            names, columns = self._columns()
            header = "# " + json.dumps({"stats": self.stats, "meta": self.meta, "n": self.n}) + "\n" + ",".join(names)
            table = np.column_stack(columns) if len(self.t) else np.zeros((0, len(names)))
            return _atomic_write(path, lambda f: np.savetxt(f, table, delimiter=",", header=header, comments="",
                                                             fmt="%.17g"))
        raise ValueError(f"path: expected a .npz or .csv file name, got {path!r}")

    @classmethod
    def load(cls, path) -> "Result":
        """Load a result written by :meth:`save`."""
        path = os.fspath(path)
        if path.endswith(".npz"):
            with np.load(path) as f:
                header = json.loads(str(f["header"]))
                return cls(**{k: f[k] for k in ARRAYS}, stats=header["stats"], meta=header["meta"])
        if path.endswith(".csv"):
            with open(path) as f:
                header = json.loads(f.readline()[1:])
                names = f.readline().strip().split(",")
            table = np.loadtxt(path, delimiter=",", skiprows=2, ndmin=2).reshape(-1, len(names))
            n = header["n"]
            arrays, col = {}, 0
            for k in ARRAYS:
                width = 1 if k == "t" else (n if k in ("q", "qd", "qdd", "tau") else 2)
                arrays[k] = table[:, col] if k == "t" else table[:, col:col + width]
                col += width
            return cls(**arrays, stats=header["stats"], meta=header["meta"])
        raise ValueError(f"path: expected a .npz or .csv file name, got {path!r}")

    def _columns(self):
        names, columns = ["t"], [self.t]
        for k in ARRAYS[1:]:
            a = getattr(self, k)
            if k in ("q", "qd", "qdd", "tau"):
                names += [f"{k}{i + 1}" for i in range(a.shape[1])]
            else:
                names += [f"{k}_x", f"{k}_y"]
            columns.append(a)
        return names, columns

    # pictures ----------------------------------------------------------------------------------------------
    def plot(self, path=None, *, snapshots: int = 8, model=None):
        """The paper's Fig. 2 layout: motion in the x-y plane (arm snapshots, tip path, reference path), joint
        torques tau(t) and the task error. Returns the Figure; writes it to `path` if given (no window opens)."""
        from matplotlib.figure import Figure

        from . import plot as draw

        model = model or self.model()
        fig = Figure(figsize=(11, 5), layout="constrained")
        grid = fig.add_gridspec(2, 2, width_ratios=[1.1, 1])
        ax = fig.add_subplot(grid[:, 0])
        draw.snapshots(model, self.q, ax, count=snapshots)
        if np.isfinite(self.x_ref).all():
            ax.plot(self.x_ref[:, 0], self.x_ref[:, 1], "--", color="k", linewidth=1, label="reference")
        ax.legend(loc="best", fontsize="small")
        ax.set_title("motion in the x-y plane")
        ax_tau = fig.add_subplot(grid[0, 1])
        ax_tau.plot(self.t, self.tau)
        ax_tau.set_ylabel("tau [N m]")
        ax_tau.legend([f"tau{i + 1}" for i in range(self.n)], fontsize="x-small", ncol=min(self.n, 5))
        ax_tau.set_title("control signals")
        ax_err = fig.add_subplot(grid[1, 1], sharex=ax_tau)
        ax_err.plot(self.t, self.error * 1e3)
        ax_err.set_ylabel("task error [mm]")
        ax_err.set_xlabel("t [s]")
        ax_err.legend(["e_x", "e_y"], fontsize="x-small")
        if path is not None:
            _atomic_write(path, lambda f: fig.savefig(f, format=os.path.splitext(os.fspath(path))[1][1:], dpi=110))
        return fig

    def plot_trajectory(self, path=None, *, points=None, snapshots: int = 10, model=None):
        """The paper's Fig. 3 layout for trajectory generation: the path with arm snapshots (and the given via
        `points`), the joint trajectories q(t) and the path velocity |xd|(t). Returns the Figure."""
        from matplotlib.figure import Figure

        from . import plot as draw

        model = model or self.model()
        fig = Figure(figsize=(11, 5), layout="constrained")
        grid = fig.add_gridspec(2, 2, width_ratios=[1.1, 1])
        ax = fig.add_subplot(grid[:, 0])
        draw.snapshots(model, self.q, ax, count=snapshots)
        if points is not None:
            P = np.asarray(points, dtype=float)
            ax.plot(P[:, 0], P[:, 1], "s", color="k", markersize=5, label="path points")
        ax.legend(loc="best", fontsize="small")
        ax.set_title("path in the x-y plane")
        ax_q = fig.add_subplot(grid[0, 1])
        ax_q.plot(self.t, self.q)
        ax_q.set_ylabel("q [rad]")
        ax_q.legend([f"q{i + 1}" for i in range(self.n)], fontsize="x-small", ncol=min(self.n, 5))
        ax_q.set_title("joint trajectories")
        ax_v = fig.add_subplot(grid[1, 1], sharex=ax_q)
        ax_v.plot(self.t, np.linalg.norm(self.xd, axis=1))
        ax_v.set_ylabel("path velocity [m/s]")
        ax_v.set_xlabel("t [s]")
        if path is not None:
            _atomic_write(path, lambda f: fig.savefig(f, format=os.path.splitext(os.fspath(path))[1][1:], dpi=110))
        return fig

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
        writer = PillowWriter(fps=fps) if path.endswith(".gif") else FFMpegWriter(fps=fps)
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        tmp = os.path.join(os.path.dirname(os.path.abspath(path)), ".tmp-" + os.path.basename(path))
        try:
            with writer.saving(fig, tmp, dpi):
                for j, i in enumerate(frames):
                    links.set_data(P[j, 0], P[j, 1])
                    trace.set_data(P[: j + 1, 0, -1], P[: j + 1, 1, -1])
                    label.set_text(f"t = {self.t[i]:.2f} s")
                    writer.grab_frame()
            os.replace(tmp, path)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
        return len(frames)

