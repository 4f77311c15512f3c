"""The catalog is the one declaration of every kind: each entry builds from Python keywords and from a run file to
the same simulation, and the stub, the run-file schema, the window and the README all carry every field with the
same default."""
import ast
import inspect
import pathlib
import pickle
import re

import numpy as np
import pytest

import nrplanar
from nrplanar import build, catalog, kinds, runfile, schema, study
from nrplanar.gui.form import Form

ROOT = pathlib.Path(__file__).resolve().parents[2]
STUB = pathlib.Path(kinds.__file__).with_suffix(".pyi")
ARM = {"n": 4, "length": 0.5}
Q0 = [0.9, -0.6, -0.5, -0.4]
KINDS = [e for e in catalog.ENTRIES if e.group in ("controller", "task", "criterion")]


def tip():
    arm = nrplanar.Model.uniform(**ARM)
    return nrplanar.kinmodel(arm, Q0, np.zeros(4))[0]


def required(e: catalog.Entry) -> dict:
    """Values for a kind's required fields (the only parameters the table cannot supply): near the tip of the arm
    at Q0, so that every task is reachable. A new kind with a required field fails here until it gets one."""
    x = tip()
    samples = {
        ("controller", "q_ref"): [q + 0.1 for q in Q0],
        ("task", "x"): (x + [0.05, 0.0]).tolist(),
        ("task", "x0"): x.tolist(),
        ("task", "x1"): (x + [-0.1, 0.05]).tolist(),
        ("task", "center"): (x - [0.1, 0.0]).tolist(),
        ("task", "radius"): 0.1,
        ("task", "points"): [x.tolist(), (x + [-0.05, 0.05]).tolist(), (x + [-0.1, 0.0]).tolist()],
        ("criterion", "q_min"): [q - 2.0 for q in Q0],
        ("criterion", "q_max"): [q + 2.0 for q in Q0],
        ("solver", "t_end"): 1.0,
    }
    out = {}
    for f in e.fields:
        if f.required:
            assert (e.group, f.name) in samples, f"{e.title}.{f.name} is required: give the test a sample value"
            out[f.name] = samples[(e.group, f.name)]
    return out


def setups():
    """(id, controller (kind, params), task (kind, params) or None) covering every kind of the catalog."""
    line = ("line", required(catalog.entry("task", "line")))
    out = []
    for e in catalog.entries("controller"):
        out.append((f"controller:{e.name}", (e.name, required(e)), line if e.follows_task else None))
    for e in catalog.entries("task"):
        out.append((f"task:{e.name}", ("pseudoinverse", {"null_damping": 1.0}), (e.name, required(e))))
    for e in catalog.entries("criterion"):
        spec = {"kind": e.name, **required(e)}
        gain = -0.1 if e.name in ("condition_number", "joint_limit_distance") else 0.1
        out.append((f"criterion:{e.name}", ("pseudoinverse", {"criterion": spec, "criterion_gain": gain}), line))
    return out


@pytest.mark.parametrize("name, controller, task", setups(), ids=[s[0] for s in setups()])
def test_python_keywords_and_a_run_file_give_the_same_run(name, controller, task):
    ckind, cparams = controller
    kinematic = catalog.entry("controller", ckind).kinematic
    sections = {"arm": ARM, "controller": {"kind": ckind, **cparams}, "initial": {"q": Q0},
                "solver": {"t_end": 0.2, "dt": 0.02}}
    if task is not None:
        sections["task"] = {"kind": task[0], **task[1]}
    text = runfile.dumps(sections)
    from_file = study.simulate_run(runfile.loads(text, f"{name}.toml"))

    arm = nrplanar.Model.uniform(**ARM)
    make = getattr(nrplanar, catalog.entry("controller", ckind).title)
    params = dict(cparams)
    if isinstance(params.get("criterion"), dict):
        spec = dict(params["criterion"])
        params["criterion"] = getattr(nrplanar, catalog.entry("criterion", spec.pop("kind")).title)(arm, **spec)
    the_task = None if task is None else getattr(nrplanar, catalog.entry("task", task[0]).title)(**task[1])
    by_hand = nrplanar.simulate(arm, make(arm, **params), the_task, 0.2, Q0, None if kinematic else np.zeros(4),
                                dt=0.02)
    assert len(by_hand.t) == 11 and by_hand.stats["steps"] > 0
    for key in ("t", "q", "qd", "qdd", "tau", "x", "x_ref", "error"):
        np.testing.assert_array_equal(getattr(from_file, key), getattr(by_hand, key), err_msg=key)
    assert from_file.meta["controller"] == by_hand.meta["controller"]


@pytest.mark.parametrize("e", KINDS, ids=[e.title for e in KINDS])
def test_the_factory_has_the_tables_keywords_and_defaults(e):
    sig = inspect.signature(getattr(nrplanar, e.title))
    names = [p for p in sig.parameters if p != "model"]
    assert names == [f.name for f in e.fields]
    for f in e.fields:
        p = sig.parameters[f.name]
        assert (p.default is inspect.Parameter.empty) == f.required
        if not f.required:
            assert p.default == f.default
    assert all(f.name in getattr(nrplanar, e.title).__doc__ for f in e.fields)


