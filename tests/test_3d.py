"""3-D: the same Newton-multigrid solver on boxes. Truth from exact solutions (identity, separable
products of 1-D equidistributions, the radial solution of `radMA2nd` for the ball of equal volume),
observed orders, symmetry, and the validity of every cell."""

import itertools
import math

import numpy as np
import pytest

import otmesh
from conftest import observed_orders
from otmesh import analysis as A
from otmesh import densities as D
from otmesh import exact

CUBE = ((-0.5, 0.5),) * 3
BOX = ((0.0, 1.0), (0.0, 0.7), (0.0, 1.3))  # non-cubic


def assert_valid(m):
    """Every returned 3-D mesh: all corner Jacobians of every hexahedron > 0 (computed here from
    the node arrays, not taken from the solver's report), and the residual below rtol."""
    corners = A.corner_jacobians(tuple(m.nodes))
    assert corners.min() > 0, corners.min()
    assert m.residual <= 1e-10 and m.converged


@pytest.mark.parametrize("bc", list(itertools.product(["neumann", "periodic"], repeat=3)))
def test_uniform_density_gives_the_identity(bc):
    # rho constant: phi = 0 solves the discrete equation exactly, so the map is the identity to
    # rounding for every combination of boundary conditions, nx != ny != nz, a non-cubic box
    m = otmesh.solve(D.constant(2.5), n=(9, 11, 13), domain=BOX, bc=bc)
    XI, ETA, ZETA = np.meshgrid(*m.axes, indexing="ij")
    err = max(np.abs(m.x - XI).max(), np.abs(m.y - ETA).max(), np.abs(m.z - ZETA).max())
    assert err < 1e-12, (bc, err)
    assert m.theta == pytest.approx(2.5, rel=1e-14)
    assert_valid(m)


def _inverse(F, target, lo, hi, iters=200):
    """x with F(x) = target by bisection (F increasing), vectorised; independent of otmesh."""
    a, b = np.full_like(target, lo), np.full_like(target, hi)
    for _ in range(iters):
        mid = 0.5 * (a + b)
        below = F(mid) < target
        a, b = np.where(below, mid, a), np.where(below, b, mid)
    return 0.5 * (a + b)


def _front_map(xi, lo, hi, alpha, beta, c):
    """The 1-D equidistribution map of rho(s) = 1 + alpha sech^2(beta (s - c)) on [lo, hi] with both
    ends fixed: C(x) = theta (xi - lo), C(x) = (x - lo) + (alpha / beta)(tanh(beta(x - c)) - tanh(beta(lo - c)))."""
    C = lambda x: (x - lo) + alpha / beta * (np.tanh(beta * (x - c)) - np.tanh(beta * (lo - c)))
    theta = C(hi) / (hi - lo)
    return _inverse(C, theta * (xi - lo), lo, hi)


def _shock_map(xi, L, alpha, beta):
    """The 1-D periodic map of rho(s) = 1 + alpha sum_k sech^2(beta (s/L - 1/2 - k)) on [0, L]:
    rho is symmetric about L/2, so x(0) = 0 and C(x) = theta xi with C(x) = int_0^x rho."""
    ks = np.arange(-3, 4)  # beta >= 8: images further away change C by < 1e-20
    C = lambda x: (
        x
        + alpha
        * L
        / beta
        * np.sum(np.tanh(beta * (x[..., None] / L - 0.5 - ks)) - np.tanh(beta * (-0.5 - ks)), axis=-1)
    )
    theta = float(C(np.array([L]))[0]) / L
    return _inverse(C, theta * xi, 0.0, L)


def _product_errors(bc):
    """Max-norm node errors of a separable product density on three grids halving h."""
    params = [(3.0, 12.0, 0.45), (2.0, 10.0, 0.4), (4.0, 9.0, 0.7)]  # (alpha, beta, centre) per axis
    if bc == "neumann":
        factors = [
            D.front(al, be, normal=tuple(float(a == k) for a in range(3)), offset=c)
            for k, (al, be, c) in enumerate(params)
        ]
        exact_maps = [lambda xi, k=k: _front_map(xi, *BOX[k], *params[k]) for k in range(3)]
    else:
        periods = [hi - lo for lo, hi in BOX]
        factors = [
            D.linear_shock(al, be, direction=tuple(int(a == k) for a in range(3)), offset=0.5, period=periods)
            for k, (al, be, _) in enumerate(params)
        ]
        exact_maps = [lambda xi, k=k: _shock_map(xi, periods[k], *params[k][:2]) for k in range(3)]
    rho = D.product(*factors)
    errs = []
    for n in ((17, 21, 25), (33, 41, 49), (65, 81, 97)):
        m = otmesh.solve(rho, n=n, domain=BOX, bc=bc)
        assert_valid(m)
        e = 0.0
        for k in range(3):
            # the exact x_k depends on xi_k only: evaluate it on the axis and broadcast
            xk = exact_maps[k](m.axes[k]).reshape([-1 if a == k else 1 for a in range(3)])
            e = max(e, np.max(np.abs(m.nodes[k] - xk)))
        errs.append(e)
    return errs


