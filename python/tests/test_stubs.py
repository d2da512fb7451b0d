"""The type stubs (piano/_native.pyi) against the extension module itself: every public
name of the module is declared in the stubs and every declared name exists, each class's
members agree, and where the module's signatures can be read (PyO3 gives each function
and method a ``__text_signature__``) the parameters agree: names, kinds and defaults."""

from __future__ import annotations

import ast
import inspect
from pathlib import Path

import pytest

from piano import _native

STUBS = Path(__file__).resolve().parents[1] / "piano" / "_native.pyi"
TREE = ast.parse(STUBS.read_text(), filename=str(STUBS))
# Names that only the stubs use (aliases of types), never the module.
PRIVATE = {"_Path", "_Cell", "_Params"}


def stub_names() -> dict[str, ast.AST]:
    out: dict[str, ast.AST] = {}
    for node in TREE.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            out[node.name] = node
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out[node.target.id] = node
        elif isinstance(node, ast.Assign):
            for t in node.targets:
                if isinstance(t, ast.Name):
                    out[t.id] = node
    return {k: v for k, v in out.items() if k not in PRIVATE}


def module_names() -> set[str]:
    dunder = {"__version__"}
    return {n for n in dir(_native) if not n.startswith("__") or n in dunder} - {"_native"}


def test_the_stubs_declare_exactly_the_module_s_names():
    declared, present = set(stub_names()), module_names()
    assert present - declared == set(), "in the module, missing from _native.pyi"
    assert declared - present == set(), "in _native.pyi, missing from the module"


def members(cls: type) -> set[str]:
    """The members a class adds to object's: its methods, properties and slots."""
    base = set(dir(object)) | {"__module__", "__dict__", "__weakref__"}
    return {m for m in dir(cls) if m not in base}


def stub_members(node: ast.ClassDef) -> dict[str, ast.FunctionDef]:
    """A stub class's methods and properties, with those of its bases in the stubs."""
    out: dict[str, ast.FunctionDef] = {}
    for base in node.bases:
        if isinstance(base, ast.Name) and base.id in stub_names():
            out.update(stub_members(stub_names()[base.id]))
    out.update({f.name: f for f in node.body if isinstance(f, ast.FunctionDef)})
    return out


CLASSES = [n for n, node in stub_names().items() if isinstance(node, ast.ClassDef)]


@pytest.mark.parametrize("name", CLASSES)
def test_each_class_s_members_agree(name):
    cls = getattr(_native, name)
    declared = set(stub_members(stub_names()[name])) - {"__init__"}
    present = members(cls) - {"__new__", "__init__"}
    # __repr__ is every class's, declared or not.
    present.discard("__repr__")
    declared.discard("__repr__")
    assert present - declared == set(), f"{name}: in the module, missing from _native.pyi"
    assert declared - present == set(), f"{name}: in _native.pyi, missing from the module"


def stub_parameters(f: ast.FunctionDef) -> list[tuple[str, str, object]]:
    """(name, kind, default) of a stub's parameters, `self` left out."""
    a = f.args
    out = []
    positional = a.posonlyargs + a.args
    defaults = [None] * (len(positional) - len(a.defaults)) + list(a.defaults)
    for i, (p, d) in enumerate(zip(positional, defaults)):
        kind = "POSITIONAL_ONLY" if i < len(a.posonlyargs) else "POSITIONAL_OR_KEYWORD"
        out.append((p.arg, kind, d))
    for p, d in zip(a.kwonlyargs, a.kw_defaults):
        out.append((p.arg, "KEYWORD_ONLY", d))
    out = [(n, k, inspect.Parameter.empty if d is None else ast.literal_eval(d)) for n, k, d in out]
    return [p for p in out if p[0] != "self"]


def module_parameters(obj) -> list[tuple[str, str, object]]:
    sig = inspect.signature(obj)
    out = []
    for p in sig.parameters.values():
        if p.name == "self":
            continue
        # PyO3 marks `self` positional-only (`self, /`): the rest may be named.
        kind = "POSITIONAL_OR_KEYWORD" if p.kind == p.POSITIONAL_ONLY else p.kind.name
        out.append((p.name, kind, p.default))
    return out


def signatures():
    for name, node in stub_names().items():
        if isinstance(node, ast.FunctionDef):
            yield name, getattr(_native, name), node
        elif isinstance(node, ast.ClassDef):
            cls = getattr(_native, name)
            for m, f in stub_members(node).items():
                target = cls if m == "__init__" else inspect.getattr_static(cls, m, None)
                if m.startswith("__") and m != "__init__":
                    continue  # slots (__bool__, __len__) have the fixed signatures of Python
                if any(isinstance(d, ast.Name) and d.id == "property" for d in f.decorator_list):
                    # A property in the stubs is a data descriptor in the module.
                    assert hasattr(target, "__get__") and not callable(target), f"{name}.{m}"
                    continue
                yield f"{name}.{m}", target, f


SIGNATURES = list(signatures())


@pytest.mark.parametrize("name,obj,stub", SIGNATURES, ids=[s[0] for s in SIGNATURES])
def test_signatures_agree_where_the_module_has_them(name, obj, stub):
    assert module_parameters(obj) == stub_parameters(stub), name


def test_the_stubs_bases_are_the_module_s():
    for name, node in stub_names().items():
        if isinstance(node, ast.ClassDef):
            bases = [b.id for b in node.bases if isinstance(b, ast.Name)]
            assert [c.__name__ for c in getattr(_native, name).__bases__ if c is not object] == bases, name


def test_the_check_finds_a_difference():
    # The comparison itself: a stub with a renamed keyword does not agree with the module.
    f = ast.parse("def pddl_plan(domain, problem, *, serch='gbfs'): ...").body[0]
    assert module_parameters(_native.pddl_plan) != stub_parameters(f)
