"""nrplanar.Circle, Segment and Polygon: the catalog's obstacle group as Python constructors (typed keywords, checks
naming the field, repr, pickling), and nrplanar.clearance taking them as it takes dicts."""
import inspect
import math
import pickle

import numpy as np
import pytest

import nrplanar
from nrplanar import catalog


def test_the_shapes_are_catalog_kinds_with_typed_keywords():
    assert catalog.names("obstacle") == ["circle", "segment", "polygon"]
    assert list(inspect.signature(nrplanar.Circle).parameters) == ["center", "radius"]
    assert list(inspect.signature(nrplanar.Segment).parameters) == ["a", "b"]
    assert list(inspect.signature(nrplanar.Polygon).parameters) == ["vertices"]
    c = nrplanar.Circle([0.5, 1.0], 0.25)
    assert isinstance(c, nrplanar.Obstacle)
    assert c.kind == "circle" and c.params == {"center": [0.5, 1.0], "radius": 0.25}
    assert repr(c) == "nrplanar.Circle(center=[0.5, 1.0], radius=0.25)"
    assert nrplanar.Circle(radius=0.25, center=np.array([0.5, 1.0])).params == c.params
    s = nrplanar.Segment(a=[0, 0], b=[1, 0])
    assert s.params == {"a": [0.0, 0.0], "b": [1.0, 0.0]}
    p = nrplanar.Polygon([[0, 0], [1, 0], [0, 1]])
    assert p.params == {"vertices": [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]}
    for o in (c, s, p):
        back = pickle.loads(pickle.dumps(o))
        assert type(back) is nrplanar.Obstacle and back.kind == o.kind and back.params == o.params
        assert repr(back) == repr(o)


@pytest.mark.parametrize("make, error, message", [
    (lambda: nrplanar.Circle([0, 0], -1), nrplanar.ParameterError, r"Circle: radius: must be > 0, got -1"),
    (lambda: nrplanar.Circle([0, math.nan], 1), nrplanar.ParameterError, r"center\[1\]: must be finite"),
    (lambda: nrplanar.Circle(radius=1), TypeError, r"missing a required argument: 'center'"),
    (lambda: nrplanar.Circle([0, 0, 1], 1), ValueError, r"center: expected 2 numbers"),
    (lambda: nrplanar.Segment([1, 2], [1, 2]), nrplanar.ParameterError, r"b: must differ from a"),
    (lambda: nrplanar.Polygon([[0, 0], [1, 0], [0.2, 0.2], [0, 1]]), nrplanar.ParameterError,
     r"vertices\[2\]: the polygon is not convex"),
    (lambda: nrplanar.Polygon([[0, 0], [1, 0]]), nrplanar.ParameterError, r"at least 3 vertices"),
])
def test_bad_shapes_name_the_field(make, error, message):
    with pytest.raises(error, match=message) as info:
        make()
    if error is nrplanar.ParameterError:
        assert info.value.kind in ("Circle", "Segment", "Polygon") and info.value.field in message


def test_clearance_takes_the_shapes_and_dicts_alike():
    arm = nrplanar.Model.uniform(4, length=0.5)
    q = np.array([0.3, -0.4, 0.8, 0.2])
    objects = [nrplanar.Circle([0.6, 0.9], 0.2), nrplanar.Segment([1.4, -1.0], [1.4, 1.0]),
               nrplanar.Polygon([[0.0, -0.6], [0.5, -0.6], [0.5, -0.3], [0.0, -0.3]])]
    dicts = [{"kind": o.kind, **o.params} for o in objects]
    d1, g1 = nrplanar.clearance(arm, q, objects, link_radius=0.01)
    d2, g2 = nrplanar.clearance(arm, q, dicts, link_radius=0.01)
    d3, g3 = nrplanar.clearance(arm, q, [objects[0], dicts[1], objects[2]], link_radius=0.01)
    assert d1 == d2 == d3 and np.array_equal(g1, g2) and np.array_equal(g1, g3)
    # each shape alone: the minimum over the shapes is the clearance of all of them
    alone = [nrplanar.clearance(arm, q, [o], link_radius=0.01)[0] for o in objects]
    assert d1 == min(alone)
    with pytest.raises(TypeError, match=r"obstacles: expected a list of obstacles"):
        nrplanar.clearance(arm, q, objects[0])
