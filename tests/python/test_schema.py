"""The run-file schema: every section checked key by key, errors naming the file, line, section, key and entry."""
import pytest

from nrplanar import runfile, schema
from nrplanar.schema import RunFileError

from test_runfile import GOOD


@pytest.mark.parametrize("change, message, section, key", [
    (("Kv = 40.0", "Kvv = 40.0"), r"good.toml:18: \[controller\] Kvv: unknown key; allowed keys: kind, Kp, Kv, "
     r"null_damping", "controller", "Kvv"),
    (('kind = "line"', 'kind = "spiral"'), r"good.toml:10: \[task\] kind: got 'spiral'; allowed values: none, point",
     "task", "kind"),
    (("rtol = 1e-9", "rtol = -1e-9"), r"good.toml:27: \[solver\] rtol: must be in \(0, 1\), got -1e-09", "solver",
     "rtol"),
    (("m = [1.0, 1.0, 0.8]", "m = [1.0, 1.0]"), r"good.toml:5: \[arm\] m: expected shape \(3,\), one entry per joint, got \(2,\)", "arm", "m"),
    (("m = [1.0, 1.0, 0.8]", "m = [1.0, -1.0, 0.8]"), r"good.toml:5: \[arm\] m\[1\]: must be >= 0, got -1", "arm",
     "m"),
    (("q = [0.1, 0.5, 0.4]", "q = [0.1, nan, 0.4]"), r"good.toml:23: \[initial\] q: expected a list of 3", "initial",
     "q"),
    (('animation = "gif"', 'animation = "avi"'), r"\[output\] animation: got 'avi'; allowed values: none, gif, mp4",
     "output", "animation"),
    (("x1 = [0.6, 0.8]", ""), r"\[task\] x1: needed", "task", "x1"),
    (("T = 2.0", "T = 0.0"), r"good.toml:13: \[task\] T: must be > 0, got 0", "task", "T"),
    (("T = 2.0", 'T = "2.0"'), r"\[task\] T: expected a real number, got str '2.0'", "task", "T"),
    (("[solver]", "[solvers]"), r"unknown section \[solvers\]; allowed sections: arm, task", "solvers", None),
    (("I = [0.02, 0.02, 0.01]", ""), r"\[arm\] I: needed", "arm", "I"),
    (("B = [0.1, 0.1, 0.1]", "B = [[0.1, 0.2, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]]"),
     r"\[arm\] B\[1,0\]: B must be symmetric", "arm", "B"),
    (("q_max = [2.0, 2.0, 2.0]", "q_max = [2.0, -3.0, 2.0]"), r"\[controller\] JointLimitDistance: q_max\[1\]: must "
     r"exceed q_min\[1\]", "controller", "criterion"),
    (('kind = "joint_limit_distance"', 'kind = "beauty"'), r"\[controller\] criterion: unknown criterion 'beauty'",
     "controller", "criterion"),
    (("Kp = 400.0", "Kp = -400.0"), r"\[controller\] Kp: must be >= 0, got -400", "controller", "Kp"),
    (("t_end = 2.5", "t_end = 2.5\noutput_times = [0.0, 3.0]"), r"\[solver\] output_times\[1\] = 3 lies outside",
     "solver", "output_times"),
])
def test_bad_files_name_the_line_section_and_key(change, message, section, key):
    with pytest.raises(RunFileError, match=message) as info:
        runfile.loads(GOOD.replace(*change), "good.toml")
    assert (info.value.section, info.value.key) == (section, key)


def test_the_entry_and_the_inner_kinds_field_are_reported():
    with pytest.raises(RunFileError) as info:
        runfile.loads(GOOD.replace("m = [1.0, 1.0, 0.8]", "m = [1.0, -1.0, 0.8]"))
    assert info.value.index == 1
    with pytest.raises(RunFileError) as info:
        runfile.loads(GOOD.replace("q_max = [2.0, 2.0, 2.0]", "q_max = [2.0, -3.0, 2.0]"))
    assert (info.value.key, info.value.inner, info.value.index) == ("criterion", "q_max", 1)


def test_a_controller_that_follows_a_task_needs_one():
    with pytest.raises(RunFileError, match=r"pseudoinverse follows a task"):
        runfile.loads('[arm]\nn = 3\n[controller]\nkind = "pseudoinverse"\n')
    run = runfile.loads('[arm]\nn = 3\n[controller]\nkind = "pd_gravity"\nq_ref = [0.1, 0.2, 0.3]\n')
    assert run.task == {"kind": "none"}


def test_the_arm_takes_one_form_only():
    preset = runfile.loads('[arm]\npreset = "path4r"\n[controller]\nkind = "pd_gravity"\nq_ref = [0, 0, 0, 0]\n')
    assert preset.arm == {"preset": "path4r"} and preset.n == 4
    uniform = runfile.loads('[arm]\nn = 2\nlength = 0.5\n[controller]\nkind = "pd_gravity"\nq_ref = [0, 0]\n')
    assert uniform.arm == {"n": 2, "length": 0.5, "mass": 1.0, "friction": 0.0, "m_load": 0.0, "g0": 9.81}
    for text, key, what in [('preset = "line5r"\nL = [1.0]', "L", "a preset arm takes no other key"),
                            ('preset = "line5r"\nn = 4', "n", "a preset arm takes no other key"),
                            ("L = [1.0]\nLc = [0.5]\nm = [1.0]\nI = [0.1]\nlength = 2.0", "length",
                             "belongs to a uniform arm"),
                            ("n = 0", "n", "n: must be >= 1"),
                            ("n = 2.5", "n", "n: expected a whole number"),
                            ('preset = "line6r"', "preset", "allowed values: line5r, path4r")]:
        with pytest.raises(RunFileError, match=what) as info:
            schema.check_run({**__import__("tomllib").loads(f"[arm]\n{text}\n")})
        assert info.value.key == key


def test_a_kinematic_controller_takes_no_initial_velocity():
    text = runfile.example_text("path4r").replace("x = [1.2, 0.2]", "x = [1.2, 0.2]\nqd = [0.0, 0.0, 0.0, 0.0]")
    with pytest.raises(RunFileError, match=r"\[initial\] qd: the controller is kinematic") as info:
        runfile.loads(text)
    assert info.value.line is not None


@pytest.mark.parametrize("name, message", [
    ("", "expected a file name"), (".hidden", "not starting with a dot"), ("../../x", "without a folder"),
    ("a/b", "without a folder"),
])
def test_output_names_stay_inside_the_output_folder(name, message):
    with pytest.raises(RunFileError, match=message):
        runfile.loads(GOOD + f'name = "{name}"\n')


def test_t_end_may_be_left_out_and_then_comes_from_the_task():
    run = runfile.loads(GOOD.replace("t_end = 2.5\n", ""))
    assert "t_end" not in run.solver
    from nrplanar import build

    assert build.objects(run).options.t_end == 2.0  # the line's T


def test_run_file_error_is_a_value_error():
    assert issubclass(RunFileError, ValueError)
