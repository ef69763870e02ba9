"""Property-based tests (hypothesis): over random densities, boxes, sizes and boundary conditions,
every solve either converges to a valid mesh or says honestly that it did not, and the mesh
transforms with the problem's symmetries. Examples are drawn reproducibly (derandomize) and kept
few, so that the suite stays within its time budget; bench/fuzz.py runs the long campaign."""

import math

import numpy as np
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import otmesh
from otmesh.errors import ConvergenceError

SETTINGS = settings(max_examples=12, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def problems(draw, harsh=False):
    """(density, n, domain) with features resolved on the grid (widths of 2-6 cells, heights up to
    30), or, when harsh, also under-resolved and strong ones (0.5-6 cells, heights up to 500)."""
    w = draw(st.floats(0.3, 3.0))
    h = draw(st.floats(0.3, 3.0))
    x0 = draw(st.floats(-5.0, 5.0))
    y0 = draw(st.floats(-5.0, 5.0))
    n = (draw(st.integers(17, 41)), draw(st.integers(17, 41)))
    kind = draw(st.sampled_from(["ring", "bump", "front"]))
    amp = draw(st.floats(0.5, 500.0 if harsh else 30.0))
    cx, cy = x0 + w * draw(st.floats(0.2, 0.8)), y0 + h * draw(st.floats(0.2, 0.8))
    cells = min(w / (n[0] - 1), h / (n[1] - 1))
    width = cells * draw(st.floats(0.5 if harsh else 2.0, 6.0))
    if kind == "ring":
        a = min(w, h) * draw(st.floats(0.1, 0.3))
        rho = otmesh.densities.ring(amp, 1.0 / (2 * a * width), a, centre=(cx, cy))
    elif kind == "bump":
        rho = otmesh.densities.ring(amp, 1.0 / (3 * width) ** 2, 0.0, centre=(cx, cy))
    else:
        angle = draw(st.floats(0.0, math.pi))
        normal = (math.cos(angle), math.sin(angle))
        rho = otmesh.densities.front(amp, 1.0 / width, normal, normal[0] * cx + normal[1] * cy)
    return rho, n, ((x0, x0 + w), (y0, y0 + h))


def solve_or_error(rho, n, domain, bc="neumann"):
    try:
        m = otmesh.solve(rho, n=n, domain=domain, bc=bc)
        event("converged")
        return m, True
    except ConvergenceError as e:
        assert e.result is not None
        event("ConvergenceError")
        return e.result, False


@settings(max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(problems(harsh=True))
def test_every_solve_converges_or_reports_a_valid_mesh(problem):
    rho, n, domain = problem
    m, ok = solve_or_error(rho, n, domain)
    # whatever the outcome: a valid mesh, finite, whose report describes it
    assert m.invalid_cells == 0
    assert np.all(np.isfinite(m.x)) and np.all(np.isfinite(m.y))
    assert math.isfinite(m.residual) and m.history[-1] == m.residual
    # the sides are mapped onto themselves (Neumann: the normal derivative of phi vanishes)
    (xa, xb), (ya, yb) = domain
    scale = max(abs(xa), abs(xb), abs(ya), abs(yb))
    assert np.max(np.abs(m.x[0, :] - xa)) <= 4e-16 * scale and np.max(np.abs(m.x[-1, :] - xb)) <= 4e-16 * scale
    assert np.max(np.abs(m.y[:, 0] - ya)) <= 4e-16 * scale and np.max(np.abs(m.y[:, -1] - yb)) <= 4e-16 * scale
    if ok:
        assert m.residual <= 1e-10
        # per cell the equidistribution error sums to zero (same quadrature as theta)
        e = otmesh.analysis.cell_equidistribution_error(m)
        cell = np.prod([(b - a) / (k - 1) for (a, b), k in zip(domain, m.shape)])
        area = np.prod([b - a for a, b in domain])
        assert abs(np.sum(e + 1.0) * cell / area - 1.0) < 1e-12


@SETTINGS
@given(problems())
def test_reflecting_the_density_reflects_the_mesh(problem):
    rho, n, domain = problem
    (xa, xb), _ = domain
    m, ok = solve_or_error(rho, n, domain)
    if not ok:
        return
    # theta_h (the discrete constant) and theta (quadrature of rho on the mesh) agree to the
    # discretisation error: O(h^2), a few percent for a feature 2 cells wide at 17 nodes
    assert abs(m.theta_h / m.theta - 1.0) < 0.1
    mirrored = otmesh.densities.from_callable(lambda x, y: rho(xa + xb - x, y))
    r, ok_r = solve_or_error(mirrored, n, domain)
    assert ok_r
    # x -> xa + xb - x maps the box onto itself; the optimal map commutes with it. The callable's
    # finite-difference gradient and the solver's tolerance (1e-10 in log rho) bound the
    # difference: 1e-7 of the box
    size = max(b - a for a, b in domain)
    assert np.max(np.abs(r.x[::-1, :] - (xa + xb - m.x))) < 1e-7 * size
    assert np.max(np.abs(r.y[::-1, :] - m.y)) < 1e-7 * size


@SETTINGS
@given(problems(), st.floats(1e-3, 1e3), st.floats(-10.0, 10.0), st.floats(-10.0, 10.0))
def test_translating_the_box_and_scaling_rho(problem, c, dx, dy):
    rho, n, domain = problem
    m, ok = solve_or_error(rho, n, domain)
    if not ok:
        return
    moved = ((domain[0][0] + dx, domain[0][1] + dx), (domain[1][0] + dy, domain[1][1] + dy))
    r, ok_r = solve_or_error(otmesh.densities.from_callable(lambda x, y: c * rho(x - dx, y - dy)), n, moved)
    assert ok_r
    # the same map, shifted; c changes theta only. Rounding of the shifted coordinates and the
    # callable's finite differences: 1e-7 of the box
    size = max(b - a for a, b in domain)
    assert np.max(np.abs(r.x - dx - m.x)) < 1e-7 * size
    assert np.max(np.abs(r.y - dy - m.y)) < 1e-7 * size
    assert abs(r.theta / (c * m.theta) - 1.0) < 1e-8
