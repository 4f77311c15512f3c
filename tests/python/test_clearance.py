"""clearance(model, q, obstacles, link_radius): against a reference written here from the definitions (the signed
distance of the origin to the Minkowski difference, as a convex hull; circles by the perpendicular foot), on random
arms, shapes and configurations (hypothesis, derandomised); the gradient against central differences of that
reference; batches; bad input."""
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import nrplanar
from nrplanar import _nrplanar

clearance = getattr(nrplanar, "clearance", None) or _nrplanar.clearance


def cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def point_segment(x, a, b):
    d, w = b - a, x - a
    along = w @ d
    if along <= 0:
        return math.hypot(*w)
    if along >= d @ d:
        return math.hypot(*(x - b))
    return abs(cross(d, w)) / math.hypot(*d)


def hull(points):
    """Convex hull, counter-clockwise (monotone chain)."""
    pts = sorted(map(tuple, points))
    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(np.subtract(lower[-1], lower[-2]), np.subtract(p, lower[-2])) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(np.subtract(upper[-1], upper[-2]), np.subtract(p, upper[-2])) <= 0:
            upper.pop()
        upper.append(p)
    return [np.array(p) for p in lower[:-1] + upper[:-1]]


def signed_distance(p0, p1, obstacle):
    """Signed distance between the segment [p0, p1] and an obstacle dict, by definition."""
    if obstacle["kind"] == "circle":
        return point_segment(np.array(obstacle["center"]), p0, p1) - obstacle["radius"]
    corners = [obstacle["a"], obstacle["b"]] if obstacle["kind"] == "segment" else obstacle["vertices"]
    h = hull([np.array(o) - p for o in corners for p in (p0, p1)])
    origin = np.zeros(2)
    d = min(point_segment(origin, h[i], h[(i + 1) % len(h)]) for i in range(len(h)))
    inside = len(h) >= 3 and all(cross(h[(i + 1) % len(h)] - h[i], origin - h[i]) > 0 for i in range(len(h)))
    return -d if inside else d


def reference(L, q, obstacles, r):
    phi = np.cumsum(q)
    P = np.vstack([np.zeros(2), np.cumsum(np.column_stack([L * np.cos(phi), L * np.sin(phi)]), axis=0)])
    return min(signed_distance(P[k], P[k + 1], o) for k in range(len(L)) for o in obstacles) - r


coordinate = st.floats(-2.0, 2.0, allow_nan=False)
point = st.tuples(coordinate, coordinate).map(list)


@st.composite
def obstacle(draw):
    kind = draw(st.sampled_from(["circle", "segment", "polygon"]))
    c = np.array(draw(point))
    if kind == "circle":
        return {"kind": "circle", "center": list(c), "radius": draw(st.floats(0.05, 1.0))}
    if kind == "segment":
        angle, length = draw(st.floats(0, 2 * math.pi)), draw(st.floats(0.1, 2.0))
        return {"kind": "segment", "a": list(c), "b": list(c + length * np.array([math.cos(angle), math.sin(angle)]))}
    m = draw(st.integers(3, 7))
    start, size = draw(st.floats(0, 2 * math.pi)), draw(st.floats(0.1, 1.0))
    angles = start + 2 * math.pi * (np.arange(m) + np.array(draw(st.lists(st.floats(0.0, 0.6), min_size=m, max_size=m)))) / m
    corners = c + size * np.column_stack([np.cos(angles), 0.6 * np.sin(angles)])
    return {"kind": "polygon", "vertices": (corners if draw(st.booleans()) else corners[::-1]).tolist()}


@st.composite
def scenes(draw):
    n = draw(st.integers(1, 5))
    L = np.array(draw(st.lists(st.floats(0.2, 1.0), min_size=n, max_size=n)))
    q = np.array(draw(st.lists(st.floats(-math.pi, math.pi), min_size=n, max_size=n)))
    return L, q, draw(st.lists(obstacle(), min_size=1, max_size=4)), draw(st.sampled_from([0.0, 0.05]))


def arm(L):
    return nrplanar.Model(L, L / 2, np.ones_like(L), np.ones_like(L) / 12)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(scenes())
def test_distance_is_the_reference_minimum(scene):
    L, q, obstacles, r = scene
    d, grad = clearance(arm(L), q, obstacles, link_radius=r)
    assert abs(d - reference(L, q, obstacles, r)) <= 1e-12
    assert grad.shape == (len(L),)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(scenes())
