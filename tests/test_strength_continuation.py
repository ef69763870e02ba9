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
    # Reliability campaign case 269: a bump of height 370 on a 0.772 x 5.57 box, 96 x 122 nodes.
    # The 25 x 32 grid (after three grids inserted below it) runs continuation and falls short of
    # t = 1 (286 Newton steps, 14 continuation steps, measured). The 49 x 62
    # grid after it starts from the identity: it used to continue from t = 0 on its own path; it
    # now steps through the failed grid's path as far as that went and on from there, and
    # converges (133 steps, 12 continuation steps, measured), and the finer grids from its
    # solution (9 finest-grid steps). (Campaign case 220, this test's case before, no longer has
    # a grid that falls short: its coarsest grid's node values, which miss the front's mass,
    # give way to continuation with the means there, kMassGap.)
    rho = D.ring(370.216, 1570.32, 0.0, centre=(2.40769, 6.64907))
    domain = ((1.708987747328683, 2.4813550608090127), (1.4263654316295757, 6.99162897314711))
    m = otmesh.solve(rho, n=(96, 122), domain=domain)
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
    assert tuple(follower.nodes) == (49, 62)
    # the path saved it Newton steps: the same grid's own continuation from the identity takes
    # more (measured: 133 along the path, 145 alone in 11 continuation steps; before the density
    # model was limited inside continuation, kDensityTrust, 177 along the path, and alone it did
    # not reach t = 1 within the finest grid's 200 steps)
    alone = otmesh.solve(rho, n=(49, 62), domain=domain, nested=False, check=False)
    assert alone.levels[-1].continuation_steps > 0
    assert follower.newton_iterations < alone.iterations
