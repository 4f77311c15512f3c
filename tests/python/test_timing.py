"""Time-optimal motion along a path (nrplanar.time_optimal, TOPP-RA) against scipy's spline and toppra, and its
properties checked independently through nrplanar.rnea on scipy's spline: limits at and between the grid points,
bang-bang, slower scalings feasible; the infeasible cases; the redundancy-aware joint path."""
import numpy as np
import pytest

import nrplanar

scipy_interpolate = pytest.importorskip("scipy.interpolate", reason="scipy is needed for the spline reference")
CubicSpline = scipy_interpolate.CubicSpline


def setup(n, seed=0, k=6):
    """A random smooth joint path of a uniform n-R arm and limits it can meet (torque 2.5 x the largest gravity)."""
    rng = np.random.default_rng(seed)
    arm = nrplanar.Model.uniform(n, length=1.8 / n, mass=4.0 / n)
    s = np.linspace(0.0, 1.0, k)
    Q = np.cumsum(0.5 * rng.uniform(-1, 1, (k, n)), axis=0)
    g = np.abs(nrplanar.gravity(arm, CubicSpline(s, Q)(np.linspace(0, 1, 400)))).max()
    return arm, s, Q, dict(qd_max=np.full(n, 2.0), qdd_max=np.full(n, 8.0), tau_max=np.full(n, 2.5 * g))


def ratios(arm, spline, lim, s, x, u):
    """|value| / limit of every limit at the states (s, x = s_dot^2, u = s_ddot), shape (m, 3 n), by rnea."""
    q, dq, ddq = spline(s), spline(s, 1), spline(s, 2)
    qd = dq * np.sqrt(np.maximum(x, 0))[:, None]
    qdd = dq * np.asarray(u)[:, None] + ddq * x[:, None]
    tau = nrplanar.rnea(arm, q, qd, qdd)
    return np.hstack([np.abs(qd) / lim["qd_max"], np.abs(qdd) / lim["qdd_max"], np.abs(tau) / lim["tau_max"]])


def stage_ratio(arm, spline, lim, r):
    """The largest ratio of each interval's limits as the interpolation scheme enforces them (at both ends)."""
    x = r.sd ** 2
    start = ratios(arm, spline, lim, r.s[:-1], x[:-1], r.sdd[:-1]).max(axis=1)
    end = ratios(arm, spline, lim, r.s[1:], x[1:], r.sdd[:-1]).max(axis=1)
    return np.maximum(start, end)


def test_joint_path_is_scipys_not_a_knot_spline():
    rng = np.random.default_rng(1)
    for k in (2, 3, 4, 5, 9, 60):
        s = np.cumsum(rng.uniform(0.1, 2.0, k))
        Q = rng.normal(size=(k, 3))
        ours, ref = nrplanar.JointPath(s, Q), CubicSpline(s, Q)
        t = np.linspace(s[0] - 0.5, s[-1] + 0.5, 997)  # extrapolation too
        for d in (0, 1, 2):
            scale = 1 + np.abs(ref(t, d)).max()
            assert np.abs(ours(t, d) - ref(t, d)).max() <= 1e-12 * scale, (k, d)
    natural = nrplanar.JointPath(s, Q, end="natural")
    assert np.abs(natural(t, 0) - CubicSpline(s, Q, bc_type="natural")(t)).max() < 1e-12 * (1 + np.abs(Q).max())


