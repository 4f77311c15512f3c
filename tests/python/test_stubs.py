"""The shipped type stubs describe the compiled module: every public name is in them, with its arguments."""
import ast
import inspect
import pathlib

import nrplanar
from nrplanar import _nrplanar

STUB = pathlib.Path(nrplanar.__file__).with_name("_nrplanar.pyi")


def test_stub_and_marker_ship_with_the_package():
    assert STUB.exists() and STUB.with_name("py.typed").exists()


def test_every_public_name_is_in_the_stub_with_its_argument_names():
    tree = ast.parse(STUB.read_text())
    stubbed = {node.name: node for node in tree.body if isinstance(node, (ast.FunctionDef, ast.ClassDef))}
    exceptions = [n for n in dir(_nrplanar) if isinstance(getattr(_nrplanar, n), type)
                  and issubclass(getattr(_nrplanar, n), BaseException)]
    assert {"ParameterError", "SimulationError", "CollisionError"} <= set(exceptions)  # made at import: no stub
    for name in (n for n in dir(_nrplanar) if not n.startswith("_") and n not in exceptions):
        assert name in stubbed, f"{name} is missing from {STUB.name}; regenerate it with make stubs"
        obj = getattr(_nrplanar, name)
        node = stubbed[name]
        if inspect.isbuiltin(obj) and isinstance(node, ast.FunctionDef):
            doc_signature = obj.__doc__.splitlines()[0]
            for arg in node.args.args:
                assert arg.arg in doc_signature, f"{name}: argument {arg.arg} not in {doc_signature}"


def test_the_classes_of_the_catalog_have_its_typed_keywords_in_the_stub():
    from nrplanar import catalog

    tree = ast.parse(STUB.read_text())
    classes = {node.name: node for node in tree.body if isinstance(node, ast.ClassDef)}
    methods = {(c, f.name): f for c, node in classes.items() for f in node.body if isinstance(f, ast.FunctionDef)}
    for (cls, method), e in {("Model", "__init__"): catalog.entry("arm", "links"),
                             ("Model", "uniform"): catalog.entry("arm", "uniform"),
                             ("SolverOptions", "__init__"): catalog.entry("solver", "solver")}.items():
        args = methods[(cls, method)].args
        assert [a.arg for a in args.args + args.kwonlyargs if a.arg != "self"] == [f.name for f in e.fields]
