"""The simulation window's logic without a display: the form, its validation and run files, and the runner."""
import time

import numpy as np
import pytest

from nrplanar import build, runfile, study
from nrplanar.gui import form as F
from nrplanar.gui.runner import Runner


@pytest.mark.parametrize("name", F.EXAMPLES)
def test_an_example_fills_the_form_and_gives_back_the_same_run(name):
    form = F.Form.example(name)
    assert form.validate() == {}
    assert form.to_run().as_dict() == runfile.example(name).as_dict()


def test_the_line5r_preset_fills_the_table_with_the_papers_arm():
    form = F.Form.example("line5r")
    assert form.n == 5
    assert [form.values[f"arm.L.{i}"] for i in range(1, 6)] == ["0.4"] * 5
    assert form.values["arm.m.3"] == "2.0" and form.values["arm.Lc.5"] == "0.2"
    assert form.values["arm.B"] == "0.1" and form.values["arm.m_load"] == "0.5"
    assert form.values["task.kind"] == "line" and form.values["task.line.x1"] == "0.75, 0.55"
    assert form.values["task.line.x0"] == ""  # the tip at the start
    assert form.values["controller.kind"] == "pseudoinverse" and form.values["controller.pseudoinverse.Kp"] == "400.0"
    assert form.values["initial.q"] == "1.4, -0.5, -0.6, -0.5, -0.4"
    # the table still holds the preset's arm, so the run names the preset
    assert form.to_run().arm == {"preset": "line5r"}


def test_path4r_fills_the_points_table():
    form = F.Form.example("path4r")
    assert form.points[0] == ["1.2", "0.2"] and len(form.points) == 6
    assert form.values["initial.x"] == "1.2, 0.2"
    assert form.values["solver.t_end"] == ""  # the path's own duration


def test_arm_presets_fill_the_table():
    form = F.Form.example("line5r")
    form.apply_arm_preset("path4r")
    assert form.n == 4 and form.values["arm.L.1"] == "0.45" and form.values["arm.B"] == "0.0"
    assert form.values["initial.q"] == "1.4, -0.5, -0.6, -0.5"  # joint vectors follow n
    assert form.validate() == {}
    form.apply_arm_preset("uniform", n=7)
    assert form.n == 7 and form.values["arm.L.7"] == "1.0"
    assert form.to_run().arm == {"n": 7, "length": 1.0, "mass": 1.0, "friction": 0.0, "m_load": 0.0, "g0": 9.81}
    form.values["arm.L.7"] = "0.9"  # no longer the uniform arm: written link by link
    assert form.to_run().arm["L"] == [1.0] * 6 + [0.9]


def test_the_uniform_example_is_a_valid_run():
    form = F.Form.example("uniform")
    assert form.validate() == {}
    run = form.to_run()
    assert run.arm == {"n": 3, "length": 1.0, "mass": 1.0, "friction": 0.0, "m_load": 0.0, "g0": 9.81}
    assert run.task["kind"] == "circle" and len(study.simulate_run(run).t) == 401


@pytest.mark.parametrize("field, text, reason", [
    ("arm.L.2", "-1", "must be > 0"),  # the Model rejects it, and names link 2
    ("arm.m.4", "-2", "must be >= 0"),
    ("arm.I.1", "x", "not a number"),
    ("solver.rtol", "abc", "not a number: 'abc'"),
    ("solver.rtol", "-1e-8", "must be in (0, 1)"),
    ("controller.pseudoinverse.Kp", "-3", "Kp: must be >= 0, got -3"),
    ("controller.pseudoinverse.Kv", "x", "not a number"),
    ("controller.pseudoinverse.criterion.kind", "joint_limit_distance", "a value is needed"),
    ("initial.q", "1, 2", "expected a list of 5 finite numbers"),
    ("task.line.x1", "", "a value is needed"),
    ("task.line.T", "2 s", "not a number"),
    ("task.line.T", "0", "T: must be > 0"),
    ("arm.B", "1, 2", "expected a number, shape (5,) or (5, 5)"),
    ("arm.B", "0.1, 0.2; 0.3, 0.1", "expected a number, shape (5,) or (5, 5)"),
    ("solver.max_steps", "1.5", "not a whole number"),
    ("playback.speed", "0", "must be > 0"),
    ("initial.x", "9, 9", "cannot reach"),
    ("obstacle.2.radius", "-0.07", "radius: must be > 0, got -0.07"),
    ("obstacle.1.center", "0.45", "center: expected 2 numbers (x, y)"),
    ("obstacle.2.radius", "wide", "not a number: 'wide'"),
    ("limits.q_max", "1.7, 1.2, 1.2, 1.2, 1.2, 1.2, -1.3", "q_max[6]: must exceed q_min[6]"),
])
def test_a_bad_value_names_its_field_and_blocks_the_run(field, text, reason):
    form = F.Form.example("obstacles7r" if field.startswith(("obstacle.", "limits.")) else "line5r")
    form.values[field] = text
    errors = form.validate()
    if field == "controller.pseudoinverse.criterion.kind":  # both of the criterion's limits are missing
        field = "controller.pseudoinverse.criterion.q_min"
    assert list(errors)[0] == field
    assert reason in errors[field]
    if field != "playback.speed":  # not part of a run
        with pytest.raises(F.FieldError) as info:
            form.to_run()
        assert info.value.field == field


