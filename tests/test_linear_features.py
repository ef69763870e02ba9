"""otmesh.exact.linear_features (section 3): the exact map against closed forms and an independent
bisection, its geometry, and the numerical solver converging to it at second order."""

import math

import numpy as np
import pytest

import otmesh
from conftest import UNIT, assert_untangled
from otmesh import exact

SQ2 = math.sqrt(2.0)


def _R1_closed(xp, alpha=50.0):
    """R1 of section 3.2.1 as printed: x' + (1/sqrt2) sum_n [tanh(50(sqrt2 x' - n)) - tanh(-50 n)]."""
    n = np.arange(-6, 8)
    return xp + np.sum(np.tanh(alpha * (SQ2 * np.asarray(xp)[..., None] - n)) - np.tanh(-alpha * n), axis=-1) / SQ2


def _map_by_bisection(xi, eta, alpha=50.0):
    """x(xi) of section 3.2.1 computed without otmesh: bisection on the closed-form R1."""
    target = 3.0 * (xi + eta) / SQ2
    lo, hi = np.full_like(target, -2.0), np.full_like(target, 3.0)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        below = _R1_closed(mid, alpha) < target
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    xp = 0.5 * (lo + hi)
    yp = (-xi + eta) / SQ2  # rho2 = 1: y' = eta'
    return (xp - yp) / SQ2, (xp + yp) / SQ2


@pytest.fixture(scope="module")
def shock1():
    return exact.linear_features(exact.periodic_shock(50.0), direction=(1, 1))


@pytest.fixture(scope="module")
def shocks2():
    return exact.linear_features(exact.periodic_shock(50.0), exact.periodic_shock(10.0, 25.0), direction=(1, 1))


def test_R1_matches_closed_form_and_inverts(shock1):
    s = np.linspace(-1.0, 2.0, 20001)
    R = shock1.R1(s)
    # the adaptive Chebyshev integral against the printed closed form: rounding level (R ~ 10)
    assert np.max(np.abs(R - _R1_closed(s))) < 1e-13
    assert np.all(np.diff(R) > 0)  # strictly increasing (rho1 > 0)
    back = shock1.R1_inv(R)
    assert np.max(np.abs(back - s)) < 1e-13  # inverse to rounding: x' = R1^{-1}(R1(x'))
    v = np.linspace(-3.0, 6.0, 10001)
    assert np.all(np.diff(shock1.R1_inv(v)) >= 0)  # monotone inverse
    # theta1 = 3 + O(exp(-50)) (the images make it exact), R1(x' + L) = R1(x') + theta1 L
    assert shock1.theta1 == pytest.approx(3.0, rel=1e-14)
    assert shock1.theta2 == 1.0


def test_map_against_independent_bisection(shock1):
    XI, ETA = np.meshgrid(np.linspace(0, 1, 41), np.linspace(0, 1, 41), indexing="ij")
    x, y = shock1.map(XI, ETA)
    xb, yb = _map_by_bisection(XI, ETA)
    assert max(np.abs(x - xb).max(), np.abs(y - yb).max()) < 1e-13


def test_two_shocks_theta_and_periodicity(shocks2):
    # theta2 = 1 + (10/25)(2/sqrt2)/(1/sqrt2)... = 1.8 + O(exp(-25)); theta = 5.4 (`theta1` lemma)
    assert shocks2.theta2 == pytest.approx(1.8, rel=1e-10)
    assert shocks2.theta == pytest.approx(5.4, rel=1e-10)
    xi, eta = np.random.default_rng(0).random((2, 200))
    x0, y0 = shocks2.map(xi, eta)
    for dxi, deta in ((1, 0), (0, 1), (1, -1)):  # x(xi + k) = x(xi) + k on the periodic square
        x1, y1 = shocks2.map(xi + dxi, eta + deta)
        assert np.max(np.abs(x1 - x0 - dxi)) < 1e-12 and np.max(np.abs(y1 - y0 - deta)) < 1e-12


