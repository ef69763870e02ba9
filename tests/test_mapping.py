"""The map of a mesh between its nodes (otmesh.mapping): exact at the nodes, continuous, the
inverse of itself, and the moving of other meshes through it (otmesh.io.adapt)."""

import numpy as np
import pytest

import otmesh
from otmesh import mapping

BOX2 = ((-0.5, 0.5), (-0.5, 0.5))


@pytest.fixture(scope="module")
def ring2():
    return otmesh.solve(otmesh.densities.ring(10, 100, 0.25), n=33, domain=BOX2)


@pytest.fixture(scope="module")
def ring3():
    return otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=13, domain=((-0.5, 0.5),) * 3)


@pytest.mark.parametrize("which", ["ring2", "ring3"])
def test_forward_is_exact_at_the_nodes(which, request):
    m = request.getfixturevalue(which)
    xi = np.stack([c.ravel() for c in np.meshgrid(*m.axes, indexing="ij")], axis=-1)
    # the multilinear interpolant at a node is that node (one weight is 1 up to rounding)
    assert np.abs(mapping.forward(m, xi) - m.points).max() < 1e-15


def test_forward_is_continuous_across_cells(ring2):
    m = ring2
    h = 1.0 / 32
    # points just either side of a cell face: the images differ by O(gap), not O(h)
    y = np.linspace(-0.49, 0.49, 50)
    x0 = -0.5 + 10 * h
    gap = 1e-9
    left = mapping.forward(m, np.column_stack([np.full_like(y, x0 - gap), y]))
    right = mapping.forward(m, np.column_stack([np.full_like(y, x0 + gap), y]))
    lip = np.abs(np.diff(m.x, axis=0)).max() / h  # the largest stretch of the map along x
    assert np.abs(left - right).max() <= 4 * lip * gap


def test_forward_is_linear_inside_a_cell_edge(ring2):
    m = ring2
    # along a grid line the multilinear map is linear between two nodes: the midpoint's image
    # is the mean of the nodes' images
    xi = np.array([[m.xi[5] + 0.5 * (m.xi[6] - m.xi[5]), m.eta[7]]])
    mid = 0.5 * (np.array([m.x[5, 7], m.y[5, 7]]) + np.array([m.x[6, 7], m.y[6, 7]]))
    assert np.abs(mapping.forward(m, xi)[0] - mid).max() < 1e-15


@pytest.mark.parametrize("which", ["ring2", "ring3"])
def test_inverse_inverts_forward(which, request):
    m = request.getfixturevalue(which)
    rng = np.random.default_rng(3)
    p = rng.uniform(-0.5, 0.5, size=(400, m.dim))
    xi = mapping.inverse(m, p)
    # Newton stops at 1e-12 of the box's width
    assert np.abs(mapping.forward(m, xi) - p).max() <= 1e-12
    # and the identity mesh's inverse is the identity
    u = otmesh.uniform_mesh(m.shape, m.domain)
    assert np.abs(mapping.inverse(u, p) - p).max() <= 1e-12


def test_points_outside_the_box_are_refused_or_clipped(ring2):
    with pytest.raises(ValueError, match=r"1 of 2 points lie outside the box in x"):
        mapping.forward(ring2, [[0.0, 0.0], [0.7, 0.1]])
    clipped = mapping.forward(ring2, [[0.7, 0.1]], outside="clip")
    assert np.allclose(clipped, mapping.forward(ring2, [[0.5, 0.1]]))
    with pytest.raises(ValueError, match=r"shape \(k, 2\)"):
        mapping.forward(ring2, np.zeros((3, 3)))
    with pytest.raises(ValueError, match="not finite"):
        mapping.forward(ring2, [[np.nan, 0.0]])


def test_periodic_axis_repeats_the_map():
    m = otmesh.solve(
        otmesh.densities.ring(20, 50, 0.2, centre=(0.5, 0.5)),  # periodic in x: equal at x = 0 and 1
        n=(24, 17),
        domain=((0, 1), (0, 1)),
        bc=("periodic", "neumann"),
    )
    p = np.array([[0.3, 0.4], [0.95, 0.2]])
    shifted = p + [[1.0, 0.0], [-2.0, 0.0]]
    # x(xi + L e_x) = x(xi) + L e_x on a periodic axis
    diff = mapping.forward(m, shifted) - mapping.forward(m, p)
    assert np.allclose(diff, [[1.0, 0.0], [-2.0, 0.0]], atol=1e-14)
    q = mapping.inverse(m, np.array([[0.999, 0.5], [0.001, 0.5]]))
    assert np.allclose(mapping.forward(m, q), [[0.999, 0.5], [0.001, 0.5]], atol=1e-12)


meshio = pytest.importorskip("meshio")


