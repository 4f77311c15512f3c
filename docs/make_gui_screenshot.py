"""Make docs/gui.png, the README's picture of the simulation window: an example run to its end (by default
obstacles7r, which shows the obstacles, the joint limits in the joint plot and the clearance plot).

Run it on a display, for instance a virtual one:

    xvfb-run -a -s "-screen 0 1280x800x24" python docs/make_gui_screenshot.py [OUT.png [EXAMPLE]]

The window is captured with ImageMagick's ``import`` (by its full path: a ``convert`` stand-in may come first on
PATH, so the ImageMagick tools are not looked up there).
"""

import os
import subprocess
import sys
import tkinter as tk

from nrplanar.gui.app import App

IMPORT = "/usr/bin/import"
SPEED = "4"  # simulated seconds per second: a 3 s run takes 0.75 s


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    out = argv[0] if argv else os.path.join(os.path.dirname(os.path.abspath(__file__)), "gui.png")
    example = argv[1] if len(argv) > 1 else "obstacles7r"
    root = tk.Tk()
    app = App(root)
    app.load_example(example)
    app.vars["playback.speed"].set(SPEED)
    root.update()
    app.run_button.invoke()
    if not app.wait(timeout=60):
        print("the run did not finish", file=sys.stderr)
        return 1
    for _ in range(20):  # let the last redraws land
        root.update()
        root.after(20)
    subprocess.run([IMPORT, "-window", "root", out], check=True)
    app.close()
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
