"""``otmesh figures``: every figure label of sections 2 to 5 written, with its caption and numbers."""

import subprocess
import sys

import pytest

from otmesh.figures import CAPTIONS, FIGURES, make_figures

LABELS = [
    "fig1:map",
    "R1",
    "shocke1",
    "shocke3",
    "meshapprox_0",
    "meshapprox_025",
    "meshapprox3_025",
    "ringmesh3PMA",
    "blowupPMA",
    "mesh6",
    "metrics_example6b",
    "sinemesh",
    "qs_sin",
    "blmesh",
    "blmesh2",
    "BL_lin_zoom",
    "ring3d",
]


def test_every_label_of_the_issue_has_a_figure_and_caption():
    assert set(LABELS) <= set(FIGURES) and set(FIGURES) <= set(CAPTIONS)


def test_make_figures_writes_pngs_and_index(tmp_path):
    done = make_figures(str(tmp_path), log=lambda s: None, dpi=50)
    assert list(done) == list(FIGURES)
    for d in done.values():
        png = tmp_path / d["file"]
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 2000
    index = (tmp_path / "index.md").read_text()
    for label in FIGURES:
        assert f"## {label}" in index and CAPTIONS[label][:40] in index
    # numbers measured on the figures: the exact values of section 3.2 and theta of 5.1
    assert done["shocke1"]["numbers"]["Q_s on the shock"] == pytest.approx(8.5294, abs=1e-4)
    assert done["meshapprox_0"]["numbers"]["(50,100)"]["theta"] == pytest.approx(3.0, rel=1e-12)
    assert done["metrics_example6b"]["numbers"]["theta"] == pytest.approx(1.4, rel=1e-4)
    # the Buckley-Leverett run behind blmesh: conservative and within [0, 1]
    assert abs(done["blmesh"]["numbers"]["mass error"]) < 1e-12
    # the 3-D ring's theta: the mesh quadrature against the exact ball of equal volume (their
    # integrals differ only by the sech^2 tail outside the ball, ~1e-30)
    r3 = done["ring3d"]["numbers"]
    assert r3["theta (mesh quadrature)"] == pytest.approx(r3["theta of the ball of equal volume (exact)"], rel=1e-5)
    # along the straight flank of the front the linear prediction holds (the paper's observation)
    assert done["BL_lin_zoom"]["numbers"]["low curvature vs J~"]["median_angle_deg"] < 3.0


def test_cli_figures_only_and_errors(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "otmesh", "figures", "--out", str(tmp_path), "--only", "R1"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "R1.png").exists() and (tmp_path / "index.md").exists()
    r = subprocess.run(
        [sys.executable, "-m", "otmesh", "figures", "--out", str(tmp_path), "--only", "nope"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "not recognised" in r.stderr
