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
