"""The reusable solver (otmesh.MongeAmpereSolver): warm starts give the cold solve's mesh, in a
few Newton steps; a start too far away falls back to the cold solve and says so."""

import numpy as np
import pytest

import otmesh

BOX = ((-0.5, 0.5), (-0.5, 0.5))


def ring(cx):
    return otmesh.densities.ring(10, 100, 0.25, centre=(cx, 0.0))


def test_warm_start_gives_the_cold_mesh():
    solver = otmesh.MongeAmpereSolver(n=129, domain=BOX)
    solver.solve(ring(0.0))
    warm = solver.solve(ring(1 / 200))  # the centre moves by 1/200 of the box
    cold = otmesh.solve(ring(1 / 200), n=129, domain=BOX)
    assert warm.report.warm_started and not cold.report.warm_started
    # nested iteration on the change: the coarse grids start close (cold: from the identity)
    steps = lambda m: sum(lv.newton_iterations for lv in m.levels)
    assert warm.converged and steps(warm) < steps(cold)
    assert warm.history[0] < 0.2  # the finest grid's start (from the previous mesh alone: 0.35)
    # both solve the same discrete equations to 1e-10: the meshes agree to the conditioning
    # of that system times 1e-10 (nodes move by O(h^2 max|F|) per unit of F)
    assert max(np.abs(a - b).max() for a, b in zip(warm.nodes, cold.nodes)) < 1e-10
    assert abs(warm.theta_h - cold.theta_h) < 1e-10


def test_warm_start_from_a_far_mesh_falls_back():
    solver = otmesh.MongeAmpereSolver(n=65, domain=BOX)
    far = otmesh.solve(otmesh.densities.ring(20, 100, 0.1, centre=(0.3, 0.3)), n=65, domain=BOX)
    # a phi0 of a ring elsewhere: Newton from it uses up its 12 steps (measured: "ended
    # max_iterations in 12 Newton steps"), and the cold solve's mesh comes back, saying so
    out = solver.solve(otmesh.densities.ring(20, 100, 0.1, centre=(-0.3, -0.3)), phi0=far.phi)
    cold = otmesh.solve(otmesh.densities.ring(20, 100, 0.1, centre=(-0.3, -0.3)), n=65, domain=BOX)
    assert out.converged and not out.report.warm_started
    assert "after a warm start from phi0 that ended" in out.message
    assert np.array_equal(out.x, cold.x)  # the same deterministic cold solve


def test_same_density_is_converged_at_once():
    solver = otmesh.MongeAmpereSolver(n=65, domain=BOX)
    first = solver.solve(ring(0.0))
    again = solver.solve(ring(0.0))
    assert again.report.warm_started and again.iterations == 0
    assert np.array_equal(again.x, first.x)


def test_3d_warm_start():
    box = ((-0.5, 0.5),) * 3
    solver = otmesh.MongeAmpereSolver(n=17, domain=box)
    solver.solve(otmesh.densities.ring(5, 50, 0.25))
    m = solver.solve(otmesh.densities.ring(5, 50, 0.25, centre=(0.005, 0.0, 0.0)))
    assert m.report.warm_started and m.converged and m.iterations <= 4
    # the predictor through the same code path: from the third call on it starts the finest grid
    # closer than the nested warm start did (measured 8.4e-3 and 1.3e-3 against 0.12: linear,
    # then quadratic extrapolation of a ring moving at constant speed)
    runs = [solver.solve(otmesh.densities.ring(5, 50, 0.25, centre=(0.005 * k, 0.0, 0.0))) for k in (2, 3)]
    assert all(r.report.predicted and r.converged for r in runs)
    assert all(r.history[0] < 0.5 * m.history[0] for r in runs)
    cold = otmesh.solve(otmesh.densities.ring(5, 50, 0.25, centre=(0.015, 0.0, 0.0)), n=17, domain=box)
    assert max(np.abs(a - b).max() for a, b in zip(runs[-1].nodes, cold.nodes)) < 1e-10  # both to rtol


def test_options_are_checked_once_and_named():
    with pytest.raises(ValueError, match="solver option"):
        otmesh.MongeAmpereSolver(n=17, domain=BOX, rtoll=1e-8)
    with pytest.raises(ValueError, match="rtol"):
        otmesh.MongeAmpereSolver(n=17, domain=BOX, rtol=-1.0)
    solver = otmesh.MongeAmpereSolver(n=17, domain=BOX)
    with pytest.raises(ValueError, match=r"phi0 must have the grid's shape \(17, 17\)"):
        solver.solve(ring(0.0), phi0=np.zeros((16, 17)))
    with pytest.raises(ValueError, match="phi0 has 1 non-finite"):
        bad = np.zeros((17, 17))
        bad[3, 3] = np.nan
        solver.solve(ring(0.0), phi0=bad)
    with pytest.raises(TypeError, match="warm must be True or False"):
        otmesh.MongeAmpereSolver(n=17, domain=BOX, warm="yes")
    solver.solve(ring(0.0))
    solver.reset()
    assert not solver.solve(ring(0.0)).report.warm_started


