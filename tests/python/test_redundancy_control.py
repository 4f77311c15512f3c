"""Task priority, null-space obstacle avoidance and SNS from Python (issue 12): the kinds of the catalog in simulated
runs of a 7-R arm along a line past two circles, checked against independent routes (nrplanar.clearance on the
recorded joints, the limits on every sample)."""
import numpy as np
import pytest

import nrplanar as nr

N = 7
Q0 = np.array([1.3, -0.35, -0.35, -0.35, -0.35, -0.35, -0.35])
OBSTACLES = [nr.Circle([0.45, 0.99], 0.08), nr.Circle([0.05, 0.58], 0.07)]


def arm():
    L = np.full(N, 0.3)
    m = np.full(N, 1.0)
    return nr.Model(L=L, Lc=L / 2, m=m, I=m * L**2 / 12, B=0.1)


def line(model):
    x0, _, _ = nr.kinmodel(model, Q0, np.zeros(N))
    return nr.LineTask(x0, x0 + np.array([-1.0, 0.0]), T=2.0, t0=0.25)


def run(model, control, dt=0.01, **kw):
    return nr.simulate(model, control, line(model), 2.5, Q0, np.zeros(N), dt=dt, **kw)


def test_plain_control_collides_and_the_avoiding_controllers_pass():
    model = arm()
    with pytest.raises(nr.CollisionError) as hit:
        run(model, nr.PseudoinverseControl(model, Kp=400, Kv=40, null_damping=2.0), obstacles=OBSTACLES)
    assert 0.5 < hit.value.time < 2.25
    criterion = nr.ObstacleClearance(model, obstacles=OBSTACLES, activation=0.15)
    for control in (nr.PseudoinverseControl(model, Kp=400, Kv=40, null_damping=2.0, criterion=criterion,
                                            criterion_gain=400.0),
                    nr.TaskPriorityControl(model, Kp=400, Kv=40, null_damping=2.0, obstacles=OBSTACLES,
                                           activation=0.15)):
        r = run(model, control, obstacles=OBSTACLES)
        assert r.t[-1] == pytest.approx(2.5)
        d, _ = nr.clearance(model, r.q, OBSTACLES)  # the recorded clearance by the independent query
        np.testing.assert_allclose(r.clearance, d, rtol=0, atol=1e-12)
        assert d.min() > 0.02
        assert np.abs(r.error).max() < 1e-6  # the tip task is the primary one: untouched by the avoidance


def test_the_links_capsule_radius_reaches_the_recorded_clearance_and_the_collision():
    model = arm()
    criterion = nr.ObstacleClearance(model, obstacles=OBSTACLES, activation=0.15, link_radius=0.03)
    control = nr.PseudoinverseControl(model, Kp=400, Kv=40, null_damping=2.0, criterion=criterion, criterion_gain=400.0)
    r = run(model, control, obstacles=OBSTACLES, link_radius=0.03)  # a keyword of the Collision table
    same = run(model, control, obstacles=OBSTACLES, collision=nr.Collision(link_radius=0.03))
    np.testing.assert_array_equal(r.clearance, same.clearance)
    assert r.meta["collision"] == {"link_radius": 0.03}
    d, _ = nr.clearance(model, r.q, OBSTACLES, link_radius=0.03)
    np.testing.assert_allclose(r.clearance, d, rtol=0, atol=1e-12)
    thin, _ = nr.clearance(model, r.q, OBSTACLES)
    np.testing.assert_allclose(thin - r.clearance, 0.03, rtol=0, atol=1e-12)  # a capsule is the segment, grown
    # (16) without avoidance: fat links touch earlier than thin ones
    plain = nr.PseudoinverseControl(model, Kp=400, Kv=40, null_damping=2.0)
    times = []
    for radius in (0.0, 0.03):
        with pytest.raises(nr.CollisionError) as hit:
            run(model, plain, obstacles=OBSTACLES, link_radius=radius)
        times.append(hit.value.time)
    assert times[1] < times[0]
    with pytest.raises(nr.ParameterError) as bad:
        run(model, plain, obstacles=OBSTACLES, link_radius=-0.01)
    assert bad.value.field == "link_radius"
    with pytest.raises(TypeError, match="collision"):
        run(model, plain, obstacles=OBSTACLES, collision=3)