@pytest.mark.parametrize("bc", ["neumann", "periodic"])
def test_separable_product_density_converges_at_second_order(bc):
    # rho1(x) rho2(y) rho3(z): P is a sum of 1-D potentials, so the exact map is each axis' own 1-D
    # equidistribution (computed above by bisection on the closed-form integral). The discrete
    # equation separates the same way, and central differences are second order: the max-norm
    # node error must fall like h^2 (order >= 1.8 over the finest pair).
    errs = _product_errors(bc)
    orders = observed_orders(errs)
    print(bc, "max-norm errors", errs, "orders", orders)
    assert orders[-1] >= 1.8, (errs, orders)


@pytest.fixture(scope="module")
def ring3d():
    return otmesh.solve(D.ring(10, 200, 0.25), n=65, domain=CUBE)


def test_ring_against_the_exact_solution_of_the_ball(ring3d):
    # Section 4.4 in 3-D: compare the cube's Neumann solve with the exact radial solution
    # (`radMA2nd`, d = 3) for the ball of equal volume, r* = R* = (3 / (4 pi))^(1/3), whose theta
    # equals the cube's up to the sech^2 tail outside the ball (~1e-30).
    m = ring3d
    assert_valid(m)
    rs = (3 / (4 * math.pi)) ** (1 / 3)
    sol = exact.radial(exact.rho_sech(10, 200, 0.25), rs, rs, dim=3)
    assert m.theta == pytest.approx(sol.theta, rel=1e-6)  # measured 7e-8 (the quadrature, below)
    XI = np.meshgrid(*m.axes, indexing="ij")
    r = np.sqrt(sum(c * c for c in XI))
    R_num = np.sqrt(m.x**2 + m.y**2 + m.z**2)
    dR = np.abs(R_num - sol.R(r))
    ring = r <= 0.30  # inside the ring and along it
    near_box = r >= 0.45
    print("radius error inside/along the ring", dR[ring].max(), "near the box", dR[near_box].max())
    # measured at n = 65: 6.8e-4 inside and along the ring (0.3% of a; 6.0e-3 at n = 33, 1.1e-3
    # at 97: discretisation and the cube's shape mixed), 2.8e-2 near the box, the same at n = 33,
    # 65 and 97: the cube's corners are far from the ball's sphere, not a discretisation error
    assert dR[ring].max() < 1.5e-3
    assert dR[near_box].max() > 10 * dR[ring].max()
    # Q_s at the same physical radius (the exact Q_s generalised to d = 3, `otmesh.exact`):
    # 1.2e-4 inside the ring; along it the layer is steep (pointwise 15%), but the largest Q_s
    # agrees with the exact maximum to 0.25% (7.7% at n = 33)
    Q = A.skewness(m)
    Qe = sol._skew_of_R(R_num)[0]
    inside, along = R_num < 0.2, (R_num >= 0.2) & (R_num < 0.3)
    print("Q_s relative error inside", np.max(np.abs(Q / Qe - 1)[inside]), "max along", Q[along].max())
    assert np.max(np.abs(Q / Qe - 1)[inside]) < 5e-4
    assert abs(Q[along].max() / sol.qs_max()["qs"] - 1) < 1e-2


def test_theta_is_the_quadrature_of_rho(ring3d):
    # theta = (1 / |cube|) int rho: the ring's integral is radial (the sphere R = a = 0.25 and its
    # sech^2 layer lie inside the cube), 1 + alpha1 int_0^inf 4 pi R^2 sech^2(alpha2 (R^2 - a^2)) dR
    from scipy.integrate import quad

    f = lambda R: 4 * math.pi * R * R / math.cosh(200 * (R * R - 0.0625)) ** 2
    integral, err = quad(f, 0, 0.5, points=[0.25], limit=200, epsabs=1e-14)
    theta = 1 + 10 * integral
    # Gauss quadrature on the adapted cells (which resolve the layer): measured 7e-8 relative at
    # 65^3 (1.5e-5 at 33^3)
    assert ring3d.theta == pytest.approx(theta, rel=1e-6), (ring3d.theta, theta)


