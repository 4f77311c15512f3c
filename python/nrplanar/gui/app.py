"""The simulation window (the paper's Fig. 1): manipulator, task and control panels, the task plane animated while
the run simulates, and the plots and exports of its result.

The widgets only mirror a :class:`~nrplanar.gui.form.Form`: each entry writes its string into the form, which
checks it and builds the run; the window marks what the form rejects. The simulation runs on a worker thread
(:class:`~nrplanar.gui.runner.Runner`), and Tk's thread polls its queue with ``after()``.
"""

from __future__ import annotations

import collections
import json
import math
import queue
import re
import sys
import time
import tkinter as tk
import traceback
from tkinter import filedialog, ttk
from tkinter import font as tkfont

import numpy as np
from matplotlib.backends.backend_tkagg import FigureCanvasTkAgg
from matplotlib.figure import Figure

from .. import catalog, runfile, schema
from .. import plot as draw
from .._nrplanar import joint_positions
from ..files import atomic_write
from .form import (ARM_KEYS, ARM_PRESETS, CLICK_DIGITS, CONTROLLER_KINDS, CRITERIA, EXAMPLES, LINK_KEYS,
                   OBSTACLE_KINDS, SOLVER_FIELDS, SWITCHED, TASK_KINDS, FieldError, Form, describe, field_info)
from .form import _click_field, _criterion_entry, _points_field
from .runner import Runner

