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


# the world of a run: limits, obstacles, contact ------------------------------------------------------------------
def _circle(ax, table, style):
    from matplotlib.patches import Circle

    return ax.add_patch(Circle(table["center"], table["radius"], **style))


def _segment(ax, table, style):
    (line,) = ax.plot(*np.transpose([table["a"], table["b"]]), "-", color=style["edgecolor"], linewidth=4,
                      solid_capstyle="butt", zorder=style["zorder"])
    return line


def _polygon(ax, table, style):
    from matplotlib.patches import Polygon

    P = np.asarray(table["vertices"], dtype=float)
    if P.ndim != 2 or P.shape[1] != 2 or len(P) < 3:
        raise ValueError(f"vertices: expected three or more points (x, y), got shape {P.shape}")
    return ax.add_patch(Polygon(P, **style))


# How each obstacle kind of the catalog is drawn from its table (test_plot_world checks that every kind has one).
OBSTACLE_DRAWINGS = {"circle": _circle, "segment": _segment, "polygon": _polygon}


def obstacle(table: dict, ax=None, **style):
    """Draw one obstacle given as a table ({"kind": "circle", "center": ..., "radius": ...}, or an obstacle's
    ``{"kind": o.kind, **o.params}``) in metres; `style` goes to the patch (facecolor, ...). Returns the artist."""
    ax = _axes(ax)
    style = {"facecolor": "#c9b8a8", "edgecolor": "#804040", "linewidth": 1.5, "alpha": 0.8, "zorder": 1, **style}
    return OBSTACLE_DRAWINGS[table["kind"]](ax, table, style)


def obstacles(tables, ax=None, **style):
    """Draw the obstacles of a run (Result.meta["obstacles"], a Run's obstacle tables); returns the Axes."""
    ax = _axes(ax)
    for table in tables or ():
        obstacle(table, ax, **style)
    return ax


def _over_time(ax, ylabel):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    ax.grid(True, color="0.9")
    return ax


def _limit(result, key):
    """A per-joint limit of the run's Limits (result.meta["limits"]), as an array, or None."""
    value = (result.meta.get("limits") or {}).get(key)
    return None if value is None else np.asarray(value, dtype=float)


def joint_limits(result, ax=None):
    """q(t) [rad] of every joint with its stops q_min, q_max (dashed, in the joint's colour) when the run had them.
    Returns the Axes."""
    ax = _over_time(ax, "q [rad]")
    lines = ax.plot(result.t, result.q, linewidth=1)
    for key in ("q_min", "q_max"):
        if (bound := _limit(result, key)) is not None:
            for line, b in zip(lines, bound):
                ax.axhline(b, color=line.get_color(), linestyle="--", linewidth=0.8)
    return ax


def saturation(result, ax=None):
    """Torque saturation: the commanded tau (dotted) and the applied tau (solid) [N m] of every joint, with the
    limits +-tau_max (dashed) when the run had them; a run without limits shows its tau alone. Returns the Axes."""
    ax = _over_time(ax, "tau [N m]")
    applied = result.tau if result.tau_applied is None else result.tau_applied
    lines = ax.plot(result.t, applied, linewidth=1.2)
    if result.tau_applied is not None:
        for line, tau in zip(lines, result.tau.T):
            ax.plot(result.t, tau, ":", color=line.get_color(), linewidth=1)
    if (tau_max := _limit(result, "tau_max")) is not None:
        for line, b in zip(lines, tau_max):
            for sign in (-1.0, 1.0):
                ax.axhline(sign * b, color=line.get_color(), linestyle="--", linewidth=0.8)
    ax.set_title("applied (solid), commanded (dotted), limits (dashed)", fontsize="small")
    return ax


