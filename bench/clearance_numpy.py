#!/usr/bin/env python3
"""Clearance queries per second: nrplanar's C++ query (bench/clearance) beside a vectorised numpy implementation of
the same query, a 20-link arm (capsules of radius 0.05 m) against 10 obstacles of mixed shapes, side by side in one run.

The numpy route below is written from the definitions of world/clearance.hpp (signed distance: separating axes, then
the nearest vertex-edge pair; gradient (p - p_j) x n), vectorised over configurations x links x obstacles. Before
anything is timed it is checked against the C++ results on 256 configurations that the C++ bench dumps (distance,
pair and gradient); the run stops if they differ by more than 1e-12.

    python bench/clearance_numpy.py [--bench build/dev/bench/clearance] [--repeat 5]

If the nrplanar module is importable (PYTHONPATH=build/dev/python) and has clearance(), its per-call time from Python
is measured too, after the same check.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class NumpyWorld:
    """The obstacles as arrays: circles (centres, radii), and convex shapes grouped by vertex count, each with its
    vertices counter-clockwise, outward unit edge normals, support values and edge lengths (a wall is a 2-gon whose
    two edges are the wall both ways, one of them distinct)."""

    def __init__(self, obstacles):
        self.count = len(obstacles)
        circles = [(k, o) for k, o in enumerate(obstacles) if o["kind"] == "circle"]
        self.circle_ids = np.array([k for k, _ in circles], dtype=int)
        self.C = np.array([o["center"] for _, o in circles], dtype=float).reshape(-1, 2)
        self.R = np.array([o["radius"] for _, o in circles], dtype=float)
        groups = {}
        for k, o in enumerate(obstacles):
            if o["kind"] == "circle":
                continue
            V = np.array([o["a"], o["b"]] if o["kind"] == "segment" else o["vertices"], dtype=float)
            if o["kind"] == "polygon":
                x, y = V[:, 0], V[:, 1]
                if np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) < 0:
                    V = V[::-1]
            groups.setdefault((len(V), o["kind"] == "segment"), []).append((k, V))
        self.groups = []
        for (m, wall), members in sorted(groups.items()):
            V = np.array([v for _, v in members])  # (G, m, 2)
            e = np.roll(V, -1, axis=1) - V
            length = np.linalg.norm(e, axis=-1)
            U = np.stack([e[..., 1], -e[..., 0]], axis=-1) / length[..., None]
            H = np.sum(U * V, axis=-1)
            self.groups.append(dict(ids=np.array([k for k, _ in members]), V=V, U=U, H=H, len=length,
                                    edges=1 if wall else m))


def joints(L, Q):
    """Base, joints and tip (K, n+1, 2) of the configurations Q (K, n)."""
    phi = np.cumsum(Q, axis=1)
    P = np.zeros((Q.shape[0], Q.shape[1] + 1, 2))
    P[:, 1:, 0] = np.cumsum(L * np.cos(phi), axis=1)
    P[:, 1:, 1] = np.cumsum(L * np.sin(phi), axis=1)
    return P


def dot(a, b):
    return np.sum(a * b, axis=-1)


def circles(P0, D, DD, w, r):
    """Distance, link point and normal (K, n, c[, 2]) of every link against every circle."""
    t = np.clip(dot(w.C - P0[:, :, None], D[:, :, None]) / DD[..., None], 0.0, 1.0)
    lp = P0[:, :, None] + t[..., None] * D[:, :, None]
    v = lp - w.C
    s = np.linalg.norm(v, axis=-1)
    left = np.stack([-D[..., 1], D[..., 0]], axis=-1) / np.sqrt(DD)[..., None]
    with np.errstate(invalid="ignore", divide="ignore"):
        normal = np.where(s[..., None] > 0, v / s[..., None], left[:, :, None])
    return s - w.R - r, lp, normal


def nearest_vertex_edge(Q0, D, DD, g):
    """The nearest pair between the segments Q0 + t D (K, n, G, 2) and the group's shapes: squared distance, link
    point, obstacle point. Candidates in the C++ order: for each edge its distance to the first end, to the second,
    then every vertex to the link (the first minimum wins)."""
    E = g["edges"]
    A, U, length = g["V"][:, :E], g["U"][:, :E], g["len"][:, :E]
    T = np.stack([-U[..., 1], U[..., 0]], axis=-1)  # edge tangents (G, E, 2)
    ends = np.stack([Q0, Q0 + D[:, :, None]], axis=-2)  # (K, n, G, 2 ends, 2)
    rel = ends[:, :, :, None] - A[:, :, None]  # (K, n, G, E, 2 ends, 2)
    s = np.clip(dot(rel, T[:, :, None]), 0.0, length[:, :, None])
    o_end = A[:, :, None] + s[..., None] * T[:, :, None]  # (K, n, G, E, 2 ends, 2)
    d_end = dot(ends[:, :, :, None] - o_end, ends[:, :, :, None] - o_end)
    V = g["V"]
    tv = np.clip(dot(V - Q0[:, :, :, None], D[:, :, None, None]) / DD[:, :, None, None], 0.0, 1.0)
    lp_v = Q0[:, :, :, None] + tv[..., None] * D[:, :, None, None]  # (K, n, G, m, 2)
    d_v = dot(lp_v - V, lp_v - V)
    K, n, G = Q0.shape[:3]
    d2 = np.concatenate([d_end.reshape(K, n, G, -1), d_v], axis=-1)
    lp = np.concatenate([np.broadcast_to(ends[:, :, :, None], o_end.shape).reshape(K, n, G, -1, 2), lp_v], axis=-2)
    op = np.concatenate([o_end.reshape(K, n, G, -1, 2), np.broadcast_to(V, lp_v.shape)], axis=-2)
    i = np.argmin(d2, axis=-1)[..., None]
    pick = lambda a: np.take_along_axis(a, i[..., None], axis=-2)[..., 0, :]  # noqa: E731
    return np.take_along_axis(d2, i, axis=-1)[..., 0], pick(lp), pick(op)


def convex(P0, D, DD, g, r):
    """Distance, link point and normal (K, n, G[, 2]) of every link against every shape of one group."""
    U, V, H = g["U"], g["V"], g["H"]
    m = V.shape[1]
    a0, a1 = dot(P0[:, :, None, None], U), dot((P0 + D)[:, :, None, None], U)
    nl = np.stack([-D[..., 1], D[..., 0]], axis=-1) / np.sqrt(DD)[..., None]
    s = dot(V, nl[:, :, None, None])  # (K, n, G, m)
    base = dot(P0, nl)[..., None]
    gaps = np.concatenate([np.minimum(a0, a1) - H, (base - s.max(-1))[..., None], (s.min(-1) - base)[..., None]], -1)
    k = np.argmax(gaps, axis=-1)  # the first maximum: edges, then +n_l, then -n_l, as in C++
    sep = np.take_along_axis(gaps, k[..., None], axis=-1)[..., 0]
    K, n, G = sep.shape
    axes = np.concatenate([np.broadcast_to(U, (K, n, G, m, 2)), np.broadcast_to(nl[:, :, None, None], (K, n, G, 1, 2)),
                           -np.broadcast_to(nl[:, :, None, None], (K, n, G, 1, 2))], axis=-2)
    axis = np.take_along_axis(axes, k[..., None, None], axis=-2)[..., 0, :]
    apart = sep > 0
    shift = np.where(apart, 0.0, -sep)[..., None] * axis
    d2, lp, op = nearest_vertex_edge(P0[:, :, None] + shift, D, DD, g)
    lp = lp - shift
    dist = np.sqrt(d2)
    with np.errstate(invalid="ignore", divide="ignore"):
        normal = np.where((apart & (dist > 0))[..., None], (lp - op) / dist[..., None], axis)
    return np.where(apart, dist, sep) - r, lp, normal


def clearance(L, Q, world, r=0.0):
    """Smallest signed distance over links and obstacles, its link and obstacle, and its gradient, for each row of Q
    (K, n): d (K,), link (K,), obstacle (K,), grad (K, n)."""
    P = joints(L, Q)
    P0, D = P[:, :-1], P[:, 1:] - P[:, :-1]
    DD = dot(D, D)
    K, n = Q.shape
    dist = np.empty((K, n, world.count))
    lp = np.empty((K, n, world.count, 2))
    normal = np.empty((K, n, world.count, 2))
    if len(world.R):
        dist[:, :, world.circle_ids], lp[:, :, world.circle_ids], normal[:, :, world.circle_ids] = circles(P0, D, DD, world, r)
    for g in world.groups:
        dist[:, :, g["ids"]], lp[:, :, g["ids"]], normal[:, :, g["ids"]] = convex(P0, D, DD, g, r)
    j = np.argmin(dist.reshape(K, -1), axis=1)  # the first minimum: lowest link, then lowest obstacle, as in C++
    link, obstacle = j // world.count, j % world.count
    rows = np.arange(K)
    p, nv = lp[rows, link, obstacle], normal[rows, link, obstacle]
    rel = p[:, None] - P[:, :n]
    grad = np.where(np.arange(n)[None] <= link[:, None], rel[..., 0] * nv[:, None, 1] - rel[..., 1] * nv[:, None, 0], 0.0)
    return dist[rows, link, obstacle], link, obstacle, grad


def best_time(f, repeat, number):
    """Least time per call over `repeat` rounds of `number` calls [s]."""
    best = np.inf
    for _ in range(repeat):
        t0 = time.process_time()
        for _ in range(number):
            f()
        best = min(best, (time.process_time() - t0) / number)
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bench", default=os.path.join(ROOT, "build", "dev", "bench", "clearance"),
                    help="the C++ bench binary (target clearance, -DNRPLANAR_BUILD_BENCH=ON)")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "scene.json")
        subprocess.run([args.bench, "--dump=" + path], check=True)
        with open(path) as f:
            scene = json.load(f)
        out = subprocess.run([args.bench, "--benchmark_filter=^clearance/", "--benchmark_format=json",
                              "--benchmark_repetitions=%d" % args.repeat, "--benchmark_min_time=0.2"],
                             check=True, capture_output=True, text=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    cpp = {}
    for b in runs:
        ns = b["cpu_time"] * {"ns": 1, "us": 1e3, "ms": 1e6}[b["time_unit"]]
        cpp[b["run_name"]] = min(cpp.get(b["run_name"], np.inf), ns * 1e-9)

    L, r = np.array(scene["L"]), scene["link_radius"]
    Q = np.array([x["q"] for x in scene["queries"]])
    world = NumpyWorld(scene["obstacles"])
    d, link, obstacle, grad = clearance(L, Q, world, r)
    ref_d = np.array([x["distance"] for x in scene["queries"]])
    ref_g = np.array([x["gradient"] for x in scene["queries"]])
    err_d, err_g = np.max(np.abs(d - ref_d)), np.max(np.abs(grad - ref_g))
    same_pair = np.all(link == [x["link"] for x in scene["queries"]]) and np.all(obstacle == [x["obstacle"] for x in scene["queries"]])
    print("numpy vs C++ on %d configurations (%d overlapping): max |d| error %.1e m, max gradient error %.1e m/rad, "
          "same pairs: %s" % (len(Q), int(np.sum(ref_d < 0)), err_d, err_g, same_pair))
    if not (err_d < 1e-12 and err_g < 1e-12 and same_pair):
        sys.exit("numpy and C++ disagree: nothing timed")

    rows = [("C++ clearance(), fixed N = 20", cpp["clearance/fixed/20x10"]),
            ("C++ clearance(), dynamic N", cpp["clearance/dynamic/20x10"])]
    try:
        import nrplanar as nr
        py_clearance = getattr(nr, "clearance", None) or nr._nrplanar.clearance  # before and after the export
    except (ImportError, AttributeError):
        py_clearance = None
    if py_clearance:
        model = nr.Model(L, L / 2, np.ones_like(L), np.ones_like(L) / 12)
        obstacles = scene["obstacles"]
        got = [py_clearance(model, q, obstacles, link_radius=r) for q in Q]
        err_m = max(max(abs(a - b) for a, b in zip([x[0] for x in got], ref_d)),
                    max(np.max(np.abs(np.asarray(x[1]) - g)) for x, g in zip(got, ref_g)))
        print("nrplanar.clearance from Python vs C++: max error %.1e" % err_m)
        if err_m > 1e-12:
            sys.exit("nrplanar.clearance disagrees with the C++ bench: nothing timed")
        q0 = Q[0]
        rows.append(("nrplanar.clearance from Python, one query per call (obstacles as dicts)",
                     best_time(lambda: py_clearance(model, q0, obstacles, link_radius=r), args.repeat, 2000)))
        rows.append(("nrplanar.clearance from Python, 256 queries per call",
                     best_time(lambda: py_clearance(model, Q, obstacles, link_radius=r), args.repeat, 50) / len(Q)))
    q1 = Q[:1]
    rows.append(("numpy, one query per call", best_time(lambda: clearance(L, q1, world, r), args.repeat, 200)))
    rows.append(("numpy, 256 queries per call (vectorised over configurations too)",
                 best_time(lambda: clearance(L, Q, world, r), args.repeat, 5) / len(Q)))
    base = rows[0][1]
    print("\n20-link arm, 10 obstacles (4 circles, 3 walls, 3 polygons), capsules r = %.2f m, CPU time per query\n" % r)
    print("| route | us per query | queries/s | time / C++ fixed N |")
    print("|---|---:|---:|---:|")
    for name, t in rows:
        print("| %s | %.3g | %.3g | %.3g |" % (name, t * 1e6, 1 / t, t / base))


if __name__ == "__main__":
    main()