def test_parse_errors_come_first_and_all_at_once():
    form = F.Form.example("line5r")
    form.values["arm.L.1"] = "-1"  # parses; rejected later
    form.values["solver.rtol"] = "abc"
    form.values["controller.pseudoinverse.Kp"] = ""
    assert set(form.validate()) == {"solver.rtol", "controller.pseudoinverse.Kp"}
    assert form.validate()["controller.pseudoinverse.Kp"] == "a value is needed"


def test_semantic_checks_map_back_to_fields():
    form = F.Form.example("path4r")
    form.points[1] = ["1.2", "0.2"]
    assert list(form.validate()) == ["task.path.points.2.x"]  # the point that repeats the one before
    assert "coincides with point 0" in form.validate()["task.path.points.2.x"]
    form = F.Form.example("line5r")
    form.values["task.kind"] = "point"
    form.values["task.point.x"] = "0.5, 0.5"
    form.values["solver.t_end"] = ""
    assert list(form.validate()) == ["solver.t_end"]  # a point has no end of its own
    form.values["task.kind"] = "none"
    assert "follows a task" in form.validate()["controller.kind"]
    form.values["controller.kind"] = "pd_gravity"
    assert list(form.validate()) == ["controller.pd_gravity.q_ref"]
    form.values["controller.pd_gravity.q_ref"] = "0, 0, 0, 0, 0"
    form.values["solver.t_end"] = "1.0"
    assert form.validate() == {}


def test_round_trip_form_toml_form(tmp_path):
    form = F.Form.example("line5r")
    form.values["arm.L.3"] = "0.35"  # no longer the preset: the arm is written out link by link
    form.values["arm.B"] = "0.1, 0.2, 0.1, 0.2, 0.1"
    form.values["task.line.x0"] = "1.0, 0.6"
    form.values["controller.pseudoinverse.criterion.kind"] = "manipulability"
    form.values["controller.pseudoinverse.criterion_gain"] = "0.3"
    form.values["solver.method"] = "bdf"
    path = tmp_path / "setup.toml"
    path.write_text(form.dumps())
    run = runfile.load(path)
    assert run.arm["L"] == [0.4, 0.4, 0.35, 0.4, 0.4]
    assert np.array_equal(run.arm["B"], np.diag([0.1, 0.2, 0.1, 0.2, 0.1]))
    again = F.Form()
    again.from_run(run)
    assert again.to_run().as_dict() == form.to_run().as_dict()
    for field in ("arm.L.3", "arm.B", "task.line.x0", "controller.pseudoinverse.criterion.kind",
                  "solver.method", "initial.q"):
        assert again.values[field] == form.values[field]


def test_a_full_friction_matrix_round_trips():
    form = F.Form.example("line5r")
    form.set_n(2)
    form.values["arm.B"] = "0.2, 0.05; 0.05, 0.1"
    run = form.to_run()
    assert run.arm["B"] == [[0.2, 0.05], [0.05, 0.1]]
    again = F.Form()
    again.from_run(run)
    assert again.values["arm.B"] == "0.2, 0.05; 0.05, 0.1"


def test_set_n_resizes_the_table_and_the_joint_vectors():
    form = F.Form.example("line5r")
    form.set_n(7)
    assert form.values["arm.L.7"] == "0.4" and form.values["initial.q"].endswith("-0.4, 0.0, 0.0")
    assert form.validate() == {}
    run = form.to_run()
    assert run.n == 7 and len(run.arm["L"]) == 7  # no longer the preset: link by link
    form.set_n(3)
    assert "arm.L.4" not in form.values and form.values["initial.q"] == "1.4, -0.5, -0.6"
    with pytest.raises(ValueError):
        form.set_n(0)


