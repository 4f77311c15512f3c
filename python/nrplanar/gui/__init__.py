"""The simulation window: ``nrplanar gui [FILE]`` or ``python -m nrplanar.gui [FILE]``.

The logic of the form (fields, presets, validation, run files) is in :mod:`nrplanar.gui.form`, the worker thread
that simulates while the window animates in :mod:`nrplanar.gui.runner`, the Tk widgets in :mod:`nrplanar.gui.app`.
"""

from __future__ import annotations

import argparse
import sys


def main(argv=None) -> int:
    """Open the window, optionally on a run file; returns the exit status once it is closed."""
    parser = argparse.ArgumentParser(prog="nrplanar gui", description="The nrplanar simulation window.")
    parser.add_argument("file", nargs="?", help="a run file (TOML) to open; default: the line5r example")
    args = parser.parse_args(argv)
    import tkinter as tk

    try:
        root = tk.Tk()
    except tk.TclError as e:  # no display
        print(f"nrplanar gui: cannot open a window: {e}", file=sys.stderr)
        return 1
    from .app import App

    App(root, path=args.file)
    root.mainloop()
    return 0
