"""The ring and blow-up densities of section 4 on the square [-1/2, 1/2]^2 (Neumann)."""

import numpy as np
import pytest

import otmesh
from conftest import SQUARE, assert_untangled


@pytest.fixture(scope="module")
def ring61():
    rho = otmesh.densities.ring(alpha1=10, alpha2=200, a=0.25)
    return otmesh.solve(rho, n=61, domain=SQUARE, bc="neumann")


def test_ring_theta(ring61):
    # theta = 1 + alpha1 * (pi / alpha2) (1 + tanh(alpha2 a^2)) = 1.3141593 (the feature decays
    # below 1e-30 before the square's boundary); the paper quotes 1.31416.
    exact = 1 + 10 * np.pi / 200 * (1 + np.tanh(200 * 0.25**2))
    assert ring61.theta == pytest.approx(exact, abs=5e-6)
    assert round(ring61.theta, 5) == 1.31416
    assert ring61.converged and ring61.residual <= 1e-10
    assert_untangled(ring61)


def test_ring_square_symmetry(ring61):
    # The density and the square are invariant under x -> -x, y -> -y and x <-> y, and the
    # solution is unique, so the mesh is too (up to the solver tolerance 1e-10 on F).
    x, y = ring61.x, ring61.y
    tol = 1e-9
    assert np.max(np.abs(x[::-1, :] + x)) < tol
    assert np.max(np.abs(y[::-1, :] - y)) < tol
    assert np.max(np.abs(y[:, ::-1] + y)) < tol
    assert np.max(np.abs(x.T - y)) < tol


def test_ring_skewness_profile(ring61):
    q = otmesh.skewness(ring61)
    assert q.min() >= 1 - 1e-12  # Q_s >= 1 by the AM-GM inequality
    c = 30  # centre node: J = lambda I by symmetry, so Q_s = 1
    assert q[c, c] == pytest.approx(1.0, abs=1e-9)
    # corners: J is diagonal (Neumann) with equal entries (x <-> y symmetry), so Q_s = 1
    for i, j in [(0, 0), (0, -1), (-1, 0), (-1, -1)]:
        assert q[i, j] == pytest.approx(1.0, abs=1e-9)
    # Section 4.2: inside the ring the mesh is isotropic (Q_s ~ 1), the maximum is on the ring
    # (radially symmetric value 3.1 at R = a), and the paper's 60 x 60 numerical values are
    # 3.1 at (a, 0), 3.3 at (a, a)/sqrt(2) and 1.2 at (1/2, 0). They are read off a coarse
    # mesh, so allow 10%.
    R = np.hypot(ring61.x, ring61.y)
    inside = R < 0.15
    assert q[inside].max() < 1.1
    axis = q[:, c]
    k = int(np.argmax(axis[c:])) + c
    assert R[k, c] == pytest.approx(0.25, abs=0.02)
    assert axis[k] == pytest.approx(3.1, rel=0.1)
    diag = np.array([q[i, i] for i in range(61)])
    kd = int(np.argmax(diag[c:])) + c
    assert R[kd, kd] == pytest.approx(0.25, abs=0.02)
    assert diag[kd] == pytest.approx(3.3, rel=0.1)
    assert axis[-1] == pytest.approx(1.2, rel=0.1)


@pytest.mark.parametrize(
    "name, rho",
    [
        ("ring", otmesh.densities.ring(alpha1=10, alpha2=200, a=0.25)),
        ("blowup", otmesh.densities.blowup(alpha1=50, alpha2=100)),
    ],
)
def test_newton_steps_do_not_grow_with_n(name, rho):
    # Nested iteration: the finest grid starts from the interpolated coarser solution, so its
    # Newton steps stay bounded (they fall, as the interpolation error falls with h^2).
    steps = {}
    for n in (33, 65, 129, 257, 513, 1025):
        m = otmesh.solve(rho, n=n, domain=SQUARE, bc="neumann", rtol=1e-10)
        assert m.converged and m.residual <= 1e-10
        assert_untangled(m)
        steps[n] = m.iterations
    print(name, "finest-grid Newton steps:", steps)
    assert max(steps[n] for n in (257, 513, 1025)) <= steps[129]
    assert steps[1025] <= 6