def test_clicks_on_the_plane_add_path_points():
    form = F.Form.example("path4r")
    assert form.click(0.51234, -0.2) == "task.path.points.7"
    assert form.points[-1] == ["0.512", "-0.2"]  # rounded to a millimetre
    form.click(1.0, 0.0)
    assert len(form.points) == 8 and form.validate() == {}
    assert form.to_run().task["points"][-2:] == [[0.512, -0.2], [1.0, 0.0]]
    form.remove_point(7)
    assert form.points[-1] == ["1.0", "0.0"]
    form.points.clear()
    assert form.validate()["task.path.points"] == "points: needed"
    form.click(0.5, 0.5)
    assert "at least 2 points" in form.validate()["task.path.points"]
    form.click(0.9, 0.5)
    assert form.validate() == {}


def test_a_click_places_the_point_line_end_or_centre():
    form = F.Form.example("line5r")
    assert form.click(0.6, 0.4) == "task.line.x1" and form.values["task.line.x1"] == "0.6, 0.4"
    form.values["task.kind"] = "circle"
    assert form.click(0.3, 0.9) == "task.circle.center"
    form.values["task.kind"] = "none"
    with pytest.raises(ValueError, match="nothing to place"):
        form.click(0.0, 0.0)


def test_preview_builds_the_arm_at_its_initial_configuration():
    form = F.Form.example("path4r")
    model, q0, task = form.preview()
    assert model.n == 4 and task.duration > 0
    import nrplanar
    np.testing.assert_allclose(nrplanar.joint_positions(model, q0)[:, -1], [1.2, 0.2], atol=1e-12)
    form.values["arm.L.1"] = "-1"
    assert form.preview() == (None, None, None)


def test_fmt_round_trips_floats():
    for x in (0.1, 2.0, 1e-08, 0.026666666666666672, -3.5e20, 100000.0):
        assert float(F.fmt(x)) == x


def drain(runner, timeout=10.0):
    items, end = [], time.monotonic() + timeout
    while time.monotonic() < end:
        item = runner.samples.get(timeout=timeout)
        items.append(item)
        if item[0] != "sample":
            return items
    raise AssertionError("the run did not end")


def short_line5r(t_end):
    run = runfile.example("line5r")
    run.solver["t_end"] = t_end
    return run, build.objects(run)


def test_the_runner_streams_every_sample_and_gives_the_same_result():
    runner = Runner()
    run, objects = short_line5r(0.5)
    runner.start(run, objects, speed=100.0)
    items = drain(runner)
    assert items[-1][0] == "done"
    result, reference = items[-1][1], study.simulate_run(run)
    np.testing.assert_array_equal(result.q, reference.q)
    samples = items[:-1]
    assert [s[1] for s in samples] == list(result.t)
    np.testing.assert_array_equal(np.array([s[3] for s in samples]), result.x)
    assert all(s[6] is None for s in samples)  # no contact in this run


def test_the_runner_streams_the_contact_of_a_contact_run():
    runner = Runner()
    run = runfile.example("wipe4r")
    run.solver["t_end"] = 0.3
    runner.start(run, build.objects(run), speed=100.0)
    items = drain(runner)
    result = items[-1][1]
    for k, item in enumerate(items[:-1]):
        points, forces = item[6]
        np.testing.assert_array_equal(points.reshape(-1), result.contact_point[k])
        np.testing.assert_array_equal(forces.reshape(-1), result.contact_pair_force[k])


def test_the_runner_paces_to_real_time_times_the_speed():
    runner = Runner()
    wall = time.perf_counter()
    runner.start(*short_line5r(0.4), speed=2.0)
    items = drain(runner)
    wall = time.perf_counter() - wall
    assert items[-1][0] == "done"
    assert 0.18 < wall < 1.5  # 0.4 s simulated at twice real time
    samples = items[:-1]
    factor = (samples[-1][1] - samples[0][1]) / (samples[-1][5] - samples[0][5])
    assert factor == pytest.approx(2.0, rel=0.2)


def test_the_runner_pauses_and_stops_with_the_partial_result():
    runner = Runner()
    runner.start(*short_line5r(3.0), speed=1.0)
    time.sleep(0.2)
    runner.pause()
    assert runner.paused
    time.sleep(0.1)
    seen = runner.samples.qsize()
    time.sleep(0.2)
    assert runner.samples.qsize() <= seen + 1  # at most the sample under way when Pause came
    runner.stop()
    items = drain(runner)
    kind, error, partial = items[-1]
    assert kind == "failed" and runner.stopped and "stopped by the observer" in str(error)
    assert 0.0 < partial.t[-1] < 1.0
    full = study.simulate_run(short_line5r(3.0)[0])
    np.testing.assert_array_equal(partial.q, full.q[: len(partial.t)])
    with pytest.raises(ValueError):
        runner.speed = 0.0
