"""Run files: checked key by key with the line named; a checked run writes back to an equal run."""
import pytest

from nrplanar import runfile
from nrplanar.runfile import RunFileError

GOOD = """
[arm]
L = [0.5, 0.5, 0.4]
Lc = [0.25, 0.25, 0.2]
m = [1.0, 1.0, 0.8]
I = [0.02, 0.02, 0.01]
B = [0.1, 0.1, 0.1]

[task]
kind = "line"
start = [0.9, 0.3]
end = [0.6, 0.8]
duration = 2.0

[controller]
kind = "pseudoinverse"
Kp = 400.0
Kv = 40.0

[initial]
q = [0.1, 0.5, 0.4]

[solver]
t_end = 2.5
rtol = 1e-9

[output]
formats = ["npz", "csv"]
animation = "gif"
"""


def test_good_file_gets_defaults():
    run = runfile.loads(GOOD, "good.toml")
    assert run.arm["n"] == 3 and run.arm["B"] == [0.1, 0.1, 0.1]
    assert run.task == {"kind": "line", "start": [0.9, 0.3], "end": [0.6, 0.8], "duration": 2.0, "t_start": 0.0}
    assert run.controller["Kv"] == 40.0 and run.controller["null_damping"] == 0.0
    assert run.initial["qd"] == [0.0, 0.0, 0.0]
    assert run.solver["method"] == "adams" and run.solver["rtol"] == 1e-9 and run.solver["atol"] == 1e-10
    assert run.output["animation"] == "gif" and run.output["figure"] is True


def test_round_trip():
    run = runfile.loads(GOOD, "good.toml")
    again = runfile.loads(runfile.dumps(run), "again.toml")
    assert again.as_dict() == run.as_dict()


@pytest.mark.parametrize("change, message", [
    (("Kv = 40.0", "Kvv = 40.0"), r"good.toml:18: \[controller\] Kvv: unknown key; allowed keys: kind, Kp, Kv"),
    (('kind = "line"', 'kind = "spiral"'), r"good.toml:10: \[task\] kind: got 'spiral'; allowed values: none, point"),
    (("rtol = 1e-9", "rtol = -1e-9"), r"good.toml:25: \[solver\] rtol: must be > 0, got -1e-09"),
    (("m = [1.0, 1.0, 0.8]", "m = [1.0, 1.0]"), r"good.toml:5: \[arm\] m: expected a list of 3 finite numbers"),
    (("q = [0.1, 0.5, 0.4]", "q = [0.1, nan, 0.4]"), r"good.toml:21: \[initial\] q: expected a list of 3"),
    (('animation = "gif"', 'animation = "avi"'), r"\[output\] animation: got 'avi'; allowed values: none, gif, mp4"),
    (("end = [0.6, 0.8]", ""), r"\[task\]: a line task needs end"),
    (("[solver]", "[solvers]"), r"unknown section \[solvers\]; allowed sections: arm, task"),
    (("duration = 2.0", "duration = two"), r"good.toml: not valid TOML"),
    (("I = [0.02, 0.02, 0.01]", ""), r"\[arm\]: L is given, so Lc, m and I are needed too; missing I"),
])
def test_bad_files_name_the_line_key_and_allowed_values(change, message):
    with pytest.raises(RunFileError, match=message):
        runfile.loads(GOOD.replace(*change), "good.toml")


def test_controller_that_needs_a_task():
    text = '[arm]\npreset = "uniform"\nn = 3\n[controller]\nkind = "pseudoinverse"\n'
    with pytest.raises(RunFileError, match=r"pseudoinverse follows a task"):
        runfile.loads(text)


def test_run_file_error_is_a_value_error():
    assert issubclass(RunFileError, ValueError)
