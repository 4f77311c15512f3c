"""Result records: files round-trip with their metadata; figures and animations are written headless."""
import os
import shutil
import stat
import tempfile
import threading

import matplotlib

matplotlib.use("Agg")
import numpy as np
import pytest
from PIL import Image

import nrplanar
from nrplanar.result import Result


def synthetic_result(n=3, T=41):
    """A motion q(t) = q0 + t w with its kinematics, packed as a Result (no simulator involved)."""
    arm = nrplanar.Model.uniform(n, length=0.5, friction=0.1, m_load=0.2)
    t = np.linspace(0.0, 2.0, T)
    w = np.linspace(0.2, -0.3, n)
    q = 0.3 + t[:, None] * w
    qd = np.tile(w, (T, 1))
    x, J, _ = nrplanar.kinmodel(arm, q, qd)
    xd = np.einsum("kij,kj->ki", J, qd)
    x_ref = x + 1e-3 * np.sin(t)[:, None]
    return Result(t=t, q=q, qd=qd, qdd=np.zeros_like(q), tau=np.cos(t)[:, None] * np.ones(n), x=x, xd=xd,
                  x_ref=x_ref, xd_ref=xd, error=x_ref - x, stats={"steps": 12, "rhs_evals": 30},
                  meta={"model": arm.params(), "task": {"kind": "test"}})


@pytest.mark.parametrize("suffix", [".npz", ".csv"])
def test_save_load_round_trip(tmp_path, suffix):
    r = synthetic_result()
    path = r.save(tmp_path / f"run{suffix}")
    back = Result.load(path)
    for k in ("t", "q", "qd", "qdd", "tau", "x", "xd", "x_ref", "xd_ref", "error"):
        np.testing.assert_array_equal(getattr(back, k), getattr(r, k), err_msg=k)
    assert back.stats == r.stats and back.meta == r.meta
    np.testing.assert_array_equal(back.model().B, 0.1 * np.eye(3))
    assert "41 samples" in repr(back)


def test_save_rejects_unknown_suffix_and_leaves_nothing(tmp_path):
    with pytest.raises(ValueError, match="npz or .csv"):
        synthetic_result().save(tmp_path / "run.txt")
    assert list(tmp_path.iterdir()) == []


def test_figures_are_written(tmp_path):
    r = synthetic_result()
    r.plot(tmp_path / "fig2.png")
    r.plot_trajectory(tmp_path / "fig3.png", points=r.x[::10])
    for name in ("fig2.png", "fig3.png"):
        with Image.open(tmp_path / name) as im:
            assert im.size[0] > 600 and im.size[1] > 300


def test_animation_has_one_frame_per_interval(tmp_path):
    r = synthetic_result()
    frames = r.animate(tmp_path / "motion.gif", fps=10)
    assert frames == 21  # 2 s at 10 frames per second, both ends included
    with Image.open(tmp_path / "motion.gif") as im:
        assert im.n_frames == frames
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".tmp-")]


def test_animation_rejects_bad_arguments(tmp_path):
    with pytest.raises(ValueError, match="fps"):
        synthetic_result().animate(tmp_path / "m.gif", fps=0)
    with pytest.raises(ValueError, match="gif or .mp4"):
        synthetic_result().animate(tmp_path / "m.avi")


# Every kind of result, both formats: what is saved loads back the same, and a damaged file is refused ---------------
def result_of(kind):
    """A result of each kind the simulator returns: dynamic, kinematic, with the plant's optional arrays, dynamic
    with the state alone (record_torques=False), failed (the partial result of a cancelled run), and empty."""
    arm = nrplanar.Model.uniform(3, friction=0.1)
    q0 = np.array([0.3, 0.4, 0.5])
    x0 = nrplanar.kinmodel(arm, q0, np.zeros(3))[0]
    line = nrplanar.LineTask(x0, x0 + [0.1, -0.1], T=0.3)
    if kind == "dynamic":
        return nrplanar.simulate(arm, nrplanar.PseudoinverseControl(arm), line, 0.4, q0, dt=0.01)
    if kind == "kinematic":
        return nrplanar.simulate(arm, nrplanar.ClikControl(arm), line, 0.4, q0, dt=0.01)
    if kind == "plant":
        return nrplanar.simulate(arm, nrplanar.PseudoinverseControl(arm), line, 0.4, q0, dt=0.01, tau_max=[20.0] * 3,
                                 obstacles=[{"kind": "circle", "center": [0.0, -2.0], "radius": 0.3}])
    if kind == "states":  # a dynamic run that records the state alone
        return nrplanar.simulate(arm, nrplanar.PseudoinverseControl(arm), line, 0.4, q0, dt=0.01, tau_max=[20.0] * 3,
                                 record_torques=False)
    if kind == "failed":
        cancel = threading.Event()
        cancel.set()
        with pytest.raises(nrplanar.SimulationError) as info:
            nrplanar.simulate(arm, nrplanar.PseudoinverseControl(arm), line, 0.4, q0, dt=0.01, cancel=cancel)
        return info.value.partial_result
    r = synthetic_result()
    return Result(**{k: getattr(r, k)[:0] for k in r.arrays()}, stats=r.stats, meta=r.meta)


KINDS = ["dynamic", "kinematic", "plant", "states", "failed", "empty"]


