"""Nested iteration starts each finer grid from the coarser grid's mesh, also where its cubic
interpolant folds cells (issue 10: a globalisation that does not throw away a good iterate)."""

import otmesh

# A strong bump (peak/theta about 140) on a 7.2 x 8.5 box with 110 x 25 nodes, from the reliability
# campaign (bench/fuzz.py --seed 0 --max-n 129, case 858). The coarse grid (56 x 25) converges (by
# continuation in the strength, 156 Newton steps); the cubic interpolant of its potential folds
# cells of the finer grid at the bump's edge, where the compression changes within a cell (P'' at
# a node below a sixth of its neighbours' sum: see interpolate.hpp). The start used to be scaled
# back towards the identity until no cell folded, after which the finer grid's Newton and
# continuation ran out of their 200 steps. Now it is moved only towards the convex interpolant,
# which keeps P convex along the axes.
BUMP = dict(
    rho=otmesh.densities.ring(286.395, 13.3711, 0.0, centre=(-0.51347, 3.97476)),
    n=(110, 25),
    domain=((-1.0938320121258047, 6.08643455524583), (0.23844422001188503, 8.778518954525518)),
)


def test_a_folding_interpolant_still_starts_from_the_coarse_mesh():
    m = otmesh.solve(**BUMP, coarsest=32)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    coarse, finest = m.levels
    assert coarse.converged and list(coarse.nodes) == [56, 25]
    # from the coarse mesh: plain Newton, no continuation from the identity (7 steps measured;
    # 200 and continuation_failed before)
    assert finest.continuation_steps == 0 and m.iterations <= 12
