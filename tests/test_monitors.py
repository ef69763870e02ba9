"""Monitor functions (otmesh.monitors): derivative recovery at its order on exact fields, the
interpolation-error monitor's mesh against uniform, the intensity rule, and bad input."""

import numpy as np
import pytest

import otmesh
from otmesh import monitors

BOX = ((-0.5, 0.5), (-0.5, 0.5))


def field(x, y):
    return np.tanh(3 * (x + 0.5 * y)) + x * x * y


def field_derivatives(x, y):
    t = np.tanh(3 * (x + 0.5 * y))
    s = 1 - t * t  # sech^2
    g = (3 * s + 2 * x * y, 1.5 * s + x * x)
    d2 = -2 * t * s  # (tanh)'' / k^2
    hxx = 9 * d2 + 2 * y
    hxy = 4.5 * d2 + 2 * x
    hyy = 2.25 * d2
    return g, np.stack([np.stack([hxx, hxy], -1), np.stack([hxy, hyy], -1)], -2)


def test_recovery_is_second_order_on_the_uniform_grid():
    # second-order differences everywhere (central inside, one-sided at the boundary): errors
    # of gradient and Hessian fall by ~4 per halving of h at every node
    errs = []
    for n in (17, 33, 65):
        m = otmesh.uniform_mesh(n, BOX)
        g, H = monitors.recover(field(m.x, m.y), m)
        gt, Ht = field_derivatives(m.x, m.y)
        errs.append((np.abs(g - np.stack(gt, -1)).max(), np.abs(H - Ht).max()))
    errs = np.array(errs)
    orders = np.log2(errs[:-1] / errs[1:])
    assert (orders > 1.7).all(), orders


def test_recovery_on_an_adapted_mesh():
    # through the chain rule on a smooth map: second order at interior nodes; at the boundary
    # nodes the discrete map's third differences (x_xixi there) are first-order accurate, and
    # so is the Hessian (measured orders 1.6, 1.8, 1.9 inside; 1.1, 0.9, 1.4 on the boundary)
    inner, edge = [], []
    for n in (33, 65, 129):
        m = otmesh.solve(otmesh.densities.ring(2, 5, 0.3), n=n, domain=BOX)
        g, H = monitors.recover(field(m.x, m.y), m)
        gt, Ht = field_derivatives(m.x, m.y)
        E = np.abs(H - Ht).max(axis=(-1, -2))
        inner.append(E[1:-1, 1:-1].max())
        edge.append(E.max())
        assert np.abs(g - np.stack(gt, -1))[1:-1, 1:-1].max() < 20.0 / n**2  # second order (0.015 at n = 33)
    assert np.log2(inner[1] / inner[2]) > 1.7
    assert np.log2(edge[0] / edge[2]) > 2 * 0.8


def test_recovery_is_exact_for_quadratics_on_the_uniform_grid():
    m = otmesh.uniform_mesh((9, 13), ((0, 2), (0, 1)))
    g, H = monitors.recover(1 + 2 * m.x - m.y + 0.5 * m.x**2 + 3 * m.x * m.y - m.y**2, m)
    # second-order differences (central and one-sided) are exact on quadratics
    assert np.abs(g[..., 0] - (2 + m.x + 3 * m.y)).max() < 1e-12
    assert np.abs(H - np.array([[1.0, 3.0], [3.0, -2.0]])).max() < 1e-10


def test_recovery_3d_order():
    errs = []
    for n in (9, 17, 33):
        m = otmesh.uniform_mesh(n, ((0, 1),) * 3)
        u = np.sin(m.x + 2 * m.y) * np.cos(m.z)
        _, H = monitors.recover(u, m)
        exact_xy = -2 * np.sin(m.x + 2 * m.y) * np.cos(m.z)
        errs.append(np.abs(H[..., 0, 1] - exact_xy).max())
    assert np.log2(errs[0] / errs[1]) > 1.7 and np.log2(errs[1] / errs[2]) > 1.7


def test_exponents():
    # gamma = d p / (d + (2 - m) p): derived in the module notes
    assert monitors.exponent("L2", 2) == pytest.approx(2 / 3)
    assert monitors.exponent("L2", 3) == pytest.approx(6 / 7)
    assert monitors.exponent("H1", 2) == pytest.approx(1.0)
    assert monitors.exponent("H1", 3) == pytest.approx(6 / 5)
    assert monitors.exponent("Linf", 3) == pytest.approx(1.5)
    assert monitors.exponent("Lp", 2, p=4) == pytest.approx(8 / 10)


