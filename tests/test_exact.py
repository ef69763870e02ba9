"""The solver against exact solutions: identity, a 1-D front with Neumann conditions, and a mixed
periodic/Neumann rectangle. (The linear features of section 3 are in test_linear_features.py.)"""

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
            n=(cells + 1, cells + 1 + cells // 2),
            domain=((0.0, 2.0), (0.0, 1.0)),
            bc=("periodic", "neumann"),
        )
        assert_untangled(m)
        ye, _ = _front_exact(m.eta, alpha, beta)
        XI, _ = np.meshgrid(m.xi, m.eta, indexing="ij")
        errors.append(max(np.max(np.abs(m.y - ye[None, :])), np.max(np.abs(m.x - XI))))
    assert observed_orders(errors)[0] >= 1.8, errors
