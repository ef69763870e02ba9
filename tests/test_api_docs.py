"""Every public function, class and method has a docstring; the ones still without an Examples
section are listed in tests/data/api_without_examples.txt, a list that may only shrink: a new
public item without Examples fails, and so does a listed item that has gained them (take it off
the list)."""

import importlib
import inspect
from pathlib import Path

MODULES = [
    "otmesh",
    "otmesh.analysis",
    "otmesh.buckley_leverett",
    "otmesh.conservation",
    "otmesh.densities",
    "otmesh.errors",
    "otmesh.examples",
    "otmesh.exact",
    "otmesh.exact.linear",
    "otmesh.exact.profiles",
    "otmesh.io",
    "otmesh.mapping",
    "otmesh.mesh",
    "otmesh.monitors",
    "otmesh.moving",
    "otmesh.plotting",
    "otmesh.prediction",
    "otmesh.solver",
]
KNOWN = Path(__file__).parent / "data" / "api_without_examples.txt"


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


def test_items_without_examples_only_shrink():
    api = public_api()
    without = {k for k, d in api.items() if "Examples" not in d}
    known = {line.strip() for line in KNOWN.read_text().splitlines() if line.strip() and not line.startswith("#")}
    new = sorted(without - known)
    done = sorted(known - without)
    assert not new, f"public items without an Examples section (add one): {new}"
    assert not done, f"these have Examples now or are gone: take them off {KNOWN.name}: {done}"
    print(f"{len(api) - len(without)} of {len(api)} public items have Examples")
