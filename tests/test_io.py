"""Export: .npz and meshio formats (VTU, XDMF, Gmsh) read back with the same points, cells and data."""

import subprocess
import sys

import numpy as np
import pytest

import otmesh
from conftest import SQUARE
from otmesh import io

meshio = pytest.importorskip("meshio")


@pytest.fixture(scope="module")
def ring():
    return otmesh.solve(otmesh.densities.ring(10, 200, 0.25), n=(17, 21), domain=SQUARE)


@pytest.mark.parametrize("suffix", [".vtu", ".xdmf", ".msh"])
@pytest.mark.parametrize("cells", ["quad", "triangle"])
def test_mesh_files_round_trip(tmp_path, ring, suffix, cells):
    if suffix == ".xdmf":
        pytest.importorskip("h5py")
    path = tmp_path / f"ring{suffix}"
    io.write_mesh(ring, path, cell_type=cells)
    back = meshio.read(path)
    assert np.allclose(back.points[:, :2], np.column_stack([ring.x.ravel(), ring.y.ravel()]), rtol=0, atol=1e-15)
    block, lines = back.cells  # the cells, then the boundary lines (test_export_tags.py)
    assert block.type == cells and lines.type == "line" and len(lines.data) == 2 * (16 + 20)
    ncells = 16 * 20 * (1 if cells == "quad" else 2)
    assert block.data.shape == (ncells, 4 if cells == "quad" else 3)
    assert np.array_equal(block.data, io._cells(17, 21, cells))
    data = io.point_data(ring)
    for k in ("Q_s", "rho", "det_J", "equidistribution_error"):
        assert np.allclose(np.ravel(back.point_data[k]), data[k], rtol=1e-14, atol=0)
    # every cell is counter-clockwise (positive area) in the file's numbering
    P = back.points[:, :2][block.data]
    area = 0.5 * np.sum(P[:, :, 0] * np.roll(P[:, :, 1], -1, 1) - np.roll(P[:, :, 0], -1, 1) * P[:, :, 1], axis=1)
    assert area.min() > 0


def test_npz_round_trip(tmp_path, ring):
    path = io.save(ring, tmp_path / "r.npz")
    d = io.load_npz(path)
    assert np.array_equal(d["x"], ring.x) and d["bc"] == ("neumann", "neumann") and d["converged"] is True


def test_errors(tmp_path, ring, monkeypatch):
    with pytest.raises(ValueError, match="unknown mesh file suffix '.foo'"):
        io.write_mesh(ring, tmp_path / "a.foo")
    with pytest.raises(ValueError, match="cell_type"):
        io.write_mesh(ring, tmp_path / "a.vtu", cell_type="hex")
    monkeypatch.setitem(sys.modules, "meshio", None)  # as if the extra were not installed
    with pytest.raises(ImportError, match=r'pip install "otmesh\[io\]"'):
        io.write_mesh(ring, tmp_path / "a.vtu")
    io.save(ring, tmp_path / "still.npz")  # .npz needs no meshio


def test_cli_out_picks_format_from_suffix(tmp_path):
    run = lambda *a: subprocess.run([sys.executable, "-m", "otmesh", "mesh", *a], capture_output=True, text=True)
    out = tmp_path / "ring.vtu"
    r = run("--density", "ring", "--n", "20", "--out", str(out), "--cells", "triangle")
    assert r.returncode == 0, r.stderr
    back = meshio.read(out)
    assert back.points.shape == (400, 3) and back.cells[0].type == "triangle"
    r = run("--density", "ring", "--n", "20", "--out", str(tmp_path / "ring.foo"))
    assert r.returncode == 2 and "unknown mesh file suffix" in r.stderr and "converged" not in r.stdout


def test_load_npz_names_what_is_wrong(tmp_path):
    text = tmp_path / "notes.npz"
    text.write_text("this is not an archive\n")
    with pytest.raises(ValueError, match="is not an .npz file"):
        io.load_npz(text)
    bad = tmp_path / "bad.npz"
    np.savez(bad, theta=np.arange(3.0), x=np.zeros((2, 2)))
    with pytest.raises(ValueError, match="field 'theta' should hold a single float"):
        io.load_npz(bad)
    bad_bc = tmp_path / "bad_bc.npz"
    np.savez(bad_bc, bc=np.array([1.0, 2.0]))
    with pytest.raises(ValueError, match="field 'bc' should hold text"):
        io.load_npz(bad_bc)
    with pytest.raises(FileNotFoundError):
        io.load_npz(tmp_path / "missing.npz")
