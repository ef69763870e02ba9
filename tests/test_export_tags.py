"""Boundary tags in every export: facets by side in cell sets, cell data and Gmsh physical groups,
read back through meshio and by scikit-fem with the sides found by name."""

import os

import numpy as np
import pytest

import otmesh
from otmesh.io import SIDES, boundary_facets

meshio = pytest.importorskip("meshio")

BOX2 = ((-0.5, 0.5), (-0.5, 0.5))
BOX3 = ((-0.5, 0.5),) * 3


@pytest.fixture(scope="module")
def m2():
    return otmesh.solve(otmesh.densities.ring(10, 100, 0.25), n=(13, 9), domain=BOX2)


@pytest.fixture(scope="module")
def m3():
    return otmesh.solve(otmesh.densities.ring(5, 30, 0.25), n=(7, 6, 5), domain=BOX3)


def _side_of(points, facets, box):
    """The side every node of each facet lies on, from the coordinates alone (or -1)."""
    d = len(box)
    out = []
    for f in facets:
        P = points[f][:, :d]
        tag = -1
        for a in range(d):
            for s, v in enumerate(box[a]):
                if np.allclose(P[:, a], v, atol=1e-12):
                    tag = 2 * a + s + 1
        out.append(tag)
    return np.array(out)


@pytest.mark.parametrize("cell_type", ["quad", "triangle"])
def test_2d_facets_lie_on_their_sides_and_point_outwards(m2, cell_type):
    mesh = otmesh.io.to_meshio(m2, cell_type)
    lines = mesh.cells[1]
    assert lines.type == "line" and len(lines.data) == 2 * (12 + 8)
    tags = mesh.cell_data["otmesh:boundary"][1]
    assert (_side_of(mesh.points, lines.data, m2.domain) == tags).all()
    # outward: the interior lies to the left of each counter-clockwise edge
    P = mesh.points[lines.data][:, :, :2]
    t = P[:, 1] - P[:, 0]
    mid = P.mean(axis=1)
    to_centre = -mid  # the box is centred at the origin
    assert ((t[:, 0] * to_centre[:, 1] - t[:, 1] * to_centre[:, 0]) > 0).all()
    for name, tag in zip(SIDES, range(1, 5)):
        idx = mesh.cell_sets[name][1]
        assert (tags[idx] == tag).all() and mesh.field_data[name][0] == tag


@pytest.mark.parametrize("cell_type", ["hexahedron", "tetra"])
def test_3d_faces_lie_on_their_sides_and_point_outwards(m3, cell_type):
    mesh = otmesh.io.to_meshio(m3, cell_type)
    faces = mesh.cells[1]
    per_quad = 1 if cell_type == "hexahedron" else 2
    assert len(faces.data) == per_quad * 2 * (6 * 5 + 6 * 4 + 5 * 4)
    tags = mesh.cell_data["otmesh:boundary"][1]
    assert (_side_of(mesh.points, faces.data, m3.domain) == tags).all()
    P = mesh.points[faces.data]
    normal = np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0])
    outward = P.mean(axis=1)  # the box is centred at the origin
    assert (np.einsum("ij,ij->i", normal, outward) > 0).all()


def test_tetra_boundary_triangles_are_faces_of_the_tetrahedra(m3):
    mesh = otmesh.io.to_meshio(m3, "tetra")
    tets = mesh.cells[0].data
    faces = set()
    for skip in range(4):
        keep = [i for i in range(4) if i != skip]
        faces.update(map(tuple, np.sort(tets[:, keep], axis=1)))
    tri = np.sort(mesh.cells[1].data, axis=1)
    assert all(tuple(t) in faces for t in tri)


def test_periodic_axes_have_no_boundary():
    got = boundary_facets((5, 6), "quad", ("periodic", "neumann"))
    assert [name for name, _, _ in got] == ["bottom", "top"]


@pytest.mark.parametrize("suffix", [".msh", ".vtu", ".xdmf"])
def test_round_trip_keeps_the_tags(m2, tmp_path, suffix):
    pytest.importorskip("h5py") if suffix == ".xdmf" else None
    path = otmesh.io.write_mesh(m2, tmp_path / f"m{suffix}")
    back = meshio.read(path)
    types = [c.type for c in back.cells]
    assert "quad" in types and "line" in types
    key = "gmsh:physical" if suffix == ".msh" else "otmesh:boundary"
    tags = np.concatenate([d for c, d in zip(back.cells, back.cell_data[key]) if c.type == "line"])
    assert sorted(np.unique(tags)) == [1, 2, 3, 4]
    if suffix == ".msh":
        assert {k: int(v[0]) for k, v in back.field_data.items()} == {
            "left": 1,
            "right": 2,
            "bottom": 3,
            "top": 4,
            "domain": 5,
        }


skfem = pytest.importorskip("skfem")


@pytest.mark.parametrize("cell_type,boundary_count", [("quad", 8), ("triangle", 8)])
def test_scikit_fem_finds_the_sides_by_name(m2, tmp_path, cell_type, boundary_count):
    path = otmesh.io.write_mesh(m2, tmp_path / "m.msh", cell_type=cell_type)
    fem = skfem.Mesh.load(path)
    assert set(fem.boundaries) == {"left", "right", "bottom", "top"}
    # the left side's facets are exactly those with both nodes at x = -0.5
    left = fem.facets[:, fem.boundaries["left"]]
    assert np.allclose(fem.p[0, left], -0.5) and left.shape[1] == boundary_count
    # and the loaded mesh is the adapted one: the same nodes
    assert np.allclose(np.sort(fem.p[0]), np.sort(m2.x.ravel()))


def test_scikit_fem_3d_hexahedra(m3, tmp_path):
    path = otmesh.io.write_mesh(m3, tmp_path / "m.msh")
    fem = skfem.Mesh.load(path)
    assert set(fem.boundaries) == set(SIDES)
    assert fem.boundaries["back"].size == 6 * 5  # z = hi: (nx - 1) (ny - 1) faces
    assert os.path.getsize(path) > 0