def test_the_clearance_criterion_is_the_clearance_query():
    model = arm()
    q = Q0 + 0.1
    d, grad = nr.clearance(model, q, OBSTACLES, link_radius=0.01)
    c = nr.ObstacleClearance(model, obstacles=OBSTACLES, link_radius=0.01)
    w, g = c.gradient(q)
    assert w == c.value(q) == d
    np.testing.assert_array_equal(g, grad)
    c0 = nr.ObstacleClearance(model, obstacles=OBSTACLES, link_radius=0.01, activation=d + 0.05)
    w, g = c0.gradient(q)
    assert w == pytest.approx(-0.05**2 / 2, abs=1e-15)
    np.testing.assert_allclose(g, 0.05 * grad, rtol=0, atol=1e-15)


def test_sns_keeps_the_joint_limits_where_plain_control_leaves_them():
    model = arm()
    q_min, q_max = np.full(N, -1.2), np.full(N, 1.2)
    q_min[0], q_max[0] = 1.0, 1.7
    plain = run(model, nr.PseudoinverseControl(model, Kp=400, Kv=40, null_damping=2.0))
    assert plain.q[:, 0].max() > q_max[0] + 0.1
    r = run(model, nr.SnsControl(model, Kp=400, Kv=40, null_damping=2.0, q_min=q_min, q_max=q_max,
                                 qd_max=np.full(N, 3.0)), dt=0.001)
    assert np.all(r.q >= q_min) and np.all(r.q <= q_max)
    assert np.all(np.abs(r.qd) <= 3.0)
    assert r.q[:, 0].max() > q_max[0] - 0.02  # it reached the limit
    assert np.abs(r.error).max() < 1e-6  # and the task stayed feasible


def test_bad_parameters_name_the_field():
    model = arm()
    with pytest.raises(ValueError, match="activation"):
        nr.TaskPriorityControl(model, activation=-1.0)
    with pytest.raises(ValueError, match="q_max"):
        nr.SnsControl(model, q_min=np.zeros(N), q_max=-np.ones(N))
    with pytest.raises(ValueError, match="projection"):
        nr.TaskPriorityControl(model, projection="sideways")


def test_sns_reports_its_task_scale_at_every_sample_and_the_files_keep_it(tmp_path):
    """Result.signals: SNS's task scale s (1 while the task fits, < 1 when scaled down to the acceleration limits)
    and its saturated rows, through the result files."""
    model = arm()
    sns = nr.SnsControl(model, Kp=400, Kv=40, null_damping=2.0, qdd_max=np.full(N, 0.5))
    r = run(model, sns)
    from nrplanar import catalog
    assert list(r.signals) == [g.name for g in catalog.entry("controller", "sns").signals] == ["scale", "saturated"]
    assert "Reports after each call" in nr.SnsControl.__doc__ and "scale" in catalog.markdown()
    s = r.signals["scale"]
    assert s.shape == (len(r.t),) and s.max() == 1.0 and 0.0 <= s.min() < 0.9
    assert np.all(np.abs(r.qdd) <= 0.5 + 1e-9)
    assert np.all(r.signals["saturated"][s < 1] >= 1)
    for name in ("r.npz", "r.csv"):
        back = nr.Result.load(r.save(tmp_path / name))
        for k, a in r.signals.items():
            np.testing.assert_array_equal(back.signals[k], a)
    assert run(model, nr.PseudoinverseControl(model, Kp=400, Kv=40)).signals == {}
    assert run(model, sns, record_torques=False).signals == {}
