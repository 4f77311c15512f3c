"""Batches of states: (k, n) arguments give the same values as k single calls."""
import numpy as np
import pytest

import nrplanar
from conftest import random_model_args


@pytest.mark.parametrize("n, k", [(1, 3), (4, 7), (9, 2)])
def test_batch_equals_single_calls(n, k, rng):
    arm = nrplanar.Model(**random_model_args(n, rng))
    Q, Qd = rng.uniform(-3, 3, (k, n)), rng.uniform(-3, 3, (k, n))
    batched = nrplanar.dynmodel(arm, Q, Qd)
    kin = nrplanar.kinmodel(arm, Q, Qd)
    P = nrplanar.joint_positions(arm, Q)
    assert [a.shape for a in batched] == [(k, 2), (k, 2, n), (k, 2, n), (k, n, n), (k, n), (k, n)]
    for i in range(k):
        for a, b in zip(batched, nrplanar.dynmodel(arm, Q[i], Qd[i])):
            np.testing.assert_array_equal(a[i], b)
        for a, b in zip(kin, nrplanar.kinmodel(arm, Q[i], Qd[i])):
            np.testing.assert_array_equal(a[i], b)
        np.testing.assert_array_equal(P[i], nrplanar.joint_positions(arm, Q[i]))


def test_one_dimensional_arguments_apply_to_every_row(rng):
    arm = nrplanar.Model.uniform(3)
    Q, qd = rng.uniform(-1, 1, (5, 3)), rng.uniform(-1, 1, 3)
    x, J, Jd = nrplanar.kinmodel(arm, Q, qd)
    np.testing.assert_array_equal(Jd[3], nrplanar.kinmodel(arm, Q[3], qd)[2])


def test_joint_positions_of_a_stretched_arm():
    arm = nrplanar.Model.uniform(3, length=0.5)
    np.testing.assert_allclose(nrplanar.joint_positions(arm, np.zeros(3)), [[0, 0.5, 1.0, 1.5], [0, 0, 0, 0]])
    np.testing.assert_allclose(nrplanar.joint_positions(arm, [np.pi / 2, 0, 0]), [[0, 0, 0, 0], [0, 0.5, 1, 1.5]],
                               atol=1e-15)


@pytest.mark.parametrize("Q, Qd, word", [
    (np.zeros((4, 3)), np.zeros((5, 3)), "qd: expected 4 rows"), (np.zeros((4, 2)), np.zeros(3), r"q: expected shape"),
    (np.zeros((2, 2, 3)), np.zeros(3), "q: expected shape"),
])
def test_batch_shape_errors(Q, Qd, word):
    with pytest.raises(ValueError, match=word):
        nrplanar.dynmodel(nrplanar.Model.uniform(3), Q, Qd)


def test_batch_nan_names_row_and_column():
    Q = np.zeros((4, 3))
    Q[2, 1] = np.inf
    with pytest.raises(ValueError, match=r"q\[2, 1\] must be finite"):
        nrplanar.kinmodel(nrplanar.Model.uniform(3), Q, np.zeros(3))
