"""The package's surface: everything public has a docstring, and the type
stubs (flightlin/_flightlin.pyi) name exactly what the compiled module has."""

from __future__ import annotations

import ast
import inspect
from pathlib import Path

import flightlin
import flightlin._flightlin as native

STUB = Path(flightlin.__file__).with_name("_flightlin.pyi")


def public_members(cls):
    return {k for k in vars(cls) if not k.startswith("_")}


def stub_tree():
    tree = ast.parse(STUB.read_text())
    classes = {}
    functions = set()
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            classes[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        elif isinstance(node, ast.FunctionDef):
            functions.add(node.name)
    return classes, functions


def test_everything_public_has_a_docstring():
    assert flightlin.__doc__ and native.__doc__
    for name in flightlin.__all__:
        obj = getattr(flightlin, name)
        if name == "__version__":
            continue
        assert inspect.getdoc(obj), name
        if isinstance(obj, type) and obj.__module__ == "flightlin":
            for k in public_members(obj):
                assert inspect.getdoc(getattr(obj, k)), f"{name}.{k}"


def test_the_stubs_match_the_module():
    classes, functions = stub_tree()
    runtime_classes = {n for n in native.__all__ if isinstance(getattr(native, n), type)}
    runtime_functions = {n for n in native.__all__ if callable(getattr(native, n)) and n not in runtime_classes}
    assert set(classes) == runtime_classes
    assert functions == runtime_functions
    for node in ast.parse(STUB.read_text()).body:
        if isinstance(node, ast.FunctionDef):
            params = [a.arg for a in node.args.posonlyargs + node.args.args + node.args.kwonlyargs]
            assert params == list(inspect.signature(getattr(native, node.name)).parameters), node.name
    for name in runtime_classes:
        assert classes[name] == public_members(getattr(native, name)), name
        # the stubs' signatures are the module's
        for m in classes[name]:
            member = getattr(getattr(native, name), m)
            if callable(member):
                stub_fn = next(
                    n for n in ast.parse(STUB.read_text()).body if isinstance(n, ast.ClassDef) and n.name == name
                )
                fn = next(f for f in stub_fn.body if isinstance(f, ast.FunctionDef) and f.name == m)
                params = [a.arg for a in fn.args.posonlyargs + fn.args.args + fn.args.kwonlyargs]
                assert params == list(inspect.signature(member).parameters), f"{name}.{m}"


def test_all_is_complete():
    public = {n for n in dir(flightlin) if not n.startswith("_") and n not in ("annotations", "Any", "Mapping")}
    assert public - {"to_pandas"} <= set(flightlin.__all__)
    assert all(hasattr(flightlin, n) for n in flightlin.__all__)
    assert "symbolic" not in flightlin.__all__  # not until the symbolic issue lands
