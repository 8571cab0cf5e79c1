"""The typed stubs (``taskspace/_native.pyi``) and the extension agree: every class, function
and method the stubs declare exists, and every public one the extension has is declared."""
import ast
import os

import taskspace
from taskspace import _native


def declared():
    path = os.path.join(os.path.dirname(taskspace.__file__), "_native.pyi")
    tree = ast.parse(open(path).read())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            out[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        elif isinstance(node, ast.FunctionDef):
            out[node.name] = None
    return out


def test_stubs_match_the_extension():
    stubs = declared()
    for name, methods in stubs.items():
        obj = getattr(_native, name)
        for m in methods or ():
            assert m == "__init__" or hasattr(obj, m), f"{name}.{m}"
    for name in dir(_native):
        obj = getattr(_native, name)
        if name.startswith("_") or not callable(obj) or name in ("LoadError", "ConfigError"):
            continue
        assert name in stubs, f"{name} missing from the stubs"
        if isinstance(obj, type):
            public = {m for m in dir(obj) if not m.startswith("_")}
            assert public <= stubs[name], f"{name}: {public - stubs[name]} missing"
