"""Result records: files round-trip with their metadata; figures and animations are written headless."""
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
