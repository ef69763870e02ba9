"""otmesh.analysis: the identities of section 2 on computed meshes, exactness on the exact
solutions of sections 3 and 4, cell measures, and tangled input."""

import dataclasses

import numpy as np
import pytest

import otmesh
from conftest import SQUARE, observed_orders
from otmesh import analysis as A
from otmesh import exact

RING = otmesh.densities.ring(10, 200, 0.25)


@pytest.fixture(scope="module")
def ring_meshes():
    return [otmesh.solve(RING, n=n, domain=SQUARE) for n in (65, 129, 257)]


def test_det_M_equals_rho_squared_at_second_order(ring_meshes):
    # the lemma before `cbjac2`: det M = theta^2 / det(J)^2 = rho^2 for the exact map; the discrete
    # map has rho det J = theta_h, so the error is (theta / theta_h)^2 - 1 = O(h^2)
    errs = []
    for m in ring_meshes:
        M = A.metric_tensor(m)
        rho = m.density(m.x, m.y)
        errs.append(np.max(np.abs(np.linalg.det(M) / rho**2 - 1)))
    orders = observed_orders(errs)
    print("det M = rho^2: errors", errs, "observed orders", orders)
    assert np.all(orders > 1.8), orders
    # and the equidistribution error rho J / theta - 1 (`eqal2`) is second order too
    eq = [np.max(np.abs(A.equidistribution_error(m))) for m in ring_meshes]
    assert np.all(observed_orders(eq) > 1.8), eq


def test_skewness_at_least_one_and_self_alignment(ring_meshes):
    m = ring_meshes[1]
    q = A.skewness(m)
    assert q.min() >= 1 - 1e-14  # (s1/s2 + s2/s1)/2 >= 1
    assert q.max() == pytest.approx(
        0.5 * (lambda a: a.sigma1 / a.sigma2 + a.sigma2 / a.sigma1)(A.singular_values(m)).max(), rel=1e-12
    )
    # Q_a of the mesh against its own metric: J^T M J = theta I exactly, so Q_a = 1 (`eqal4a`)
    qa = A.alignment(m, A.metric_tensor(m))
    assert np.max(np.abs(qa - 1)) < 1e-12
    # against the isotropic metric M = rho I (`smm`), Q_a is Q_s: the mesh is not aligned to it
    qa_iso = A.alignment(m, lambda x, y: RING(x, y)[..., None, None] * np.eye(2))
    assert np.allclose(qa_iso, q, rtol=1e-12)


def _check_axes_against(J, l1, l2, e1, e2, tol=1e-10):
    ax = A.singular_values(J)
    big, small = np.maximum(l1, l2), np.minimum(l1, l2)
    assert np.max(np.abs(ax.sigma1 - big) / big) < tol and np.max(np.abs(ax.sigma2 - small) / small) < tol
    e_big = np.where((l1 >= l2)[..., None], e1, e2)
    aniso = np.abs(l1 - l2) > 1e-6 * big  # eigenvectors are defined only where lambda1 != lambda2
    cosang = np.abs(np.sum(ax.u1 * e_big, axis=-1))
    assert np.max(1 - cosang[aniso]) < tol


def test_exact_linear_features_reproduced():
    lf = exact.linear_features(exact.periodic_shock(50.0), exact.periodic_shock(10.0, 25.0), direction=(1, 1))
    XI, ETA = np.meshgrid(np.linspace(0, 1, 101), np.linspace(0, 1, 101), indexing="ij")
    J = lf.jacobian(XI, ETA)
    l1, l2 = lf.eigenvalues(XI, ETA)
    e1, e2 = np.broadcast_to(lf.e1, J.shape[:-1]), np.broadcast_to(lf.e2, J.shape[:-1])
    _check_axes_against(J, l1, l2, e1, e2)
    assert np.max(np.abs(A.skewness(J) - lf.skewness(XI, ETA))) < 1e-10
    assert np.max(np.abs(A.metric_tensor(J, lf.theta) - lf.metric(XI, ETA)) / np.abs(lf.metric(XI, ETA)).max()) < 1e-10


@pytest.mark.parametrize("a1,a2,a", [(10, 200, 0.25), (50, 100, 0.0)])
def test_exact_radial_solution_reproduced(a1, a2, a):
    sol = exact.radial(exact.rho_sech(a1, a2, a), 0.5, 0.5)
    g = np.linspace(-0.5, 0.5, 81)
    XI, ETA = np.meshgrid(g, g, indexing="ij")
    J = sol.jacobian(XI, ETA)
    r = np.hypot(XI, ETA)
    l1, l2 = sol.eigenvalues(r)
    with np.errstate(invalid="ignore", divide="ignore"):
        e1 = np.stack([XI / r, ETA / r], -1)
    e1[r == 0] = (1.0, 0.0)
    e2 = np.stack([-e1[..., 1], e1[..., 0]], -1)
    _check_axes_against(J, l1, l2, e1, e2)
    assert np.max(np.abs(A.skewness(J) - sol.skewness(r))) < 1e-10
    assert np.allclose(A.metric_tensor(J, sol.theta), sol.metric(XI, ETA), rtol=1e-10, atol=1e-12)


