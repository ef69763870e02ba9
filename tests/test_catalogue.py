"""The README's catalogue of bad inputs: every entry raises what it says."""

import pathlib
import re

import numpy as np
import pytest

import otmesh
from otmesh import analysis, io
from otmesh import densities as D

README = pathlib.Path(__file__).resolve().parents[1] / "README.md"


def entries():
    text = README.read_text()
    block = text.split("<!-- catalogue -->")[1].split("<!-- /catalogue -->")[0]
    rows = []
    for line in block.splitlines():
        m = re.match(r"\| `(.+)` \| `(\w+)` \| (.+) \|$", line.strip())
        if m:
            rows.append(m.groups())
    return rows


def test_the_catalogue_has_at_least_25_entries():
    assert len(entries()) >= 25


@pytest.mark.parametrize("call, error, words", entries())
def test_catalogue_entry(call, error, words, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "notes.txt").write_text("not an archive\n")
    names = {"np": np, "otmesh": otmesh, "io": io, "analysis": analysis, "D": D}
    with pytest.raises(Exception) as info:
        eval(call, names)
    assert type(info.value).__name__ == error
    assert words in str(info.value)
