"""Fuzz over the public surface: every model function of the compiled module (found in its stub, so a new one is
fuzzed without an edit here) and every parameter of every kind in the catalog, given garbage in one argument,
either raises ValueError or TypeError naming that argument, or returns finite values."""
import ast
import pathlib
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import nrplanar
from nrplanar import catalog

STUB = pathlib.Path(nrplanar.__file__).with_name("_nrplanar.pyi")
STATE = ("q", "qd", "qdd", "tau")


def state_functions():
    """Each public function whose arguments are the model and state arrays (keyword-only options aside)."""
    out = []
    for node in ast.parse(STUB.read_text()).body:
        if isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
            args = node.args.args
            if (len(args) > 1 and args[0].arg == "model" and all(a.arg in STATE for a in args[1:])
                    and all("ArrayLike" in ast.unparse(a.annotation) for a in args[1:])):
                out.append((node.name, tuple(a.arg for a in args[1:])))
    return out


FUNCTIONS = state_functions()

# Not real numbers, or not the shape asked for: each must be refused, by the argument's name.
REFUSED = {
    "complex": lambda n: np.zeros(n) + 1j,
    "bool": lambda n: np.ones(n, dtype=bool),
    "datetime": lambda n: np.array(["2020-01-01"] * n, dtype="datetime64[D]"),
    "timedelta": lambda n: np.ones(n, dtype="timedelta64[s]"),
    "numeric strings": lambda n: np.array(["1.5"] * n),
    "list of strings": lambda n: ["0.5"] * n,
    "list with None": lambda n: [0.0] * (n - 1) + [None],
    "objects": lambda n: np.array([0.5] * n, dtype=object),
    "None": lambda n: None,
    "a string": lambda n: "0.5",
    "a dict": lambda n: {"q": 0.5},
    "nan": lambda n: np.r_[np.zeros(n - 1), np.nan],
    "inf": lambda n: np.r_[np.full(n - 1, 0.1), -np.inf],
    "one too long": lambda n: np.zeros(n + 1),
    "one too short": lambda n: np.zeros(n - 1),
    "empty": lambda n: np.zeros(0),
    "three axes": lambda n: np.zeros((2, 2, n)),
    "batch of the wrong width": lambda n: np.zeros((3, n + 1)),
}
# Real numbers in another form than a float64 array: each must be taken as the same numbers.
ACCEPTED = {
    "integers": lambda n: np.arange(n) % 2,
    "float32": lambda n: np.linspace(-1, 1, n, dtype=np.float32),
    "list of floats": lambda n: [0.25] * n,
    "strided view": lambda n: np.linspace(-1, 1, 2 * n)[::2],
    "big-endian": lambda n: np.linspace(-1, 1, n).astype(">f8"),
    "a batch": lambda n: np.linspace(-1, 1, 3 * n).reshape(3, n),
}


def named(message, name):
    return re.search(rf"(^|\W){re.escape(name)}(\W|$)", message) is not None


def call(function, arm, args, which, value):
    n = arm.n
    given = {a: np.full(n, 0.3) for a in args}
    given[which] = value
    return getattr(nrplanar, function)(arm, *(given[a] for a in args))


def outputs(result):
    return result if isinstance(result, tuple) else (result,)


@settings(max_examples=250, deadline=None, derandomize=True)
@given(st.sampled_from(FUNCTIONS), st.integers(1, 6), st.sampled_from(sorted(REFUSED)), st.data())
def test_garbage_in_any_state_argument_is_refused_by_name(function, n, kind, data):
    name, args = function
    which = data.draw(st.sampled_from(args))
    if n == 1 and kind in ("list with None", "one too short", "nan", "inf"):
        n = 2  # these need a second entry to differ from the plain cases
    arm = nrplanar.Model.uniform(n)
    with pytest.raises((ValueError, TypeError)) as info:
        call(name, arm, args, which, REFUSED[kind](n))
    assert named(str(info.value), which), f"{name}({which}={kind}): {info.value}"


@settings(max_examples=120, deadline=None, derandomize=True)
@given(st.sampled_from(FUNCTIONS), st.integers(1, 6), st.sampled_from(sorted(ACCEPTED)), st.data())
def test_real_numbers_in_any_form_give_the_float64_result(function, n, kind, data):
    name, args = function
    which = data.draw(st.sampled_from(args))
    arm = nrplanar.Model.uniform(n)
    value = ACCEPTED[kind](n)
    got = call(name, arm, args, which, value)
    want = call(name, arm, args, which, np.array(value, dtype=np.float64))
    for g, w in zip(outputs(got), outputs(want)):
        assert np.all(np.isfinite(g)) and np.asarray(g).dtype == np.float64
        np.testing.assert_array_equal(g, w)


def test_every_state_function_of_the_module_is_fuzzed():
    names = {f for f, _ in FUNCTIONS}
    assert {"kinmodel", "dynmodel", "rnea", "aba", "crba", "gravity", "rnea_derivatives", "aba_derivatives",
            "regressor", "energy"} <= names


# The catalog: every field of every kind ------------------------------------------------------------------------
KINDS = [e for g in ("controller", "task", "criterion", "solver", "limits") for e in catalog.entries(g)]
FIELDS = [(e, f) for e in KINDS for f in e.fields if f.type in ("number", "integer", "joints", "point")]
BAD_FIELD_VALUES = {
    "nan": float("nan"), "inf": float("inf"), "complex": 1j, "a string": "1.5", "a list of strings": ["a", "b"],
    "complex array": np.array([1j, 1j]),
}


def minimal(e, n):
    """The required fields of `e` with plain values for an n-joint arm."""
    plain = {"point": [0.5, 0.2], "points": [[0.5, 0.2], [0.6, 0.3], [0.7, 0.2]], "number": 1.0, "integer": 1,
             "joints": [0.1] * n}
    return {f.name: plain[f.type] for f in e.fields if f.required}


@pytest.mark.parametrize("kind", sorted(BAD_FIELD_VALUES))
@pytest.mark.parametrize("e,f", FIELDS, ids=[f"{e.title}.{f.name}" for e, f in FIELDS])
def test_garbage_in_any_catalog_field_is_refused_by_name(e, f, kind):
    n = 2
    params = dict(minimal(e, n), **{f.name: BAD_FIELD_VALUES[kind]})
    with pytest.raises((ValueError, TypeError)) as info:
        catalog.check(e.group, e.name, params, n)
    assert named(str(info.value), f.name), f"{e.title}.{f.name} = {kind}: {info.value}"