def test_cells_of_uniform_and_stretched_grids():
    m = otmesh.solve(otmesh.densities.constant(1.0), n=(9, 13), domain=((0, 2), (0, 1)))
    areas = A.cell_areas(m)
    assert areas.sum() == pytest.approx(2.0, rel=1e-13) and np.allclose(areas, 2 / 8 / 12)
    assert np.allclose(A.min_angles(m), 90.0) and np.allclose(A.aspect_ratios(m), 1.0)
    # a sheared and stretched parallelogram grid: x = 2 xi + eta, y = eta (J = [[2, 1], [0, 1]])
    xi, eta = np.meshgrid(np.linspace(0, 1, 5), np.linspace(0, 1, 5), indexing="ij")
    x, y = 2 * xi + eta, eta
    assert np.allclose(A.cell_areas((x, y)), 2 * 0.25**2)
    assert np.allclose(A.min_angles((x, y)), 45.0)  # the angle between (2, 0) and (1, 1)
    s = np.linalg.svd(np.array([[2.0, 1.0], [0.0, 1.0]]), compute_uv=False)
    assert np.allclose(A.aspect_ratios((x, y)), s[0] / s[1])


def test_summary_points_at_the_worst_cells(ring_meshes):
    m = ring_meshes[0]
    s = A.summary(m)
    assert s["tangled_cells"] == 0 and s["tangled_nodes"] == 0
    assert s["skewness"]["max"] == pytest.approx(float(np.max(A.skewness(m))))
    i, j = s["skewness"]["worst"]
    assert A.skewness(m)[i, j] == pytest.approx(s["skewness"]["max"], rel=1e-13)  # two formulas for Q_s
    assert s["cell_area"]["min"] == pytest.approx(m.min_cell_area, rel=1e-12)


def test_tangled_result_is_reported_not_divided_by_zero(ring_meshes):
    m = ring_meshes[0]
    x = m.x.copy()
    x[10, 10], x[11, 10] = x[11, 10], x[10, 10]  # swap two nodes: cells around them fold
    J = A.jacobian(m).copy()
    J[20, 20, 0, 0] = -0.5  # det J < 0 at one node
    J[21, 21, 1, 1] = 0.0  # det J = 0 at another (division by zero if unguarded)
    J[21, 21, 0, 0] = 0.0
    bad = dataclasses.replace(m, nodes=(x, m.y), _jac=J, _cache={})
    with np.errstate(all="raise"):  # any unguarded 1/0 or 0/0 would raise FloatingPointError
        with pytest.warns(A.TangledMeshWarning, match="tangled"):
            s = A.summary(bad)
        with pytest.warns(A.TangledMeshWarning, match="2 nodes with det J <= 0"):
            q = A.skewness(bad)
    assert s["tangled_cells"] >= 1 and s["tangled_nodes"] == 2
    assert np.isnan(q[20, 20]) and np.isnan(q[21, 21]) and np.isfinite(q[0, 0])


def test_bad_input():
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 2, 2\)"):
        A.skewness(np.zeros((4, 3)))
    with pytest.raises(TypeError, match="MeshResult"):
        A.equidistribution_error(np.zeros((3, 3, 2, 2)))
    with pytest.raises(ValueError, match="needs theta="):
        A.metric_tensor(np.eye(2)[None])
    m = otmesh.solve(otmesh.densities.constant(1.0), n=9)
    with pytest.raises(ValueError, match="does not match"):
        A.alignment(m, np.ones((3, 3, 2, 2)))
    with pytest.raises(ValueError, match="shape"):
        A.cell_areas((np.zeros((3, 3)), np.zeros((3, 4))))


def test_cell_equidistribution_error_converges_and_conserves():
    # per physical cell (quadrature of rho against theta times the computational cell): the
    # same 3-point Gauss rule as theta, so the errors weighted by the cell measures sum to zero
    # to rounding; O(h^2) under refinement (observed 1.85 over 129 -> 257), while the nodal error
    # of a converged solve is only the constant theta_h / theta - 1
    rho = otmesh.densities.ring(10, 200, 0.25)
    errs = []
    for n in (65, 129, 257):
        m = otmesh.solve(rho, n=n, domain=((-0.5, 0.5), (-0.5, 0.5)))
        e = A.cell_equidistribution_error(m)
        assert e.shape == (n - 1, n - 1)
        assert abs(np.sum(e + 1.0) / (n - 1) ** 2 - 1.0) < 1e-12
        errs.append(np.max(np.abs(e)))
    assert np.log2(errs[1] / errs[2]) > 1.7
    m3 = otmesh.solve(rho, n=9, domain=((-0.5, 0.5),) * 3)
    e3 = A.cell_equidistribution_error(m3)
    assert e3.shape == (8, 8, 8) and abs(np.mean(e3)) < 1e-12