def test_centred_ring_has_the_cube_symmetries(ring3d):
    # reflections x -> -x (and the same for y, z) and permutations of the axes map the centred
    # ring and the cube onto themselves, so they map the mesh onto itself, up to the solver's
    # tolerance (rtol 1e-10 on max |F|; the smoother's order is not symmetric, so not bit for bit)
    m = ring3d
    x, y, z = m.nodes
    tol = 1e-9
    assert np.max(np.abs(x + x[::-1, :, :])) < tol  # x(-xi, eta, zeta) = -x
    assert np.max(np.abs(y - y[::-1, :, :])) < tol
    assert np.max(np.abs(x - np.transpose(y, (1, 0, 2)))) < tol  # swap xi and eta
    assert np.max(np.abs(x - np.transpose(z, (2, 1, 0)))) < tol  # swap xi and zeta


def test_permuting_the_axes_permutes_the_mesh():
    # an off-centre blob on a non-cubic box with nx != ny != nz; permute (x, y, z) -> (y, z, x) in
    # the density, the box and the node counts: the mesh is the same, axes permuted
    f = lambda x, y, z: 1 + 8 * np.exp(-40 * ((x - 0.6) ** 2 + (y - 0.3) ** 2 + (z - 0.8) ** 2))
    g = lambda x, y, z: f(z, x, y)  # g(y, z, x) = f(x, y, z)
    n = (17, 13, 21)
    m1 = otmesh.solve(f, n=n, domain=BOX, rtol=1e-12)
    m2 = otmesh.solve(g, n=(n[1], n[2], n[0]), domain=(BOX[1], BOX[2], BOX[0]), rtol=1e-12)
    for k in range(3):
        # node (i, j, k) of m1 is node (j, k, i) of m2; its coordinate k is m2's coordinate k - 1
        diff = m1.nodes[k] - np.transpose(m2.nodes[(k - 1) % 3], (2, 0, 1))
        assert np.max(np.abs(diff)) < 1e-10


def test_densities_in_3d():
    pts = np.random.default_rng(0).random((3, 500)) - 0.5
    h = 1e-6
    for rho in (
        D.ring(10, 50, 0.2, centre=(0.1, 0.0, -0.1)),
        D.blowup(5, 30),
        D.front(3, 10, (1, 2, 2), 0.1),
        D.linear_shock(4, 8, direction=(1, 0, 1)),
        D.product(D.front(2, 5, (1, 0, 0)), D.ring(3, 20, 0.1)),
    ):
        g = rho.gradient(*pts)
        for a in range(3):
            e = np.zeros(3)
            e[a] = h
            fd = (rho(*(pts + e[:, None])) - rho(*(pts - e[:, None]))) / (2 * h)
            assert np.max(np.abs(g[a] - fd)) < 1e-5 * (1 + np.max(np.abs(fd)))  # O(h^2) FD error
    # the ring is the same function of the 3-D radius whatever the direction
    r = D.ring(10, 200, 0.25)
    assert float(r(0.25, 0, 0)) == float(r(0, 0, 0.25)) == 11.0
    # a periodic shock along (1, 0, 1) repeats with period 1 in x and in z
    s = D.linear_shock(4, 8, direction=(1, 0, 1))
    assert np.allclose(s(*pts), s(pts[0] + 1, pts[1] + 0.37, pts[2] - 1), rtol=1e-14)


def test_sampled_3d_is_third_order_and_positive():
    # tricubic convolution (Keys) of log rho: third order for smooth data (errors fall ~8x per
    # halving), exact at the samples, positive everywhere
    f = lambda x, y, z: np.exp(np.sin(2 * x) * np.cos(y) + 0.5 * z)
    box = ((0, 1), (0, 1.5), (-0.5, 0.5))
    q = np.random.default_rng(1).random((3, 2000)) * np.array([[1], [1.5], [1]]) + np.array([[0], [0], [-0.5]])
    errs = []
    for n in (9, 17, 33):
        grids = np.meshgrid(*(np.linspace(lo, hi, n) for lo, hi in box), indexing="ij")
        rho = D.sampled(f(*grids), box)
        assert np.allclose(rho(*grids), f(*grids), rtol=1e-13)
        errs.append(np.max(np.abs(rho(*q) / f(*q) - 1)))
    assert np.all(observed_orders(errs) > 2.7), errs


