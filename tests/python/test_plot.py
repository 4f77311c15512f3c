"""nrplanar.plot draws the arm where the kinematics put it."""
import matplotlib

matplotlib.use("Agg")
import numpy as np

import nrplanar
import nrplanar.plot


def test_arm_links_pass_through_the_joints():
    arm = nrplanar.Model.uniform(3, length=0.5)
    q = [np.pi / 2, -np.pi / 2, 0.0]
    ax = nrplanar.plot.arm(arm, q)
    links = ax.lines[0]
    np.testing.assert_allclose(links.get_xdata(), [0, 0, 0.5, 1.0], atol=1e-15)
    np.testing.assert_allclose(links.get_ydata(), [0, 0.5, 0.5, 0.5], atol=1e-15)


def test_snapshots_draw_the_tip_path():
    arm = nrplanar.Model.uniform(2)
    Q = np.linspace([0.0, 0.0], [1.0, 0.5], 25)
    ax = nrplanar.plot.snapshots(arm, Q, count=5)
    path = [line for line in ax.lines if line.get_label() == "tip path"][0]
    tips = nrplanar.kinmodel(arm, Q, np.zeros(2))[0]
    np.testing.assert_allclose(path.get_xydata(), tips, atol=1e-15)
