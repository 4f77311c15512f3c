"""Result plots of a run's world on real runs: clearance over time, torque saturation (commanded and applied with
the limits), the joint stops, the contact's normal and friction forces (decomposed by the contact's geometry,
checked against the known normals of a wall and of a circle)."""
import matplotlib

matplotlib.use("Agg")
import numpy as np
import pytest

import nrplanar as nr
from nrplanar import catalog, plot, runfile, study


@pytest.fixture(scope="module")
def wipe():
    return study.simulate_run(runfile.example("wipe4r"), progress=False)


@pytest.fixture(scope="module")
def obstacles():
    return study.simulate_run(runfile.example("obstacles7r"), progress=False)


@pytest.fixture(scope="module")
def saturated():
    """A 3-R arm whose PD controller asks for more torque than its actuators give."""
    model = nr.Model.uniform(3, length=0.4, mass=1.0, friction=0.1)
    control = nr.PdGravityControl(model, q_ref=[0.8, -0.4, 0.3], Kp=200.0, Kd=10.0)
    return nr.simulate(model, control, None, 1.0, [0.0, 0.0, 0.0], tau_max=[15.0, 10.0, 5.0], dt=0.01)


def test_the_wall_normal_and_friction_are_the_force_along_the_walls_axes(wipe):
    Fn, Ft = plot.contact_components(wipe)
    assert Fn.shape == Ft.shape == (len(wipe.t), 1)
    touching = wipe.contact_state[:, 0] > 0
    # the wall x = 0.7 pushes along n = (-1, 0); t = e_z x n = (0, -1)
    assert np.allclose(Fn[touching, 0], -wipe.contact_force[touching, 0], atol=1e-12, rtol=0)
    assert np.allclose(Ft[touching, 0], -wipe.contact_force[touching, 1], atol=1e-12, rtol=0)
    assert np.isnan(Fn[~touching]).all()
    slip = wipe.contact_state[:, 0] == 2
    mu = wipe.meta["contact"]["friction"]
    assert np.all(np.abs(Ft[slip, 0]) <= mu * Fn[slip, 0] * (1 + 1e-9))


def test_a_link_on_a_circle_is_pushed_along_the_radius():
    model = nr.Model.uniform(2, length=0.5, mass=1.0, friction=0.5)
    control = nr.PdGravityControl(model, q_ref=[-0.6, 0.0], Kp=20.0, Kd=2.0)
    centre, radius = np.array([0.35, -0.12]), 0.08
    r = nr.simulate(model, control, None, 1.5, [0.4, 0.0], obstacles=[nr.Circle(centre, radius)],
                    contact=nr.Contact(links=True, radius=0.01), dt=0.005)
    Fn, Ft = plot.contact_components(r)
    assert Fn.shape == (len(r.t), 2)  # two links against one circle
    link0 = r.contact_state[:, 0] > 0
    assert link0.sum() > 10
    p = r.contact_point[link0, :2]
    F = r.contact_pair_force[link0, :2]
    n = (p - centre) / np.linalg.norm(p - centre, axis=1, keepdims=True)  # the circle's outward normal at p
    assert np.allclose(np.linalg.norm(p - centre, axis=1), radius, atol=1e-12, rtol=0)
    assert np.allclose(Fn[link0, 0], np.einsum("ij,ij->i", F, n), atol=1e-9, rtol=0)
    assert np.allclose(Ft[link0, 0], F[:, 1] * n[:, 0] - F[:, 0] * n[:, 1], atol=1e-9, rtol=0)
    assert np.all(Fn[link0, 0] >= 0)  # never pulls


def test_contact_forces_plot_the_sums_and_the_cone(wipe):
    ax = plot.contact_forces(wipe)
    Fn, Ft = plot.contact_components(wipe)
    lines = ax.get_lines()
    assert np.array_equal(lines[0].get_ydata(), np.nansum(Fn, axis=1))
    assert np.array_equal(lines[1].get_ydata(), np.nansum(Ft, axis=1))
    assert np.array_equal(lines[2].get_ydata(), 0.3 * np.nansum(Fn, axis=1))
    moving = (wipe.t > 1.5) & (wipe.t < 3.0)
    assert np.max(np.abs(np.nansum(Fn, axis=1)[moving] - 10.0)) < 0.07  # within 0.7 % of the set 10 N


def test_saturation_shows_applied_commanded_and_limits(saturated):
    r = saturated
    assert np.all(np.abs(r.tau_applied) <= np.array([15.0, 10.0, 5.0]) + 1e-12)
    assert np.any(np.abs(r.tau) > np.array([15.0, 10.0, 5.0]))  # the controller asked for more
    ax = plot.saturation(r)
    lines = ax.get_lines()
    for j in range(3):
        assert np.array_equal(lines[j].get_ydata(), r.tau_applied[:, j])
        assert np.array_equal(lines[3 + j].get_ydata(), r.tau[:, j])
    bounds = sorted(float(line.get_ydata()[0]) for line in lines[6:])
    assert bounds == [-15.0, -10.0, -5.0, 5.0, 10.0, 15.0]


def test_clearance_and_joint_limits(obstacles):
    ax = plot.clearance(obstacles, activation=0.15)
    line, minimum = ax.get_lines()[:2]
    assert np.array_equal(line.get_ydata(), obstacles.clearance)
    assert minimum.get_ydata()[0] == obstacles.clearance.min() > 0.05
    ax = plot.joint_limits(obstacles)
    flat = sorted({float(line.get_ydata()[0]) for line in ax.get_lines()[7:]})
    assert flat == [-1.2, 1.0, 1.2, 1.7]


def test_every_obstacle_kind_is_drawn_and_the_figures_show_the_obstacles(obstacles):
    assert set(plot.OBSTACLE_DRAWINGS) == set(catalog.names("obstacle"))
    ax = plot.obstacles([{"kind": "circle", "center": [0.1, 0.2], "radius": 0.3},
                         {"kind": "segment", "a": [0.0, 0.0], "b": [1.0, 0.5]},
                         {"kind": "polygon", "vertices": [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]}])
    circle, triangle = ax.patches
    assert tuple(circle.center) == (0.1, 0.2) and circle.radius == 0.3
    assert np.array_equal(triangle.get_xy()[:3], [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    assert np.array_equal(np.column_stack(ax.get_lines()[0].get_data()), [[0.0, 0.0], [1.0, 0.5]])
    plane = obstacles.plot().axes[0]
    assert [tuple(p.center) for p in plane.patches] == [(0.45, 0.99), (0.05, 0.58)]


def test_plot_world_has_a_panel_for_each_part_of_the_world(wipe, obstacles, saturated, tmp_path):
    assert len(wipe.plot_world().axes) == 2  # clearance, contact force
    assert len(obstacles.plot_world(tmp_path / "world.png").axes) == 3  # clearance, saturation, joint stops
    assert (tmp_path / "world.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(saturated.plot_world().axes) == 2
    free = study.simulate_run(runfile.example("line5r"), progress=False)
    with pytest.raises(ValueError, match="no obstacles, limits or contact"):
        free.plot_world()
    with pytest.raises(ValueError, match="no clearance"):
        plot.clearance(free)
    with pytest.raises(ValueError, match="no contact"):
        plot.contact_components(free)