POLL_MS = 30
VALIDATE_MS = 150  # typing pauses this long before the form is checked and the arm redrawn
RTF_WINDOW = 1.0  # [s] of wall time over which the real-time factor is measured
BAD = "#ffb0b0"
WIDTH, HEIGHT = 1280, 800
FONT_SIZE = 9  # small enough for all panels to fit a 1280 x 800 screen
GRAB = 0.015  # a press this close to an obstacle (a fraction of the plane's width) grabs it for dragging
NEW_SIZE = 0.08  # a new obstacle's size, a fraction of the arm's reach
class App:
    """The window on a Tk root. ``path`` is a run file to open (default: the line5r example)."""

    def __init__(self, root: tk.Tk, *, path=None):
        self.root = root
        self.form = Form.example("line5r")
        self.runner = Runner()
        self.vars: dict[str, tk.StringVar] = {}
        self.widgets: dict[str, tk.Widget] = {}
        self.errors: dict[str, str] = {}
        self.result = None  # the last run's Result (partial if it failed or was stopped)
        self.result_run = None  # the Run it came from
        self.frames = 0  # task-plane redraws during runs
        self._model = None
        self._trace: list = []
        self._rtf: collections.deque = collections.deque()
        self._last_sample = None
        self._pending = None
        self._quiet = False  # set while the window writes fields itself
        self.busy = False  # from Run until the run's end has been shown
        self._dirty = False  # the setup changed since the plane last showed it (a result stays until then)
        self.duration = None  # the path task's duration label, when shown
        self._drag = None  # (obstacle index, press point, its fields at the press) while an obstacle is dragged
        self._placing = None  # the kind of obstacle the next click on the task plane places
        self.obstacle_artists: list = []  # what the task plane draws for each obstacle, in the form's order
        self.contact_artists: list = []  # contact points and force arrows of the shown result
        self.reported: list = []  # exceptions raised in callbacks (shown in the status line), oldest first
        root.title("nrplanar: dynamic simulation of n-R planar manipulators")
        # the figures ask for little room, so the window's size is set here and they fill what is left
        # (less the menu bar, which lies outside the geometry when no window manager frames the window)
        root.geometry(f"{min(WIDTH, root.winfo_screenwidth())}x{min(HEIGHT, root.winfo_screenheight() - 30)}+0+0")
        root.report_callback_exception = self._report
        self._style()
        self._menu()
        self._layout()
        if path is not None:
            self.open_setup(path)
        else:
            self._rebuild()
        root.protocol("WM_DELETE_WINDOW", self.close)
        root.after(POLL_MS, self._poll)

    # building the window ------------------------------------------------------------------------------------
    def _style(self):
        for name in ("TkDefaultFont", "TkTextFont", "TkMenuFont", "TkHeadingFont"):
            tkfont.nametofont(name).configure(size=FONT_SIZE)
        style = ttk.Style(self.root)
        style.theme_use("clam")  # the theme whose entries take a background colour
        style.configure("Bad.TEntry", fieldbackground=BAD)
        style.map("Bad.TCombobox", fieldbackground=[("readonly", BAD)])
        style.configure("Bad.TLabel", foreground="#b00000")
        style.configure("Error.TLabel", foreground="#b00000")
        style.configure("Head.TLabel", font=("TkDefaultFont", FONT_SIZE, "bold"))

    def _menu(self):
        bar = tk.Menu(self.root)
        file = tk.Menu(bar, tearoff=False)
        file.add_command(label="Open setup...", command=self.open_setup)
        file.add_command(label="Save setup...", command=self.save_setup)
        file.add_separator()
        file.add_command(label="Export figure...", command=self.export_figure)
        file.add_command(label="Export animation...", command=self.export_animation)
        file.add_command(label="Export results...", command=self.export_results)
        file.add_separator()
        file.add_command(label="Quit", command=self.close)
        bar.add_cascade(label="File", menu=file)
        examples = tk.Menu(bar, tearoff=False)
        for name in (*EXAMPLES, "uniform"):
            label = runfile.summary(name) if name in EXAMPLES else "a uniform 3-R arm on a circle"
            examples.add_command(label=label, command=lambda name=name: self.load_example(name))
        bar.add_cascade(label="Examples", menu=examples)
        self.root.config(menu=bar)

    def _layout(self):
        root = self.root
        root.columnconfigure(1, weight=1)
        root.rowconfigure(0, weight=1)
        left = ttk.Frame(root, padding=4)
        left.grid(row=0, column=0, sticky="ns")
        right = ttk.Frame(root, padding=4)
        right.grid(row=0, column=1, sticky="nsew")
        right.columnconfigure(0, weight=1)
        right.rowconfigure(0, weight=1)

        # Manipulator panel
        arm = ttk.LabelFrame(left, text="Manipulator", padding=4)
        arm.pack(fill="x")
        top = ttk.Frame(arm)
        top.pack(fill="x")
        ttk.Label(top, text="preset").pack(side="left")
        self.preset = tk.StringVar(value="line5r")
        ttk.Combobox(top, textvariable=self.preset, values=ARM_PRESETS, width=8, state="readonly").pack(side="left")
        ttk.Button(top, text="Apply", width=6, command=self.apply_preset).pack(side="left", padx=2)
        ttk.Label(top, text="   links n").pack(side="left")
        self.n_var = tk.StringVar()
        self.n_box = ttk.Spinbox(top, from_=1, to=12, width=4, textvariable=self.n_var, state="readonly",
                                 command=self._n_changed)
        self.n_box.pack(side="left")
        self.links = ttk.Frame(arm)
        self.links.pack(fill="x", pady=2)
        rest = ttk.Frame(arm)
        rest.pack(fill="x")
        for i, key in enumerate(ARM_KEYS):
            self._field(rest, f"arm.{key}", i // 2, 2 * (i % 2), width=10 if key == "B" else 6)
        for i, f in enumerate(schema.INITIAL):
            self._field(rest, f"initial.{f.name}", 2 + i, 0, width=32, span=3)

        # Task and world, a tab each: the task; the obstacles (add one of a kind, its fields in a row, drag it on
        # the task plane); the limits, the contact and the force sensor (a switch, and the fields while on)
        world = ttk.Notebook(left, padding=2)
        world.pack(fill="both", expand=True, pady=(4, 0))
        task = ttk.Frame(world, padding=4)
        world.add(task, text="Task")
        obstacles = ttk.Frame(world, padding=4)
        world.add(obstacles, text="Obstacles")
        self.switched = {}
        for section, e in SWITCHED.items():
            self.switched[section] = ttk.Frame(world, padding=4)
            world.add(self.switched[section], text=e.title)
        solver = ttk.Frame(world, padding=4)  # the solver's options: a tab, since the control panel is full
        world.add(solver, text="Solver")
        for i, f in enumerate(SOLVER_FIELDS):
            self._field(solver, f"solver.{f.name}", i, 0, width=10)
        self.world = world
        kinds = ttk.Frame(task)
        kinds.pack(fill="x")
        self.vars["task.kind"] = tk.StringVar()
        for kind in TASK_KINDS:
            ttk.Radiobutton(kinds, text=kind, value=kind, variable=self.vars["task.kind"],
                            command=self._task_kind_changed).pack(side="left")
        self.task_fields = ttk.Frame(task)
        self.task_fields.pack(fill="both", expand=True, pady=2)

        head = ttk.Frame(obstacles)
        head.pack(fill="x")
        self.obstacle_kind = tk.StringVar(value=OBSTACLE_KINDS[0])
        ttk.Combobox(head, textvariable=self.obstacle_kind, values=OBSTACLE_KINDS, width=8,
                     state="readonly").pack(side="left")
        ttk.Button(head, text="Place", width=6, command=self.place_obstacle).pack(side="left", padx=2)
        ttk.Label(head, text="then click on the plane;\ndrag one there to move it", foreground="#666666").pack(
            side="left", padx=4)
        self.obstacle_frame = ttk.Frame(obstacles)
        self.obstacle_frame.pack(fill="x")

        # task plane and result plots
        figures = ttk.Frame(right)
        figures.grid(row=0, column=0, sticky="nsew")
        figures.columnconfigure(0, weight=5)
        figures.columnconfigure(1, weight=4)
        figures.rowconfigure(0, weight=1)
        self.plane_fig = Figure(figsize=(3, 3), dpi=100)
        self.plane_fig.subplots_adjust(left=0.17, right=0.97, bottom=0.1, top=0.95)
        self.ax = self.plane_fig.add_subplot()
        self.ax.set_aspect("equal", adjustable="datalim")  # the plane fills its part of the window
        self.ax.set_xlabel("x [m]")
        self.ax.set_ylabel("y [m]")
        self.ax.grid(True, color="0.9")
        (self.ref_line,) = self.ax.plot([], [], "-", color="0.75", linewidth=4, label="reference")
        (self.points_line,) = self.ax.plot([], [], "s", color="k", markersize=5, label="path points")
        (self.trace_line,) = self.ax.plot([], [], "-", color="C3", linewidth=1.3, label="tip trace")
        (self.arm_line,) = self.ax.plot([], [], "-o", color="C0", linewidth=3, markersize=6,
                                        markerfacecolor="white", label="arm")
        self.ax.plot([0.0], [0.0], marker=(3, 0, 0), color="0.3", markersize=12)
        self.time_text = self.ax.text(0.02, 0.97, "", transform=self.ax.transAxes, va="top")
        self.ax.legend(loc="lower left", fontsize="small")
        # The moving parts are blitted over a saved background during a run: redrawing the whole figure at
        # every frame would hold the animation to a few frames per second.
        self._moving = (self.trace_line, self.arm_line, self.time_text)
        for artist in self._moving:
            artist.set_animated(True)
        self._background = None
        self.plane = FigureCanvasTkAgg(self.plane_fig, master=figures)
        self.plane.mpl_connect("draw_event", self._drawn)
        self.plane.get_tk_widget().grid(row=0, column=0, sticky="nsew")
        self.plane.mpl_connect("button_press_event", self._clicked)
        self.plane.mpl_connect("motion_notify_event", self._dragged)
        self.plane.mpl_connect("button_release_event", self._released)
        self.plots_fig = Figure(figsize=(2.5, 3), dpi=100)
        self.plots = FigureCanvasTkAgg(self.plots_fig, master=figures)
        self.plots.get_tk_widget().grid(row=0, column=1, sticky="nsew")
        self._plot_result()

        # Control panel
        control = ttk.LabelFrame(right, text="Control", padding=4)
        control.grid(row=1, column=0, sticky="ew", pady=(4, 0))
        scheme = ttk.Frame(control)
        scheme.grid(row=0, column=0, sticky="nw")
        ttk.Label(scheme, text="scheme").grid(row=0, column=0, sticky="w")
        self.vars["controller.kind"] = tk.StringVar()
        box = ttk.Combobox(scheme, textvariable=self.vars["controller.kind"], values=CONTROLLER_KINDS, width=20,
                           state="readonly")
        box.grid(row=0, column=1, columnspan=3, sticky="w")
        box.bind("<<ComboboxSelected>>", lambda e: self._controller_kind_changed())
        self.widgets["controller.kind"] = box
        self.gains = ttk.Frame(scheme)
        self.gains.grid(row=1, column=0, columnspan=4, sticky="nw")

        # buttons and status
        bar = ttk.Frame(right)
        bar.grid(row=2, column=0, sticky="ew", pady=(4, 0))
        self.run_button = ttk.Button(bar, text="Run", command=self.run)
        self.pause_button = ttk.Button(bar, text="Pause", command=self.pause, state="disabled")
        self.stop_button = ttk.Button(bar, text="Stop", command=self.stop, state="disabled")
        self.reset_button = ttk.Button(bar, text="Reset", command=self.reset)
        for b in (self.run_button, self.pause_button, self.stop_button, self.reset_button):
            b.pack(side="left", padx=2)
        ttk.Label(bar, text="   playback speed x").pack(side="left")
        self._entry(bar, "playback.speed", width=6).pack(side="left")
        self.message = ttk.Label(bar, text="", style="Error.TLabel")
        self.message.pack(side="left", padx=8)
        self.status = ttk.Label(root, text="ready", relief="sunken", anchor="w", padding=(4, 1))
        self.status.grid(row=1, column=0, columnspan=2, sticky="ew")

        # one tooltip, shown over a field marked invalid
        self.tip = tk.Label(root, bg="#ffffe0", relief="solid", borderwidth=1, justify="left", wraplength=360)

    def _entry(self, parent, field: str, *, width: int = 8) -> ttk.Entry:
        """An entry bound to the form's field: typing writes the form and schedules a check."""
        var = self.vars.setdefault(field, tk.StringVar())
        var.set(self._value(field))
        var.trace_add("write", lambda *a, field=field: self._changed(field))
        entry = ttk.Entry(parent, textvariable=var, width=width)
        self._bind_tip(entry, field)
        self.widgets[field] = entry
        return entry

    def _field(self, parent, field, row, column, *, width=8, span=1, choices=None, command=None):
        """A labelled entry for a field id, or a list to choose from for a choice; the label is the table's
        name and unit, and the field's meaning shows when the pointer rests on it."""
        info = field_info(field)
        label = ttk.Label(parent, text=info.label if info else field.split(".")[-1])
        label.grid(row=row, column=column, sticky="w", padx=(0, 3))
        choices = choices or (info.choices if info is not None and info.type == "choice" else None)
        if info is not None and info.type == "obstacles":  # not typed: the run's obstacles, or the run file's own
            own = self.form.values.get(field, "")
            widget = ttk.Label(parent, text=f"its own {len(json.loads(own))} (from the run file)" if own else
                               "the run's (Obstacles tab)", foreground="#666666")
        elif choices:
            var = self.vars.setdefault(field, tk.StringVar())
            var.set(self._value(field))
            var.trace_add("write", lambda *a, field=field: self._changed(field))
            widget = ttk.Combobox(parent, textvariable=var, values=list(choices), width=width + 3, state="readonly")
            if command is not None:
                widget.bind("<<ComboboxSelected>>", lambda e: command())
            self._bind_tip(widget, field)
            self.widgets[field] = widget
        else:
            widget = self._entry(parent, field, width=width)
        if info is not None:
            self._bind_help(label, info)
        widget.grid(row=row, column=column + 1, columnspan=span, sticky="w", padx=(0, 6), pady=1)

    def _value(self, field: str) -> str:
        m = re.match(r"task\.\w+\.\w+\.(\d+)\.([xy])$", field)
        if m:
            return self.form.points[int(m.group(1)) - 1]["xy".index(m.group(2))]
        return self.form.values.get(field, "")

    def _rebuild(self):
        """Re-create the parts that depend on n, the task kind and the controller, from the form."""
        self._dirty = not self.runner.running
        self._quiet = True
        try:
            rebuilt = (r"(arm\.(L|Lc|m|I)\.|task\.\w+\.|controller\.\w+\.|obstacle\.|"
                       + "|".join(rf"{section}\." for section in SWITCHED) + ")")
            for field in [f for f in {*self.widgets, *self.vars} if re.match(rebuilt, f)]:
                self.widgets.pop(field, None)
                self.vars.pop(field, None)
            self.duration = None
            for frame in (self.links, self.task_fields, self.gains, self.obstacle_frame, *self.switched.values()):
                for child in frame.winfo_children():
                    child.destroy()
            self._build_links()
            self._build_task()
            self._build_gains()
            self._build_obstacles()
            self._build_plant()
            for field, var in self.vars.items():
                if var.get() != self._value(field):
                    var.set(self._value(field))
            self.n_var.set(str(self.form.n))
            if self.form.arm_preset is not None:
                self.preset.set(self.form.arm_preset.get("preset", "uniform"))
        finally:
            self._quiet = False
        self._revalidate()

    def _build_links(self):
        heads = ("link", "L [m]", "Lc [m]", "m [kg]", "I [kg m²]")
        for j, head in enumerate(heads):
            ttk.Label(self.links, text=head, style="Head.TLabel").grid(row=0, column=j, sticky="w")
        for i in range(1, self.form.n + 1):
            ttk.Label(self.links, text=str(i)).grid(row=i, column=0)
            for j, key in enumerate(LINK_KEYS, 1):
                self._entry(self.links, f"arm.{key}.{i}", width=19 if key == "I" else 8).grid(
                    row=i, column=j, padx=1, pady=1)

    def _build_task(self):
        kind = self.form.values["task.kind"]
        frame = self.task_fields
        if kind == "none":
            ttk.Label(frame, text="no task: the joint-space controllers hold q_ref").grid(row=0, column=0)
            return
        fields = [f for f in catalog.entry("task", kind).fields if f.type != "points"]
        for i, f in enumerate(fields):
            self._field(frame, f"task.{kind}.{f.name}", i // 2, 2 * (i % 2), width=12 if f.type == "point" else 7)
        points = _points_field(kind)
        if points is None:
            if (click := _click_field(kind)) is not None:
                ttk.Label(frame, text=f"click on the task plane to place {click.name}",
                          foreground="#666666").grid(row=9, column=0, columnspan=4, sticky="w")
            return
        self.duration = ttk.Label(frame, text="")
        self.duration.grid(row=2, column=0, columnspan=4, sticky="w")
        table_id = f"task.{kind}.{points.name}"
        head = ttk.Label(frame, text=f"{points.label}  (type, or click on the task plane)", style="Head.TLabel")
        head.grid(row=3, column=0, columnspan=4, sticky="w")
        self.widgets[table_id] = head
        self._bind_tip(head, table_id)
        # the table scrolls: a path may have many points
        box = ttk.Frame(frame)
        box.grid(row=4, column=0, columnspan=4, sticky="nsew")
        frame.rowconfigure(4, weight=1)
        canvas = tk.Canvas(box, height=150, width=300, highlightthickness=0)
        scroll = ttk.Scrollbar(box, orient="vertical", command=canvas.yview)
        table = ttk.Frame(canvas)
        table.bind("<Configure>", lambda e: canvas.configure(scrollregion=canvas.bbox("all")))
        canvas.create_window((0, 0), window=table, anchor="nw")
        canvas.configure(yscrollcommand=scroll.set)
        canvas.pack(side="left", fill="both", expand=True)
        scroll.pack(side="right", fill="y")
        for j, h in enumerate(("#", "x", "y")):
            ttk.Label(table, text=h, style="Head.TLabel").grid(row=0, column=j)
        for i in range(1, len(self.form.points) + 1):
            ttk.Label(table, text=str(i)).grid(row=i, column=0, padx=2)
            for j, c in enumerate("xy", 1):
                self._entry(table, f"{table_id}.{i}.{c}", width=9).grid(row=i, column=j, padx=1, pady=1)
            ttk.Button(table, text="✕", width=2, command=lambda i=i: self._remove_point(i)).grid(row=i, column=3)
        buttons = ttk.Frame(frame)
        buttons.grid(row=5, column=0, columnspan=4, sticky="w")
        ttk.Button(buttons, text="Add point", command=self._add_point).pack(side="left")
        ttk.Button(buttons, text="Clear", command=self._clear_points).pack(side="left", padx=2)

    def _build_gains(self):
        kind = self.form.values["controller.kind"]
        row = 1
        for i, f in enumerate(catalog.entry("controller", kind).fields):
            if f.type == "criterion":
                continue
            self._field(self.gains, f"controller.{kind}.{f.name}", row + i // 2, 2 * (i % 2),
                        width=14 if f.type == "joints" else 7)
        fields = catalog.entry("controller", kind).fields
        if not any(f.type == "criterion" for f in fields):
            return
        row += (len(fields) + 1) // 2
        self._field(self.gains, f"controller.{kind}.criterion.kind", row, 0, choices=CRITERIA, width=16,
                    command=self._rebuild)
        entry = _criterion_entry(self.form.values.get(f"controller.{kind}.criterion.kind", "none"))
        for i, g in enumerate(entry.fields if entry is not None else ()):
            self._field(self.gains, f"controller.{kind}.criterion.{g.name}", row + 1 + i // 2, 2 * (i % 2),
                        width=14 if g.type == "joints" else 7)

    def _build_obstacles(self):
        """A row per obstacle: its number and kind, its fields (from its kind's table), a button to remove it."""
        for i in range(1, self.form.obstacles + 1):
            kind = self.form.values[f"obstacle.{i}.kind"]
            row = ttk.Frame(self.obstacle_frame)
            row.pack(fill="x")
            ttk.Label(row, text=f"{i} {kind}", width=8).grid(row=0, column=0, sticky="w")
            for j, f in enumerate(catalog.entry("obstacle", kind).fields):
                self._field(row, f"obstacle.{i}.{f.name}", 0, 1 + 2 * j, width=22 if f.type == "points" else
                            9 if f.type == "point" else 6)
            ttk.Button(row, text="✕", width=2, command=lambda i=i: self.remove_obstacle(i)).grid(row=0, column=9)

    def _build_plant(self):
        """[limits], [contact] and [force_sensor], a tab each: a switch (the run has the section or not), its fields
        while on."""
        for section, e in SWITCHED.items():
            frame = self.switched[section]
            var = self.vars[f"{section}.on"] = tk.StringVar(value=self.form.values[f"{section}.on"])
            ttk.Checkbutton(frame, text=f"on ([{section}] in the run)", variable=var, onvalue="true",
                            offvalue="false",
                            command=lambda section=section: self.switch(section, self.vars[f"{section}.on"].get())
                            ).grid(row=0, column=0, columnspan=4, sticky="w")
            if self.form.values[f"{section}.on"] != "true":
                ttk.Label(frame, text=e.summary, wraplength=350, foreground="#666666").grid(
                    row=1, column=0, columnspan=4, sticky="w")
                continue
            for i, f in enumerate(e.fields):
                self._field(frame, f"{section}.{f.name}", 1 + i, 0, width=24 if f.type == "joints" else 8)

    # reacting to the user ----------------------------------------------------------------------------------------
    def switch(self, section: str, on: str):
        """Give the run a [limits], [contact] or [force_sensor] section ("true") or none ("false")."""
        self.form.values[f"{section}.on"] = on
        self._rebuild()

    def place_obstacle(self):
        """Place: the next left click on the task plane puts an obstacle of the chosen kind there."""
        self._placing = self.obstacle_kind.get()
        self.status_text(f"click on the task plane to place the {self._placing}")

    def add_obstacle(self, kind: str | None = None, at=None):
        """Add an obstacle of `kind` (default: the chosen one) at the point `at` [m] (default: the middle of the
        task plane), sized by the arm's reach: its first point at `at`, each further one a step away, each number
        NEW_SIZE of the reach (a polygon is a triangle around `at`). Returns its index."""
        kind = kind or self.obstacle_kind.get()
        (x0, x1), (y0, y1) = self.ax.get_xlim(), self.ax.get_ylim()
        centre = np.array([(x0 + x1) / 2, (y0 + y1) / 2] if at is None else at, dtype=float)
        model = self.form.preview()[0]
        size = NEW_SIZE * (float(np.sum(model.L)) if model is not None else 1.0)
        params, step = {}, 0
        for f in catalog.entry("obstacle", kind).fields:
            if f.type == "point":
                params[f.name] = np.round(centre + [size * step, size * step], CLICK_DIGITS).tolist()
                step += 1
            elif f.type == "points":
                angles = 2 * np.pi * np.arange(3) / 3 + np.pi / 2
                ring = centre + size * np.column_stack([np.cos(angles), np.sin(angles)])
                params[f.name] = np.round(ring, CLICK_DIGITS).tolist()
            elif f.type == "number":
                params[f.name] = round(size, CLICK_DIGITS)
        index = self.form.add_obstacle(kind, params)
        self._rebuild()
        self.status_text(f"added obstacle {index} ({kind}) at ({centre[0]:.3f}, {centre[1]:.3f}): drag it to move it")
        return index

    def remove_obstacle(self, index: int):
        """Remove obstacle `index` (1-based); the ones after it move up."""
        self.form.remove_obstacle(index)
        self._rebuild()

    def _changed(self, field: str):
        if self._quiet:
            return
        text = self.vars[field].get()
        m = re.match(r"task\.\w+\.\w+\.(\d+)\.([xy])$", field)
        if m:
            self.form.points[int(m.group(1)) - 1]["xy".index(m.group(2))] = text
        else:
            self.form.values[field] = text
        if field != "playback.speed" and not self.runner.running:
            self._dirty = True
        if field == "playback.speed" and self.runner.running:
            try:
                self.runner.speed = self.form.speed
            except ValueError:
                pass  # marked by the check below
        if self._pending is not None:
            self.root.after_cancel(self._pending)
        self._pending = self.root.after(VALIDATE_MS, self._revalidate)

    def _n_changed(self):
        self.form.set_n(int(self.n_var.get()))
        self._rebuild()

    def _task_kind_changed(self):
        self.form.values["task.kind"] = self.vars["task.kind"].get()
        self._rebuild()

    def _controller_kind_changed(self):
        self.form.values["controller.kind"] = self.vars["controller.kind"].get()
        self._rebuild()

    def apply_preset(self):
        """Put the chosen preset arm into the table (the task and controller stay)."""
        self.form.apply_arm_preset(self.preset.get())
        self._rebuild()

    def load_example(self, name: str):
        """Load a whole example setup ("line5r", "path4r", "uniform")."""
        if self.runner.running:
            self.status_text("stop the run first", error=True)
            return
        speed = self.form.values["playback.speed"]
        self.form = Form.example(name)
        self.form.values["playback.speed"] = speed
        if name in ARM_PRESETS:
            self.preset.set(name)
        self.reset()
        self._rebuild()

    def _add_point(self):
        x, y = (self.form.points[-1] if self.form.points else ("0.0", "0.0"))
        self.form.add_point(x, y)
        self._rebuild()

    def _remove_point(self, index):
        self.form.remove_point(index)
        self._rebuild()

    def _clear_points(self):
        self.form.points.clear()
        self._rebuild()

    def _clicked(self, event):
        """A left click on the task plane places the task (path points, the point, the line's end, the centre)."""
        if event.inaxes is not self.ax or event.button != 1 or self.runner.running:
            return
        if self._placing is not None:
            kind, self._placing = self._placing, None
            self.add_obstacle(kind, (event.xdata, event.ydata))
            return
        x0, x1 = self.ax.get_xlim()
        index = self.form.obstacle_at(event.xdata, event.ydata, GRAB * (x1 - x0))
        if index is not None:  # a press on an obstacle grabs it: dragging moves it
            self._drag = (index, (event.xdata, event.ydata), self.form.obstacle_fields(index))
            return
        try:
            field = self.form.click(event.xdata, event.ydata)
        except ValueError as e:
            self.status_text(str(e))
            return
        self._rebuild()
        self.status_text(f"{describe(field)} set to ({event.xdata:.3f}, {event.ydata:.3f})")

    def _dragged(self, event):
        """While an obstacle is grabbed: it follows the pointer, moved from where it was at the press (so that the
        millimetre rounding does not add up along the way)."""
        if self._drag is None or event.inaxes is not self.ax:
            return
        index, (x, y), fields = self._drag
        for key, text in fields.items():
            self.form.values[f"obstacle.{index}.{key}"] = text
        self.form.move_obstacle(index, event.xdata - x, event.ydata - y)
        self._draw_obstacles()
        self.plane.draw_idle()

    def _released(self, event):
        """The end of a drag: the obstacle's fields show where it went, and the setup is checked again."""
        if self._drag is None:
            return
        self._dragged(event)
        index = self._drag[0]
        self._drag = None
        self._dirty = True
        self._rebuild()
        self.status_text(f"obstacle {index} moved")

    def _revalidate(self) -> dict:
        """Check the form, mark its invalid fields, redraw the arm at its initial configuration."""
        self._pending = None
        self.errors = self.form.validate()
        for field, widget in self.widgets.items():
            bad = self._error_of(field) is not None
            if isinstance(widget, ttk.Combobox):
                widget.configure(style="Bad.TCombobox" if bad else "TCombobox")
            elif isinstance(widget, ttk.Entry):
                widget.configure(style="Bad.TEntry" if bad else "TEntry")
            elif isinstance(widget, ttk.Label):
                widget.configure(style="Bad.TLabel" if bad else "Head.TLabel")
        if self.errors:
            field, reason = next(iter(self.errors.items()))
            more = f"  (+{len(self.errors) - 1} more)" if len(self.errors) > 1 else ""
            self.message.configure(text=f"{describe(field)}: {reason}{more}")
        else:
            self.message.configure(text="")
        if not self.runner.running:
            self.run_button.configure(state="disabled" if self.errors else "normal")
            if self.result is None or self._dirty:
                self._draw_preview()
            self._dirty = False
        return self.errors

    def _error_of(self, field):
        """The reason a field is marked: its own error, or that of the widget standing for it (a table)."""
        if field in self.errors:
            return self.errors[field]
        unshown = [f for f in self.errors if f not in self.widgets and f.startswith(field + ".")]
        return self.errors[unshown[0]] if unshown else None

    def _bind_help(self, label, info):
        """The meaning of a field, with its range, while the pointer rests on its label."""
        text = info.doc + (f" ({info.range_text})" if info.range_text else "")
        label.bind("<Enter>", lambda e: self._show_text(label, text), add="+")
        label.bind("<Leave>", lambda e: self.tip.place_forget(), add="+")

    def _show_text(self, widget, text):
        self.tip.configure(text=text)
        x = widget.winfo_rootx() - self.root.winfo_rootx()
        y = widget.winfo_rooty() - self.root.winfo_rooty() + widget.winfo_height() + 2
        self.tip.place(x=x, y=y)
        self.tip.lift()

    def _bind_tip(self, widget, field):
        widget.bind("<Enter>", lambda e: self._show_tip(widget, field), add="+")
        widget.bind("<Leave>", lambda e: self.tip.place_forget(), add="+")

    def _show_tip(self, widget, field):
        reason = self._error_of(field)
        if reason is not None:
            self._show_text(widget, f"{describe(field)}: {reason}")

    # drawing ----------------------------------------------------------------------------------------------------
    def _draw_preview(self):
        """The arm at its initial configuration, the reference and the path points, as the form stands."""
        model, q0, task = self.form.preview()
        self._trace = []
        self.trace_line.set_data([], [])
        self.time_text.set_text("")
        self._draw_reference(task)
        self._draw_obstacles()
        self._draw_contacts()
        if model is not None:
            reference = np.column_stack([self.ref_line.get_data(), self.points_line.get_data()]).T
            self._set_limits(model, q0, reference)
            P = joint_positions(model, q0)
            self.arm_line.set_data(P[0], P[1])
        self.plane.draw_idle()

    def _draw_reference(self, task):
        kind = self.form.values["task.kind"]
        self.ref_line.set_marker("x" if kind == "point" else "")
        self.ref_line.set_markersize(10)
        if task is None:
            self.ref_line.set_data([], [])
        else:
            horizon = task.duration
            if not horizon > 0:  # a task that never ends: one turn of a periodic one, else a second
                omega = task.params.get("omega", 0.0)
                horizon = 2 * math.pi / abs(omega) if omega else 1.0
            X = np.array([task(t)[0] for t in np.linspace(0.0, horizon, 300)])
            self.ref_line.set_data(X[:, 0], X[:, 1])
        points = []
        if _points_field(kind) is not None:
            for x, y in self.form.points:
                try:
                    points.append((float(x), float(y)))
                except ValueError:
                    continue
        P = np.array(points).reshape(-1, 2)
        self.points_line.set_data(P[:, 0], P[:, 1])
        if task is not None and self.duration is not None:
            self.duration.configure(text=f"path duration {task.duration:.3f} s (length / velocity, with ramps)")

    def _draw_obstacles(self):
        """The form's obstacles in the task plane, as far as their fields parse (red: one the run rejects)."""
        for artist in self.obstacle_artists:
            artist.remove()
        self.obstacle_artists = []
        for i in range(1, self.form.obstacles + 1):
            unparsed: dict = {}
            table = self.form.obstacle_table(i, unparsed)
            if unparsed:
                continue
            bad = any(f.startswith(f"obstacle.{i}.") for f in self.errors)
            try:
                artist = draw.obstacle(table, self.ax, facecolor="#f4a0a0" if bad else "#c9b8a8")
            except (ValueError, TypeError, KeyError):  # parsed, but no shape (a polygon of two vertices)
                continue
            self.obstacle_artists.append(artist)

    def _draw_contacts(self, P=None, F=None):
        """The contact points P (pairs, 2) [m] (NaN while apart) and the environment's forces F (pairs, 2) [N] on
        the arm there, as dots and arrows (the largest a quarter of the arm's reach); nothing for None. Drawn with
        the moving parts: live from the observer's contact during a run, from the result's last sample after it."""
        for artist in self.contact_artists:
            artist.remove()
        self.contact_artists = []
        if P is None:
            return
        touching = np.isfinite(P).all(axis=1)
        if not touching.any():
            return
        reach = float(np.sum(self._model.L))
        scale = 0.25 * reach / max(float(np.max(np.linalg.norm(F[touching], axis=1))), 1e-12)
        (dots,) = self.ax.plot(P[touching, 0], P[touching, 1], "o", color="C1", markersize=6, zorder=4,
                               label="contact")
        arrows = self.ax.quiver(P[touching, 0], P[touching, 1], scale * F[touching, 0], scale * F[touching, 1],
                                angles="xy", scale_units="xy", scale=1, color="C1", zorder=4, width=0.006)
        self.contact_artists = [dots, arrows]
        for artist in self.contact_artists:
            artist.set_animated(True)

    def _drawn(self, event):
        """After a full redraw: keep the figure without its moving parts, then draw them on top."""
        self._background = self.plane.copy_from_bbox(self.plane_fig.bbox)
        self._draw_moving()

    def _draw_moving(self):
        for artist in (*self._moving, *self.contact_artists):
            self.plane_fig.draw_artist(artist)

    def _set_limits(self, model, q0, task_points):
        """Frame the base, the arm at q0 and the reference, with room for the arm to move; the data limits, not
        fixed view limits, so that the equal aspect widens whichever side the window allows."""
        reach = float(np.sum(model.L))
        P = np.column_stack([joint_positions(model, q0), np.zeros((2, 1)), np.asarray(task_points).reshape(-1, 2).T])
        pad = 0.25 * reach
        low = np.maximum(P.min(axis=1) - pad, -1.05 * reach)
        high = np.minimum(P.max(axis=1) + pad, 1.05 * reach)
        self.ax.dataLim.set_points(np.array([low, high]))
        self.ax.autoscale_view()

    def _plot_result(self):
        """tau(t) (applied and commanded, with the torque limits), q(t) (with the joint stops), the task error and,
        for a run with contact or obstacles, the contact's forces or the clearance, of the last result (empty axes
        before a run)."""
        fig = self.plots_fig
        fig.clear()
        r = self.result
        have = r is not None and len(r.t)
        titles = ["control signals tau [N m]", "joint angles q [rad]", "task error [mm]"]
        if have and r.contact_force is not None:
            titles.append("contact force [N]")
        elif have and r.clearance is not None:
            titles.append("clearance [m]")
        # room between the plots for each one's title (clear() forgets a figure's margins, so they are set here)
        axes = fig.subplots(len(titles), 1, sharex=True,
                            gridspec_kw=dict(left=0.17, right=0.97, bottom=0.09, top=0.88, hspace=0.6))
        if have:
            if r.tau.shape[1]:
                draw.saturation(r, axes[0])
            else:
                axes[0].text(0.5, 0.5, "kinematic run: no torques", ha="center", va="center",
                             transform=axes[0].transAxes, color="0.5")
            draw.joint_limits(r, axes[1])
            lines = axes[1].get_lines()[: r.n]
            if np.isfinite(r.error).all():
                axes[2].plot(r.t, r.error * 1e3, linewidth=1)
                axes[2].legend(["e_x", "e_y"], fontsize="x-small", loc="upper right")
            if len(titles) == 4:
                (draw.contact_forces if r.contact_force is not None else draw.clearance)(r, axes[3])
                axes[3].legend(fontsize="xx-small", loc="upper right")
            # one legend of the joints, above the plots, so that it hides no curve
            fig.legend(lines, [f"joint {i + 1}" for i in range(r.n)], loc="upper center", ncol=min(r.n, 4),
                       fontsize="x-small", frameon=False)
        else:
            axes[1].text(0.5, 0.5, "plots appear after a run", ha="center", va="center",
                         transform=axes[1].transAxes, color="0.5")
        for ax, title in zip(axes, titles):
            ax.set_title(title, fontsize="small", loc="right")  # the axis' scale factor goes on the left
            ax.set_title("", loc="center")
            ax.set_xlabel("")
            ax.set_ylabel("")
            ax.tick_params(labelsize="small")
            ax.grid(True, color="0.9")
        axes[-1].set_xlabel("t [s]", fontsize="small")
        self.plots.draw_idle()

    # running ----------------------------------------------------------------------------------------------------
    def run(self):
        """Start the simulation of the form's setup on a worker thread (Run)."""
        if self.runner.running:
            return
        if self._revalidate():
            self.status_text("fix the marked fields first", error=True)
            return
        run, objects = self.form.build()
        self._model = objects.model
        self.result, self.result_run = None, run
        self._plot_result()
        self._draw_preview()
        self._rtf.clear()
        self._last_sample = None
        self.root.update_idletasks()  # draw the cleared plots now, not while the first frames come in
        self.runner.start(run, objects, speed=self.form.speed)
        self.busy = True
        self.run_button.configure(state="disabled")
        self.pause_button.configure(state="normal", text="Pause")
        self.stop_button.configure(state="normal")
        self.status_text("running")

    def pause(self):
        """Pause or resume the run."""
        if self.runner.paused:
            self._rtf.clear()
            self.runner.resume()
            self.pause_button.configure(text="Pause")
            self.status_text("running")
        elif self.runner.running:
            self.runner.pause()
            self.pause_button.configure(text="Resume")
            self.status_text("paused" + self._progress())

    def stop(self):
        """Stop the run; its result so far is kept."""
        self.runner.stop()

    def reset(self):
        """Stop a run, drop the result and show the arm at its initial configuration again."""
        if self.runner.running:
            self.runner.stop()
            self.runner.join(timeout=5)
            self._drain()
        self.result = self.result_run = None
        self._plot_result()
        self._revalidate()
        self._draw_preview()
        self.status_text("ready")

    def _poll(self):
        """Every POLL_MS: show what the worker sent."""
        try:
            self._drain()
        finally:
            self.root.after(POLL_MS, self._poll)

    def _drain(self):
        """Take what the worker sent: move the arm to the newest sample, extend the trace, finish a run."""
        moved, final = False, None
        while final is None:
            try:
                item = self.runner.samples.get_nowait()
            except queue.Empty:
                break
            if item[0] == "sample":
                _, t, q, x, steps, wall, contact = item
                self._trace.append(x)
                self._last_sample = (t, q, steps, contact)
                self._rtf.append((wall, t))
                while self._rtf and wall - self._rtf[0][0] > RTF_WINDOW:
                    self._rtf.popleft()
                moved = True
            else:
                final = item  # shown after the samples before it
        if moved:
            t, q, steps, contact = self._last_sample
            self._draw_contacts(*(contact or (None, None)))
            P = joint_positions(self._model, q)
            self.arm_line.set_data(P[0], P[1])
            T = np.array(self._trace)
            self.trace_line.set_data(T[:, 0], T[:, 1])
            self.time_text.set_text(f"t = {t:.3f} s")
            if self._background is None:
                self.plane.draw_idle()
            else:
                self.plane.restore_region(self._background)
                self._draw_moving()
                self.plane.blit(self.plane_fig.bbox)
            self.frames += 1
            if self.runner.running and not self.runner.paused:
                self.status_text("running" + self._progress())
        if final is not None:
            if final[0] == "done":
                self._finished(final[1], None)
            else:
                self._finished(final[2], final[1])

    def _progress(self) -> str:
        """Simulated time, real-time factor (over the last RTF_WINDOW of wall time) and solver steps."""
        if self._last_sample is None:
            return ""
        t, _, steps, _ = self._last_sample
        rtf = ""
        if len(self._rtf) > 1:
            (wall0, t0), (wall1, t1) = self._rtf[0], self._rtf[-1]
            if wall1 > wall0:
                rtf = f"   real-time factor {(t1 - t0) / (wall1 - wall0):.2f}"
        return f":   t = {t:.3f} s{rtf}   solver steps {steps}"

    def _finished(self, result, error):
        """The end of a run: keep its result (partial if it failed or was stopped), plot it, say how it ended."""
        self.runner.join(timeout=5)
        self.busy = False
        self.result = result
        self._plot_result()
        if result is not None and len(result.t):
            # the plane ends on the result itself: a failed run's last state comes after the last observed sample
            P = joint_positions(self._model, result.q[-1])
            self.arm_line.set_data(P[0], P[1])
            self.trace_line.set_data(result.x[:, 0], result.x[:, 1])
            self.time_text.set_text(f"t = {result.t[-1]:.3f} s")
            if result.contact_point is not None:
                self._draw_contacts(result.contact_point[-1].reshape(-1, 2), result.contact_pair_force[-1].reshape(-1, 2))
            else:
                self._draw_contacts()
            self.plane.draw_idle()
        self.run_button.configure(state="normal")
        self.pause_button.configure(state="disabled", text="Pause")
        self.stop_button.configure(state="disabled")
        self._revalidate()
        if error is None:
            self.status_text(f"finished{self._progress()}   max task error "
                             f"{np.nanmax(np.linalg.norm(result.error, axis=1)) * 1e3:.3g} mm"
                             if np.isfinite(result.error).any() else f"finished{self._progress()}")
        elif self.runner.stopped:
            self.status_text("stopped" + self._progress() + "   (the result so far is kept)")
        else:
            self.status_text(f"simulation failed: {error}" + ("   (the result so far is kept)" if result else ""),
                             error=True)

    # files ------------------------------------------------------------------------------------------------------
    def open_setup(self, path=None):
        """Read a run file into the form."""
        path = path or filedialog.askopenfilename(parent=self.root, title="Open setup",
                                                  filetypes=[("run files", "*.toml"), ("all files", "*")])
        if not path:
            return
        try:
            run = runfile.load(path)
        except (OSError, schema.RunFileError) as e:
            self.status_text(f"cannot open {path}: {e}", error=True)
            self._rebuild()
            return
        self.reset()
        self.form.from_run(run)
        self._rebuild()
        self.status_text(f"opened {path}")

    def save_setup(self, path=None):
        """Write the form as a run file (the same TOML as the command line reads)."""
        try:
            text = self.form.dumps()
        except FieldError as e:
            self.status_text(f"cannot save: {describe(e.field)}: {e.reason}", error=True)
            return
        path = path or filedialog.asksaveasfilename(parent=self.root, title="Save setup", defaultextension=".toml",
                                                    filetypes=[("run files", "*.toml")])
        if path:
            self._write(path, lambda: atomic_write(path, lambda f: f.write(text.encode("utf-8"))))

    def export_figure(self, path=None):
        """The result as the paper's figure: Fig. 3's layout for a path, Fig. 2's otherwise."""
        if not self._have_result():
            return
        path = path or filedialog.asksaveasfilename(parent=self.root, title="Export figure", defaultextension=".png",
                                                    filetypes=[("PNG", "*.png"), ("PDF", "*.pdf"), ("SVG", "*.svg")])
        if not path:
            return
        task = self.result_run.task
        if task["kind"] == "path":
            self._write(path, lambda: self.result.plot_trajectory(path, points=task["points"]))
        else:
            self._write(path, lambda: self.result.plot(path))

    def export_animation(self, path=None):
        """The motion as a GIF (or MP4 with ffmpeg)."""
        if not self._have_result():
            return
        path = path or filedialog.asksaveasfilename(parent=self.root, title="Export animation",
                                                    defaultextension=".gif",
                                                    filetypes=[("GIF", "*.gif"), ("MP4 (ffmpeg)", "*.mp4")])
        if path:
            self._write(path, lambda: self.result.animate(path, fps=self.result_run.output["fps"]))

    def export_results(self, path=None):
        """The arrays of the result as .npz or .csv."""
        if not self._have_result():
            return
        path = path or filedialog.asksaveasfilename(parent=self.root, title="Export results", defaultextension=".npz",
                                                    filetypes=[("numpy", "*.npz"), ("CSV", "*.csv")])
        if path:
            self._write(path, lambda: self.result.save(path))

    def _have_result(self) -> bool:
        if self.result is None or not len(self.result.t):
            self.status_text("nothing to export: run a simulation first", error=True)
            return False
        return True

    def _write(self, path, write):
        self.status_text(f"writing {path} ...")
        self.root.configure(cursor="watch")
        self.root.update_idletasks()
        try:
            write()
        except Exception as e:  # a bad name, a full disk, no ffmpeg: the window stays
            self.status_text(f"cannot write {path}: {e}", error=True)
        else:
            self.status_text(f"wrote {path}")
        finally:
            self.root.configure(cursor="")

    # the rest ---------------------------------------------------------------------------------------------------
    def status_text(self, text: str, *, error: bool = False):
        """Show `text` in the status line (red for an error)."""
        self.status.configure(text=text, foreground="#b00000" if error else "black")

    def _report(self, kind, value, tb):
        """Tk's handler of an exception in a callback: shown in the status line, the window goes on."""
        traceback.print_exception(kind, value, tb, file=sys.stderr)
        self.reported.append(value)
        self.status_text(f"error: {kind.__name__}: {value}", error=True)

    def close(self):
        """Stop a run and close the window."""
        if self.runner.running:
            self.runner.stop()
            self.runner.join(timeout=5)
        self.root.destroy()

    def wait(self, *, timeout: float = 30.0) -> bool:
        """Pump Tk's events until the run ends (for scripts and tests); False on timeout."""
        end = time.monotonic() + timeout
        while self.busy and time.monotonic() < end:
            self.root.update()
            time.sleep(0.005)
        self.root.update()
        return not self.busy
