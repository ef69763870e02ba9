"""The solver against exact solutions: identity, the paper's separable linear shock (section
3.2.1), a 1-D front with Neumann conditions, and a mixed periodic/Neumann rectangle."""

import numpy as np
import pytest

import otmesh
from conftest import UNIT, assert_untangled, observed_orders


def test_uniform_density_gives_identity():
    # rho constant: phi = 0 solves F = 0 exactly, so the map is the identity to rounding.
    for bc in ["neumann", "periodic", ("periodic", "neumann")]:
        m = otmesh.solve(otmesh.densities.constant(2.5), n=(17, 23), domain=((0, 2), (-1, 1)), bc=bc)
        XI, ETA = np.meshgrid(m.xi, m.eta, indexing="ij")
        assert np.max(np.abs(m.x - XI)) < 1e-12
        assert np.max(np.abs(m.y - ETA)) < 1e-12
        assert m.theta_h == pytest.approx(2.5, rel=1e-12)  # theta = mean of a constant
        assert_untangled(m)


def test_uniform_callable_gives_identity():
    m = otmesh.solve(lambda x, y: np.ones_like(x), n=21)
    XI, ETA = np.meshgrid(m.xi, m.eta, indexing="ij")
    assert np.max(np.abs(m.x - XI)) < 1e-12 and np.max(np.abs(m.y - ETA)) < 1e-12


def _shock_exact(xi, eta, alpha):
    """Exact map of section 3.2.1 (xstuff, ystuff), computed independently of otmesh.

    With s = x + y = sqrt(2) x' and sigma = xi + eta, equidistribution along e1 gives
    S(s) = theta sigma, S(s) = s + sum_k [tanh(alpha (s - k)) + tanh(alpha k)], theta = 3
    (the periodic sum makes S(s + 1) = S(s) + 3 exactly); e2 components are unchanged.
    """
    sigma = xi + eta
    target = 3.0 * sigma
    ks = np.arange(-4, 7)

    def S(s):
        return s + np.sum(np.tanh(alpha * (s[..., None] - ks)) + np.tanh(alpha * ks), axis=-1)

    lo, hi = np.full_like(sigma, -1.0), np.full_like(sigma, 3.0)
    for _ in range(200):  # bisection to machine precision (S is strictly increasing)
        mid = 0.5 * (lo + hi)
        below = S(mid) < target
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    s = 0.5 * (lo + hi)
    return xi + 0.5 * (s - sigma), eta + 0.5 * (s - sigma)


def test_periodic_shock_second_order():
    # n = 64, 128, 256 nodes (h = 1/63, 1/127, 1/255). The error is all along e1 (the shock
    # normal); it is largest at the shock's edges, where the mesh spacing changes from 3h/51 to
    # 3h across a few nodes, so the max-norm order is still pre-asymptotic at n = 64 (about 1.6)
    # and reaches 1.8 from n = 256 on; the RMS node error is second order from n = 64.
    rho = otmesh.densities.linear_shock(alpha=50, direction=(1, 1))
    rms, mx, hs = [], [], []
    for n in (64, 128, 256, 512):
        m = otmesh.solve(rho, n=n, domain=UNIT, bc="periodic")
        assert_untangled(m)
        XI, ETA = np.meshgrid(m.xi, m.eta, indexing="ij")
        xe, ye = _shock_exact(XI, ETA, 50.0)
        err = np.hypot(m.x - xe, m.y - ye)
        rms.append(np.sqrt(np.mean(err**2)))
        mx.append(err.max())
        hs.append(1.0 / (n - 1))
        # theta = 3 exactly for the periodic sum; m.theta is 3 x 3 Gauss quadrature on the
        # adapted cells (error ~1e-5 at n = 64), and the discrete theta_h converges to it
        assert m.theta == pytest.approx(3.0, abs=3e-5)
        assert m.theta_h == pytest.approx(3.0, rel=2e-2)
    hs = np.array(hs)
    order_rms = np.log(np.array(rms[:-1]) / rms[1:]) / np.log(hs[:-1] / hs[1:])
    order_max = np.log(np.array(mx[:-1]) / mx[1:]) / np.log(hs[:-1] / hs[1:])
    print("periodic shock: rms", rms, "orders", order_rms, "; max", mx, "orders", order_max)
    assert np.all(order_rms[:2] >= 1.8), order_rms  # n = 64 -> 128 -> 256
    assert order_max[2] >= 1.8, order_max  # n = 256 -> 512


def _front_exact(xi, alpha, beta):
    """x + (alpha/beta)(tanh(beta(x - 1/2)) + tanh(beta/2)) = theta xi, by bisection."""
    theta = 1 + 2 * alpha / beta * np.tanh(beta / 2)
    lo, hi = np.zeros_like(xi), np.ones_like(xi)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        below = mid + alpha / beta * (np.tanh(beta * (mid - 0.5)) + np.tanh(beta / 2)) < theta * xi
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return 0.5 * (lo + hi), theta


@pytest.mark.parametrize("kind", ["builtin", "callable"])
def test_neumann_front_second_order(kind):
    alpha, beta = 10.0, 40.0
    if kind == "builtin":
        rho = otmesh.densities.front(alpha, beta, normal=(1, 0), offset=0.5)
    else:
        def rho(x, y):
            return 1 + alpha / np.cosh(beta * (x - 0.5)) ** 2  # gradient by finite differences
    errors = []
    for cells in (64, 128, 256):  # at 32 cells the front (width 1/40) is still pre-asymptotic
        m = otmesh.solve(rho, n=cells + 1, domain=UNIT, bc="neumann")
        assert_untangled(m)
        xe, theta = _front_exact(m.xi, alpha, beta)
        XI, ETA = np.meshgrid(m.xi, m.eta, indexing="ij")
        errors.append(max(np.max(np.abs(m.x - xe[:, None])), np.max(np.abs(m.y - ETA))))
        assert m.theta == pytest.approx(theta, rel=1e-6)
    orders = observed_orders(errors)
    print(kind, "front: errors", errors, "orders", orders)
    assert np.all(orders >= 1.8), orders


def test_mixed_bc_rectangle_matches_1d_map():
    # periodic in x, Neumann in y, aspect ratio 2, nx != ny: a front in y has the 1-D exact map
    alpha, beta = 10.0, 40.0
    errors = []
    for cells in (64, 128):
        m = otmesh.solve(
            otmesh.densities.front(alpha, beta, normal=(0, 1), offset=0.5),
            n=(cells + 1, cells + 1 + cells // 2), domain=((0.0, 2.0), (0.0, 1.0)),
            bc=("periodic", "neumann"),
        )
        assert_untangled(m)
        ye, _ = _front_exact(m.eta, alpha, beta)
        XI, _ = np.meshgrid(m.xi, m.eta, indexing="ij")
        errors.append(max(np.max(np.abs(m.y - ye[None, :])), np.max(np.abs(m.x - XI))))
    assert observed_orders(errors)[0] >= 1.8, errors


def test_two_orthogonal_shocks_converge():
    # section 3.2.2: rho = rho1(x') rho2(y'); theta = theta1 theta2 = 3 * 1.8 = 5.4
    rho = otmesh.densities.product(
        otmesh.densities.linear_shock(50, direction=(1, 1)),
        otmesh.densities.linear_shock(10, 25, direction=(1, -1)),
    )
    m = otmesh.solve(rho, n=97, domain=UNIT, bc="periodic")
    assert_untangled(m)
    assert m.theta == pytest.approx(3.0 * 1.8, rel=1e-6)
