# SPDX-License-Identifier: GPL-3.0-or-later
"""The hand-written type stubs (dcurves/__init__.pyi) against the module,
by introspection, both ways: every public name, every class member, every
parameter (name, kind, default) of every function and method."""

import ast
import inspect
import pathlib
import re
import types

import pytest

import dcurves

STUB = pathlib.Path(dcurves.__file__).with_name("__init__.pyi")
TREE = ast.parse(STUB.read_text())
PYBIND_CLASSES = ("Curve", "CurveList", "Document", "Renderer", "Plan", "Animation")
ERROR_CLASSES = [n for n in dcurves.__all__ if isinstance(getattr(dcurves, n), type)
                 and issubclass(getattr(dcurves, n), (Exception, Warning))]


def stub_top():
    names = {}
    for node in TREE.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            names[node.name] = node
        elif isinstance(node, ast.AnnAssign):
            names[node.target.id] = node
    return {k: v for k, v in names.items() if not k.startswith("_") or k == "__version__"}


def stub_members(cls_node):
    members = {}
    for node in cls_node.body:
        if isinstance(node, ast.FunctionDef):
            members.setdefault(node.name, node)  # a property's getter first
        elif isinstance(node, ast.AnnAssign):
            members[node.target.id] = node
        elif isinstance(node, ast.Assign):
            members[node.targets[0].id] = node
    return members


def test_public_names_both_ways():
    # Submodules (dcurves.dask once imported) have their own names.
    public = {n for n in dir(dcurves) if not n.startswith("_")
              and not isinstance(getattr(dcurves, n), types.ModuleType)} | {"__version__"}
    assert set(stub_top()) == public
    assert set(dcurves.__all__) | {"__version__"} == public


@pytest.mark.parametrize("name", PYBIND_CLASSES)
def test_class_members_both_ways(name):
    cls = getattr(dcurves, name)
    ours = stub_members(stub_top()[name])
    dunder = {"__init__", "__len__", "__getitem__", "__setitem__", "__delitem__", "__iter__"}
    runtime = {n for n in vars(cls) if not n.startswith("_")} | (dunder & set(vars(cls)))
    if not (vars(cls)["__init__"].__doc__ or "").startswith("__init__("):
        runtime.discard("__init__")  # pybind11's stand-in: no constructor
    assert set(ours) == runtime
    # Attributes: a property in the module; writable exactly when the stub
    # declares a plain attribute or a setter.
    for member, node in ours.items():
        value = vars(cls)[member]
        if isinstance(node, ast.AnnAssign):
            assert isinstance(value, property) and value.fset is not None, member
        elif any(isinstance(d, ast.Name) and d.id == "property" for d in node.decorator_list):
            setter = any(isinstance(n, ast.FunctionDef) and n.name == member and n.decorator_list
                         and isinstance(n.decorator_list[0], ast.Attribute)
                         and n.decorator_list[0].attr == "setter"
                         for n in stub_top()[name].body)
            assert isinstance(value, property) and (value.fset is not None) == setter, member
        else:
            assert callable(value) and not isinstance(value, property), member


def test_error_classes():
    for name in ERROR_CLASSES:
        cls, node = getattr(dcurves, name), stub_top()[name]
        bases = [ast.unparse(b) for b in node.bases]
        assert [b.__name__ for b in cls.__bases__] == bases, name
    assert {m.name: int(m) for m in dcurves.ErrorCode} == {
        n.targets[0].id: n.value.value for n in stub_top()["ErrorCode"].body}
    attrs = set(stub_members(stub_top()["Error"])) - {"__init__"}
    e = dcurves.ParseError("m", "f", 1, 2)
    assert all(hasattr(e, a) for a in attrs)
    assert attrs == {"code", "message", "file", "line", "column"}


def split_params(text):
    """'a: X[b, c] = 1, *, d: int = 2' -> ['a: X[b, c] = 1', '*', 'd: int = 2']."""
    out, depth, cur = [], 0, ""
    for ch in text:
        if ch in "[(":
            depth += 1
        elif ch in "])":
            depth -= 1
        if ch == "," and depth == 0:
            out.append(cur.strip())
            cur = ""
        else:
            cur += ch
    if cur.strip():
        out.append(cur.strip())
    return out


def literal(text):
    value = ast.literal_eval(text)
    return tuple(value) if isinstance(value, list) else value


def runtime_params(func):
    """(name, keyword-only, default or inspect._empty) from pybind11's signature line."""
    first = func.__doc__.splitlines()[0]
    match = re.fullmatch(r"\w+\((.*)\) -> .*", first)
    assert match, first
    params, kw_only = [], False
    for p in split_params(match.group(1)):
        if p == "*":
            kw_only = True
            continue
        name, _, rest = p.partition(":")
        default = literal(rest.split(" = ", 1)[1]) if " = " in rest else inspect.Parameter.empty
        if name != "self" and not name.startswith("**"):
            params.append((name.strip(), kw_only, default))
    return params


def stub_params(node):
    args = node.args
    positional = args.posonlyargs + args.args
    defaults = [inspect.Parameter.empty] * (len(positional) - len(args.defaults)) + \
        [literal(ast.unparse(d)) for d in args.defaults]
    out = [(a.arg, False, d) for a, d in zip(positional, defaults) if a.arg != "self"]
    out += [(a.arg, True, literal(ast.unparse(d)) if d is not None else inspect.Parameter.empty)
            for a, d in zip(args.kwonlyargs, args.kw_defaults)]
    return out


def callables():
    for name, node in stub_top().items():
        if isinstance(node, ast.FunctionDef):
            yield name, getattr(dcurves, name), node
        elif name in PYBIND_CLASSES:
            for member, sub in stub_members(node).items():
                value = vars(getattr(dcurves, name))[member]
                if isinstance(value, staticmethod):
                    value = value.__func__
                if isinstance(sub, ast.FunctionDef) and not isinstance(value, property) and \
                        (not member.startswith("__") or member == "__init__"):
                    yield f"{name}.{member}", value, sub


@pytest.mark.parametrize("name,func,node", list(callables()), ids=lambda v: v if isinstance(v, str) else "")
def test_signatures(name, func, node):
    ours = stub_params(node)
    if name == "vectorize":
        # image, then the keywords the module accepts, with their defaults.
        defaults = dcurves._dcurves._vectorize_defaults()
        assert ours[0] == ("image", False, inspect.Parameter.empty)
        assert {p[0]: p[2] for p in ours[1:]} == {k: literal(repr(v)) for k, v in defaults.items()}
        assert all(p[1] for p in ours[1:])
        assert [p[0] for p in ours[1:]] == list(defaults)  # the same order as the docstring's
        return
    assert ours == runtime_params(func)


def test_docstrings():
    for name in ("load", "vectorize", "read_image", "write_image"):
        assert len(getattr(dcurves, name).__doc__) > 200, name
    for name in PYBIND_CLASSES:
        cls = getattr(dcurves, name)
        assert cls.__doc__ and len(cls.__doc__) > 50, name
        for member, value in vars(cls).items():
            if not member.startswith("_"):
                assert (value.__doc__ or "").strip(), f"{name}.{member}"