def test_jacobian_metric_and_skewness(shocks2):
    xi, eta = np.random.default_rng(1).random((2, 300)) * 0.9 + 0.05
    J = shocks2.jacobian(xi, eta)
    # J against central differences of the map (h = 1e-6: error ~ h^2 |x'''| + eps/h ~ 1e-8 relative
    # on these features, whose Jacobian entries vary on a scale ~1/50)
    h = 1e-6
    xp, yp = shocks2.map(xi + h, eta)
    xm, ym = shocks2.map(xi - h, eta)
    xq, yq = shocks2.map(xi, eta + h)
    xr, yr = shocks2.map(xi, eta - h)
    Jfd = np.stack([np.stack([(xp - xm), (xq - xr)], -1), np.stack([(yp - ym), (yq - yr)], -1)], -2) / (2 * h)
    assert np.max(np.abs(J - Jfd)) < 1e-5 * np.max(np.abs(J))
    # Monge-Ampere itself: rho(x(xi)) det J = theta (`MAls`)
    x, y = shocks2.map(xi, eta)
    assert np.max(np.abs(shocks2.rho(x, y) * np.linalg.det(J) / shocks2.theta - 1)) < 1e-13
    # J symmetric with eigenvectors e1, e2 (`jacex34`)
    assert np.allclose(J, np.swapaxes(J, -1, -2), atol=1e-15)
    l1, l2 = shocks2.eigenvalues(xi, eta)
    assert np.allclose(J @ shocks2.e1, l1[:, None] * shocks2.e1, rtol=1e-13, atol=1e-15)
    assert np.allclose(J @ shocks2.e2, l2[:, None] * shocks2.e2, rtol=1e-13, atol=1e-15)
    # M = theta J^-T J^-1 (`eqal4a`), eigenvalues mu_i = theta / lambda_i^2 (`spotty2`)
    M = shocks2.metric(xi, eta)
    Ji = np.linalg.inv(J)
    assert np.allclose(M, shocks2.theta * np.swapaxes(Ji, -1, -2) @ Ji, rtol=1e-12)
    assert np.allclose(np.linalg.det(M), (shocks2.rho(x, y)) ** 2, rtol=1e-12)  # det M = rho^2
    Q = shocks2.skewness(xi, eta)
    JtJ = np.swapaxes(J, -1, -2) @ J
    assert np.allclose(Q, np.trace(JtJ, axis1=-2, axis2=-1) / (2 * np.sqrt(np.linalg.det(JtJ))), rtol=1e-12)  # `qske`
    assert Q.min() >= 1.0


def test_paper_values_of_section_3_2(shock1, shocks2):
    # 3.2.1: on the shock lambda1 = 3/51, Q_s = 8.529; off it lambda1 = 3, Q_s = 1.667 (printed digits)
    L = shock1.period
    assert float(shock1.skewness(0.0, 0.0)) == pytest.approx(0.5 * (17 + 1 / 17), rel=1e-12)
    assert round(float(shock1.skewness(0.0, 0.0)), 3) == 8.529
    mid = L / 2 * shock1.e1  # xi' = L/2 maps to x' = L/2 (R1(L/2) = theta1 L/2 by symmetry): midway between shocks
    assert round(float(shock1.skewness(*mid)), 3) == 1.667
    # 3.2.2's four regions at the exact rho values: 15.31 (printed truncated: exact 15.316), 9.19, 1.57, 1.13
    q1 = [float(shocks2.rho1(v)) for v in (0.0, L / 2)]
    q2 = [float(shocks2.rho2(v)) for v in (0.0, L / 2)]
    qs = lambda i, j: (
        0.5 * (shocks2.theta1 * q2[j] / (shocks2.theta2 * q1[i]) + shocks2.theta2 * q1[i] / (shocks2.theta1 * q2[j]))
    )
    assert math.floor(qs(0, 1) * 100) / 100 == 15.31
    assert round(qs(1, 0), 2) == 9.19 and round(qs(0, 0), 2) == 1.57 and round(qs(1, 1), 2) == 1.13


def _errors_against(lf, rho, sizes, points=1):
    # one scheme for every n (auto sampling would average rho on the coarser of these grids only)
    rms, mx = [], []
    for n in sizes:
        m = otmesh.solve(rho, n=n, domain=UNIT, bc="periodic", density_points=points)
        assert_untangled(m)
        XI, ETA = np.meshgrid(m.xi, m.eta, indexing="ij")
        xe, ye = lf.map(XI, ETA)
        err = np.hypot(m.x - xe, m.y - ye)
        rms.append(np.sqrt(np.mean(err**2)))
        mx.append(err.max())
    h = 1.0 / (np.array(sizes) - 1.0)
    o_rms = np.log(np.array(rms[:-1]) / rms[1:]) / np.log(h[:-1] / h[1:])
    o_max = np.log(np.array(mx[:-1]) / mx[1:]) / np.log(h[:-1] / h[1:])
    return o_rms, o_max, rms, mx