def test_pma_3d_reaches_the_newton_mesh():
    # PMA's steady state solves rho det(I + H_h phi) = const with the solver's differences, so with a
    # fixed density it converges to otmesh.solve's mesh
    rho = D.ring(5, 40, 0.2)
    m = otmesh.solve(rho, n=17, domain=CUBE, rtol=1e-12, density_points=1)  # PMA samples the nodes
    pma = otmesh.moving.PMA(n=17, domain=CUBE, eps=1.0, gamma=0.1)
    pma.relax(rho, dt=0.02, rtol=1e-13, max_steps=5000)  # explicit in (rho det)^(1/3): a stable step
    err = max(np.abs(a - b).max() for a, b in zip(pma.nodes, m.nodes))
    assert err < 1e-10, err


def test_bad_input_in_3d(tmp_path):
    rho = D.ring(10, 200, 0.25)
    with pytest.raises(ValueError, match="n has 2 values but the domain has 3 axes"):
        otmesh.solve(rho, n=(17, 17), domain=CUBE)
    with pytest.raises(ValueError, match="bc must be one value or one per axis"):
        otmesh.solve(rho, n=9, domain=CUBE, bc=("neumann", "periodic"))
    with pytest.raises(TypeError, match="takes 2 coordinates .* the domain has 3 axes"):
        otmesh.solve(lambda x, y: 1 + x * 0, n=9, domain=CUBE)
    with pytest.raises(TypeError, match="takes 3 coordinates .* the domain has 2 axes"):
        otmesh.solve(lambda x, y, z: 1 + x * 0, n=9)
    with pytest.raises(TypeError, match="takes 4"):
        otmesh.solve(lambda x, y, z, w: 1 + x, n=9, domain=CUBE)
    with pytest.raises(ValueError, match="returned shape"):
        otmesh.solve(lambda x, y, z: np.ones((3, 3)), n=9, domain=CUBE)
    with pytest.raises(TypeError, match="takes 2 coordinates but the domain has 3"):
        otmesh.solve(D.sinusoid(20, 100), n=9, domain=CUBE)
    with pytest.raises(ValueError, match="values have 3 axes but the domain has 2 intervals"):
        D.sampled(np.ones((4, 4, 4)), ((0, 1), (0, 1)))
    with pytest.raises(ValueError, match="at least 3 samples per axis"):
        D.sampled(np.ones((4, 2, 4)), CUBE)
    with pytest.raises(ValueError, match="domain must have 2 or 3 intervals"):
        otmesh.solve(rho, n=9, domain=((0, 1),) * 4)
    with pytest.raises(ValueError, match=r"needs an estimated .* GiB .* available"):
        otmesh.solve(rho, n=4000, domain=CUBE)  # refused before any allocation
    with pytest.raises(ValueError, match="centre must be a point"):
        D.ring(1, 1, 0, centre=(0, 0, 0, 0))


def test_analysis_in_3d():
    m = otmesh.solve(D.ring(10, 100, 0.25), n=33, domain=CUBE, density_points=3)
    J = A.jacobian(m)
    assert J.shape == (33, 33, 33, 3, 3) and np.array_equal(J, np.swapaxes(J, -1, -2))  # J = Hess P
    q = A.skewness(m)
    assert q.min() >= 1 - 1e-14  # arithmetic mean >= geometric mean of sigma_i^2
    ax = A.singular_values(m)
    assert np.all(ax.sigma1 >= ax.sigma2) and np.all(ax.sigma2 >= ax.sigma3)
    # Q_s from the singular values: mean(sigma^2) / prod(sigma^2)^(1/3)
    s2 = ax.sigma**2
    assert np.allclose(q, s2.mean(-1) / np.prod(s2, -1) ** (1 / 3), rtol=1e-12)
    # u_i are eigenvectors: J u_i = sigma_i u_i for the positive definite J
    assert np.allclose(J @ ax.u1[..., None], ax.sigma1[..., None, None] * ax.u1[..., None], atol=1e-12)
    # M = theta^(2/3) J^-T J^-1: det M = theta^2 / det(J)^2 = rho_h^2 (theta / theta_h)^2 on the
    # discrete solution (rho_h: rho as the solve sampled it, here dual-cell means, asked for: this
    # ring, 1/50 wide, is not resolved by 33 nodes), and Q_a of J against its own M is 1
    M = A.metric_tensor(m)
    assert m.report.density_points == 3
    rho = m.report.rho_h
    assert np.max(np.abs(np.linalg.det(M) / rho**2 - (m.theta / m.theta_h) ** 2)) < 1e-10
    assert np.max(np.abs(A.alignment(m, M) - 1)) < 1e-12
    s = A.summary(m)
    assert s["tangled_cells"] == 0 and s["corner_jacobian"]["min"] > 0 and "sigma3" in s
    assert s["cell_area"]["min"] == pytest.approx(m.min_cell_area)
    # the cell volumes tile the cube: their sum is its volume, to rounding
    assert m.cell_measures.sum() == pytest.approx(1.0, rel=1e-12)
    assert 0 < s["min_angle"]["min"] <= 90 and s["aspect_ratio"]["min"] >= 1 - 1e-12