def _unstructured_triangulation(n, rng):
    """A Delaunay-free unstructured triangulation of the unit-centred square: a jittered grid
    split along random diagonals (all triangles counter-clockwise)."""
    t = np.linspace(-0.5, 0.5, n)
    X, Y = np.meshgrid(t, t, indexing="ij")
    h = t[1] - t[0]
    inner = (np.abs(X) < 0.5 - 1e-12) & (np.abs(Y) < 0.5 - 1e-12)
    X = X + inner * rng.uniform(-0.25 * h, 0.25 * h, X.shape)
    Y = Y + inner * rng.uniform(-0.25 * h, 0.25 * h, Y.shape)
    k = np.arange(n * n).reshape(n, n)
    a, b, c, d = k[:-1, :-1].ravel(), k[1:, :-1].ravel(), k[1:, 1:].ravel(), k[:-1, 1:].ravel()
    flip = rng.random(a.size) < 0.5
    t1 = np.where(flip[:, None], np.stack([a, b, d], 1), np.stack([a, b, c], 1))
    t2 = np.where(flip[:, None], np.stack([b, c, d], 1), np.stack([a, c, d], 1))
    pts = np.column_stack([X.ravel(), Y.ravel(), np.zeros(n * n)])
    return meshio.Mesh(pts, [("triangle", np.concatenate([t1, t2]))])


def test_adapt_moves_an_unstructured_triangulation(ring2):
    tri = _unstructured_triangulation(41, np.random.default_rng(5))
    moved = otmesh.io.adapt(tri, ring2)
    P = moved.points[:, :2][moved.cells[0].data]
    area = (P[:, 1, 0] - P[:, 0, 0]) * (P[:, 2, 1] - P[:, 0, 1]) - (P[:, 1, 1] - P[:, 0, 1]) * (P[:, 2, 0] - P[:, 0, 0])
    assert (area > 0).all()  # every triangle kept valid (adapt checks, this restates it)
    # the map sends the box onto itself: the moved triangles still tile it
    assert abs(0.5 * area.sum() - 1.0) < 1e-12
    # and the triangles follow the density: those on the ring are smaller (rho is 11 on the ring
    # and about 1 beyond r = 0.4, so equidistribution makes them several times smaller; half is
    # a loose bound that a map ignoring rho would fail)
    c = P.mean(axis=1)
    r = np.hypot(c[:, 0], c[:, 1])
    assert np.median(area[np.abs(r - 0.25) < 0.02]) < 0.5 * np.median(area[r > 0.4])


def test_adapt_moves_a_tetrahedral_mesh_in_3d(ring3):
    # the same code path in 3-D: a tetrahedral mesh of the cube (Kuhn, 6 per cube) moved through
    # a 3-D ring mesh stays valid and still tiles the cube (the map sends the box onto itself)
    tet = otmesh.io.to_meshio(otmesh.uniform_mesh(9, ring3.domain), "tetra", with_data=False)
    moved = otmesh.io.adapt(tet, ring3)
    P = moved.points[moved.cells[0].data]
    vol = np.linalg.det(P[:, 1:] - P[:, :1]) / 6
    assert (vol > 0).all()
    assert abs(vol.sum() - 1.0) < 1e-12
    # the boundary triangles stay on their faces: Neumann sides map onto themselves
    tags = moved.cell_data["otmesh:boundary"][1]
    F = moved.points[moved.cells[1].data]
    left = F[tags == 1]
    assert np.abs(left[..., 0] + 0.5).max() < 1e-14


def test_adapt_refuses_meshes_that_do_not_fit(ring2):
    outside = meshio.Mesh(
        np.array([[0.0, 0.0, 0.0], [0.7, 0.0, 0.0], [0.0, 0.3, 0.0]]), [("triangle", np.array([[0, 1, 2]]))]
    )
    with pytest.raises(ValueError, match="outside the box"):
        otmesh.io.adapt(outside, ring2)
    lifted = meshio.Mesh(
        np.array([[0.0, 0.0, 1.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0]]), [("triangle", np.array([[0, 1, 2]]))]
    )
    with pytest.raises(ValueError, match="nonzero coordinate"):
        otmesh.io.adapt(lifted, ring2)
    with pytest.raises(TypeError, match="meshio.Mesh"):
        otmesh.io.adapt(np.zeros((3, 2)), ring2)
    inverted = meshio.Mesh(
        np.array([[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1]]), [("quad", np.array([[0, 3, 2, 1]]))]
    )
    with pytest.raises(ValueError, match="input mesh has 1 invalid quad"):
        otmesh.io.adapt(inverted, ring2)


def test_adapt_flags_cells_the_map_folds():
    import dataclasses

    # a mesh whose map folds: columns 5 and 6 of a uniform grid swapped. Every cell of a finer
    # mesh between them is turned inside out, and adapt must say so (never silently)
    u = otmesh.uniform_mesh(11, ((0, 1), (0, 1)))
    x = u.x.copy()
    x[[5, 6]] = x[[6, 5]]
    folded = dataclasses.replace(u, nodes=(x, u.y), _cache={})
    fine = otmesh.io.to_meshio(otmesh.uniform_mesh(21, ((0, 1), (0, 1))), "quad", with_data=False)
    with pytest.raises(ValueError, match=r"of 400 quad cells are not valid"):
        otmesh.io.adapt(fine, folded)
    with pytest.warns(otmesh.analysis.TangledMeshWarning):
        out = otmesh.io.adapt(fine, folded, check=False)
    valid = out.cell_data["otmesh:valid"][0]
    # the cells between the swapped columns (xi in (0.5, 0.6): fine columns 10 and 11) fold
    assert (valid.reshape(20, 20)[10:12] == 0).all()
    assert valid.reshape(20, 20)[:9].all() and valid.reshape(20, 20)[13:].all()
