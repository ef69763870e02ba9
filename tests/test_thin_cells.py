"""Long, thin cells: multigrid coarsens only the short side until the cells are square
(semi-coarsening, transfer.hpp), so the linear solves stay cheap and Newton stays quadratic."""

import otmesh

# A product of two fronts on a 0.151 x 9.2 box with 78 x 104 nodes: cells 46 times longer than
# wide (campaign case 15, bench/fuzz.py --seed 0 --max-n 129). Coarsening both axes, the V-cycle
# barely reduced the error along the long side: FGMRES hit its cap of 300 iterations in every
# Newton step of the finest grid, Newton converged linearly (a factor 0.3 per step) and stalled
# at 6e-9 after 61 steps. The C++ tests check the V-cycle's factor on such grids (0.06 and 0.2
# against 0.86).
THIN = dict(
    rho=otmesh.densities.product(
        otmesh.densities.front(65.4368, 133.974, (1.0, 0.0), 0.374426),
        otmesh.densities.front(65.4368, 0.908713, (0.0, 1.0), 0.967367),
    ),
    n=(78, 104),
    domain=((0.2855824018230977, 0.43619846109044136), (-1.9743644693427593, 7.22770242951991)),
)


def test_thin_cells_converge_quadratically_with_cheap_linear_solves():
    m = otmesh.solve(**THIN)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    finest = m.levels[-1]
    # 5 Newton steps and 47 FGMRES iterations on the finest grid (measured): about 10 cycles a
    # step, as on square cells
    assert finest.newton_iterations <= 8
    assert finest.krylov_iterations <= 15 * finest.newton_iterations
