"""The simulation window on a real display (Xvfb in CI): run, animate, pause, stop, invalid fields, exports and a
screenshot. Skipped when there is no display or Tk cannot start."""
import os
import shutil
import subprocess
import time

import numpy as np
import pytest

from nrplanar import runfile, study

tk = pytest.importorskip("tkinter")


@pytest.fixture(scope="module")
def app():
    if not os.environ.get("DISPLAY"):
        pytest.skip("no DISPLAY (run under xvfb-run)")
    try:
        root = tk.Tk()
    except tk.TclError as e:
        pytest.skip(f"Tk cannot start: {e}")
    from nrplanar.gui.app import App

    window = App(root)
    root.update()
    yield window
    assert window.reported == []  # no callback failed along the way
    window.close()


def pump(app, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        app.root.update()
        time.sleep(0.005)


def set_field(app, field, text):
    """Type into a field as a user would, and let the window check it."""
    app.vars[field].set(text)
    pump(app, 0.25)


def load(app, tmp_path, t_end, speed):
    run = runfile.example("line5r")
    run.solver["t_end"] = t_end
    path = tmp_path / f"line5r_{t_end}.toml"
    path.write_text(runfile.dumps(run))
    app.open_setup(str(path))
    set_field(app, "playback.speed", speed)
    return runfile.load(path)


def test_run_animates_and_gives_the_result_of_simulate_run(app, tmp_path):
    run = load(app, tmp_path, 1.0, "1.5")
    assert app.form.to_run().as_dict() == run.as_dict()
    drawn = []  # the arm's joint positions each time the window moved it
    set_data = app.arm_line.set_data
    app.arm_line.set_data = lambda x, y: (drawn.append(np.array(x)), set_data(x, y))
    try:
        app.run_button.invoke()
        assert app.busy and str(app.run_button["state"]) == "disabled"
        assert app.wait(timeout=10)
    finally:
        del app.arm_line.set_data
    changes = sum(not np.array_equal(a, b) for a, b in zip(drawn, drawn[1:]))
    assert changes >= 4 and app.frames >= 4  # the arm moved on screen while it simulated
    assert "finished" in app.status["text"] and "real-time factor" in app.status["text"]
    assert "solver steps" in app.status["text"]
    np.testing.assert_array_equal(app.result.q, study.simulate_run(run).q)
    assert len(app.trace_line.get_xdata()) == len(app.result.t)
    assert len(app.plots_fig.axes) == 3 and app.plots_fig.axes[0].lines  # tau(t), q(t), error


def test_exports_and_setup_files(app, tmp_path):
    assert app.result is not None
    app.export_figure(str(tmp_path / "fig.png"))
    app.export_results(str(tmp_path / "res.npz"))
    app.export_animation(str(tmp_path / "anim.gif"))
    app.save_setup(str(tmp_path / "setup.toml"))
    for name in ("fig.png", "res.npz", "anim.gif", "setup.toml"):
        assert (tmp_path / name).stat().st_size > 0, name
    assert runfile.load(tmp_path / "setup.toml").as_dict() == app.form.to_run().as_dict()
    app.export_results(str(tmp_path / "res.txt"))  # a bad name: reported, no crash
    assert "cannot write" in app.status["text"]


def test_pause_and_stop_keep_the_partial_result(app, tmp_path):
    run = load(app, tmp_path, 3.0, "1")
    app.run_button.invoke()
    pump(app, 0.3)
    app.pause_button.invoke()
    assert app.runner.paused and str(app.pause_button["text"]) == "Resume"
    pump(app, 0.1)
    t_paused = app._last_sample[0]
    pump(app, 0.3)
    assert app._last_sample[0] == t_paused
    app.pause_button.invoke()
    pump(app, 0.2)
    assert app._last_sample[0] > t_paused
    app.stop_button.invoke()
    assert app.wait(timeout=5)
    assert "stopped" in app.status["text"]
    partial = app.result
    assert 0.2 < partial.t[-1] < 2.0
    full = study.simulate_run(run)
    np.testing.assert_array_equal(partial.q, full.q[: len(partial.t)])
    assert app.plots_fig.axes[0].lines  # the partial result is plotted


def test_a_failed_simulation_shows_the_error_and_keeps_the_partial_result(app, tmp_path):
    load(app, tmp_path, 1.0, "50")
    set_field(app, "solver.max_steps", "5")  # too few for the start of the motion at t = 0.25 s
    app.run_button.invoke()
    assert app.wait(timeout=10)
    assert "simulation failed" in app.status["text"] and "CV_TOO_MUCH_WORK" in app.status["text"]
    assert "the result so far is kept" in app.status["text"]
    assert 0.0 < app.result.t[-1] < 0.3 and app.plots_fig.axes[1].lines
    assert len(app.trace_line.get_xdata()) == len(app.result.t)
    assert str(app.run_button["state"]) == "normal"  # the window goes on


def test_an_invalid_field_is_marked_and_blocks_run(app):
    app.reset()
    set_field(app, "arm.L.2", "-1")
    assert str(app.run_button["state"]) == "disabled"
    assert str(app.widgets["arm.L.2"]["style"]) == "Bad.TEntry"
    assert "L (link 2): L[1]: must be > 0, got -1" in app.message["text"]
    app.widgets["arm.L.2"].event_generate("<Enter>", x=2, y=2)  # the pointer over the field shows why
    pump(app, 0.05)
    assert app.tip.winfo_ismapped() and "must be > 0" in app.tip["text"]
    app.widgets["arm.L.2"].event_generate("<Leave>")
    pump(app, 0.05)
    assert not app.tip.winfo_ismapped()
    app.run()
    assert not app.busy and "fix the marked fields" in app.status["text"]
    set_field(app, "solver.rtol", "abc")
    assert str(app.widgets["solver.rtol"]["style"]) == "Bad.TEntry"
    set_field(app, "solver.rtol", "1e-8")
    set_field(app, "arm.L.2", "0.4")
    assert str(app.run_button["state"]) == "normal" and app.message["text"] == ""
    assert str(app.widgets["arm.L.2"]["style"]) == "TEntry"


def test_clicks_on_the_task_plane_add_path_points(app):
    from matplotlib.backend_bases import MouseEvent

    app.load_example("path4r")
    pump(app, 0.1)
    before = len(app.form.points)
    x, y = app.ax.transData.transform((0.3, 0.6))
    MouseEvent("button_press_event", app.plane, x, y, button=1)._process()
    pump(app, 0.25)
    assert len(app.form.points) == before + 1
    assert float(app.vars[f"task.path.points.{before + 1}.x"].get()) == pytest.approx(0.3, abs=2e-3)
    assert len(app.points_line.get_xdata()) == before + 1
    assert str(app.run_button["state"]) == "normal"


def test_screenshot(app, tmp_path):
    if not os.path.exists("/usr/bin/import") and shutil.which("import") is None:
        pytest.skip("ImageMagick's import is not installed")
    pump(app, 0.2)
    shot = tmp_path / "window.png"
    subprocess.run(["/usr/bin/import" if os.path.exists("/usr/bin/import") else "import", "-window", "root",
                    str(shot)], check=True, timeout=20)
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
