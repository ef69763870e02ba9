"""The package's shape: the compiled core's checked-in stubs match it, and matplotlib is imported
only by otmesh.plotting."""

import ast
import pathlib

import otmesh
from otmesh import _core

PKG = pathlib.Path(otmesh.__file__).parent


def _stub_names():
    """Top-level names of the stub, and each class's members (its bases' included)."""
    tree = ast.parse((PKG / "_core.pyi").read_text())
    top, own, bases = set(), {}, {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            top.add(node.name)
        if isinstance(node, ast.ClassDef):
            own[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)} | {
                n.target.id for n in node.body if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name)
            }
            bases[node.name] = [b.id for b in node.bases if isinstance(b, ast.Name)]

    def members(cls):
        out = set(own.get(cls, ()))
        for b in bases.get(cls, ()):
            out |= members(b)
        return out

    return top, {cls: members(cls) for cls in own}


def test_stubs_list_every_name_of_the_compiled_core():
    top, members = _stub_names()
    public = {n for n in dir(_core) if not n.startswith("_")}
    assert public == top, (public - top, top - public)
    for cls, names in members.items():
        have = {n for n in dir(getattr(_core, cls)) if not n.startswith("_")}
        declared = {n for n in names if not n.startswith("_")}
        assert declared <= have, (cls, declared - have)
        assert have <= declared, (cls, have - declared)
    assert (PKG / "py.typed").exists()


def test_matplotlib_is_imported_by_the_plotting_module_only():
    for path in PKG.rglob("*.py"):
        if path.name == "plotting.py":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                assert not any(a.name.split(".")[0] == "matplotlib" for a in node.names), path
            elif isinstance(node, ast.ImportFrom):
                assert (node.module or "").split(".")[0] != "matplotlib", path
