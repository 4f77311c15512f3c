"""nrplanar.simulate(..., obstacles=[...], contact=nrplanar.Contact(...)): the contact force against the statics of
an arm at rest, the force controllers' set force, the Result's contact arrays through a file, bad parameters."""
import math

import numpy as np
import pytest

import nrplanar as nr


def arm3():
    return nr.Model.uniform(3, length=0.4, mass=1.0, friction=0.2)


Q0 = np.array([-0.6, 1.2, 0.9])  # the tip at 2/3 of the reach


def wall_beyond_tip(model, gap, radius=0.01):
    """A vertical wall `gap` beyond the tip ball at Q0 (its normal (-1, 0) points towards the arm)."""
    x, _, _ = nr.kinmodel(model, Q0, np.zeros(3))
    xw = x[0] + radius + gap
    return x, xw, {"kind": "segment", "a": [xw, -1.0], "b": [xw, 1.0]}


TIGHT = dict(method="bdf", rtol=1e-10, atol=1e-12, max_steps=1000000)


def test_an_arm_at_rest_on_a_wall_satisfies_the_statics():
    m = arm3()
    x0, xw, wall = wall_beyond_tip(m, 0.005)
    d = 0.01
    imp = nr.ImpedanceControl(m, stiffness=1000, damping=60, null_damping=5)
    r = nr.simulate(m, imp, nr.PointTask([xw - 0.01 + d, x0[1]]), 6.0, Q0, obstacles=[wall],
                    contact=nr.Contact(stiffness=1e4, damping=1e5, friction=0.0), dt=0.05, **TIGHT)
    T = len(r.t)
    assert r.contact_force.shape == (T, 2) and r.contact_point.shape == (T, 2) and r.contact_state.shape == (T, 1)
    assert r.contact_energy.shape == (T, 4)
    q, F = r.q[-1], r.contact_force[-1]
    # J^T F = g(q) - tau at rest; the contact point is on the wall, and so is where the tip ball's force acts
    _, J, _, _, _, _ = nr.kinematics(m, q, np.zeros(3))
    p = r.contact_point[-1]
    assert p[0] == pytest.approx(xw, abs=1e-12)
    tip = r.x[-1]
    # the force acts at p on the last link: J_p = J + (tip - p) correction through the last link's rotation
    Jp = J + np.outer([-(p - tip)[1], (p - tip)[0]], np.ones(3))
    np.testing.assert_allclose(Jp.T @ F, nr.gravity(m, q) - r.tau[-1], atol=1e-8 * np.linalg.norm(F))
    assert -F[0] == pytest.approx(1000 * 1e4 * d / (1000 + 1e4), rel=1e-8)
    assert [e["kind"] for e in r.events][:1] == ["contact_onset"]
    assert r.meta["contact"]["stiffness"] == 1e4
    assert r.meta["options"]["method"] == "bdf"


def test_a_contact_run_gets_bdf_unless_it_names_its_method():
    m = arm3()
    _, _, wall = wall_beyond_tip(m, 0.005)
    c = nr.PdGravityControl(m, q_ref=Q0)
    assert nr.simulate(m, c, None, 0.05, Q0, obstacles=[wall], contact=nr.Contact()).meta["options"]["method"] == "bdf"
    named = nr.simulate(m, c, None, 0.05, Q0, obstacles=[wall], contact=nr.Contact(), method="adams")
    assert named.meta["options"]["method"] == "adams"
    assert nr.simulate(m, c, None, 0.05, Q0).meta["options"]["method"] == "adams"


def test_hybrid_control_presses_with_the_set_force_while_sliding():
    m = arm3()
    x0, xw, wall = wall_beyond_tip(m, 0.005)
    line = nr.LineTask([xw - 0.01, x0[1]], [xw - 0.01, x0[1] + 0.2], 2.0, 1.5)
    hyb = nr.HybridForceControl(m, normal=[-1, 0], force=10, null_damping=10)
    r = nr.simulate(m, hyb, line, 5.0, Q0, obstacles=[wall], contact=dict(friction=0.3), dt=0.01, **TIGHT)
    sliding = (r.t > 1.9) & (r.t < 3.1)
    assert np.all(r.contact_state[sliding, 0] == 2)
    assert np.max(np.abs(-r.contact_force[sliding, 0] - 10) / 10) < 0.01
    # sliding at |F_t| = mu F_n against the motion (+y): the friction on the arm points down
    np.testing.assert_allclose(r.contact_force[sliding, 1], -0.3 * -r.contact_force[sliding, 0], rtol=1e-9)
    kinds = [e["kind"] for e in r.events]
    assert "slip" in kinds and "stick" in kinds


