"""otmesh.exact.radial (section 4): the radial ODE solved exactly in d dimensions, Lemma 4.1's
geometry, section 4.1's asymptotics, and the square's Neumann solve against the disc solution."""

import math

import numpy as np
import pytest

import otmesh
from otmesh import exact

PAPER_CASES = [(10.0, 200.0, 0.0), (50.0, 100.0, 0.0), (10.0, 200.0, 0.25), (50.0, 100.0, 0.25)]
HARD_CASES = [(1e3, 1e4, 0.25), (1e3, 1e4, 0.0), (1e3, 1e4, 0.49)]  # alpha1 up to 1e3, alpha2 up to 1e4


def _FR_stable(R, a1, a2, a):
    """Left side of `FR`: R^2 + alpha_r [tanh(alpha2 (R^2 - a^2)) + tanh(alpha2 a^2)], written as
    R^2 + alpha_r sinh(alpha2 R^2) / (cosh(alpha2 (R^2 - a^2)) cosh(alpha2 a^2)) so that the two
    tanh terms do not cancel for small R (the identity tanh u + tanh v = sinh(u+v)/(cosh u cosh v))."""
    u, v = a2 * (R**2 - a * a), a2 * a * a
    with np.errstate(over="ignore", invalid="ignore"):
        t = np.sinh(a2 * R**2) / (np.cosh(u) * np.cosh(v))
    t = np.where(np.isfinite(t), t, np.tanh(u) + np.tanh(v))  # large arguments: no cancellation
    return R**2 + (a1 / a2) * t


@pytest.mark.parametrize("a1,a2,a", PAPER_CASES + HARD_CASES)
def test_2d_map_solves_closed_form_FR(a1, a2, a):
    sol = exact.radial(exact.rho_sech(a1, a2, a), 0.5, 0.5)
    theta = _FR_stable(np.array(0.5), a1, a2, a) / 0.25  # `theta` from FR at the boundary
    assert sol.theta == pytest.approx(float(theta), rel=1e-14)
    r = np.linspace(0.0, 0.5, 200001)
    R = sol.R(r)
    # F(R(r)) = theta r^2 at every sample (also r -> 0), to rounding: the residual is bounded by
    # 1e-14 times theta r^2 (rounding of F, summed over panels) plus 2 R^2 rho(R) = R dF/dR (one
    # rounding of R moves F by that much; it dominates on steep features such as alpha2 = 1e4)
    k = r > 0
    dF = np.abs(_FR_stable(R[k], a1, a2, a) - theta * r[k] ** 2)
    # (alpha2 = 1e4: rho itself is computable only to ~alpha2 a^2 eps ~ 1e-13 relative, since
    # R^2 - a^2 rounds before the sech^2)
    tol = 1e-14 if a2 <= 200 else 1e-13
    assert np.max(dF / (theta * r[k] ** 2 + 2 * R[k] ** 2 * sol.rho(R[k]))) < tol
    assert R[0] == 0.0 and R[-1] == pytest.approx(0.5, rel=1e-14)  # boundary to boundary
    assert np.all(np.diff(R) > 0)  # strictly monotone


# 8th-order central differences: with step 1e-4 the truncation error is ~1e-12 on these features
_W8 = np.array([1 / 280, -4 / 105, 1 / 5, -4 / 5, 0, 4 / 5, -1 / 5, 4 / 105, -1 / 280])


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("a1,a2,a", PAPER_CASES)
def test_differential_form_radMA_holds_to_1e10(dim, a1, a2, a):
    # rho(R) (R/r)^(d-1) dR/dr = theta (`radMA`, n-D) with dR/dr by finite differences of the
    # returned R(r) -- independent of how otmesh computes R
    sol = exact.radial(exact.rho_sech(a1, a2, a), 0.5, 0.5, dim=dim)
    r = np.linspace(1e-3, 0.499, 4001)
    step = 1e-4
    Rs = sol.R(r[:, None] + step * np.arange(-4, 5)[None, :])
    dR = Rs @ _W8 / step
    R = Rs[:, 4]
    res = sol.rho(R) * (R / r) ** (dim - 1) * dR / sol.theta - 1
    assert np.max(np.abs(res)) < 1e-10