@pytest.mark.parametrize("n", [4, 10, 30])
@pytest.mark.parametrize("discretization", ["interpolation", "collocation"])
def test_agrees_with_toppra(n, discretization):
    toppra = pytest.importorskip("toppra", reason="toppra (pip install toppra) is the reference of this test")
    import toppra.algorithm
    import toppra.constraint as constraint
    toppra.setup_logging("WARNING")
    arm, s, Q, lim = setup(n)
    grid = 1000
    r = nrplanar.time_optimal(arm, s, Q, grid=grid, discretization=discretization, **lim)
    scheme = (constraint.DiscretizationType.Interpolation if discretization == "interpolation"
              else constraint.DiscretizationType.Collocation)
    tau = lim["tau_max"]
    constraints = [constraint.JointVelocityConstraint(lim["qd_max"]),
                   constraint.JointAccelerationConstraint(lim["qdd_max"], discretization_scheme=scheme),
                   constraint.JointTorqueConstraint(lambda q, qd, qdd: nrplanar.rnea(arm, q, qd, qdd),
                                                    np.c_[-tau, tau], np.zeros(n), discretization_scheme=scheme)]
    gridpoints = np.linspace(0, 1, grid + 1)
    instance = toppra.algorithm.TOPPRA(constraints, toppra.SplineInterpolator(s, Q), gridpoints=gridpoints,
                                       solver_wrapper="seidel")
    _, sd, _, K = instance.compute_parameterization(0, 0, return_data=True)
    T_toppra = np.sum(2 * np.diff(gridpoints) / (sd[:-1] + sd[1:]))
    assert abs(r.duration / T_toppra - 1) < 5e-3
    assert abs(r.duration / T_toppra - 1) < 1e-5  # what it is: the same discrete problem, solved exactly
    resolution = np.abs(np.diff(r.sd)).max()  # the profile's change over one grid interval
    assert np.abs(r.sd - sd).max() <= resolution
    assert np.abs(r.controllable[:, 1] - np.sqrt(K[:, 1])).max() <= resolution


def test_limits_hold_and_one_is_active_on_every_interval():
    arm, s, Q, lim = setup(4, seed=2)
    r = nrplanar.time_optimal(arm, s, Q, grid=500, **lim)
    spline = CubicSpline(s, Q)
    worst = stage_ratio(arm, spline, lim, r)
    assert worst.max() <= 1 + 1e-10
    # bang-bang: some limit is active, except on an interval that joins the upper end of the next controllable set
    # from inside (a switch to braking), which the next interval then rides
    ku = r.controllable[:, 1] ** 2
    joins = (r.sd[1:] ** 2 >= ku[1:] * (1 - 1e-12)) & (r.sd[:-1] ** 2 < ku[:-1] * (1 - 1e-9))
    slack = worst < 1 - 1e-7
    assert not np.any(slack & ~joins)
    assert np.all(worst[1:][slack[:-1]] >= 1 - 1e-7)
    assert slack.sum() <= 10
    # the torques reported are the model's
    assert np.abs(r.tau - nrplanar.rnea(arm, r.q, r.qd, r.qdd)).max() < 1e-9 * lim["tau_max"].max()
    assert np.allclose(r.q, spline(r.s), atol=1e-13)


def test_between_grid_points_the_limits_are_exceeded_by_second_order_only():
    """Fine re-sampling of the constant-s_ddot motion inside every interval: the excess over the limits is at most
    3e-5 of a limit at grid 1000 and shrinks 16-fold for 4 times the grid (O(delta^2), interpolation scheme)."""
    arm, s, Q, lim = setup(4)
    spline = CubicSpline(s, Q)
    excess = []
    for grid in (250, 1000):
        r = nrplanar.time_optimal(arm, s, Q, grid=grid, **lim)
        x, worst = r.sd ** 2, 0.0
        for f in np.linspace(0.05, 0.95, 10):
            si = r.s[:-1] + f * np.diff(r.s)
            worst = max(worst, ratios(arm, spline, lim, si, x[:-1] + 2 * r.sdd[:-1] * (si - r.s[:-1]), r.sdd[:-1]).max())
        excess.append(worst - 1)
    assert excess[1] < 3e-5
    assert excess[1] < excess[0] / 10


def test_every_slower_uniform_scaling_is_feasible():
    arm, s, Q, lim = setup(5, seed=3)
    r = nrplanar.time_optimal(arm, s, Q, grid=400, **lim)
    spline = CubicSpline(s, Q)
    for lam in (0.999, 0.8, 0.3):  # s_dot -> lam s_dot: tau -> g + lam^2 (tau - g), |g| within the limits
        scaled = type("Scaled", (), dict(s=r.s, sd=lam * r.sd, sdd=lam ** 2 * r.sdd))
        assert stage_ratio(arm, spline, lim, scaled).max() <= 1 + 1e-10
        T = np.sum(2 * np.diff(r.s) / (scaled.sd[:-1] + scaled.sd[1:]))
        assert T == pytest.approx(r.duration / lam, rel=1e-12)


