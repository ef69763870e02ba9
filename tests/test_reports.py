"""A solve's report describes the mesh it returns, converged or not (issue 10, "honest reports")."""

import numpy as np
import pytest

import otmesh
from otmesh.errors import ConvergenceError

# A strong, off-centre bump on an odd-sized box (the reproducer of issue 10). Before, plain Newton
# failed on every grid, continuation in the strength needed about 140 Newton steps on the finest
# grid, and the solve reported residual = inf and an invalid mesh, dropping the iterate that had
# reached 1e-12 at full strength. Then (auto sampling averaging rho, the far-field Jacobian
# upwinded) plain Newton converged at rtol 1e-10 in 24 finest-grid steps; now (grids inserted
# between those of nested iteration, tests/test_grid_continuation.py) in 7, to 2.5e-13. A budget
# of 8 steps a grid (the coarsest needs 14) ends unconverged: the failure path.
HARD = dict(
    rho=otmesh.densities.ring(343.4, 10.97, 0.0, centre=(1.41, 0.5308)),
    n=64,
    domain=((0.0, 1.846), (0.0, 1.846)),
    rtol=1e-12,
    max_iterations=8,
)


def recomputed_residual(m) -> float:
    """max |log rho_h + log det J - log theta_h| from the returned mesh (J from phi in numpy)
    and rho as the solve sampled it (node values, or dual-cell means: tests/test_density_points.py
    checks those against numpy)."""
    J = m.jacobian
    det = np.linalg.det(J)
    rho = m.density(*m.nodes) if m.report.density_points == 1 else m.report.rho_h
    return float(np.max(np.abs(np.log(rho) + np.log(det) - np.log(m.theta_h))))


def test_unconverged_result_is_a_valid_mesh_with_its_own_residual():
    m = otmesh.solve(**HARD, check=False)
    assert not m.converged
    # the returned iterate is a mesh: every corner Jacobian of every cell positive
    assert m.invalid_cells == 0
    assert np.isfinite(m.residual)
    # the reported residual is the returned mesh's, to the rounding level the report states:
    # this mesh is nearly degenerate (det J ~ 1e-6 where J11 J22 ~ 3e-3), so the rounding of
    # J (eps |phi| / h^2) moves log det by that over det; the stated level includes the factor
    assert abs(m.residual - recomputed_residual(m)) <= m.report.rounding_level
    # and the history ends there
    assert m.history[-1] == m.residual


def test_convergence_error_describes_the_mesh_it_carries():
    with pytest.raises(ConvergenceError) as info:
        otmesh.solve(**HARD)
    err = info.value
    assert err.result is not None
    assert err.result.invalid_cells == 0
    assert err.history[-1] == err.result.residual
    assert abs(err.result.residual - recomputed_residual(err.result)) <= err.result.report.rounding_level


def allowance(cap: int, level, finest) -> int:
    """The Newton steps a grid may take: cap on the finest grid, min(k, 4) times as many on a grid
    with k times fewer nodes (about the same work), 3/4 of that on a grid inserted between two of
    nested iteration's (HARD's nested grids have 17, 33 and 64 nodes a side)."""
    k = min(4.0, max(1.0, np.prod(finest.nodes) / np.prod(level.nodes)))
    share = 1.0 if level.nodes[0] in (17, 33, 64) else 0.75
    return max(1, int(k * share * cap))


@pytest.mark.parametrize("cap", [1, 3, 8])  # the coarsest grid converges in 14 steps (measured)
def test_max_iterations_caps_every_grid(cap):
    m = otmesh.solve(HARD["rho"], n=HARD["n"], domain=HARD["domain"], max_iterations=cap, check=False)
    assert not m.converged
    # continuation included: no grid takes more Newton steps than allowed, and the finest grid
    # exactly cap (it ran out)
    finest = m.levels[-1]
    assert all(level.newton_iterations <= allowance(cap, level, finest) for level in m.levels)
    assert m.iterations <= cap
    # the coarsest grid (17^2, 14 times fewer nodes than 64^2) gets 4 cap: with cap 1 or 3 it
    # runs out there too (it needs 14)
    assert m.levels[0].nodes == [17, 17] and m.levels[0].newton_iterations == min(14, 4 * cap)


def test_the_reproducer_converges_without_continuation():
    args = {k: v for k, v in HARD.items() if k != "max_iterations"}
    # rtol 1e-12, near this mesh's rounding level (eps |psi| / h^2): 7 finest-grid steps to 2.5e-13
    # (measured), from a grid inserted below it
    m = otmesh.solve(**args, check=False)
    assert m.converged and m.residual <= 1e-12 and m.invalid_cells == 0
    nodes = [tuple(level.nodes) for level in m.levels]
    # nested iteration's grids (17, 33, 64 nodes a side), and between them the inserted ones
    assert [v for v in nodes if v in [(17, 17), (33, 33), (64, 64)]] == [(17, 17), (33, 33), (64, 64)]
    assert len(nodes) > 3 and nodes == sorted(nodes)
    # at the default rtol no grid needs continuation in the strength. The finest grid's node
    # values converged in 9 steps to a theta_h 19% below the mean of rho over their mesh (the
    # midpoint rule over its cells: 0.2 |log| from theta_h |box|, kMeshMassGap 0.01); the means
    # from the grid's start then converge: theta_h within 0.3%, 16 finest-grid steps (measured)
    args["rtol"] = 1e-10
    m = otmesh.solve(**args)
    assert m.converged and m.residual <= 1e-10 and m.iterations < 30
    assert m.levels[-1].density_points > 1 and abs(m.theta_h / m.theta - 1.0) < 0.01
    assert all(level.continuation_steps == 0 for level in m.levels)


def test_converged_report_matches_its_mesh():
    rho = otmesh.densities.ring(10, 200, 0.25)
    m = otmesh.solve(rho, n=65, domain=((-0.5, 0.5), (-0.5, 0.5)))
    assert m.converged and m.history[-1] == m.residual
    # recomputed in numpy from the mesh: agrees to the rounding of log det at max|F| ~ 1e-11
    assert abs(recomputed_residual(m) - m.residual) < 1e-12


def test_rounding_level_accounts_for_a_box_far_from_the_origin():
    # At x ~ 1e5 the density resolves positions only to eps * 1e5 ~ 2e-11, and the ring's
    # |grad log rho| ~ 1e2 makes that ~ 1e-9 in log rho: the solve stalls there, and the level the
    # report states must cover the stall (it said 2.7e-13 before, from the grid alone).
    rho = otmesh.densities.ring(10, 200, 0.25, centre=(1e5 + 0.5, 0.5))
    box = ((1e5, 1e5 + 1.0), (0.0, 1.0))
    m = otmesh.solve(rho, n=65, domain=box, check=False)
    if not m.converged:
        assert m.status == "stagnated"
        assert m.report.rounding_level >= m.residual
    # asking for a tolerance above the stated level converges
    m2 = otmesh.solve(rho, n=65, domain=box, rtol=max(1e-10, 2 * m.report.rounding_level))
    assert m2.converged and m2.invalid_cells == 0