@pytest.mark.parametrize("dim", [1, 2, 3, 5])
@pytest.mark.parametrize("a1,a2,a", [(50.0, 100.0, 0.25), (1e3, 1e4, 0.25)])
def test_integral_form_radMA2nd_against_quadrature(dim, a1, a2, a):
    # int_0^R rho s^(d-1) ds = theta r^d / d with the integral done by scipy's adaptive quad
    from scipy.integrate import quad

    sol = exact.radial(exact.rho_sech(a1, a2, a), 0.5, 0.5, dim=dim)

    def rho(s):  # sech^2 z = 4 e^{-2|z|} / (1 + e^{-2|z|})^2, no overflow
        e = np.exp(-2 * abs(a2 * (s * s - a * a)))
        return (1 + a1 * 4 * e / (1 + e) ** 2) * s ** (dim - 1)

    for r in (0.05, 0.2, 0.27, 0.3, 0.45, 0.5):
        R = float(sol.R(r))
        integral = quad(rho, 0, R, points=[a] if 0 < a < R else None, epsabs=0, epsrel=1e-13, limit=500)[0]
        assert integral == pytest.approx(sol.theta * r**dim / dim, rel=1e-11)


def test_dim_1_is_the_1d_equidistribution_of_section_3():
    # in 1-D the radial relation is R1(x') = theta1 xi', the same as the linear features' map
    prof = exact.periodic_shock(5.0, 10.0, period=1.0)
    lf = exact.linear_features(prof, direction=(1, 0))
    sol = exact.radial(prof, 1.0, 1.0, dim=1)
    s = np.linspace(0, 1, 1001)
    assert sol.theta == pytest.approx(lf.theta1, rel=1e-14)
    assert np.max(np.abs(sol.R(s) - lf.R1_inv(lf.theta1 * s))) < 1e-14


@pytest.mark.parametrize("a1,a2,a", PAPER_CASES)
def test_lemma_4_1_geometry(a1, a2, a):
    sol = exact.radial(exact.rho_sech(a1, a2, a), 0.5, 0.5)
    rng = np.random.default_rng(2)
    xi, eta = rng.uniform(-0.45, 0.45, (2, 400))
    J = sol.jacobian(xi, eta)
    h = 1e-6  # central differences of the map: error ~1e-7 relative here
    xp, yp = sol.map(xi + h, eta)
    xm, ym = sol.map(xi - h, eta)
    xq, yq = sol.map(xi, eta + h)
    xr, yr = sol.map(xi, eta - h)
    Jfd = np.stack([np.stack([xp - xm, xq - xr], -1), np.stack([yp - ym, yq - yr], -1)], -2) / (2 * h)
    assert np.max(np.abs(J - Jfd)) < 1e-5 * np.abs(J).max()
    # eigenvectors e1 = xi/r (radial), e2 tangential (`eigvecgen`); eigenvalues R', R/r (`eigvalgen`)
    r = np.hypot(xi, eta)
    e1 = np.stack([xi, eta], -1) / r[:, None]
    e2 = np.stack([-eta, xi], -1) / r[:, None]
    l1, l2 = sol.eigenvalues(r)
    assert np.allclose(np.einsum("kij,kj->ki", J, e1), l1[:, None] * e1, rtol=1e-12, atol=1e-14)
    assert np.allclose(np.einsum("kij,kj->ki", J, e2), l2[:, None] * e2, rtol=1e-12, atol=1e-14)
    # Monge-Ampere: rho(x) det J = theta; Q_s (`2dqs`) from qske; det M = rho^2 (`MT41`)
    x, y = sol.map(xi, eta)
    rho = sol.rho(np.hypot(x, y))
    assert np.max(np.abs(rho * np.linalg.det(J) / sol.theta - 1)) < 1e-12
    JtJ = np.swapaxes(J, -1, -2) @ J
    qs = np.trace(JtJ, axis1=1, axis2=2) / (2 * np.sqrt(np.linalg.det(JtJ)))
    assert np.allclose(sol.skewness(r), qs, rtol=1e-10)
    M = sol.metric(xi, eta)
    assert np.allclose(np.linalg.det(M), rho**2, rtol=1e-10)
    # the centre: isotropic with scale (theta / rho(0))^(1/2)
    l10, l20 = sol.eigenvalues(np.array([0.0]))
    assert l10[0] == l20[0] == pytest.approx(math.sqrt(sol.theta / float(sol.rho(0.0))), rel=1e-13)