def test_intensity_places_the_fraction():
    rng = np.random.default_rng(0)
    s = rng.exponential(size=1000) ** 3
    for frac in (0.2, 0.5, 0.8):
        a = monitors.intensity(s, 2 / 3, frac)
        rho = (1 + s / a) ** (2 / 3)
        assert 1 - 1 / rho.mean() == pytest.approx(frac, abs=1e-8)
    assert monitors.intensity(np.zeros(5), 1.0) == np.inf


def _p1_l2_error(m, u):
    """||u - P1 interpolant||_L2 over the triangles of the mesh (quads split along (i,j)-(i+1,j+1)),
    by the degree-4 Dunavant rule on each triangle."""
    pts = m.points
    tri = otmesh.io._cells(*m.shape, "triangle")
    P = pts[tri]
    area = 0.5 * np.abs(
        (P[:, 1, 0] - P[:, 0, 0]) * (P[:, 2, 1] - P[:, 0, 1]) - (P[:, 1, 1] - P[:, 0, 1]) * (P[:, 2, 0] - P[:, 0, 0])
    )
    a, b = 0.445948490915965, 0.091576213509771
    bary = np.array(
        [
            [a, a, 1 - 2 * a],
            [a, 1 - 2 * a, a],
            [1 - 2 * a, a, a],
            [b, b, 1 - 2 * b],
            [b, 1 - 2 * b, b],
            [1 - 2 * b, b, b],
        ]
    )
    w = np.array([0.223381589678011] * 3 + [0.109951743655322] * 3)
    uv = u(pts[:, 0], pts[:, 1])[tri]
    total = 0.0
    for lam, wk in zip(bary, w):
        q = np.einsum("k,tkd->td", lam, P)
        interp = uv @ lam
        total += wk * np.sum(area * (u(q[:, 0], q[:, 1]) - interp) ** 2)
    return np.sqrt(total)


def test_interpolation_error_monitor_beats_uniform_and_more_so_for_sharper_layers():
    # P1 interpolation error in L2 of a circular tanh layer at N = 33, uniform over adapted
    # (measured: 1.11, 2.63, 4.12 for K = 10, 40, 80)
    gains = []
    for K in (10, 40, 80):
        u = lambda x, y, K=K: np.tanh(K * (x * x + y * y - 0.09))
        rho = monitors.interpolation_error(u, "L2", domain=BOX)
        m = otmesh.solve(rho, n=33, domain=BOX)
        gains.append(_p1_l2_error(otmesh.uniform_mesh(33, BOX), u) / _p1_l2_error(m, u))
    assert gains[0] > 1.0 and gains[0] < gains[1] < gains[2]
    assert gains[2] > 3.0


def test_monitor_from_node_values_matches_the_callable():
    u = lambda x, y: np.tanh(10 * (x + 0.2))
    m = otmesh.solve(otmesh.densities.ring(3, 10, 0.3), n=65, domain=BOX)
    from_nodes = monitors.interpolation_error(u(m.x, m.y), mesh=m, at_nodes=True)
    direct = monitors.interpolation_error(u, domain=BOX, alpha=1.0)
    # both are (1 + |H| / alpha)^gamma: with the same alpha they agree to the recovery's error
    fixed = monitors.interpolation_error(u(m.x, m.y), mesh=m, at_nodes=True, alpha=1.0)
    assert np.abs(fixed - direct(m.x, m.y)).max() / direct(m.x, m.y).max() < 0.05
    assert from_nodes.shape == m.shape and (from_nodes >= 1).all()
    # the density for solve resamples the node monitor through the inverse map
    dens = monitors.interpolation_error(u(m.x, m.y), mesh=m, alpha=1.0)
    xs = np.linspace(-0.45, 0.45, 7)
    X, Y = np.meshgrid(xs, xs, indexing="ij")
    assert np.abs(dens(X, Y) - direct(X, Y)).max() / direct(X, Y).max() < 0.1
    m2 = otmesh.solve(dens, n=33, domain=BOX)
    assert m2.converged


def test_arc_length_and_samples():
    u = lambda x, y: np.tanh(20 * x)
    rho = monitors.arc_length(u)
    assert float(rho(0.0, 0.1)) == pytest.approx(np.sqrt(1 + 400), rel=1e-6)
    xs = np.linspace(-0.5, 0.5, 41)
    X, Y = np.meshgrid(xs, xs, indexing="ij")
    sampled = monitors.arc_length(u(X, Y), domain=BOX)
    # second-order differences of tanh(20 x) on h = 1/40: a few per cent at the layer
    assert float(sampled(0.0, 0.1)) == pytest.approx(np.sqrt(1 + 400), rel=0.1)
    floored = monitors.arc_length(u(X, Y), domain=BOX, floor=0.2, at_nodes=False)
    vals = floored(X, Y)
    assert vals.min() >= 0.2 * vals.max() * (1 - 1e-9)