def test_predictor_in_a_time_loop():
    # A ring moving at constant speed (1/200 of the box per call): from the third call on, the
    # start on the finest grid is phi extrapolated in time from the last solves (error O(dt^2),
    # then O(dt^3), against O(dt) for the previous mesh), and it starts closer than nested
    # iteration on the change did (measured at n = 65: max |F| 0.029-0.046 against 0.19)
    solver = otmesh.MongeAmpereSolver(n=65, domain=BOX)
    runs = [solver.solve(ring(k / 200)) for k in range(5)]
    assert [m.report.predicted for m in runs] == [False, False, True, True, True]
    for m in runs[2:]:
        assert m.history[0] < 0.5 * runs[1].history[0]
    cold = otmesh.solve(ring(4 / 200), n=65, domain=BOX)
    assert max(np.abs(a - b).max() for a, b in zip(runs[-1].nodes, cold.nodes)) < 1e-10  # as above
    # a jump: the extrapolated phi starts far (over twice the last start's max |F|), so it is not used
    jump = solver.solve(otmesh.densities.ring(20, 100, 0.1, centre=(0.3, 0.3)))
    assert jump.converged and not jump.report.predicted
    # reset forgets the sequence: no predictor until two solves have been made again
    solver.reset()
    assert not solver.solve(ring(0.0)).report.predicted
    assert not solver.solve(ring(1 / 200)).report.predicted


TILTED = (float(np.cos(0.3)), float(np.sin(0.3)))


def front(k, alpha=50.0, beta=40.0, normal=TILTED):
    return otmesh.densities.front(alpha, beta, normal=normal, offset=0.2 + 0.015 * k)


def test_warm_start_where_the_coarse_grids_do_not_resolve_the_density():
    # A front about 1/40 of the box wide moving 0.015 a call at n = 65: the 17- and 33-node grids
    # do not resolve it, their change is not the finer grids' (starting the 33 grid from its
    # previous phi plus the 17 grid's change: max |F| 3.2, 12 steps without converging), so each
    # grid takes the better of that start and its previous phi alone. Before, 5 of these 7 warm
    # calls failed and were replaced by the cold solve
    solver = otmesh.MongeAmpereSolver(n=65, domain=((0.0, 1.0), (0.0, 1.0)))
    runs = [solver.solve(front(k)) for k in range(8)]
    assert all(m.report.warm_started and m.converged for m in runs[1:])


def test_warm_nested_iteration_after_inserted_grids():
    # The cold solve of test_grid_continuation's narrow ring inserts a grid between those of
    # nested iteration (41 x 46 and 81 x 91 with coarsest=32); the next call still runs nested
    # iteration on the change over nested iteration's own grids (it ran on the finest grid alone
    # before: the inserted grid's solution did not line up)
    from test_grid_continuation import RING

    solver = otmesh.MongeAmpereSolver(n=RING["n"], domain=RING["domain"], coarsest=32)
    first = solver.solve(RING["rho"])
    assert [tuple(lv.nodes) for lv in first.report.levels] == [(41, 46), (58, 65), (81, 91)]
    moved = otmesh.densities.ring(61.9246, 3291.22, 0.0250725, centre=(2.03862, 1.89966))
    second = solver.solve(moved)
    assert second.report.warm_started and second.converged
    assert [tuple(lv.nodes) for lv in second.report.levels] == [(41, 46), (81, 91)]


def test_warm_calls_solve_the_cold_solves_equations():
    # 60 calls of the moving front at n = 129: a warm call on the finest grid alone samples rho
    # as the last solve did there (node values or dual-cell means; auto sampling otherwise
    # chooses on that grid alone, where nested iteration chose from the coarser grids), so it
    # solves the cold solve's discrete equations and gives its mesh (to the 1e-10 of the first
    # test). Before, calls 53-59 averaged where the cold solve took node values: 2e-3 apart
    box = ((-0.5, 0.5), (-0.5, 0.5))
    solver = otmesh.MongeAmpereSolver(n=129, domain=box)
    for k in range(60):
        rho = otmesh.densities.front(50, 40, normal=TILTED, offset=-0.3 + 0.015 * k)
        warm = solver.solve(rho)
        if k >= 50:
            cold = otmesh.solve(rho, n=129, domain=box)
            assert warm.report.density_points == cold.report.density_points
            assert max(np.abs(a - b).max() for a, b in zip(warm.nodes, cold.nodes)) < 1e-10