def test_outer_asymptotics_hold_away_from_the_feature_only():
    sol = exact.radial(exact.rho_sech(10.0, 200.0, 0.25), 0.5, 0.5)
    # theteqn with the exact gamma is an identity: theta = (R*^2 + gamma) / r*^2
    bv = sol.boundary_values()
    assert bv["theta"] == pytest.approx(sol.theta, rel=1e-14)
    # boundary eigenvalues: lambda1 = theta / rho(R*) = theta up to sech^2(37.5) ~ 1e-32; lambda2 = 1
    l1, l2 = sol.eigenvalues(np.array([0.5]))
    assert l1[0] == pytest.approx(bv["lambda1"], rel=1e-13) and l2[0] == pytest.approx(bv["lambda2"], rel=1e-13)
    assert float(sol.skewness(0.5)) == pytest.approx(bv["qs"], rel=1e-13) == pytest.approx(bv["qs_thet"], rel=1e-13)
    # bigmesh / lameqn / radskew: exact (to the exponentially small sech^2 tail) once R >> a ...
    r_out = np.linspace(0.42, 0.5, 9)
    assert np.max(np.abs(sol.outer_R(r_out) / sol.R(r_out) - 1)) < 1e-9
    assert np.max(np.abs(sol.outer_skewness(r_out) / sol.skewness(r_out) - 1)) < 1e-8
    # ... and wrong on and inside the ring (R ~ a = 0.25 is where r ~ 0.29)
    r_in = np.linspace(0.15, 0.29, 8)
    with np.errstate(invalid="ignore"):
        bad = np.abs(np.nan_to_num(sol.outer_R(r_in), nan=0.0) / sol.R(r_in) - 1)
    assert bad.min() > 1e-2
    # the inner region: R ~ sqrt(theta) r where rho ~ 1 (`innerc`)
    assert float(sol.R(0.05)) == pytest.approx(float(sol.inner_R(0.05)), rel=1e-4)


def test_paper_numbers_of_section_4_3():
    # theta and Q_s at the boundary for r* = R* = 1/2 (`theteqn`, `boundthet`), to the printed digits
    th = {}
    for (a1, a2, a), (theta_p, qsb_p) in zip(PAPER_CASES, [(1.2, 61 / 60), (3.0, 5 / 3), (1.4, 1.05), (5.0, 2.6)]):
        sol = exact.radial(exact.rho_sech(a1, a2, a), 0.5, 0.5)
        th[(a1, a2, a)] = sol
        assert round(sol.theta, 1) == theta_p
        qs_b = float(sol.skewness(0.5))
        if qsb_p == 1.05:
            assert math.floor(qs_b * 100) / 100 == 1.05  # exact 1.0571: the paper truncates
        else:
            assert qs_b == pytest.approx(qsb_p, abs=5e-3 if qsb_p == 2.6 else 1e-10)
    # the maxima of Q_s (exact). a = 0, (50, 100): 6.508 at R = 0.190 (the paper's 4.4 gives 6.5;
    # its estimate qsmax gives 6.8), stretched radially ~13 times
    mx = th[(50.0, 100.0, 0.0)].qs_max()
    assert round(mx["qs"], 1) == 6.5 and round(mx["stretch"]) == 13 and 0.18 < mx["R"] < 0.2
    # a = 0.25, (50, 100): 5.1 just outside the ring (R > a), radially stretched
    mx = th[(50.0, 100.0, 0.25)].qs_max()
    assert round(mx["qs"], 1) == 5.1 and mx["R"] > 0.25 and mx["stretch"] > 1
    # a = 0.25, (10, 200): Q_s(a) = 3.1 as printed, but the maximum 3.29 is just inside the ring
    sol = th[(10.0, 200.0, 0.25)]
    mx = sol.qs_max()
    assert round(float(sol._skew_of_R(np.array([0.25]))[0][0]), 1) == 3.1
    assert 3.29 < mx["qs"] < 3.30 and 0.24 < mx["R"] < 0.25 and mx["stretch"] < 1
    # brute-force check of the maximiser on a dense sample
    R = np.linspace(0, 0.5, 400001)
    assert sol._skew_of_R(R)[0].max() <= mx["qs"] * (1 + 1e-12)


