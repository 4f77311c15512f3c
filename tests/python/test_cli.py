"""The command line and the embedded runs: outputs exist, load back and match a direct simulation."""
import base64
import json
import re
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

import nrplanar
from nrplanar import cli, runfile, study
from nrplanar.result import Result


def test_run_example_writes_everything(tmp_path, capsys):
    name = "line5r"
    assert cli.main(["run", "--example", name, "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert "max task error" in printed
    npz, csv = Result.load(tmp_path / f"{name}.npz"), Result.load(tmp_path / f"{name}.csv")
    np.testing.assert_array_equal(npz.q, csv.q)
    assert np.max(np.linalg.norm(npz.error, axis=1)) < 1e-6
    with Image.open(tmp_path / f"{name}.gif") as gif:
        assert gif.n_frames == int(np.floor(npz.t[-1] * 20 + 1e-9)) + 1
    assert (tmp_path / f"{name}.png").stat().st_size > 10_000
    assert npz.meta["run"] == runfile.example(name).as_dict()


def test_example_arms():
    arm = nrplanar.example_arm("line5r")
    np.testing.assert_array_equal(arm.L, np.full(5, 0.4))
    np.testing.assert_array_equal(arm.B, 0.1 * np.eye(5))
    assert arm.m_load == 0.5 and nrplanar.example_arm("path4r").n == 4
    with pytest.raises(ValueError, match="allowed values: line5r, path4r"):
        nrplanar.example_arm("line6r")


def test_line5r_run_equals_the_same_simulation_by_hand():
    r = study.simulate_run(runfile.example("line5r"))
    arm = nrplanar.Model.uniform(5, length=0.4, mass=2.0, friction=0.1, m_load=0.5)
    q0 = np.array([1.4, -0.5, -0.6, -0.5, -0.4])
    start = nrplanar.kinmodel(arm, q0, np.zeros(5))[0]
    by_hand = nrplanar.simulate(arm, nrplanar.PseudoinverseControl(arm, Kp=400.0, Kv=40.0, null_damping=2.0),
                                nrplanar.LineTask(start, [0.75, 0.55], T=2.0, t0=0.25), 3.0, q0, np.zeros(5),
                                rtol=1e-8, atol=1e-10, dt=0.005)
    np.testing.assert_array_equal(r.q, by_hand.q)
    np.testing.assert_allclose(r.x[-1], [0.75, 0.55], atol=1e-8)


def test_path4r_example_without_animation(tmp_path):
    assert cli.main(["run", "--example", "path4r", "--out", str(tmp_path), "--animation", "none"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["path4r.csv", "path4r.npz", "path4r.png"]


def test_html_writes_the_viewer_beside_the_other_outputs(tmp_path):
    assert cli.main(["run", "--example", "path4r", "--out", str(tmp_path), "--no-figure", "--animation", "none", "--html"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["path4r.csv", "path4r.html", "path4r.npz"]
    page = (tmp_path / "path4r.html").read_text(encoding="utf-8")
    spec = json.loads(re.search(r'<script type="application/json" id="nrv-data-0">(.*?)</script>', page, re.S).group(1))
    saved = nrplanar.Result.load(tmp_path / "path4r.npz")
    offset, rows, _ = spec["series"]["t"]
    t = np.frombuffer(base64.b64decode(spec["data"]), dtype="<f4")[offset:offset + rows]
    np.testing.assert_allclose(t, saved.t, rtol=1e-6)  # the page holds float32
    np.testing.assert_allclose(np.asarray(spec["points"]), runfile.example("path4r").task["points"], atol=1e-6)
    assert re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", page) is None  # self-contained: nothing to fetch


def test_path4r_starts_on_the_first_point_and_keeps_the_path_velocity():
    run = runfile.example("path4r")
    r = study.simulate_run(run)
    np.testing.assert_allclose(r.x[0], run.task["points"][0], atol=1e-12)
    speed = np.linalg.norm(r.xd, axis=1)
    cruise = (r.t > 0.55) & (r.t < r.t[-1] - 0.55)
    np.testing.assert_allclose(speed[cruise], 0.3, atol=1e-6)


def test_run_file_error_is_reported_with_its_line(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(runfile.dumps(runfile.example("line5r")).replace("Kv = 40.0", "Kv = -40.0"))
    assert cli.main(["run", str(bad), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:" in err and "[controller] Kv: must be >= 0, got -40" in err
    assert not (tmp_path / "out").exists()  # nothing written


def test_example_prints_a_run_file_that_loads(capsys):
    assert cli.main(["example", "path4r"]) == 0
    assert runfile.loads(capsys.readouterr().out).task["kind"] == "path"


def test_help_lists_the_commands():
    out = subprocess.run([sys.executable, "-m", "nrplanar", "--help"], capture_output=True, text=True, check=True).stdout
    for word in ("run", "example", "catalog", "gui", "--example line5r"):
        assert word in out