def test_sampled_trajectory_and_time():
    arm, s, Q, lim = setup(3, seed=4)
    r = nrplanar.time_optimal(arm, s, Q, grid=300, **lim)
    assert r.t[0] == 0 and r.t[-1] == r.duration
    dt = np.diff(r.t)
    assert np.allclose(np.diff(r.s), r.sd[:-1] * dt + 0.5 * r.sdd[:-1] * dt ** 2, atol=1e-14)  # constant s_ddot
    assert np.allclose(r.qd, CubicSpline(s, Q)(r.s, 1) * r.sd[:, None], atol=1e-12)
    assert np.all(r.mvc >= r.controllable[:, 1] - 1e-12) and np.all(r.controllable[:, 1] >= r.sd - 1e-12)
    assert r.friction_iterations == 0


def test_infeasible_requests_name_where_they_fail():
    arm = nrplanar.Model([1.0], [0.5], [2.0], [0.1])  # one link, |g| = 9.81 cos q N m
    swing = dict(s=[0.0, 1.0], Q=[[-np.pi / 2], [np.pi / 2]])
    with pytest.raises(nrplanar.InfeasiblePathError) as e:
        nrplanar.time_optimal(arm, swing["s"], swing["Q"], qdd_max=[1.0], tau_max=[8.0], grid=100,
                              discretization="collocation")
    assert e.value.field == "tau_max" and e.value.index == 0
    assert e.value.s == pytest.approx(0.65) and e.value.grid_index == 65
    assert "joint 0 cannot hold the arm against gravity" in str(e.value) and "s = 0.65 (grid index 65 of 100)" in str(e.value)
    assert isinstance(e.value, nrplanar.ParameterError) and isinstance(e.value, ValueError)
    with pytest.raises(nrplanar.InfeasiblePathError, match=r"cannot end with s_dot = 0: joint 0 cannot hold"):
        nrplanar.time_optimal(arm, [0.0, 1.0], [[-np.pi / 2], [0.0]], tau_max=[9.0], grid=50)
    with pytest.raises(ValueError, match=r"tau_max\[0\]: must be > 0, got -1"):
        nrplanar.time_optimal(arm, [0.0, 1.0], [[0.0], [1.0]], tau_max=[-1.0])
    with pytest.raises(ValueError, match=r"Q: expected shape \(2, 1\), got \(2, 2\)"):
        nrplanar.time_optimal(arm, [0.0, 1.0], [[0.0, 1.0], [1.0, 2.0]], tau_max=[10.0])
    with pytest.raises(ValueError, match=r"s\[1\]: must be > s\[0\]"):
        nrplanar.time_optimal(arm, [0.0, 0.0], [[0.0], [1.0]], tau_max=[10.0])
    with pytest.raises(ValueError, match="give at least one of qd_max, qdd_max, tau_max"):
        nrplanar.time_optimal(arm, [0.0, 1.0], [[0.0], [1.0]])
    with pytest.raises(ValueError, match="discretization: got 'x'"):
        nrplanar.time_optimal(arm, [0.0, 1.0], [[0.0], [1.0]], tau_max=[10.0], discretization="x")


def test_redundancy_aware_path_is_faster_and_traces_the_tip_path():
    arm = nrplanar.example_arm("path4r")
    points = np.array([[1.2, 0.2], [1.0, 0.8], [0.4, 1.1], [-0.1, 0.8], [0.2, 0.4], [0.7, 0.5]])
    lim = dict(tau_max=[60.0, 35.0, 15.0, 5.0], qd_max=[3.0] * 4)
    r = nrplanar.time_optimal_redundant(arm, points, [0.9, -0.7, -0.6, -0.5], grid=300, iterations=3, **lim)
    assert r.duration < r.duration_min_norm and r.saving > 0
    assert r.tip_error < 1e-9
    s = np.linspace(r.path.knots[0], r.path.knots[-1], 3001)  # independently: the tip of both joint paths
    tip = CubicSpline(np.r_[0, np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))], points, bc_type="natural")
    for path in (r.path, r.path_min_norm):
        x = nrplanar.kinematics(arm, path(s), np.zeros((len(s), 4)))[0]
        assert np.abs(x - tip(s)).max() < 1e-9
    again = nrplanar.time_optimal(arm, r.path.knots, r.path(r.path.knots), grid=300, **lim)
    assert again.duration == pytest.approx(r.duration, rel=1e-12)