def test_square_neumann_solve_against_the_disc_solution():
    # Section 4.4: on the square [-1/2, 1/2]^2 with Neumann conditions the ring mesh differs from
    # the exact disc solution mostly near the boundary. Compare with the disc of equal area
    # (r* = R* = 1/sqrt(pi)), whose theta equals the square's up to the sech^2 tail outside it.
    a1, a2, a = 10.0, 200.0, 0.25
    rs = 1 / math.sqrt(math.pi)
    sol = exact.radial(exact.rho_sech(a1, a2, a), rs, rs)
    m = otmesh.solve(otmesh.densities.ring(a1, a2, a), n=129, domain=((-0.5, 0.5), (-0.5, 0.5)))
    assert m.theta == pytest.approx(sol.theta, rel=1e-6)
    XI, ETA = np.meshgrid(m.xi, m.eta, indexing="ij")
    r = np.hypot(XI, ETA)
    R_num = np.hypot(m.x, m.y)
    dR = np.abs(R_num - sol.R(r))
    angle = np.abs(np.arctan2(XI * m.y - ETA * m.x, XI * m.x + ETA * m.y))  # Phi - phi
    ring = r <= 0.30  # inside the ring and along it (R = a is at r = 0.29)
    near_boundary = r >= 0.45
    # measured (n = 129, unchanged at 257 and 513, so not discretisation error): 1.3e-3 inside /
    # along the ring (0.5% of a), 2.2e-2 at the boundary; angles 7e-3 rad vs 3.3e-2
    assert dR[ring].max() < 2e-3 and angle[ring].max() < 1e-2
    assert dR[near_boundary].max() > 5 * dR[ring].max()
    # Q_s at the same physical radius: 0.1% inside the ring, within 8% along it (the printed
    # Q_s = 3.1 at R = a on the square vs 3.14 exact; the square's maximum 3.41 vs 3.29)
    Q = otmesh.skewness(m)
    Qe = sol._skew_of_R(R_num)[0]
    inside, along = R_num < 0.2, (R_num >= 0.2) & (R_num < 0.3)
    assert np.max(np.abs(Q / Qe - 1)[inside]) < 2e-3
    assert np.max(np.abs(Q / Qe - 1)[along]) < 8e-2
    assert abs(Q[along].max() / sol.qs_max()["qs"] - 1) < 5e-2


def test_leaf_mesh_is_the_image_of_the_square():
    sol = exact.radial(exact.rho_sech(50.0, 100.0, 0.0), 0.5, 0.5)
    x, y = sol.mesh(61)
    assert x.shape == y.shape == (61, 61)
    # circles go to circles: a side's midpoint (r = r* = 1/2) lands on R* = 1/2 and a corner
    # (r = sqrt2/2) at R = (theta r^2 - gamma)^(1/2) = (3/2 - 1/2)^(1/2) = 1 (`bigmesh`, exact out
    # there to sech^2 tails): the corner-to-side ratio is 2 > sqrt2, the "leaf-like" image
    side, corner = math.hypot(x[0, 30], y[0, 30]), math.hypot(x[0, 0], y[0, 0])
    assert side == pytest.approx(0.5, rel=1e-14)
    assert corner == pytest.approx(float(sol.outer_R(math.sqrt(0.5))), rel=1e-12)
    assert corner / side == pytest.approx(2.0, rel=1e-8)
    # the map keeps directions: Phi = phi
    g = np.linspace(-0.5, 0.5, 61)
    XI, ETA = np.meshgrid(g, g, indexing="ij")
    k = np.hypot(XI, ETA) > 0
    assert np.allclose(np.arctan2(y, x)[k], np.arctan2(ETA, XI)[k], atol=1e-14)


def test_callable_profile_and_errors():
    # a Gaussian bump by callable: theta from the closed form of int (1 + A e^{-s^2/w^2}) s ds
    A, w = 4.0, 0.1
    sol = exact.radial(lambda s: 1 + A * np.exp(-((s / w) ** 2)), 0.5, 0.5)
    expect = (0.25 + A * w * w * (1 - math.exp(-((0.5 / w) ** 2)))) / 0.25
    assert sol.theta == pytest.approx(expect, rel=1e-14)
    with pytest.raises(ValueError, match="r_star must be > 0"):
        exact.radial(exact.rho_sech(10, 200), r_star=0.0)
    with pytest.raises(ValueError, match="R_star must be > 0"):
        exact.radial(exact.rho_sech(10, 200), R_star=-1.0)
    for bad in (0, -1, 1.5, True):
        with pytest.raises(ValueError, match="dim must be an integer >= 1"):
            exact.radial(exact.rho_sech(10, 200), dim=bad)
    with pytest.raises(ValueError, match=r"finite and > 0: .*first rho\(0\.4"):
        exact.radial(lambda s: 0.4 - s + 0 * s, 0.5, 0.5)  # rho <= 0 beyond R = 0.4
    with pytest.raises(ValueError, match="alpha1 must be > -1"):
        exact.rho_sech(-1.0, 100)
    with pytest.raises(ValueError, match="radii r must be finite and >= 0"):
        sol.R(np.array([-0.1]))

    class Boom(Exception):
        pass

    def boom(s):
        raise Boom("user's rho")

    with pytest.raises(Boom):
        exact.radial(boom)