def test_export_hexahedra_and_tetrahedra(tmp_path):
    meshio = pytest.importorskip("meshio")
    from otmesh import io

    m = otmesh.solve(D.ring(10, 100, 0.25), n=(9, 11, 13), domain=BOX)
    for cells, per, size in (("hexahedron", 1, 8), ("tetra", 6, 4)):
        path = io.write_mesh(m, tmp_path / f"m_{cells}.vtu", cell_type=cells)
        back = meshio.read(path)
        assert np.allclose(back.points, m.points, rtol=0, atol=0)
        block, faces = back.cells  # the cells, then the boundary faces (test_export_tags.py)
        assert block.type == cells and block.data.shape == (8 * 10 * 12 * per, size)
        assert faces.type == ("quad" if cells == "hexahedron" else "triangle")
        for k in ("Q_s", "rho", "det_J", "equidistribution_error"):
            assert back.point_data[k].shape == (9 * 11 * 13,)
        P = back.points[block.data]
        if cells == "tetra":
            vol = np.linalg.det(P[:, 1:] - P[:, :1]) / 6
            assert vol.min() > 0  # every tetrahedron positively oriented
            assert vol.sum() == pytest.approx(0.7 * 1.3, rel=1e-12)  # and they tile the box
        else:
            # VTK order: the corner 0 -> 1, 0 -> 3, 0 -> 4 edges form a right-handed frame
            e = P[:, [1, 3, 4]] - P[:, [0]]
            assert np.linalg.det(np.swapaxes(e, 1, 2)).min() > 0
    with pytest.raises(ValueError, match="cell_type"):
        io.write_mesh(m, tmp_path / "bad.vtu", cell_type="quad")
    # the .npz keeps z and zeta
    d = io.load_npz(io.save(m, tmp_path / "m.npz"))
    assert np.array_equal(d["z"], m.z) and np.array_equal(d["zeta"], m.zeta) and d["bc"] == ("neumann",) * 3


def test_plot_slice_draws_the_slice():
    import matplotlib

    matplotlib.use("Agg")
    from otmesh import plotting

    m = otmesh.solve(D.ring(10, 100, 0.25), n=(9, 11, 13), domain=BOX)
    ax = plotting.plot_slice(m, axis=1, index=3)
    lines = [c for c in ax.collections if hasattr(c, "get_segments")]
    (lc,) = lines
    assert len(lc.get_segments()) == 9 + 13  # the slice eta = eta_3 has a 9 x 13 grid
    seg = lc.get_segments()[0]
    assert np.allclose(seg, np.column_stack([m.x[0, 3, :], m.z[0, 3, :]]))  # drawn in (x, z)
    quad = [c for c in ax.collections if c.__class__.__name__ == "QuadMesh"]
    assert len(quad) == 1 and np.allclose(np.ravel(quad[0].get_array()), A.skewness(m)[:, 3, :].ravel())
    assert ax.get_xlabel() == "x" and ax.get_ylabel() == "z"
    with pytest.raises(ValueError, match="axis must be 0, 1 or 2"):
        plotting.plot_slice(m, axis=3)
    with pytest.raises(ValueError, match="outside the 11 nodes"):
        plotting.plot_slice(m, axis=1, index=11)
    with pytest.raises(TypeError, match="3-D Mesh"):
        plotting.plot_slice(otmesh.solve(D.constant(), n=5))


def test_cli_3d(tmp_path):
    import subprocess
    import sys

    meshio = pytest.importorskip("meshio")
    out = tmp_path / "ring3d.vtu"
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "otmesh",
            "mesh",
            "--n",
            "17",
            "17",
            "17",
            "--domain",
            "-0.5",
            "0.5",
            "-0.5",
            "0.5",
            "-0.5",
            "0.5",
            "--out",
            str(out),
            "--plot",
            str(tmp_path / "s.png"),
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert "17x17x17" in r.stdout and "converged" in r.stdout
    assert meshio.read(out).cells[0].type == "hexahedron" and (tmp_path / "s.png").stat().st_size > 1000
    r = subprocess.run(
        [sys.executable, "-m", "otmesh", "mesh", "--n", "17", "17", "--domain", "0", "1", "0", "1", "0", "1"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "--n takes one value or 3" in r.stderr and "Traceback" not in r.stderr
