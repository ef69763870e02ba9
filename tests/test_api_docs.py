"""The public API (everything in __all__ of every public module, and the public methods and
properties of its classes) is documented: each item has a docstring with an Examples section;
tests/test_docs.py runs the examples as doctests."""

import importlib
import inspect

import pytest

MODULES = [
    "otmesh",
    "otmesh.analysis",
    "otmesh.buckley_leverett",
    "otmesh.cli",
    "otmesh.conservation",
    "otmesh.densities",
    "otmesh.errors",
    "otmesh.examples",
    "otmesh.exact",
    "otmesh.exact.linear",
    "otmesh.exact.profiles",
    "otmesh.figures",
    "otmesh.io",
    "otmesh.mapping",
    "otmesh.mesh",
    "otmesh.monitors",
    "otmesh.moving",
    "otmesh.plotting",
    "otmesh.prediction",
    "otmesh.solver",
]


def public_api() -> dict:
    """name -> docstring of each public item, named where it is defined (re-exports once)."""
    items: dict = {}
    for name in MODULES:
        mod = importlib.import_module(name)
        for attr in getattr(mod, "__all__", [n for n in vars(mod) if not n.startswith("_")]):
            obj = getattr(mod, attr)
            if inspect.ismodule(obj) or not (inspect.isclass(obj) or callable(obj)):
                continue
            owner = getattr(obj, "__module__", name) or name
            if not owner.startswith("otmesh"):
                continue
            qual = f"{owner}.{obj.__qualname__}"
            items[qual] = inspect.getdoc(obj) or ""
            if inspect.isclass(obj):
                for k, v in vars(obj).items():
                    if k.startswith("_") or not (callable(v) or isinstance(v, (property, classmethod, staticmethod))):
                        continue
                    items[f"{qual}.{k}"] = (v.__doc__ if isinstance(v, property) else inspect.getdoc(v)) or ""
    return items


def test_every_public_item_has_a_docstring():
    missing = sorted(k for k, d in public_api().items() if not d.strip())
    assert not missing, f"no docstring: {missing}"


def test_every_public_item_has_an_examples_section():
    api = public_api()
    without = sorted(k for k, d in api.items() if "Examples" not in d)
    assert len(api) > 150
    assert not without, f"public items without an Examples section: {without}"


def missing_sections() -> dict:
    """name -> numpydoc's codes among PR01 (a parameter not documented), PR02 (a documented
    parameter that does not exist) and RT01 (no Returns section) for every public item."""
    import dataclasses

    from numpydoc.validate import validate

    out = {}
    for name in public_api():
        obj = validate(name)  # (results and exceptions are made by otmesh, not by users: their
        if obj["type"] == "type":  # constructors' fields are documented as attributes instead)
            mod, _, attr = name.rpartition(".")
            cls = getattr(importlib.import_module(mod), attr, None)
            if cls is not None and (dataclasses.is_dataclass(cls) or issubclass(cls, Exception)):
                continue
        codes = sorted({c for c, _ in obj["errors"] if c in ("PR01", "PR02", "RT01")})
        if codes:
            out[name] = codes
    return out


def test_every_parameter_and_return_value_is_documented():
    # numpydoc's own validator on every public function, method and user-made class
    pytest.importorskip("numpydoc")
    missing = missing_sections()
    assert not missing, f"undocumented parameters or no Returns section: {missing}"


def _own_code(name: str) -> str:
    """The body (after the docstring) of a public function, method, property or class __init__."""
    import re

    mod, _, attr = name.rpartition(".")
    try:
        obj = getattr(importlib.import_module(mod), attr)
    except (ImportError, AttributeError):
        owner, _, cls = mod.rpartition(".")
        obj = getattr(getattr(importlib.import_module(owner), cls), attr)
    if isinstance(obj, property):
        obj = obj.fget
    if inspect.isclass(obj):
        init = obj.__dict__.get("__init__")
        if init is None or hasattr(obj, "__dataclass_fields__"):
            return ""
        obj = init
    try:
        src = inspect.getsource(obj)
    except (OSError, TypeError):
        return ""
    return re.split(r'"""', src)[-1] if src.count('"""') >= 2 else src


def test_items_that_raise_say_what_they_raise():
    # anything whose own code raises, or checks its arguments with otmesh._checks, has a Raises
    # section (what a bad call gets is part of the API)
    import re

    api = public_api()
    undocumented = sorted(
        n for n, d in api.items() if re.search(r"\braise\b|_checks\.", _own_code(n)) and "Raises\n" not in d
    )
    assert not undocumented, f"no Raises section: {undocumented}"
