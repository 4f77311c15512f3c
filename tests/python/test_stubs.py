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
    for name in (n for n in dir(_nrplanar) if not n.startswith("_") and n != "SimulationError"):
        assert name in stubbed, f"{name} is missing from {STUB.name}; regenerate it with pybind11-stubgen"
        obj = getattr(_nrplanar, name)
        node = stubbed[name]
        if inspect.isbuiltin(obj) and isinstance(node, ast.FunctionDef):
            doc_signature = obj.__doc__.splitlines()[0]
            for arg in node.args.args:
                assert arg.arg in doc_signature, f"{name}: argument {arg.arg} not in {doc_signature}"
