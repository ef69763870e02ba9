"""Sphinx configuration of the otmesh documentation.

pip install ".[docs]" && python -m sphinx -W -b html docs docs/_build/html
"""

import otmesh

project = "otmesh"
author = "the otmesh developers"
release = otmesh.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "gallery/*.png", "auto_gallery/*.zip"]
myst_heading_anchors = 3

autosummary_generate = True
autodoc_default_options = {"members": True, "inherited-members": False}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_validation_checks = set()  # the docstring test in tests/ checks the sections

sphinx_gallery_conf = {
    "examples_dirs": "../examples/gallery",
    "gallery_dirs": "auto_gallery",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
}

html_theme = "alabaster"
html_static_path: list = []
html_title = f"otmesh {release}"

# The docstrings write mathematics as plain text (|x|, 2 * x, det J^-1), which reStructuredText
# would read as substitutions and emphasis: escape | and lone * outside the doctest lines.
import re  # noqa: E402

_STAR = re.compile(r"(?<![*\\])\*(?!\*)")


def _plain_maths(app, what, name, obj, options, lines):
    for i, line in enumerate(lines):
        s = line.lstrip()
        if s.startswith(">>>") or s.startswith("..."):
            continue
        lines[i] = _STAR.sub(r"\\*", line.replace("|", r"\|"))


def setup(app):
    app.connect("autodoc-process-docstring", _plain_maths, priority=400)