def test_solver_converges_to_single_shock_at_second_order(shock1):
    # n = 64, 128, 256, 512 nodes. The error lies along e1 and peaks at the shock's edges, where the
    # spacing changes from 3h/51 to 3h across a few nodes: the max-norm order is pre-asymptotic at
    # n = 64 (~1.6) and reaches 1.8 from n = 256; the RMS error is second order from n = 64.
    o_rms, o_max, rms, mx = _errors_against(shock1, shock1.density(), (64, 128, 256, 512))
    print("single shock: rms", rms, o_rms, "max", mx, o_max)
    assert np.all(o_rms[:2] >= 1.8), o_rms
    assert o_max[2] >= 1.8, o_max


def test_solver_converges_to_two_shocks_at_second_order(shocks2):
    o_rms, o_max, rms, mx = _errors_against(shocks2, shocks2.density(), (64, 128, 256))
    print("two shocks: rms", rms, o_rms, "max", mx, o_max)
    assert np.all(o_rms >= 1.8), o_rms


def test_dual_cell_means_converge_to_two_shocks_at_second_order(shocks2):
    # the averaged scheme (density_points=3) is more accurate on the coarsest grid (rms 2.0e-3
    # against 2.2e-3 at n = 64), so its observed order rises later: 1.69, 1.79, 1.88 measured for
    # n = 64 .. 512, towards 2
    o_rms, o_max, rms, mx = _errors_against(shocks2, shocks2.density(), (64, 128, 256, 512), 3)
    print("two shocks, dual-cell means: rms", rms, o_rms, "max", mx, o_max)
    assert np.all(o_rms >= 1.6) and np.all(np.diff(o_rms) > 0) and o_rms[-1] >= 1.85, o_rms


def test_other_direction_and_callable_profile():
    # direction (2, -1): period L = 1/sqrt5; a smooth callable rho1 of that period and a built-in
    # rho2; the solver's mesh converges to the exact one at second order
    L = 1 / math.sqrt(5)
    rho1 = exact.from_callable(lambda s: 1.0 + 0.8 * np.cos(2 * np.pi * s / L) ** 2)
    lf = exact.linear_features(rho1, exact.periodic_shock(3.0, 8.0, period=L), direction=(2, -1))
    assert lf.theta1 == pytest.approx(1.4, rel=1e-13)  # mean of 1 + 0.8 cos^2 = 1.4
    o_rms, o_max, rms, mx = _errors_against(lf, lf.density(), (33, 65, 129))
    print("(2,-1): rms", rms, o_rms, "max", mx, o_max)
    assert np.all(o_rms >= 1.8) and np.all(o_max >= 1.7), (o_rms, o_max)


def test_bad_input():
    with pytest.raises(ValueError, match="lattice direction"):
        exact.linear_features(exact.periodic_shock(50), direction=(1, 0.5))
    with pytest.raises(ValueError, match="lattice direction"):
        exact.linear_features(exact.periodic_shock(50), direction=(1, math.sqrt(2)))
    with pytest.raises(ValueError, match=r"\(0, 0\)"):
        exact.linear_features(exact.periodic_shock(50), direction=(0, 0))
    with pytest.raises(ValueError, match="must repeat every L"):
        exact.linear_features(exact.periodic_shock(50, period=0.3), direction=(1, 1))
    with pytest.raises(ValueError, match="not periodic"):
        exact.linear_features(lambda s: 1 + s**2, direction=(1, 0))
    with pytest.raises(ValueError, match="finite and > 0"):
        exact.linear_features(lambda s: np.cos(2 * np.pi * s), direction=(1, 0))
    with pytest.raises(ValueError, match="amplitude must be > -1"):
        exact.periodic_shock(-2.0)

    class Boom(Exception):
        pass

    def bad(s):
        raise Boom("from the user's rho1")

    with pytest.raises(Boom):
        exact.linear_features(bad, direction=(1, 0))