def test_the_stub_is_generated_from_the_tables_and_lists_every_kind():
    assert STUB.read_text() == catalog.stub(), "regenerate it: nrplanar catalog --stub > python/nrplanar/kinds.pyi"
    tree = ast.parse(STUB.read_text())
    stubbed = {node.name: node for node in tree.body if isinstance(node, ast.FunctionDef)}
    for e in KINDS:
        args = stubbed[e.title].args
        names = [a.arg for a in args.args + args.kwonlyargs if a.arg != "model"]
        assert names == [f.name for f in e.fields]


@pytest.mark.parametrize("e", KINDS, ids=[e.title for e in KINDS])
def test_every_field_is_a_run_file_key_and_a_window_field_with_the_same_default(e):
    form = Form()
    section = {"kind": e.name, **required(e)}
    if e.group == "criterion":
        sections = {"arm": ARM, "controller": {"kind": "pseudoinverse", "criterion": section},
                    "task": {"kind": "point", "x": [1.0, 1.0]}}
    elif e.group == "task":
        sections = {"arm": ARM, "task": section}
    else:
        sections = {"arm": ARM, "controller": section, "task": {"kind": "point", "x": [1.0, 1.0]}}
    run = schema.check_run(sections)
    checked = {"task": run.task, "controller": run.controller}.get(e.group) or run.controller["criterion"]
    for f in e.fields:
        if e.group == "criterion":
            field_id = f"controller.pseudoinverse.criterion.{f.name}"
        elif f.type == "criterion":
            field_id = f"{e.group}.{e.name}.criterion.kind"
        else:
            field_id = f"{e.group}.{e.name}.{f.name}"
        assert field_id in form.values or f.type == "points", f"the window has no field {field_id}"
        if f.from_world:  # left out of the checked run: the run's [[obstacle]] tables when it is built
            assert f.name not in checked, f"{e.title}.{f.name}: the run's obstacles are not its default"
        elif not f.required:
            assert checked[f.name] == f.default, f"{e.title}.{f.name}: the run file's default differs"
            if f.type not in ("criterion", "points"):
                text = form.values[field_id]
                assert (text == "") == (f.default in (None, [])), field_id
                if text:
                    from nrplanar.gui.form import parse_value

                    assert parse_value(f, text) == f.default, f"{field_id}: the window's default differs"


def test_solver_options_are_one_table_for_keywords_run_files_and_the_window():
    e = catalog.entry("solver", "solver")
    options = nrplanar.SolverOptions(t_end=1.0)
    form = Form()
    run = schema.check_run({"arm": ARM, "controller": {"kind": "pd_gravity", "q_ref": Q0}})
    for f in e.fields:
        assert hasattr(options, f.name) and f"solver.{f.name}" in form.values
        if not f.required:
            assert getattr(options, f.name) == f.default == run.solver[f.name]
    with pytest.raises(TypeError, match="unexpected keyword argument 'rtl'"):
        nrplanar.SolverOptions(t_end=1.0, rtl=1e-3)


def test_the_readme_table_is_the_catalogs():
    text = (ROOT / "README.md").read_text()
    m = re.search(r"<!-- catalog -->\n(.*?)<!-- /catalog -->", text, re.S)
    assert m, "the README has no catalog table between <!-- catalog --> markers"
    assert m.group(1) == catalog.markdown(), "regenerate it: nrplanar catalog --markdown"


def test_the_command_line_offers_the_embedded_runs():
    from nrplanar import cli

    with pytest.raises(SystemExit):
        cli.main(["run", "--example", "nonesuch"])
    assert runfile.examples() == ["line5r", "obstacles7r", "path4r", "wipe4r"]


PICKLED = [e for e in catalog.ENTRIES if e.group in ("controller", "task", "criterion", "obstacle", "solver",
                                                      "limits", "contact")]


SHAPES = {"circle": {"center": [0.3, 0.2], "radius": 0.1}, "segment": {"a": [0, 1], "b": [1, 1]},
          "polygon": {"vertices": [[0, 1], [1, 1], [0.5, 2]]}}


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
@pytest.mark.parametrize("e", PICKLED, ids=[f"{e.group}:{e.name}" for e in PICKLED])
def test_every_kind_pickles_at_every_protocol_to_the_same_parameters(e, protocol):
    params = SHAPES[e.name] if e.group == "obstacle" else required(e)
    obj = catalog.build(e.group, e.name, nrplanar.Model.uniform(**ARM), params)
    back = pickle.loads(pickle.dumps(obj, protocol=protocol))
    assert type(back) is type(obj) and repr(back) == repr(obj)


def test_a_bare_new_makes_no_model():
    with pytest.raises(TypeError, match="__new__ alone"):
        nrplanar.Model.__new__(nrplanar.Model)
    arm = nrplanar.Model.uniform(3, friction=0.2)
    for p in range(pickle.HIGHEST_PROTOCOL + 1):
        back = pickle.loads(pickle.dumps(arm, protocol=p))
        np.testing.assert_array_equal(back.B, arm.B)
