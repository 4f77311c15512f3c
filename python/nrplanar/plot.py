"""Drawings of planar arms with matplotlib (imported on first use, so nrplanar itself needs only numpy).

>>> import nrplanar, nrplanar.plot
>>> ax = nrplanar.plot.arm(nrplanar.Model.uniform(3), [0.3, 0.2, -0.4])
"""

from __future__ import annotations

import numpy as np

from ._nrplanar import joint_positions


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    ax.set_aspect("equal", adjustable="datalim")
    return ax


def arm(model, q, ax=None, *, color="C0", alpha=1.0, linewidth=3.0, joints=True, base=True, label=None):
    """Draw the arm at joint angles q [rad] (shape (n,)): links, joints, tip and base, in metres.

    Returns the matplotlib Axes (a new figure's when ax is None).
    """
    ax = _axes(ax)
    P = joint_positions(model, np.asarray(q, dtype=float))
    ax.plot(P[0], P[1], "-", color=color, alpha=alpha, linewidth=linewidth, solid_capstyle="round", label=label)
    if joints:
        ax.plot(P[0, :-1], P[1, :-1], "o", color="white", markeredgecolor=color, alpha=alpha,
                markersize=1.6 * linewidth, zorder=3)
        ax.plot(P[0, -1], P[1, -1], "o", color=color, alpha=alpha, markersize=1.4 * linewidth, zorder=3)
    if base:
        reach = float(np.sum(model.L))
        ax.plot([0.0], [0.0], marker=(3, 0, 0), color="0.3", markersize=12, zorder=2)
        ax.plot([-0.06 * reach, 0.06 * reach], [-0.025 * reach] * 2, color="0.3", linewidth=2)
    return ax


def snapshots(model, Q, ax=None, *, count=8, color="C0", path=True, path_color="C3"):
    """Draw `count` evenly spaced configurations of a motion Q (shape (k, n)), fading from light to full,
    and the tip path through all k samples. Returns the Axes."""
    ax = _axes(ax)
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    picks = np.unique(np.linspace(0, len(Q) - 1, min(count, len(Q))).round().astype(int))
    for j, i in enumerate(picks):
        arm(model, Q[i], ax, color=color, alpha=0.25 + 0.75 * (j + 1) / len(picks), linewidth=2.0, base=(j == 0))
    if path:
        tips = joint_positions(model, Q)[:, :, -1]
        ax.plot(tips[:, 0], tips[:, 1], "-", color=path_color, linewidth=1.2, label="tip path")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    return ax
