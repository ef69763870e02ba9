"""The user guide's code runs as written: every ```python block of docs/guide/*.md, in order, in
one namespace per page; a ```text block right after a python block is its expected output
(doctest's matching, with ... as a wildcard)."""

import contextlib
import doctest
import io
import re
from pathlib import Path

import pytest

GUIDE = Path(__file__).resolve().parents[1] / "docs" / "guide"
FENCE = re.compile(r"```(\w+)\n(.*?)```", re.S)
PAGES = sorted(GUIDE.glob("*.md"))


def test_the_guide_has_pages():
    assert len(PAGES) >= 9


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.stem)
def test_guide_page_code_runs_and_prints_what_the_page_shows(page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    blocks = FENCE.findall(page.read_text())
    namespace: dict = {}
    checker = doctest.OutputChecker()
    flags = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
    for k, (lang, code) in enumerate(blocks):
        if lang != "python":
            continue
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            exec(compile(code, f"{page.name} block {k}", "exec"), namespace)
        if k + 1 < len(blocks) and blocks[k + 1][0] == "text":
            want = blocks[k + 1][1]
            assert checker.check_output(want, out.getvalue(), flags), (
                f"{page.name} block {k} printed\n{out.getvalue()}\nbut the page shows\n{want}"
            )
