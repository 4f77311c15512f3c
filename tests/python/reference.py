"""Independent numpy routes for the Python tests: the arm written out link by link."""
import numpy as np


def angles(q):
    return np.cumsum(q)


def joints(L, q):
    """Base, joints 2..n and tip as a (2, n+1) array: cumulative sums of the link vectors."""
    phi = angles(q)
    steps = np.vstack([L * np.cos(phi), L * np.sin(phi)])
    return np.hstack([np.zeros((2, 1)), np.cumsum(steps, axis=1)])


def kinetic_energy(p, q, qd):
    """Sum over links of 1/2 m |v_c|^2 + 1/2 I phidot^2, plus the tip load; velocities by hand."""
    phi, phid = angles(q), angles(qd)
    n = len(q)
    T = 0.0
    for i in range(n):
        lengths = np.append(p["L"][:i], p["Lc"][i])
        v = (phid[: i + 1] * lengths) @ np.column_stack([-np.sin(phi[: i + 1]), np.cos(phi[: i + 1])])
        T += 0.5 * p["m"][i] * v @ v + 0.5 * p["I"][i] * phid[i] ** 2
    vt = (phid * p["L"]) @ np.column_stack([-np.sin(phi), np.cos(phi)])
    return T + 0.5 * p["m_load"] * vt @ vt


def potential_energy(p, q):
    phi = angles(q)
    P = joints(p["L"], q)
    y_com = P[1, :-1] + p["Lc"] * np.sin(phi)
    return p["g0"] * (p["m"] @ y_com + p["m_load"] * P[1, -1])


def inertia_by_polarisation(p, q):
    n = len(q)
    E = np.eye(n)
    T = [kinetic_energy(p, q, E[i]) for i in range(n)]
    return np.array([[2 * T[i] if i == j else kinetic_energy(p, q, E[i] + E[j]) - T[i] - T[j]
                      for j in range(n)] for i in range(n)])


def gradient(f, x, step=1e-6):
    return np.array([(f(x + step * e) - f(x - step * e)) / (2 * step) for e in np.eye(len(x))])
