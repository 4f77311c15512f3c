"""Excitation trajectories for identification: a finite Fourier series per joint (Swevers, Ganseman, Tukel,
De Schutter and Van Brussel, "Optimal robot excitation and identification", IEEE T-RA 13(5), 1997), with the
coefficients chosen by :func:`excitation_trajectory` to minimise the condition number of the stacked base regressor
within joint, velocity and acceleration limits.

The series is periodic, so a run over whole periods averages the measurement noise, and q, qd, qdd are exact
(no numerical differentiation); the limits are linear in the coefficients, so they enter the optimisation as linear
constraints. scipy is needed only by :func:`excitation_trajectory`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from . import _nrplanar


@dataclasses.dataclass(frozen=True)
class FourierTrajectory:
    """q_i(t) = q0_i + sum_l a_il/(l wf) sin(l wf t) - b_il/(l wf) cos(l wf t), l = 1..H, wf = 2 pi / period
    (Swevers et al. 1997, eq. 13), so qd_i = sum_l a_il cos(l wf t) + b_il sin(l wf t).

    a, b   (n, H) velocity amplitudes [rad/s]
    q0     (n,) offsets [rad]
    period base period [s]
    condition  the condition number the coefficients were optimised for (NaN when not optimised)
    """

    a: np.ndarray
    b: np.ndarray
    q0: np.ndarray
    period: float
    condition: float = float("nan")

    @property
    def n(self) -> int:
        return self.a.shape[0]

    @property
    def harmonics(self) -> int:
        return self.a.shape[1]

    def _basis(self, t):
        wf = 2 * np.pi / self.period
        lw = wf * np.arange(1, self.harmonics + 1)
        arg = np.multiply.outer(np.asarray(t, dtype=float), lw)
        return np.sin(arg), np.cos(arg), lw

    def __call__(self, t):
        """(q, qd, qdd) at time(s) t [s]: each (n,) for a number, (k, n) for an array (k,) [rad, rad/s, rad/s^2]."""
        s, c, lw = self._basis(t)
        q = self.q0 + (s / lw) @ self.a.T - (c / lw) @ self.b.T
        qd = c @ self.a.T + s @ self.b.T
        qdd = (-s * lw) @ self.a.T + (c * lw) @ self.b.T
        return q, qd, qdd

    def sample(self, samples: int, periods: int = 1):
        """(t, q, qd, qdd) at `samples` equally spaced times per period over whole periods (the end excluded)."""
        t = np.arange(samples * periods) * (self.period / samples)
        return (t, *self(t))


def _limit(value, n: int, name: str) -> np.ndarray:
    v = np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy() if np.ndim(value) == 0 else np.asarray(
        value, dtype=float)
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{name}: expected a finite number or shape ({n},), got {np.shape(value)}")
    return v


def _linear_maps(samples: int, n: int, harmonics: int, period: float):
    """Matrices Gq, Gqd, Gqdd with q(t_k) = Gq x etc. for x = [a.ravel(), b.ravel(), q0] (rows: joint-major)."""
    probe = FourierTrajectory(np.zeros((1, harmonics)), np.zeros((1, harmonics)), np.zeros(1), period)
    s, c, lw = probe._basis(np.arange(samples) * (period / samples))
    eye = np.eye(n)
    zero = np.zeros((n * samples, n))
    Gq = np.hstack([np.kron(eye, s / lw), np.kron(eye, -c / lw), np.kron(eye, np.ones((samples, 1)))])
    Gqd = np.hstack([np.kron(eye, c), np.kron(eye, s), zero])
    Gqdd = np.hstack([np.kron(eye, -s * lw), np.kron(eye, c * lw), zero])
    return Gq, Gqd, Gqdd


def _unpack(x, n: int, harmonics: int, period: float, condition=float("nan")) -> FourierTrajectory:
    k = n * harmonics
    return FourierTrajectory(x[:k].reshape(n, harmonics).copy(), x[k:2 * k].reshape(n, harmonics).copy(),
                             x[2 * k:].copy(), period, condition)


def stacked_condition(model, q, qd, qdd, *, friction=None) -> float:
    """Condition number of the stacked base regressor of samples (k, n), columns scaled to unit norm: the quantity
    :func:`nrplanar.identify` reports, and that :func:`excitation_trajectory` minimises (inf when rank deficient)."""
    W = _nrplanar.regressor(model, q, qd, qdd, friction=friction)
    W = W.reshape(-1, W.shape[-1])
    norms = np.linalg.norm(W, axis=0)
    sv = np.linalg.svd(W / np.where(norms > 0, norms, 1.0), compute_uv=False)
    return float(sv[0] / sv[-1]) if sv[-1] > 0 else float("inf")


def excitation_trajectory(model, q_min, q_max, *, qd_max=None, qdd_max=None, period: float = 10.0,
                          harmonics: int = 5, samples: int | None = None, friction=None, seed: int = 0,
                          maxiter: int = 50) -> FourierTrajectory:
    """An excitation trajectory for identifying the base parameters of `model` (Swevers et al. 1997).

    model             the arm (its lengths and g0 fix the regressor; see nrplanar.regressor)
    q_min, q_max      joint limits [rad], numbers or (n,)
    qd_max, qdd_max   optional bounds on |qd| [rad/s] and |qdd| [rad/s^2], numbers or (n,)
    period, harmonics base period [s] and number of harmonics H of the Fourier series per joint
    samples           time samples per period for the condition number and the limits (default 20 H)
    friction          the friction layout to excite, as in nrplanar.regressor
    seed, maxiter     random start and the iteration limit of scipy.optimize.minimize (SLSQP)

    Minimises log cond(W) of the stacked base regressor W at the samples over the 2nH + n coefficients, with the
    limits as linear constraints at the samples; afterwards the amplitudes are scaled down, if needed, so that the
    limits hold at every t (a bound from Bernstein's inequality, see within_limits_everywhere). Returns the
    FourierTrajectory with its .condition.
    """
    from scipy.optimize import minimize

    n = model.n
    if harmonics < 1 or period <= 0:
        raise ValueError(f"harmonics must be >= 1 and period > 0, got {harmonics} and {period}")
    lo, hi = _limit(q_min, n, "q_min"), _limit(q_max, n, "q_max")
    if np.any(hi <= lo):
        raise ValueError(f"q_max must exceed q_min for every joint, got q_min={lo}, q_max={hi}")
    bounds = [("qd_max", qd_max), ("qdd_max", qdd_max)]
    vmax = {name: None if v is None else _limit(v, n, name) for name, v in bounds}
    for name, v in vmax.items():
        if v is not None and np.any(v <= 0):
            raise ValueError(f"{name} must be > 0, got {v}")
    samples = 20 * harmonics if samples is None else int(samples)
    _nrplanar.parameter_names(model, friction=friction)  # checks the friction layout before optimising
    k = 2 * n * harmonics  # x = [amplitudes (k), q0 (n)]

    def limits(grid):
        """A, c with A x <= c: the joint, velocity and acceleration limits at `grid` samples per period."""
        Gq, Gqd, Gqdd = _linear_maps(grid, n, harmonics, period)
        rows = [(Gq, np.repeat(lo, grid), np.repeat(hi, grid))]
        rows += [(G, -np.repeat(v, grid), np.repeat(v, grid)) for G, v in ((Gqd, vmax["qd_max"]),
                                                                           (Gqdd, vmax["qdd_max"])) if v is not None]
        return (np.vstack([np.vstack([G, -G]) for G, _, _ in rows]),
                np.concatenate([np.concatenate([-low, high]) for _, low, high in rows]))

    def shrink(x, A, c, fill):
        """x with the amplitudes scaled down, q0 kept, until A x <= fill c' (c' the room left by q0 alone)."""
        dev, room = A[:, :k] @ x[:k], c - A[:, k:] @ x[k:]
        ratio = np.max(np.where(dev > 0, dev / np.maximum(fill * room, 1e-300), 0.0))
        return np.concatenate([x[:k] / ratio, x[k:]]) if ratio > 1 else x

    def within_limits_everywhere(x):
        """x with the amplitudes scaled down so that the limits hold for every t, not only at the samples: on a
        grid of M points per period a trigonometric polynomial p of degree H exceeds its sampled maximum by at most
        (pi H / M) max|p| (Bernstein's inequality |p'| <= H max|p| in the angle wf t), and max|p| is at most its
        sampled maximum / (1 - pi H / M)."""
        grid = 200 * harmonics
        kappa = (np.pi / 200) / (1 - np.pi / 200)
        tr = _unpack(x, n, harmonics, period)
        q, qd, qdd = tr(np.arange(grid) * (period / grid))
        ratio = 0.0
        for p, up, down in ((q - tr.q0, hi - tr.q0, tr.q0 - lo), (qd, vmax["qd_max"], vmax["qd_max"]),
                            (qdd, vmax["qdd_max"], vmax["qdd_max"])):
            if up is None:
                continue
            slack = kappa * np.abs(p).max(axis=0)
            ratio = max(ratio, np.max((p.max(axis=0) + slack) / np.maximum(up, 1e-300)),
                        np.max((slack - p.min(axis=0)) / np.maximum(down, 1e-300)))
        return np.concatenate([x[:k] / ratio, x[k:]]) if ratio > 1 else x

    Gq, Gqd, Gqdd = _linear_maps(samples, n, harmonics, period)

    def objective(x):
        joint_major = lambda v: v.reshape(n, samples).T
        cond = stacked_condition(model, joint_major(Gq @ x), joint_major(Gqd @ x), joint_major(Gqdd @ x),
                                 friction=friction)
        return np.log(min(cond, 1e300))

    A, c = limits(samples)
    rng = np.random.default_rng(seed)
    x0 = shrink(np.concatenate([rng.standard_normal(k), 0.5 * (lo + hi)]), A, c, 0.9)
    res = minimize(objective, x0, method="SLSQP",
                   constraints=[{"type": "ineq", "fun": lambda x: c - A @ x, "jac": lambda x: -A}],
                   options={"maxiter": maxiter, "ftol": 1e-10})
    x = res.x if np.all(A @ res.x <= c + 1e-9) and res.fun <= objective(x0) else x0
    x = within_limits_everywhere(x)
    return _unpack(x, n, harmonics, period, float(np.exp(objective(x))))