def test_the_contact_arrays_go_through_a_file(tmp_path):
    m = arm3()
    _, xw, wall = wall_beyond_tip(m, 0.005)
    hyb = nr.HybridForceControl(m, normal=[-1, 0], force=5)
    r = nr.simulate(m, hyb, None, 0.5, Q0, obstacles=[wall], contact=nr.Contact(), dt=0.05, **TIGHT)
    assert np.isnan(r.contact_point[0]).all()  # apart at the start
    for suffix in (".npz", ".csv"):
        back = nr.Result.load(r.save(tmp_path / ("press" + suffix)))
        for k in ("contact_force", "contact_point", "contact_pair_force", "contact_state", "contact_energy"):
            np.testing.assert_array_equal(getattr(back, k), getattr(r, k))


def test_bad_contact_parameters_are_refused_by_name():
    with pytest.raises(nr.ParameterError) as e:
        nr.Contact(stiffness=-1.0)
    assert e.value.field == "stiffness" and "-1" in str(e.value)
    with pytest.raises(nr.ParameterError) as e:
        nr.Contact(friction=math.nan)
    assert e.value.field == "friction"
    m = arm3()
    with pytest.raises(nr.ParameterError) as e:  # a point cannot press on a wall
        nr.simulate(m, nr.PdGravityControl(m, q_ref=Q0), None, 0.1, Q0,
                    obstacles=[{"kind": "segment", "a": [2, -1], "b": [2, 1]}], contact=nr.Contact(radius=0.0))
    assert e.value.field == "radius"
    with pytest.raises(TypeError, match="contact"):
        nr.simulate(m, nr.PdGravityControl(m, q_ref=Q0), None, 0.1, Q0, contact=3)


def test_admittance_control_presses_with_its_set_force_at_rest():
    m = arm3()
    x0, xw, wall = wall_beyond_tip(m, 0.005)
    # the reference where the ball touches; K = 0: at rest the environment pushes back with F_d exactly
    adm = nr.AdmittanceControl(m, mass=1.0, damping=200.0, stiffness=0.0, force=[-10.0, 0.0], Kp=400, Kv=40,
                               null_damping=5)
    r = nr.simulate(m, adm, nr.PointTask([xw - 0.01, x0[1]]), 6.0, Q0, obstacles=[wall],
                    contact=nr.Contact(friction=0.0), dt=0.05, **TIGHT)
    np.testing.assert_allclose(r.contact_force[-1], [-10.0, 0.0], atol=1e-8)
    np.testing.assert_array_equal(r.measured_force, r.contact_force)  # no sensor: the true force (tip ball only)
    # the compliant frame's offset, reported at the samples: the tip sits on it at rest
    assert set(r.signals) == {"offset_x", "offset_y"}
    np.testing.assert_allclose(r.x[-1], [xw - 0.01 + r.signals["offset_x"][-1], x0[1] + r.signals["offset_y"][-1]],
                               atol=1e-9)
    assert r.signals["offset_x"][-1] > 0  # pushed into the wall, past where the ball touches
    assert [s.name for s in nr.catalog.entry("controller", "admittance").signals] == ["offset_x", "offset_y"]


def test_admittance_has_states_that_sensitivities_do_not_differentiate():
    m = arm3()
    with pytest.raises(nr.ParameterError) as e:
        nr.simulate(m, nr.AdmittanceControl(m), nr.PointTask([0.5, 0.5]), 0.1, Q0, sensitivities=["Kp"])
    assert e.value.field == "controller" and "internal states" in str(e.value)
    with pytest.raises(nr.ParameterError) as e:
        nr.AdmittanceControl(m, mass=0.0)
    assert e.value.field == "mass"


def test_the_force_sensor_low_passes_what_the_controller_measures(tmp_path):
    m = arm3()
    x0, xw, wall = wall_beyond_tip(m, 0.005)
    hyb = nr.HybridForceControl(m, normal=[-1, 0], force=10, null_damping=10)
    sensor = nr.ForceSensor(time_constant=0.05)
    r = nr.simulate(m, hyb, nr.PointTask([xw - 0.01, x0[1]]), 4.0, Q0, obstacles=[wall],
                    contact=nr.Contact(friction=0.0), force_sensor=sensor, dt=0.01, **TIGHT)
    assert r.meta["force_sensor"] == {"time_constant": 0.05, "noise": 0.0, "seed": 0}
    # the reading lags the force while it rises, and the force loop settles on the reading, which is then the force
    rising = np.flatnonzero(np.linalg.norm(r.contact_force, axis=1) > 1.0)[0]
    assert np.linalg.norm(r.measured_force[rising]) < 0.9 * np.linalg.norm(r.contact_force[rising])
    np.testing.assert_allclose(-r.contact_force[-1, 0], 10.0, rtol=1e-6)
    np.testing.assert_allclose(r.measured_force[-1], r.contact_force[-1], atol=1e-6)
    for suffix in (".npz", ".csv"):
        back = nr.Result.load(r.save(tmp_path / ("sensed" + suffix)))
        np.testing.assert_array_equal(back.measured_force, r.measured_force)
        assert back.meta["force_sensor"] == r.meta["force_sensor"]


