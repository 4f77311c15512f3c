"""Run files as text: read, checked, written back to an equal run; the embedded examples; unreadable files."""
import pytest

from nrplanar import runfile
from nrplanar.schema import RunFileError

GOOD = """
[arm]
L = [0.5, 0.5, 0.4]
Lc = [0.25, 0.25, 0.2]
m = [1.0, 1.0, 0.8]
I = [0.02, 0.02, 0.01]
B = [0.1, 0.1, 0.1]

[task]
kind = "line"
x0 = [0.9, 0.3]
x1 = [0.6, 0.8]
T = 2.0

[controller]
kind = "pseudoinverse"
Kp = 400.0
Kv = 40.0
criterion = {kind = "joint_limit_distance", q_min = [-2.0, -2.0, -2.0], q_max = [2.0, 2.0, 2.0]}
criterion_gain = -0.5

[initial]
q = [0.1, 0.5, 0.4]

[solver]
t_end = 2.5
rtol = 1e-9

[output]
formats = ["npz", "csv"]
animation = "gif"
"""


def test_good_file_gets_the_tables_defaults():
    run = runfile.loads(GOOD, "good.toml")
    assert run.n == 3
    assert run.arm["B"] == [[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]]
    assert run.task == {"kind": "line", "x0": [0.9, 0.3], "x1": [0.6, 0.8], "T": 2.0, "t0": 0.0, "link": -1,
                        "along": 0.0, "phi": [], "phi_T": 1.0, "phi_t0": 0.0}
    assert run.controller["Kv"] == 40.0 and run.controller["null_damping"] == 0.0
    assert run.controller["criterion"] == {"kind": "joint_limit_distance", "q_min": [-2.0] * 3, "q_max": [2.0] * 3}
    assert run.initial["qd"] == [0.0, 0.0, 0.0]
    assert run.solver["method"] == "adams" and run.solver["rtol"] == 1e-9 and run.solver["atol"] == 1e-10
    assert run.output["animation"] == "gif" and run.output["figure"] is True


def test_round_trip_of_every_embedded_run_and_of_a_full_one():
    for run in [runfile.loads(GOOD, "good.toml"), *(runfile.example(name) for name in runfile.examples())]:
        again = runfile.loads(runfile.dumps(run), "again.toml")
        assert again.as_dict() == run.as_dict()


def test_examples_are_listed_with_their_summary():
    assert runfile.examples() == ["line5r", "obstacles7r", "path4r", "wipe4r"]
    assert runfile.summary("line5r").startswith("The paper's first example (Fig. 2)")
    assert runfile.summary("wipe4r") == "A 4-R arm wiping a wall at 10 N"
    with pytest.raises(RunFileError, match="allowed values: line5r, obstacles7r, path4r, wipe4r"):
        runfile.example("line6r")


def test_a_file_that_is_not_toml_or_not_text_or_missing(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(GOOD.replace("T = 2.0", "T = two"))
    with pytest.raises(RunFileError, match=rf"{bad}: not valid TOML"):
        runfile.load(bad)
    bad.write_bytes(b"[arm]\nn = 3\n\xff\xfe")
    with pytest.raises(RunFileError, match=rf"{bad}: not a text file in UTF-8"):
        runfile.load(bad)
    with pytest.raises(RunFileError, match="cannot read the run file"):
        runfile.load(tmp_path / "missing.toml")