def test_bad_input_names_what_is_wrong():
    m = otmesh.uniform_mesh(9, BOX)
    with pytest.raises(ValueError, match=r"mesh's shape \(9, 9\)"):
        monitors.interpolation_error(np.zeros((8, 9)), mesh=m)
    with pytest.raises(ValueError, match="non-finite"):
        monitors.arc_length(np.full((9, 9), np.nan), mesh=m)
    with pytest.raises(ValueError, match='norm must be one of "L2", "H1", "Linf", "Lp"'):
        monitors.interpolation_error(np.zeros((9, 9)), "H2", mesh=m)
    with pytest.raises(ValueError, match="needs domain="):
        monitors.interpolation_error(lambda x, y: x)
    with pytest.raises(ValueError, match="one value per point"):
        monitors.interpolation_error(lambda x, y: np.ones(3), domain=BOX)
    with pytest.raises(ValueError, match="mesh= .* or domain="):
        monitors.arc_length(np.zeros((9, 9)))
    with pytest.raises(ValueError, match="floor must be in"):
        monitors.arc_length(np.zeros((9, 9)), mesh=m, floor=2.0)
    with pytest.raises(ValueError, match="alpha must be a finite number > 0"):
        monitors.interpolation_error(np.zeros((9, 9)), mesh=m, alpha=-1.0)


def test_resolution_smooths_the_monitor_to_the_target_cells_so_sharp_layers_converge():
    # the FEM user: u = tanh(K (r^2 - 0.09)) on [-1, 1]^2 with K = 200 (the layer ~1/120
    # wide) on 33 x 33 nodes (cells 1/16): the L2 monitor as sampled leaves a feature narrower than
    # the cells; sampled at the nodes the solve fails, averaged over the dual cells (the default)
    # it converges, slowly (96-99 Newton steps measured); smoothed over one target cell
    # (resolution=33) it converges fast (13 steps; 7-19 for K = 100, 200 and N = 17, 33, 65),
    # keeping the mean
    box = ((-1.0, 1.0), (-1.0, 1.0))
    u = lambda x, y: np.tanh(200 * (x**2 + y**2 - 0.09))
    sharp = monitors.interpolation_error(u, "L2", domain=box)
    with pytest.raises(otmesh.ConvergenceError):
        otmesh.solve(sharp, n=33, domain=box, density_points=1)
    assert otmesh.solve(sharp, n=33, domain=box).converged
    smooth = monitors.interpolation_error(u, "L2", domain=box, resolution=33)
    m = otmesh.solve(smooth, n=33, domain=box)
    assert m.converged and m.iterations < 30 and m.min_cell_area > 0
    g = np.linspace(-1, 1, 1025)
    X, Y = np.meshgrid(g, g, indexing="ij")
    a, b = np.asarray(sharp(X, Y)), np.asarray(smooth(X, Y))
    assert abs(a.mean() - b.mean()) < 1e-12 * a.mean()  # the integral (rho = 1 at the sides here)
    assert b.min() >= a.min() and b.max() < a.max()  # and the range
    # the same smoothing in 3-D (one code path per axis): samples on a uniform grid keep their mean
    box3 = ((0.0, 1.0),) * 3
    g3 = np.linspace(0, 1, 17)
    u3 = np.tanh(40 * (np.add.outer(np.add.outer(g3, g3), g3) - 1.5))
    plain = monitors.arc_length(u3, domain=box3, at_nodes=True)
    blurred = monitors.arc_length(u3, domain=box3, at_nodes=True, resolution=5)
    w = np.ones(17)
    w[[0, -1]] = 0.5  # the even extension keeps the trapezoid integral (its k = 0 mode) per axis
    trap = lambda v: np.einsum("i,j,k,ijk->", w, w, w, v)
    assert abs(trap(plain) - trap(blurred)) < 1e-12 * trap(plain) and blurred.max() < plain.max()
    with pytest.raises(ValueError, match="resolution must be at least 3"):
        monitors.arc_length(u, domain=box, resolution=2)
    with pytest.raises(ValueError, match="resolution= smooths a monitor sampled on a uniform grid"):
        monitors.arc_length(np.zeros((5, 5)), mesh=otmesh.uniform_mesh(5), resolution=5)
