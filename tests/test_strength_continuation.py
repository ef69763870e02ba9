"""Continuation in the density's strength (rho^t, t from 0 to 1): its step control (issue 10:
better continuation paths, a globalisation that does not waste its Newton steps)."""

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
    # Reliability campaign case 220: a front of height 299 on a 0.11 x 2.70 box, 72 x 115 nodes.
    # Between the 19 x 30 and 37 x 58 grids two grids are inserted; the first, 22 x 35, needs 190
    # Newton steps of continuation (9 steps). With max_iterations = 60 it gets 180 (3/4 of 4 x 60:
    # an inserted grid with 4 or more times fewer nodes than the finest) and falls short of t = 1.
    # The 26 x 42 grid after it starts from the identity: it used to continue from t = 0 on its
    # own path (with the default budget then, it ran out, and so did every grid after it). It now
    # steps through the failed grid's path as far as that went and on from there: it converges,
    # and the finer grids from its solution (7 finest-grid steps, measured).
    rho = D.front(298.884, 164.759, normal=(0.2179172326535338, 0.9759672534017858), offset=-0.683381)
    domain = ((-1.192646043560874, -1.0826297020410163), (-0.6707039136287016, 2.0265451595263126))
    m = otmesh.solve(rho, n=(72, 115), domain=domain, max_iterations=60)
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
    assert tuple(follower.nodes) == (26, 42)
    # the path saved it Newton steps: the same grid's own continuation from the identity takes
    # more (186 against 145, measured)
    alone = otmesh.solve(rho, n=(26, 42), domain=domain, nested=False)
    assert alone.levels[-1].continuation_steps > 0
    assert follower.newton_iterations < alone.iterations
