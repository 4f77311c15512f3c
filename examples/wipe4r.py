"""Wiping a wall (issue 13): a 4-R arm presses its tool ball on a vertical wall with 10 N and wipes a 0.4 m stroke
up and back, under hybrid position/force control (the force loop closed on the measured contact force, the spare
joints damped in the null space), through the compliant contact: Hunt-Crossley normal force, bristle friction
with mu = 0.3 that sticks at the stroke's ends and slides between.

Writes <out>/wipe4r.png (the arm and the wall; the normal force against the set force; the friction force against
+-mu F_n, sliding shaded) and prints the force error while sliding, the energy balance of the contact and the cost
of contact against the same stroke in free space. Headless (matplotlib's Agg backend).

    python examples/wipe4r.py [--out out] [--force 10] [--stroke 0.4]
"""
import argparse
import os
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import nrplanar as nr

X_WALL = 0.7  # the wall's line x = X_WALL [m]; its normal (-1, 0) points towards the arm


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="out", help="output folder for the PNG (default: out)")
    ap.add_argument("--force", type=float, default=10.0, help="normal force to wipe with [N]")
    ap.add_argument("--stroke", type=float, default=0.4, help="length of the stroke along the wall [m]")
    ap.add_argument("--friction", type=float, default=0.3, help="Coulomb friction coefficient mu")
    args = ap.parse_args(argv)

    model = nr.Model.uniform(4, length=0.3, mass=1.0, friction=0.1)
    contact = nr.Contact(stiffness=1e4, damping=1e5, friction=args.friction, radius=0.01)
    wall = {"kind": "segment", "a": [X_WALL, -1.0], "b": [X_WALL, 1.0]}
    centre_x = X_WALL - contact.radius  # where the ball's centre runs while it touches
    y0 = -args.stroke / 2
    # the tip 1 mm off the wall at the stroke's start: Newton steps from a bent posture
    q0 = np.array([-0.9, 1.0, 0.8, 0.6])
    for _ in range(50):
        x, J, _ = nr.kinmodel(model, q0, np.zeros(4))
        q0 = q0 + np.linalg.pinv(J) @ (np.array([centre_x - 0.001, y0]) - x)
    t_up, t_down, T = 1.0, 4.0, 2.5  # up from t_up, down from t_down, each stroke T long
    up = nr.LineTask([centre_x, y0], [centre_x, y0 + args.stroke], T, t_up)
    down = nr.LineTask([centre_x, y0 + args.stroke], [centre_x, y0], T, t_down)
    t_end = t_down + T + 1.0

    def task(t):
        return up(t) if t < t_down else down(t)

    hybrid = nr.HybridForceControl(model, normal=[-1, 0], force=args.force, force_gain=1.0, Kp=100, Kv=20,
                                   null_damping=10)
    solver = dict(method="bdf", rtol=1e-9, atol=1e-11, dt=0.005, max_steps=1000000)
    wall_time = time.perf_counter()
    r = nr.simulate(model, hybrid, task, t_end, q0, obstacles=[wall], contact=contact, **solver)
    wall_time = time.perf_counter() - wall_time
    # the same stroke in free space, without the contact: the cost of contact
    osc = nr.OperationalSpaceControl(model, Kp=100, Kv=20, null_damping=10)
    free_time = time.perf_counter()
    free = nr.simulate(model, osc, task, t_end, q0, **solver)
    free_time = time.perf_counter() - free_time

    Fn, Ft = -r.contact_force[:, 0], r.contact_force[:, 1]
    slip = r.contact_state[:, 0] == 2
    moving = ((r.t > t_up + 0.2 * T) & (r.t < t_up + 0.8 * T)) | ((r.t > t_down + 0.2 * T) & (r.t < t_down + 0.8 * T))
    force_error = np.max(np.abs(Fn[moving] - args.force)) / args.force
    W_n, W_t, E_d, V = r.contact_energy[-1]
    passivity = abs(W_n + W_t + V - r.contact_energy[0, 3] + E_d)

    fig, ax = plt.subplots(1, 3, figsize=(15, 4.6), gridspec_kw={"width_ratios": [1, 1.4, 1.4]})
    joints = nr.joint_positions(model, r.q[:: max(1, len(r.t) // 12)])
    for P in joints:
        ax[0].plot(P[0], P[1], "-o", color="0.55", lw=1, ms=2.5)
    ax[0].plot(r.x[:, 0], r.x[:, 1], color="C0", lw=1.5, label="tip ball centre")
    ax[0].axvline(X_WALL, color="k", lw=3, label="wall")
    ax[0].set_aspect("equal")
    ax[0].set_title("4-R arm wiping the wall")
    ax[0].set_xlabel("x [m]")
    ax[0].set_ylabel("y [m]")
    ax[0].legend(loc="lower left", fontsize=8)
    for a in ax[1:]:
        a.fill_between(r.t, 0, 1, where=slip, transform=a.get_xaxis_transform(), color="C1", alpha=0.12,
                       label="sliding")
        a.set_xlabel("t [s]")
    ax[1].plot(r.t, Fn, color="C0", label="normal force $F_n$")
    ax[1].axhline(args.force, color="k", ls="--", lw=1, label=f"set force {args.force:g} N")
    ax[1].set_ylabel("[N]")
    ax[1].set_title(f"Normal force (error while sliding {100 * force_error:.2f} %)")
    ax[1].legend(loc="lower right", fontsize=8)
    ax[2].plot(r.t, Ft, color="C2", label="friction force $F_t$ (along +y)")
    ax[2].plot(r.t, args.friction * Fn, color="k", ls=":", lw=1, label=r"$\pm\mu F_n$")
    ax[2].plot(r.t, -args.friction * Fn, color="k", ls=":", lw=1)
    ax[2].set_ylabel("[N]")
    ax[2].set_title(f"Sliding friction (work {W_t:.3f} J)")
    ax[2].legend(loc="lower right", fontsize=8)
    fig.suptitle(f"Wiping a wall at {args.force:g} N along {args.stroke:g} m: hybrid position/force control "
                 f"with compliant contact (mu = {args.friction:g})")
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    png = os.path.join(args.out, "wipe4r.png")
    fig.savefig(png, dpi=100)
    plt.close(fig)

    print(f"wipe4r: normal force within {100 * force_error:.3f} % of {args.force:g} N while sliding; tangential path "
          f"error <= {np.max(np.abs(r.error[r.t > t_up, 1])):.2e} m; {int(np.sum(slip))} of {len(r.t)} samples slide")
    print(f"wipe4r: contact work normal {W_n:.4f} J, friction {W_t:.4f} J, dissipated {E_d:.4f} J, stored {V:.2e} J; "
          f"passivity residual {passivity:.1e} J")
    print(f"wipe4r: {r.stats['steps']} steps, {r.stats['rhs_evals']} rhs, {wall_time * 1e3:.0f} ms with contact; "
          f"{free.stats['steps']} steps, {free.stats['rhs_evals']} rhs, {free_time * 1e3:.0f} ms in free space "
          f"(x{wall_time / free_time:.1f} wall time)")
    print(f"wrote {png}")
    return r


if __name__ == "__main__":
    main()
