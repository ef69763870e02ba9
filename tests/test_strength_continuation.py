"""Continuation in the density's strength (rho^t, t from 0 to 1): its step control (issue 10:
better continuation paths, a globalisation that does not waste its Newton steps)."""

import pytest

import otmesh
from otmesh import densities as D

# Reliability campaign case 502 (bench/fuzz.py --seed 0 --max-n 129): a ring of height 409,
# about a cell wide, on a 1.14 x 4.4 box with 19 x 29 nodes: one grid (nothing coarser), plain
# Newton fails, and continuation in the strength needs about 190 of the 200 Newton steps.
RING = dict(
    rho=D.ring(409.485, 87.9875, 0.145102, centre=(-0.748424, 1.23969)),
    n=(19, 29),
    domain=((-1.3348375259279641, -0.19487268516363532), (0.07268560536059177, 4.476134413161281)),
)


def test_continuation_halves_the_step_that_failed():
    # Before: after a step that needed a second Newton call (16 steps in all) the step length
    # doubled on the second call's 4 steps alone, to 0.5 from t = 0.75, so the step to t = 1
    # failed; halving dt gave t = 1 again (0.75 + 0.25), and that same step failed once more:
    # 12 Newton steps lost, and the budget ran out at t = 0.95 (continuation_failed, 200 steps).
    # Now the doubling counts the step's Newton steps over both calls and a failed step is halved
    # from where it ended: t = 1 in 193 steps (measured), 8 continuation steps.
    # (nested=False: the grid alone, as it was solved then; nested iteration now solves a grid
    # below it first, tests/test_grid_continuation.py)
    m = otmesh.solve(**RING, nested=False)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    # one grid, and plain Newton does not converge on it: the mesh is continuation's
    (level,) = m.levels
    assert level.continuation_steps > 0


def test_a_grid_after_a_failed_one_follows_its_path_as_far_as_it_went():
    # Reliability campaign seed 7, case 68: a bump of height 475 on a 1.51 x 0.203 box, 62 x 80
    # nodes (cells 4.7:1). The semi-coarsened 17 x 21 grid runs continuation and falls short of
    # t = 1 (244 Newton steps, 11 continuation steps, measured). The 32 x 21 grid after it starts
    # from the identity: it steps through the failed grid's path as far as that went and on from
    # there, and converges (124 steps, 11 continuation steps, measured), and the finer grids from
    # its solution (8 finest-grid steps). (Campaign cases 220 and 269, this test's cases before,
    # no longer have a grid that falls short: a coarse grid's node values that miss the feature's
    # mass give way to continuation with the means there, kMassGap and kMeshMassGap.)
    rho = D.ring(475.38687898783047, 4959.172796347864, 0.0, centre=(1.209907692833886, -1.6391389019981477))
    domain = ((0.8263275448497112, 2.3391769151753534), (-1.6798828968924835, -1.4764685995039435))
    m = otmesh.solve(rho, n=(62, 80), domain=domain)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    assert m.iterations < 30
    # a grid whose continuation fell short, then one that continued along its path and converged
    pairs = [
        (a, b)
        for a, b in zip(m.levels, m.levels[1:])
        if a.skipped and not a.converged and a.continuation_steps > 0 and b.converged and b.continuation_steps > 0
    ]
    assert len(pairs) == 1
    (failed, follower) = pairs[0]
    assert tuple(failed.nodes) == (17, 21) and tuple(follower.nodes) == (32, 21)
    # the path saved it Newton steps: the same grid's own continuation from the identity takes
    # more (measured: 124 along the path, 134 alone in 11 continuation steps)
    alone = otmesh.solve(rho, n=(32, 21), domain=domain, nested=False, check=False)
    assert alone.levels[-1].continuation_steps > 0
    assert follower.newton_iterations < alone.iterations


def test_continuation_that_reaches_a_tangled_solution_says_so_and_a_finer_grid_converges():
    # Reliability campaign case 730 (seed 0): a sinusoidal layer of height 455 about 4 cells of a
    # 100 x 91 grid wide, on a 0.876 x 1.38 torus. The mesh's nodes are xi + grad_h phi (central
    # differences) and a cell's corner Jacobian mixes the J = I + H_h phi of neighbouring nodes,
    # so a solution of the grid's equations, J positive definite at every node, can still invert
    # cells where J changes fast from node to node. Continuation in the strength now asks its
    # meshes for positive definite J alone and checks the cells of its full-strength solution.
    # Here it reaches one on every grid, whose mesh inverts cell corners (44 on the finest grid,
    # measured), and the report says so, in 17 finest-grid steps (measured; before, it failed when
    # the 200-step budget ran out, docs/guide/failures.md's output then: the bound 60 is well
    # below that budget). Whether another, untangled solution of these equations exists is not
    # known.
    layer = D.sinusoid(455.321, 18.5824, 0.276389, period=0.876127, shift=-0.838623, y0=2.546254)
    domain = ((-0.838623, 0.037503), (1.855281, 3.237226))
    with pytest.raises(otmesh.ConvergenceError, match="inverted cell corners") as e:
        otmesh.solve(layer, n=(100, 91), domain=domain, bc="periodic")
    m = e.value.result
    assert m.status == "continuation_failed" and m.iterations < 60
    assert all(level.tangled_solution > 0 for level in m.levels)
    # the tangled solution is not what is returned: the returned iterate's cells are all valid
    assert m.invalid_cells == 0 and m.min_cell_area > 0
    # twice the nodes per axis resolve the layer: converged and valid. Its coarser grids' paths
    # end at tangled solutions too, with fewer inverted corners the finer the grid (measured: 36,
    # 68, 44, 28, 16 on the 26 x 24 to 169 x 153 grids), and the finest grid's end is valid and
    # kept: as far as measured, the tangling comes from how well the grid resolves the layer
    # (through the grids that coarsen every axis, where the counts were measured; the
    # semi-coarsened grids converge too, [36, 14, 12, 0, ...] corners on theirs, and the finest
    # grid needs no continuation)
    semi = otmesh.solve(layer, n=(200, 182), domain=domain, bc="periodic")
    assert semi.converged and semi.invalid_cells == 0
    fine = otmesh.solve(layer, n=(200, 182), domain=domain, bc="periodic", semi_coarsening=False)
    assert fine.converged and fine.invalid_cells == 0
    *coarser, finest = fine.levels
    assert finest.tangled_solution == 0 and finest.continuation_steps > 0
    counts = [level.tangled_solution for level in coarser]
    assert all(c > 0 for c in counts) and counts[-3] > counts[-2] > counts[-1]