@pytest.mark.parametrize("suffix", [".npz", ".csv"])
@pytest.mark.parametrize("kind", KINDS)
def test_every_kind_of_result_round_trips(tmp_path, kind, suffix):
    r = result_of(kind)
    back = Result.load(r.save(tmp_path / f"run{suffix}"))
    assert r.arrays().keys() == back.arrays().keys()
    for k, a in r.arrays().items():
        assert getattr(back, k).shape == a.shape, k
        np.testing.assert_array_equal(getattr(back, k), a, err_msg=k)
    assert back.stats == r.stats and back.events == r.events
    if kind in ("kinematic", "states"):
        assert back.qdd.shape == (len(r.t), 0) and back.tau.shape == (len(r.t), 0)
    if kind == "plant":
        assert back.tau_applied.shape == r.q.shape and back.clearance.shape == r.t.shape


def csv_lines(tmp_path, kind="kinematic"):
    path = result_of(kind).save(tmp_path / "run.csv")
    with open(path, encoding="utf-8") as f:
        return path, f.read().splitlines(keepends=True)


@pytest.mark.parametrize("damage, message", [
    (lambda lines: lines[:len(lines) // 2], "rows"),  # cut at a line boundary
    (lambda lines: lines[:2], "rows"),  # only the header left
    (lambda lines: lines[:1] + [lines[1].replace(",q3", "")] + lines[2:], "columns"),
    (lambda lines: lines[:2] + [",".join(l.split(",")[:-1]) + "\n" for l in lines[2:]], "columns"),
    (lambda lines: lines[:2] + [l.replace(",", ",x", 1) for l in lines[2:]], "numbers"),
    (lambda lines: [lines[0].replace('"format": 1', '"format": 2')] + lines[1:], "format"),
    (lambda lines: ["# {not json\n"] + lines[1:], "JSON"),
    (lambda lines: lines[1:], "header"),
])
def test_a_damaged_csv_is_refused_naming_the_file(tmp_path, damage, message):
    path, lines = csv_lines(tmp_path)
    damaged = damage(lines)
    assert damaged != lines
    with open(path, "w", encoding="utf-8") as f:
        f.writelines(damaged)
    with pytest.raises(ValueError, match="not a result nrplanar can read") as info:
        Result.load(path)
    assert path in str(info.value) and message in str(info.value)


def test_a_csv_whose_header_says_another_n_is_refused(tmp_path):
    path, lines = csv_lines(tmp_path)
    T = len(lines) - 2
    header = lines[0].replace(f'"q": [{T}, 3]', f'"q": [{T}, 4]')
    assert header != lines[0]
    with open(path, "w", encoding="utf-8") as f:
        f.writelines([header] + lines[1:])
    with pytest.raises(ValueError, match="shape"):
        Result.load(path)


def test_a_damaged_npz_is_refused(tmp_path):
    r = result_of("dynamic")
    arrays = dict(np.load(r.save(tmp_path / "run.npz")))
    for name, change in (("q", lambda a: dict(a, q=a["q"][:-1])), ("tau", lambda a: {k: v for k, v in a.items()
                                                                                     if k != "tau"})):
        np.savez(tmp_path / f"bad-{name}.npz", **change(arrays))
        with pytest.raises(ValueError, match=name):
            Result.load(tmp_path / f"bad-{name}.npz")


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_written_files_honour_the_umask(tmp_path, umask):
    old = os.umask(umask)
    try:
        r = synthetic_result()
        paths = [r.save(tmp_path / "run.npz"), r.save(tmp_path / "run.csv")]
        r.plot(tmp_path / "run.png")
        paths.append(str(tmp_path / "run.png"))
    finally:
        os.umask(old)
    for p in paths:
        assert stat.S_IMODE(os.stat(p).st_mode) == 0o666 & ~umask, p
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.csv", "run.npz", "run.png"]  # no temporaries left


def test_a_path_through_a_link_to_another_file_system_is_written(tmp_path):
    other = tempfile.mkdtemp(dir="/dev/shm") if os.path.isdir("/dev/shm") else tempfile.mkdtemp()
    try:
        inner = os.path.join(other, "inner")
        os.mkdir(inner)
        os.symlink(inner, tmp_path / "link")
        # link/.. is the target's parent for the kernel, not tmp_path: the temporary file must be made there too
        path = synthetic_result().save(tmp_path / "link" / ".." / "x.npz")
        assert os.path.exists(os.path.join(other, "x.npz")) and not (tmp_path / "x.npz").exists()
        assert Result.load(path).t.shape == (41,)
        assert sorted(os.listdir(other)) == ["inner", "x.npz"]
    finally:
        shutil.rmtree(other)


def test_a_state_only_run_has_the_full_runs_states_and_still_plots_and_views(tmp_path):
    """record_torques=False changes what the samples record, never the integration: the states equal the full
    run's bit for bit, and the figure and the page are written without the torque columns."""
    states = result_of("states")
    arm = nrplanar.Model.uniform(3, friction=0.1)
    q0 = np.array([0.3, 0.4, 0.5])
    x0 = nrplanar.kinmodel(arm, q0, np.zeros(3))[0]
    full = nrplanar.simulate(arm, nrplanar.PseudoinverseControl(arm), nrplanar.LineTask(x0, x0 + [0.1, -0.1], T=0.3),
                             0.4, q0, dt=0.01, tau_max=[20.0] * 3)
    for k in ("t", "q", "qd", "x", "xd", "x_ref", "error"):
        np.testing.assert_array_equal(getattr(states, k), getattr(full, k), err_msg=k)
    assert full.tau.shape == full.tau_applied.shape == full.q.shape and states.tau_applied is None  # not recorded
    assert states.stats["steps"] == full.stats["steps"]
    states.plot(tmp_path / "states.png")
    with Image.open(tmp_path / "states.png") as im:
        assert im.size[0] > 600
    with open(states.to_html(tmp_path / "states.html"), encoding="utf-8") as f:
        html = f.read()
    assert "<html" in html.lower() and len(html) > 10_000