def test_sensor_noise_needs_a_sampled_controller_and_repeats_with_its_seed():
    m = arm3()
    x0, xw, wall = wall_beyond_tip(m, 0.005)
    imp = nr.ImpedanceControl(m, null_damping=5)  # it does not read the force: the motion stays the same
    run = dict(obstacles=[wall], contact=nr.Contact(), dt=0.01, **TIGHT)
    target = nr.PointTask([xw, x0[1]])
    with pytest.raises(nr.ParameterError) as e:
        nr.simulate(m, imp, target, 0.2, Q0, force_sensor=dict(noise=0.5), **run)
    assert e.value.field == "noise" and "control_period" in str(e.value)
    with pytest.raises(nr.ParameterError) as e:
        nr.simulate(m, imp, target, 0.2, Q0, force_sensor=nr.ForceSensor(), obstacles=[wall])
    assert e.value.field == "force_sensor"
    with pytest.raises(TypeError, match="force_sensor"):
        nr.simulate(m, imp, target, 0.2, Q0, force_sensor=3, **run)
    clean, a, b, other = (nr.simulate(m, imp, target, 1.0, Q0, control_period=0.01, force_sensor=s, **run)
                          for s in (None, dict(noise=0.5, seed=3), dict(noise=0.5, seed=3), dict(noise=0.5, seed=4)))
    np.testing.assert_array_equal(a.measured_force, b.measured_force)
    np.testing.assert_array_equal(a.q, clean.q)
    noise = a.measured_force - clean.measured_force
    assert 0.3 < np.std(noise) < 0.7
    assert not np.array_equal(other.measured_force, a.measured_force)


def test_an_observer_with_a_fifth_parameter_sees_the_contact_live():
    m = arm3()
    x0, xw, wall = wall_beyond_tip(m, 0.005)
    seen = []

    def observer(t, q, x, steps, contact):
        seen.append(contact)
        return True

    hyb = nr.HybridForceControl(m, normal=[-1, 0], force=5)
    r = nr.simulate(m, hyb, None, 0.5, Q0, obstacles=[wall], contact=nr.Contact(), dt=0.05, observer=observer, **TIGHT)
    assert len(seen) == len(r.t)
    for k, (points, forces) in enumerate(seen):
        assert points.shape == forces.shape == (1, 2)
        np.testing.assert_array_equal(points[0], r.contact_point[k])
        np.testing.assert_array_equal(forces[0], r.contact_pair_force[k])
    plain = []
    nr.simulate(m, hyb, None, 0.2, Q0, dt=0.05, observer=lambda t, q, x, steps, contact: plain.append(contact))
    assert plain == [None] * 5


def test_joint_torques_of_a_tip_force_balance_the_statics_at_rest():
    m = arm3()
    x0, xw, wall = wall_beyond_tip(m, 0.005)
    imp = nr.ImpedanceControl(m, stiffness=1000, damping=60, null_damping=5)
    r = nr.simulate(m, imp, nr.PointTask([xw, x0[1]]), 6.0, Q0, obstacles=[wall],
                    contact=nr.Contact(friction=0.0), dt=0.05, **TIGHT)
    q, F = r.q[-1], r.contact_force[-1]
    # without friction the wall's force on the tip ball points through its centre, the tip
    np.testing.assert_allclose(r.tau[-1] + nr.joint_torques(m, q, F), nr.gravity(m, q), atol=1e-8 * np.linalg.norm(F))
    np.testing.assert_array_equal(nr.joint_torques(m, q, F), nr.joint_torques(m, q, F, link=-1, along=0.4))

    def point(qq):  # 0.1 m along link 2 (index 1), by the joint positions
        P = nr.joint_positions(m, qq)
        return P[:, 1] + 0.25 * (P[:, 2] - P[:, 1])

    h = 1e-6
    Jp = np.column_stack([(point(q + h * e) - point(q - h * e)) / (2 * h) for e in np.eye(3)])
    np.testing.assert_allclose(nr.joint_torques(m, q, F, link=1, along=0.1), Jp.T @ F, atol=1e-8)
    with pytest.raises(nr.ParameterError) as e:
        nr.joint_torques(m, q, F, link=3)
    assert e.value.field == "point"
    with pytest.raises(ValueError, match="force"):
        nr.joint_torques(m, q, [1.0, 2.0, 3.0])
