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
