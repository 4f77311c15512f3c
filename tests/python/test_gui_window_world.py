"""The window with a world on a real display (Xvfb in CI): obstacles drawn, added, dragged with the mouse and
removed; limits and contact switched on; the limits, the contact force and the clearance in the plots; the contact
points and forces in the task plane. Skipped when there is no display or Tk cannot start."""
import time

import numpy as np

from nrplanar import catalog, plot, runfile, study

from test_gui_window import app, pump  # noqa: F401 (the window fixture, module-scoped: one window here too)


def run_example(app, name, speed):
    """Load an embedded run into the window, run it to the end at `speed`; returns the same run by study."""
    app.load_example(name)
    app.vars["playback.speed"].set(speed)
    pump(app, 0.3)
    app.run()
    assert app.wait(timeout=60)
    return study.simulate_run(runfile.example(name), progress=False)


def mouse(app, kind, x, y):
    """A mouse event of the left button at the data point (x, y) of the task plane; returns the data point the
    pixel it landed on stands for."""
    from matplotlib.backend_bases import MouseEvent

    px, py = app.ax.transData.transform((x, y))
    landed = app.ax.transData.inverted().transform((px, py))  # before the event: a release re-frames the plane
    MouseEvent(kind, app.plane, px, py, button=1)._process()
    return landed


def test_obstacles_are_drawn_and_a_drag_moves_one_by_the_dragged_distance(app):
    app.load_example("obstacles7r")
    pump(app, 0.2)
    assert len(app.obstacle_artists) == 2
    assert "controller.sns.criterion.obstacles" not in app.vars  # not typed: the criterion takes the run's
    circle = app.obstacle_artists[1]
    assert tuple(circle.center) == (0.05, 0.58) and circle.radius == 0.07
    start = mouse(app, "button_press_event", 0.05, 0.58)
    mouse(app, "motion_notify_event", 0.15, 0.53)
    end = mouse(app, "button_release_event", 0.25, 0.48)
    pump(app, 0.25)
    moved = np.array(runfile.loads(app.form.dumps()).obstacle[1]["center"])
    assert np.all(np.abs(moved - (np.array([0.05, 0.58]) + end - start)) <= 5e-4 + 1e-12)  # a millimetre's rounding
    assert np.linalg.norm(end - start) > 0.2
    assert app.vars["obstacle.2.center"].get() == f"{float(moved[0])!r}, {float(moved[1])!r}"
    assert tuple(app.obstacle_artists[1].center) == tuple(moved)
    assert app.form.obstacle_fields(1)["center"] == "0.45, 0.99"  # the other one stayed
    # a press away from every obstacle is a click for the task, not a drag
    mouse(app, "button_press_event", -0.3, -0.3)
    assert app._drag is None
    pump(app, 0.25)


def test_obstacles_added_and_removed_and_the_run_has_them(app):
    app.load_example("line5r")
    pump(app, 0.1)
    for kind in catalog.names("obstacle"):
        index = app.add_obstacle(kind)
        pump(app, 0.2)
        assert app.form.values[f"obstacle.{index}.kind"] == kind
    run = app.form.to_run()
    assert [o["kind"] for o in run.obstacle] == catalog.names("obstacle")
    assert run.obstacle[1]["a"] != run.obstacle[1]["b"]
    assert len(app.obstacle_artists) == len(run.obstacle) and app.errors == {}
    app.remove_obstacle(2)
    pump(app, 0.2)
    assert [o["kind"] for o in app.form.to_run().obstacle] == ["circle", "polygon"]
    assert len(app.obstacle_artists) == 2
    # Place, then a click on the plane: the new obstacle's first point is where the click landed
    app.obstacle_kind.set("segment")
    app.place_obstacle()
    at = mouse(app, "button_press_event", -0.4, 1.1)
    pump(app, 0.25)
    placed = app.form.to_run().obstacle[-1]
    assert placed["kind"] == "segment" and np.all(np.abs(np.subtract(placed["a"], at)) <= 5e-4 + 1e-12)
    assert app._placing is None and len(app.obstacle_artists) == 3


def test_limits_switched_on_in_the_window(app):
    app.load_example("line5r")
    pump(app, 0.1)
    assert "limits.tau_max" not in app.widgets
    app.switch("limits", "true")
    pump(app, 0.1)
    app.vars["limits.tau_max"].set("60, 60, 60, 60, 60")
    pump(app, 0.3)
    assert app.form.to_run().limits["tau_max"] == [60.0] * 5 and app.errors == {}
    app.switch("limits", "false")
    assert app.form.to_run().limits is None and "limits.tau_max" not in app.widgets


def test_a_run_with_limits_and_obstacles_shows_them_in_the_plots(app):
    expected = run_example(app, "obstacles7r", "50")
    assert np.array_equal(app.result.q, expected.q)
    axes = app.plots_fig.axes
    assert len(axes) == 4
    flat = {float(line.get_ydata()[0]) for line in axes[1].get_lines() if np.ptp(line.get_ydata()) == 0}
    assert flat == {1.0, 1.7, -1.2, 1.2}  # the joint stops q_min, q_max
    assert np.array_equal(axes[3].get_lines()[0].get_ydata(), expected.clearance)


def test_live_samples_move_the_contact_arrows_with_the_arm(app):
    expected = run_example(app, "wipe4r", "100")  # the plane set up for a contact run
    P, F = np.array([[0.69, 0.05]]), np.array([[-10.0, 2.0]])
    app.runner.samples.put(("sample", 0.5, expected.q[0], expected.x[0], 10, time.perf_counter(), (P, F)))
    app._drain()
    dots, arrows = app.contact_artists
    assert np.array_equal(np.column_stack(dots.get_data()), P)
    U = np.column_stack([arrows.U, arrows.V])[0]
    assert np.allclose(U / np.linalg.norm(U), F[0] / np.linalg.norm(F[0]), atol=1e-12, rtol=0)
    apart = np.full((1, 2), np.nan)  # the ball lifted off: no arrow
    app.runner.samples.put(("sample", 0.6, expected.q[0], expected.x[0], 11, time.perf_counter(), (apart, F)))
    app._drain()
    assert app.contact_artists == []


def test_a_contact_run_shows_the_force_and_the_contact_point(app):
    expected = run_example(app, "wipe4r", "100")
    assert np.array_equal(app.result.contact_force, expected.contact_force)
    Fn, Ft = plot.contact_components(expected)
    lines = app.plots_fig.axes[3].get_lines()
    assert np.array_equal(lines[0].get_ydata(), np.nansum(Fn, axis=1))
    assert np.array_equal(lines[1].get_ydata(), np.nansum(Ft, axis=1))
    dots, arrows = app.contact_artists
    assert np.array_equal(np.column_stack(dots.get_data()), expected.contact_point[-1].reshape(-1, 2))
    U = np.column_stack([arrows.U, arrows.V])[0]
    F = expected.contact_pair_force[-1]
    assert np.allclose(U / np.linalg.norm(U), F / np.linalg.norm(F), atol=1e-12, rtol=0)