def test_gradient_is_the_derivative_of_the_reference(scene):
    L, q, obstacles, r = scene
    d, grad = clearance(arm(L), q, obstacles, link_radius=r)
    h = 1e-6
    for i in range(len(L)):
        e = h * np.eye(len(L))[i]
        up, down = reference(L, q + e, obstacles, r), reference(L, q - e, obstacles, r)
        assume(abs((up - d) - (d - down)) < 1e-9)  # not at a kink (a tie between pairs, contact of a centre)
        assert abs((up - down) / (2 * h) - grad[i]) <= 1e-6 * (1 + abs(grad[i]))


def test_batch_equals_single_calls():
    rng = np.random.default_rng(3)
    L = np.array([0.5, 0.4, 0.6, 0.3])
    obstacles = [{"kind": "circle", "center": [0.6, 0.4], "radius": 0.2},
                 {"kind": "segment", "a": [-1.0, 0.5], "b": [0.2, 1.4]},
                 {"kind": "polygon", "vertices": [[0.8, -0.6], [1.3, -0.4], [1.0, 0.0]]}]
    Q = rng.uniform(-3, 3, (50, 4))
    d, grad = clearance(arm(L), Q, obstacles, link_radius=0.02)
    assert d.shape == (50,) and grad.shape == (50, 4)
    for k in range(50):
        dk, gk = clearance(arm(L), Q[k], obstacles, link_radius=0.02)
        assert d[k] == dk and np.array_equal(grad[k], gk)


def test_no_obstacles_is_infinitely_far():
    d, grad = clearance(arm(np.ones(3)), np.zeros(3), [])
    assert d == math.inf and not grad.any()


@pytest.mark.parametrize("obstacles, error, message", [
    ([{"kind": "circle", "center": [0, 0], "radius": -1}], ValueError, r"obstacles\[0\] \(circle\): radius: must be > 0, got -1"),
    ([{"kind": "circle", "center": [0, math.nan], "radius": 1}], ValueError, r"obstacles\[0\] \(circle\): center\[1\]: must be finite"),
    ([{"kind": "circle", "radius": 1}], ValueError, r"obstacles\[0\] \(circle\): center: needed"),
    ([{"kind": "circle", "centre": [0, 0], "radius": 1}], ValueError, r"unknown key 'centre'; allowed: kind, center, radius"),
    ([{"kind": "circle", "center": [0, 0, 1], "radius": 1}], ValueError, r"obstacles\[0\] \(circle\): center: expected 2 numbers \(x, y\), got shape \(3,\)"),
    ([{"kind": "circle", "center": [0, 0], "radius": "big"}], TypeError, r"obstacles\[0\] \(circle\): radius: expected a real number, got str"),
    ([{"kind": "segment", "a": [1, 2], "b": [1, 2]}], ValueError, r"obstacles\[0\] \(segment\): b: must differ from a"),
    ([{"kind": "polygon", "vertices": [[0, 0], [1, 0], [0.2, 0.2], [0, 1]]}], ValueError,
     r"obstacles\[0\] \(polygon\): vertices\[2\]: the polygon is not convex at \(0.2, 0.2\)"),
    ([{"kind": "polygon", "vertices": [[0, 0], [1, 0], [1, 1], [1, 0]]}], ValueError, r"vertices\[3\]: repeats vertex 1"),
    ([{"kind": "circle", "center": [0, 0], "radius": 1}, {"kind": "blob"}], ValueError, r"obstacles\[1\]: unknown kind 'blob'"),
    ([{"center": [0, 0]}], ValueError, r"obstacles\[0\]: needs a 'kind'"),
    ([(0, 0, 1)], TypeError, r"obstacles\[0\]: expected a dict"),
])
def test_bad_obstacles_name_the_obstacle_and_the_field(obstacles, error, message):
    with pytest.raises(error, match=message):
        clearance(arm(np.ones(2)), np.zeros(2), obstacles)


def test_bad_arguments():
    obstacles = [{"kind": "circle", "center": [0, 1], "radius": 0.2}]
    with pytest.raises(ValueError, match=r"link_radius: must be >= 0"):
        clearance(arm(np.ones(2)), np.zeros(2), obstacles, link_radius=-0.1)
    with pytest.raises(ValueError, match=r"q\[1\] must be finite"):
        clearance(arm(np.ones(2)), np.array([0.0, math.nan]), obstacles)
    with pytest.raises(ValueError, match=r"q: expected shape \(2,\)"):
        clearance(arm(np.ones(2)), np.zeros(3), obstacles)
