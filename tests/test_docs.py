"""The Examples sections of the docstrings run as written."""

import doctest
import importlib

import pytest

MODULES = [
    "otmesh",
    "otmesh.densities",
    "otmesh.analysis",
    "otmesh.moving",
    "otmesh.exact",
    "otmesh.exact.linear",
    "otmesh.exact.radial",
    "otmesh.exact.profiles",
    "otmesh.mapping",
    "otmesh.monitors",
    "otmesh.solver",
    "otmesh.mesh",
    "otmesh.io",
    "otmesh.errors",
    "otmesh.conservation",
    "otmesh.buckley_leverett",
    "otmesh.prediction",
    "otmesh.plotting",
    "otmesh.examples",
    "otmesh.figures",
    "otmesh.cli",
]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    mod = importlib.import_module(name)
    result = doctest.testmod(mod, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0, f"no examples found in {name}"
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"