def clearance(result, ax=None, *, activation: float | None = None):
    """The smallest link-obstacle distance over time [m] (Result.clearance), the zero line (a collision) and,
    if given, the `activation` distance of an avoidance scheme; the minimum is marked. Returns the Axes."""
    if result.clearance is None:
        raise ValueError("the run has no clearance: simulate it with obstacles")
    ax = _over_time(ax, "clearance [m]")
    ax.plot(result.t, result.clearance, color="C0", linewidth=1.2, label="clearance")
    k = int(np.argmin(result.clearance))
    ax.plot(result.t[k], result.clearance[k], "v", color="C3", label=f"min {result.clearance[k]:.4g} m")
    ax.axhline(0.0, color="k", linewidth=0.8)
    if activation is not None:
        ax.axhline(activation, color="0.5", linestyle=":", linewidth=0.8, label="activation")
    ax.legend(fontsize="x-small")
    return ax


def contact_components(result):
    """The normal and friction force of every contact pair, (F_n, F_t), each of shape (T, P) [N] (NaN while apart).

    The environment's force on pair i is F = F_n n - f t (include/nrplanar/world/contact.hpp) with n the unit normal
    from the contact point p towards the element's centre c, t = e_z x n; c is the tip for the tip ball (element
    0 without ``links``) and otherwise the point of link k's centre line nearest to p (pair i = element *
    obstacles + obstacle). Returned: F_n = F . n and F_t = F . t (the friction along t)."""
    if result.contact_point is None:
        raise ValueError("the run has no contact: simulate it with contact=nrplanar.Contact(...)")
    T, P2 = result.contact_point.shape
    pairs = P2 // 2
    obstacles = max(len(result.meta.get("obstacles") or ()), 1)
    links = bool((result.meta.get("contact") or {}).get("links", False))
    p = result.contact_point.reshape(T, pairs, 2)
    F = result.contact_pair_force.reshape(T, pairs, 2)
    c = np.empty_like(p)
    joints = joint_positions(result.model(), result.q) if links else None  # (T, 2, n + 1)
    for i in range(pairs):
        element = i // obstacles
        if not links:
            c[:, i] = result.x
            continue
        a, b = joints[:, :, element], joints[:, :, element + 1]
        s = np.clip(np.einsum("ij,ij->i", p[:, i] - a, b - a) / np.einsum("ij,ij->i", b - a, b - a), 0.0, 1.0)
        c[:, i] = a + s[:, None] * (b - a)
    n = c - p
    n /= np.linalg.norm(n, axis=2, keepdims=True)
    t = np.stack([-n[..., 1], n[..., 0]], axis=2)
    return np.einsum("tpk,tpk->tp", F, n), np.einsum("tpk,tpk->tp", F, t)


def contact_forces(result, ax=None):
    """The contact's normal force F_n and friction force F_t over time [N], summed over the pairs in contact, with
    +-mu F_n (dotted: the friction cone), the force sensor's reading |F_m| where the run has one, and the samples
    where a pair slips shaded. Returns the Axes."""
    ax = _over_time(ax, "contact force [N]")
    Fn, Ft = (np.nansum(v, axis=1) for v in contact_components(result))
    ax.plot(result.t, Fn, color="C0", linewidth=1.2, label="normal $F_n$")
    ax.plot(result.t, Ft, color="C2", linewidth=1.2, label="friction $F_t$")
    mu = (result.meta.get("contact") or {}).get("friction")
    if mu is not None:
        ax.plot(result.t, mu * Fn, ":", color="k", linewidth=0.8, label=r"$\pm\mu F_n$")
        ax.plot(result.t, -mu * Fn, ":", color="k", linewidth=0.8)
    if result.meta.get("force_sensor") and result.measured_force is not None:  # what the controller read
        ax.plot(result.t, np.linalg.norm(result.measured_force, axis=1), color="0.5", linewidth=0.7,
                label="sensor $|F_m|$")
    slip = (result.contact_state == 2).any(axis=1)
    if slip.any():
        ax.fill_between(result.t, 0, 1, where=slip, transform=ax.get_xaxis_transform(), color="C1", alpha=0.12,
                        label="sliding")
    ax.legend(fontsize="x-small")
    return ax
