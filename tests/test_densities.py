"""Built-in densities against their formulas, gradients against finite differences, the
sampled density's interpolation order, and callables."""

import numpy as np
import pytest

import otmesh
from otmesh import densities as D

rng = np.random.default_rng(0)
X = rng.uniform(-0.5, 0.5, 2000)
Y = rng.uniform(-0.5, 0.5, 2000)


def sech2(z):
    return 1 / np.cosh(z) ** 2


@pytest.mark.parametrize(
    "rho, formula",
    [
        (
            D.ring(10, 200, 0.25, centre=(0.1, -0.05)),
            lambda x, y: 1 + 10 * sech2(200 * ((x - 0.1) ** 2 + (y + 0.05) ** 2 - 0.0625)),
        ),
        (D.sinusoid(20, 100), lambda x, y: 1 + 20 * sech2(100 * (y - 0.2 * np.sin(2 * np.pi * (x + 0.5))))),
        (D.front(5, 30, normal=(3, 4), offset=0.1), lambda x, y: 1 + 5 * sech2(30 * (0.6 * x + 0.8 * y - 0.1))),
        (
            D.linear_shock(50, direction=(1, 1)),
            lambda x, y: 1 + 50 * sum(sech2(50 * (x + y - k)) for k in range(-3, 4)),
        ),
    ],
)
def test_values_and_gradients(rho, formula):
    assert np.allclose(rho(X, Y), formula(X, Y), rtol=1e-13, atol=1e-13)
    gx, gy = rho.gradient(X, Y)
    h = 1e-6  # central differences: error ~ h^2 |rho'''| ~ 1e-12 * 50^3 * 50
    fx = (formula(X + h, Y) - formula(X - h, Y)) / (2 * h)
    fy = (formula(X, Y + h) - formula(X, Y - h)) / (2 * h)
    scale = np.max(np.abs(fx)) + np.max(np.abs(fy))
    assert np.max(np.abs(gx - fx)) < 1e-6 * scale
    assert np.max(np.abs(gy - fy)) < 1e-6 * scale


def test_linear_shock_paper_values_and_periodicity():
    rho = D.linear_shock(50, direction=(1, 1))
    # on the line x + y = 0 rho = 51, away from it 1 (up to exp(-50)), section 3.2.1
    assert rho(0.3, -0.3) == pytest.approx(51.0, rel=1e-14)
    assert rho(0.25, 0.25) == pytest.approx(1.0, abs=1e-15)
    assert np.allclose(rho(X + 1, Y), rho(X, Y), rtol=1e-13)
    assert np.allclose(rho(X, Y - 1), rho(X, Y), rtol=1e-13)


def test_product_rule():
    r1, r2 = D.linear_shock(50, direction=(1, 1)), D.linear_shock(10, 25, direction=(1, -1))
    p = D.product(r1, r2)
    assert np.allclose(p(X, Y), r1(X, Y) * r2(X, Y), rtol=1e-14)
    g1, g2, gp = r1.gradient(X, Y), r2.gradient(X, Y), p.gradient(X, Y)
    assert np.allclose(gp[0], g1[0] * r2(X, Y) + r1(X, Y) * g2[0], rtol=1e-12, atol=1e-9)


def test_sampled_reproduces_samples_and_is_third_order():
    def f(x, y):
        return 2 + np.sin(2 * x) * np.cos(3 * y)

    xs, ys = np.random.default_rng(1).uniform(0, 1, (2, 500))
    errs = []
    for n in (17, 33, 65):
        g = np.linspace(0, 1, n)
        vals = f(*np.meshgrid(g, g, indexing="ij"))
        rho = D.sampled(vals, ((0, 1), (0, 1)))
        G = np.meshgrid(g, g, indexing="ij")
        assert np.allclose(rho(*G), vals, rtol=1e-13)  # interpolant passes through the samples
        errs.append(np.max(np.abs(rho(xs, ys) - f(xs, ys))))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(orders > 2.7), orders  # Keys cubic convolution: third order


def test_sampled_stays_positive_for_sharp_data():
    g = np.linspace(0, 1, 21)
    vals = np.where(np.abs(g - 0.5)[:, None] < 0.03, 100.0, 1e-3) + 0 * g[None, :]
    rho = D.sampled(vals, ((0, 1), (0, 1)))
    t = np.linspace(0, 1, 2001)
    assert rho(t, 0.5 + 0 * t).min() > 0  # interpolating log(rho) cannot undershoot zero


def test_sampled_solve_close_to_analytic():
    ring = D.ring(10, 200, 0.25)
    g = np.linspace(-0.5, 0.5, 513)
    samp = D.sampled(ring(*np.meshgrid(g, g, indexing="ij")), ((-0.5, 0.5), (-0.5, 0.5)))
    m1 = otmesh.solve(ring, n=61, domain=((-0.5, 0.5), (-0.5, 0.5)))
    m2 = otmesh.solve(samp, n=61, domain=((-0.5, 0.5), (-0.5, 0.5)))
    # sampling error ~ h^3 rho''' with h = 1/512 and a feature of width 0.01: about 1e-3 relative
    assert np.max(np.abs(m1.x - m2.x)) < 2e-3


def test_callable_with_and_without_gradient_agree():
    def f(x, y):
        return 1 + 10 / np.cosh(200 * (x**2 + y**2 - 0.0625)) ** 2

    def grad(x, y):
        z = 200 * (x**2 + y**2 - 0.0625)
        d = -4000 * np.tanh(z) / np.cosh(z) ** 2 * 2
        return d * x, d * y

    dom = ((-0.5, 0.5), (-0.5, 0.5))
    m0 = otmesh.solve(D.ring(10, 200, 0.25), n=41, domain=dom)
    m1 = otmesh.solve(f, n=41, domain=dom)
    m2 = otmesh.solve(D.from_callable(f, grad), n=41, domain=dom)
    # the gradient only enters the Newton matrix, so all converge to the same discrete solution
    assert np.max(np.abs(m1.x - m0.x)) < 1e-9
    assert np.max(np.abs(m2.x - m0.x)) < 1e-9


def test_callable_called_on_whole_arrays():
    calls = []

    def f(x, y):
        calls.append(x.shape)
        return 1 + 0.5 * np.exp(-20 * (x**2 + y**2))

    m = otmesh.solve(f, n=33, domain=((-1, 1), (-1, 1)))
    assert m.converged
    # one call per residual evaluation: a few dozen calls, each on whole arrays of all nodes (of
    # the 17 x 17 or the 33 x 33 grid of nested iteration), or of all cells (the 16 x 16 centres
    # of the coarse grid's cells, where auto sampling weighs the node values' mass)
    assert len(calls) < 100
    assert all(s[0] >= 16 * 16 for s in calls)
