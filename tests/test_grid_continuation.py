"""Continuation in the grid: where Newton on a grid of nested iteration cannot start from the
coarser grid's solution, a grid between the two is solved first (issue 10: better continuation
paths, in the grid)."""

import numpy as np
import pytest

import otmesh
from otmesh.solver import make_grid

# A ring of width 3e-4 and height 62 on a 0.154 x 0.242 box with 81 x 91 nodes (reliability
# campaign, bench/fuzz.py --seed 0 --max-n 129, case 122): about a third of a cell wide on the
# 41 x 46 grid below it. Both interpolants of that grid's solution fold cells of the 81 x 91 grid,
# so its start kept a third of the coarse map; Newton crawled at 2-4% of its step for 12 steps,
# then continuation in the strength from the identity took 44 more (56 on the finest grid).
RING = dict(
    rho=otmesh.densities.ring(61.9246, 3291.22, 0.0250725, centre=(2.03762, 1.89966)),
    n=(81, 91),
    domain=((1.9331583394325258, 2.0870276688456313), (1.8468183083093432, 2.0892105379762818)),
)


def test_a_grid_is_inserted_where_the_jump_is_too_far_for_the_density():
    m = otmesh.solve(**RING, coarsest=32)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    nodes = [tuple(level.nodes) for level in m.levels]
    # 40 x 45 cells -> 80 x 90: the inserted grid has the geometric mean, 57 x 64 cells (the
    # 41 x 46 grid itself is reached through grids below it, see below_grid)
    assert nodes[-3:] == [(41, 46), (58, 65), (81, 91)]
    assert all(level.converged for level in m.levels[-3:])
    # 7 Newton steps on the finest grid from the inserted grid's solution (measured), no continuation
    assert m.levels[-1].continuation_steps == 0 and m.iterations <= 12


def test_inserted_grids_do_not_change_the_solution():
    # the mesh is the finest grid's discrete solution whatever path reached it: without nested
    # iteration (continuation from the identity on the finest grid alone, 71 steps) and with the
    # sampling of rho that auto sampling chose on the finest grid, it is the same
    inserted = otmesh.solve(**RING, coarsest=32)
    points = inserted.levels[-1].density_points
    direct = otmesh.solve(**RING, nested=False, density_points=points)
    assert direct.converged
    # both residuals <= 1e-10: the meshes agree to rounding (measured 3.4e-14, box 0.24 wide)
    assert max(abs(a - b).max() for a, b in zip(inserted.nodes, direct.nodes)) < 1e-11


def test_the_finest_grids_newton_steps_before_an_insertion_stay_counted():
    # max_iterations caps each grid's Newton steps, the finest grid's attempts before and after a
    # grid is inserted below it together (the history has one entry per step plus the start)
    m = otmesh.solve(**RING, coarsest=32, max_iterations=3, check=False)
    assert m.levels[-1].newton_iterations <= 3
    assert m.iterations == m.levels[-1].newton_iterations


# A front of height 42 and width 1/450 on a 3.22 x 0.175 box with 129 x 125 nodes (campaign case
# 546): grids are inserted in every gap of nested iteration, and some of them need continuation in
# the strength. One that spent its whole budget of 200 steps failing was followed by 199 steps of
# continuation from the identity on the finest grid (and, with the 6-digit density here, by a
# ConvergenceError); an inserted grid now gets 3/4 of the budget.
FRONT = dict(
    rho=otmesh.densities.front(41.8393, 449.587, normal=(-0.0879585227508655, 0.9961241379845613), offset=1.02719),
    n=(129, 125),
    domain=((-1.0572093979766684, 2.166367796510512), (1.038803636396548, 1.2135106411803118)),
)


def test_an_inserted_grid_gets_part_of_the_budget():
    # (with the means' points chosen per grid, 5-9 here, this 6-digit copy of the case now ends
    # in a ConvergenceError after inserted grids that used their share; the campaign's own case
    # 546 converges, 19 s. Before: 9 finest steps from the 65 x 63 grid's solution.) With
    # max_iterations = 40 each inserted grid gets 3/4 of its allowance, its plain Newton attempts
    # included (they took 36 on the 92 x 89 grid before those were counted against the share);
    # the allowance is 40 on the finest grid and min(k, 4) times that on a grid with k times
    # fewer nodes (about the same work)
    # (through the grids that coarsen every axis: the semi-coarsened ones solve this case
    # without inserting a grid, test_semi_coarsened_grids_keep_the_long_cells_nodes)
    m = otmesh.solve(**FRONT, check=False, max_iterations=40, semi_coarsening=False)
    assert m.invalid_cells == 0
    assert m.converged == (m.residual <= 1e-10)
    originals = {(17, 17), (33, 32), (65, 63), (129, 125)}

    def allowance(level) -> float:
        return 40 * min(4.0, max(1.0, (129 * 125) / (level.nodes[0] * level.nodes[1])))

    inserted = [level for level in m.levels if tuple(level.nodes) not in originals]
    assert inserted and all(level.newton_iterations <= int(0.75 * allowance(level)) for level in inserted)
    assert all(level.newton_iterations <= allowance(level) for level in m.levels)
    # the share binds: an inserted grid ran out at exactly its share (the 92 x 89 one: 59 steps)
    assert any(not level.converged and level.newton_iterations == int(0.75 * allowance(level)) for level in inserted)


def test_semi_coarsened_grids_keep_the_long_cells_nodes():
    # FRONT's cells are 0.025 x 0.0014, 18 times longer along x than across: nested iteration
    # coarsens y alone, as multigrid does (only the axes whose spacing is within sqrt(2) of the
    # smallest), until y reaches 16 cells; then x, the only axis left that can be coarsened
    grid = make_grid(FRONT["n"], FRONT["domain"], "neumann")[0]
    chain = [tuple(a.n for a in g.axes) for g in otmesh._core.nested_grids(grid, otmesh._core.NewtonOptions())]
    assert chain == [(17, 17), (33, 17), (65, 17), (129, 17), (129, 32), (129, 63), (129, 125)]
    # on square cells (or cells within sqrt(2) of square) every axis is coarsened, as before:
    # the benchmarks' grids and the paper's examples run through the same grids either way
    for n, domain in (((129, 129), ((0, 1), (0, 1))), ((129, 65), ((0, 2), (0, 1))), ((65, 50, 50), ((0, 1),) * 3)):
        opt = otmesh._core.NewtonOptions()
        g = make_grid(n, domain, "neumann")[0]
        semi = [tuple(a.n for a in c.axes) for c in otmesh._core.nested_grids(g, opt)]
        opt.semi_coarsening = False
        assert semi == [tuple(a.n for a in c.axes) for c in otmesh._core.nested_grids(g, opt)]
    # so every grid after (129, 17) has the finest grid's 129 nodes along the front's long
    # cells, and each starts from the last grid's solution: no grid inserted, no continuation,
    # and the finest grid converges in 10 steps (measured; through the grids that coarsen every
    # axis the same solve ends in a ConvergenceError after inserted grids, the test above)
    m = otmesh.solve(**FRONT, max_iterations=40)
    assert [tuple(level.nodes) for level in m.report.levels] == chain
    assert all(level.continuation_steps == 0 for level in m.report.levels)
    assert m.iterations <= 12


def _campaign_torus_sinusoid(alpha1, alpha2, amplitude, period, shift, y0, y, n, **options):
    """The reliability campaign's sinusoid on its torus: x over one period from `shift`, y over `y`."""
    rho = otmesh.densities.sinusoid(alpha1, alpha2, amplitude, period=period, shift=shift, y0=y0)
    return otmesh.solve(rho, n=n, domain=((shift, shift + period), y), bc="periodic", **options)


@pytest.mark.filterwarnings("ignore::otmesh.errors.PeriodicityWarning")
def test_at_a_seam_jump_the_means_after_a_failed_trial_are_a_trial_too():
    # Reliability campaign seed 7, case 99: a sinusoid of height 265 on a 0.999 x 0.126 torus,
    # 84 x 114 nodes, that jumps by 62 across its y seam (PeriodicityWarning). From the
    # semi-coarsened 84 x 58 grid's mesh node values crawled after 4 steps; the means, whose
    # quadrature points jump rho as they cross the seam, then took 22 steps and stalled at
    # max|F| 0.02-0.06 before a grid was inserted (84 x 81), from whose mesh node values
    # converged in 7: 33 finest-grid steps, measured. On the finest grid, where a grid can be
    # inserted below it, the means there now end once max|F| has not halved in 3 steps: 4 + 3 +
    # 7 = 14 steps (measured), the same grids.
    m = _campaign_torus_sinusoid(
        264.993775765259,
        35.26490341377375,
        0.025208784077917525,
        0.9992492019709274,
        0.017286385565356888,
        1.008376686462639,
        (0.945354726267845, 1.0713986466574326),
        (84, 114),
    )
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    nodes = [tuple(level.nodes) for level in m.levels if not level.skipped]
    assert nodes[-3:] == [(84, 58), (84, 81), (84, 114)] and m.levels[-1].density_points == 1
    # Before the grid is inserted, the other chain is tried (see the next test): its finest
    # grid's node values do not halve max|F| in 3 steps (5.4, 4.0, 3.3, 2.2, 2.5), and that
    # trial ends there, its grids listed as skipped and its steps counted on the finest grid:
    # 18 finest-grid steps in all (measured), under the 30 with room
    trial = [tuple(level.nodes) for level in m.levels if level.skipped]
    assert trial[-1] == (71, 96) and (84, 114) not in trial
    assert m.iterations <= 20


@pytest.mark.filterwarnings("ignore::otmesh.errors.PeriodicityWarning")
def test_where_a_grid_would_be_inserted_below_the_finest_the_other_chain_is_tried():
    # Reliability campaign seed 3, case 300: a sinusoid of height 297 on a 0.518 x 0.117 torus,
    # 128 x 96 nodes, jumping across its y seam. From the semi-coarsened 128 x 49 grid's mesh
    # the finest grid's node values and then its means fail (13 steps); grids were then inserted
    # (128 x 69, then 128 x 81, refining y alone), from whose meshes they failed again, and the
    # solve gave up the chain and converged through the other one: 54 finest-grid steps,
    # measured. Now, at the first grid to be inserted below the finest, the other chain is tried
    # (its grids, then the finest grid's first Newton call, kept if it halves max|F| every 3
    # steps): node values converge in 9 from its 65 x 49 grid (4.6, 3.2, 2.6, 1.5, 0.67, 0.21,
    # 0.017, ...), 13 + 9 = 22 steps.
    args = (
        296.9169740462666,
        51.9929824962483,
        0.023451929689864644,
        0.5184798240253146,
        0.008083029954467413,
        1.8466950375006967,
        (1.788065213276035, 1.9053248617253582),
        (128, 96),
    )
    m = _campaign_torus_sinusoid(*args)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    assert "given up where a grid would be inserted below the finest" in m.message
    alone = _campaign_torus_sinusoid(*args, semi_coarsening=False)
    # the trial is the other chain's solve, unchanged where its first call converges: the same
    # grids after the skipped ones, the same mesh bit for bit
    levels = m.levels
    spent = max(i for i, level in enumerate(levels) if level.skipped)
    assert [tuple(level.nodes) for level in levels[: spent + 1]][-2:] == [(128, 49), (128, 96)]
    assert [tuple(level.nodes) for level in levels[spent + 1 :]] == [tuple(level.nodes) for level in alone.levels]
    assert np.array_equal(m.x, alone.x) and np.array_equal(m.y, alone.y)
    # every finest-grid step counted: the semi-coarsened chain's, then the other's
    assert m.iterations == levels[spent].newton_iterations + alone.iterations and m.iterations < 30


@pytest.mark.filterwarnings("ignore::otmesh.errors.PeriodicityWarning")
def test_at_a_seam_jump_the_finest_grids_means_that_stalled_are_not_tried_from_its_next_start():
    # Reliability campaign seed 22, case 866: a sinusoid of height 64 on a 0.227 x 0.459 torus,
    # 70 x 72 nodes, jumping across its y seam. The finest grid's node values crawled from the
    # 36 x 72 grid's mesh (4 steps) and its means stalled at max|F| 0.06-0.07 (10 steps); the
    # other chain's trial failed (3); from the inserted 50 x 72 grid's mesh node values crawled
    # (4) and the means stalled again at 0.059 (9), and node values converged from the 59 x 72
    # grid's mesh (5-6): 35 finest-grid steps, measured. The means are now not tried again
    # after that first stall: 26 steps (measured), the same grids and the same mesh's sampling.
    m = _campaign_torus_sinusoid(
        64.05478200866122,
        10.239714245927605,
        0.09171434269430398,
        0.22710470167753175,
        -1.2390140512917203,
        -1.5387231049681438,
        (-1.7680089617039036, -1.3094372482323837),
        (70, 72),
    )
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    nodes = [tuple(level.nodes) for level in m.levels if not level.skipped]
    assert nodes[-3:] == [(50, 72), (59, 72), (70, 72)] and m.levels[-1].density_points == 1
    # 35 before; the 9 steps of the second stall saved
    assert m.iterations <= 27


@pytest.mark.filterwarnings("ignore::otmesh.errors.PeriodicityWarning")
def test_at_a_seam_jump_means_that_converge_fast_are_kept():
    # The other side of the rule above (reliability campaign seed 11). Case 271: a sinusoid of
    # height 7.9 on a 2.72 x 0.717 torus, 29 x 73 nodes, jumping across its y seam: from the 29 x
    # 37 grid's mesh node values fail after 3 steps and the means converge in 6, each step at
    # least halving max |F| (measured: 1.3, 0.56, 0.24, 0.12, 0.0058, ...). Skipping the means
    # there for the grid between (tried) ended in a ConvergenceError.
    m = _campaign_torus_sinusoid(
        7.897925741159978,
        4.789255791110229,
        0.1433208526536449,
        2.723469500002647,
        1.3337385222006803,
        2.1061535726161504,
        (1.7478514409820383, 2.4644557042502626),
        (29, 73),
    )
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    # no grid inserted before the finest (29 x 19 and 29 x 37 are nested iteration's own)
    assert [tuple(level.nodes) for level in m.levels] == [(29, 19), (29, 37), (29, 73)]
    assert m.levels[-1].density_points > 1 and m.iterations <= 12
    # Case 438: a sinusoid of height 130 on an 8.59 x 0.278 torus, 32 x 27 nodes, whose means on
    # the finest grid start with a damped step (1.1, 1.0, 0.53, 0.073, ... 1.2e-11): ended at
    # that first step (tried), the solve converged with node values from an inserted grid's
    # mesh, whose theta_h is 20% off the quadrature of rho over it (4% with the means)
    m = _campaign_torus_sinusoid(
        130.0615302566264,
        66.73456497457623,
        0.05568552220667272,
        8.591828592926035,
        -0.4594859128113664,
        -0.6795070739745241,
        (-0.818720879491206, -0.5402932684578423),
        (32, 27),
    )
    assert m.converged and m.levels[-1].density_points > 1 and m.iterations <= 12
    # theta_h against m.theta, the Gauss quadrature of rho over the mesh's cells: 4% off with the
    # means, 20% with node values (measured); 10% tells the two apart
    assert abs(m.theta_h / m.theta - 1.0) < 0.1
    assert [tuple(level.nodes) for level in m.levels] == [(17, 27), (23, 27), (32, 27)]  # none inserted


@pytest.mark.filterwarnings("ignore::otmesh.errors.PeriodicityWarning")
def test_a_start_the_decrease_test_crawls_from_ends_for_an_inserted_grid():
    # Reliability campaign case 731: a sinusoidal layer (10.19, 27.4) on a 2.25 x 0.13 periodic
    # box with 95 x 47 nodes (periodic in y too, where the layer is not: rho jumps by 3.6 across
    # that seam, as the campaign draws it; the solve warns so). From the 48 x 24 grid's solution
    # the finest grid's Newton reached max|F| ~ 1e-2 and then crawled, each step cut by the
    # decrease test (1/2, 1/4, 1/16, ... 1/2048) until the stall test ended it: 13 steps, and 12
    # more from the first inserted grid (67 x 34), before the second one (80 x 40) gave a start
    # that converged in 5 (32 in all, measured). A step cut below 1/4 now ends Newton where a
    # grid can be inserted, whatever cut it: 26 steps, the same grids. Now rho's jump across the
    # y seam makes the trial of node values on the adapted start end only at a crawling step,
    # not at its first step that is not a full one (the means stall on the jump): from the 48 x
    # 24 grid's mesh node values converge in 7 steps, and no grid is inserted (measured).
    rho = otmesh.densities.sinusoid(
        10.191558082396703,
        27.40244737430714,
        0.026051646891489474,
        period=2.2525997039531416,
        shift=1.877865017714754,
        y0=1.2144752032008317,
    )
    # (through the grids that coarsen every axis, where the crawl was measured; the
    # semi-coarsened ones, 25 x 24, 48 x 24, 95 x 24: 7 steps too)
    m = otmesh.solve(
        rho,
        n=(95, 47),
        domain=((1.877865017714754, 4.130464721667895), (1.149346085972108, 1.2796043204295555)),
        bc="periodic",
        semi_coarsening=False,
    )
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    assert [tuple(level.nodes) for level in m.levels] == [(25, 24), (48, 24), (95, 47)]
    assert m.levels[-1].density_points == 1 and m.iterations <= 10


def test_steps_that_invert_cells_however_short_are_a_stall():
    # Reliability campaign case 975 (seed 0): a ring of height 336 and radius 0.059 on a 0.336 x
    # 8.17 box with 109 x 41 nodes, its whole extent along y within a cell or two. From the 92 x
    # 34 grid's mesh, the finest grid's first Newton steps (the means) were cut by inverting
    # cells alone, never by the decrease test, down to 3.6e-6 of the step with max|F| at 4.57:
    # 12 steps, then 24 with node values and 3 with the means from their mesh (39, measured).
    # Three steps in a row cut below 1/32 are a stall whatever cut them: the means' call ends
    # after 6, and the same node values and means follow (33, measured)
    rho = otmesh.densities.ring(
        335.8448254315348, 185.01575908814766, 0.05935053654068968, centre=(-1.6264156592954637, 2.3262236824152343)
    )
    domain = ((-1.8434308489251636, -1.5075400149242415), (1.429428254034657, 9.598646188920466))
    # (through the grids that coarsen every axis, where the stall was measured)
    m = otmesh.solve(rho, n=(109, 41), domain=domain, semi_coarsening=False)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    assert m.levels[-1].continuation_steps == 0
    # the history: the means' start and the max|F| after each of their 6 steps (4.58 ... 4.56),
    # then the node values' start: the same mesh, whose max|F| the two samplings give alike
    # (4.5823073 both, measured). Without the change entry 7 was the means' 7th step, 4.57, 3e-3
    # away
    assert abs(m.history[7] - m.history[0]) < 1e-6 * m.history[0]
    assert m.iterations <= 33
    # the semi-coarsened grids (the default) keep the finest grid's 41 nodes along the ring's
    # long cells from the 28 x 41 grid on, and the finest grid starts from the 55 x 41 grid's
    # solution: 7 steps (measured)
    semi = otmesh.solve(rho, n=(109, 41), domain=domain)
    assert semi.converged and semi.iterations <= 10
    assert [tuple(level.nodes) for level in semi.levels][-3:] == [(28, 41), (55, 41), (109, 41)]


# Reliability campaign case 1: a front of height 65 and width ~1/53 on a 2.88 x 0.225 box with
# 17 x 26 nodes, so 16 x 25 cells 18 times longer than wide: one grid, nothing coarser in nested
# iteration (it stops at 16 cells). Plain Newton from the identity fails there, and continuation
# in the strength on that grid alone takes 112 Newton steps (measured, nested=False below).
FRONT_ONE_GRID = dict(
    rho=otmesh.densities.front(64.6675, 53.1632, normal=(-0.44610584413863286, 0.8949802097394991), offset=-0.511038),
    n=(17, 26),
    domain=((1.4527156893995463, 4.332174648133532), (0.16584488099636685, 0.39039394090953927)),
)


def test_a_grid_below_a_single_grid_is_solved_where_newton_from_the_identity_fails():
    # alone, plain Newton from the identity crawls at max |F| ~ 2 for 20 steps before it converges
    # (27 steps, measured; 112 by continuation in the strength before a plain attempt converging
    # at the end of its allowance was let finish)
    alone = otmesh.solve(**FRONT_ONE_GRID, nested=False)
    assert alone.converged and alone.iterations >= 24
    # (through the grids that coarsen every axis, where this was measured: the semi-coarsened
    # grid below is 17 x 14, coarser across the cells only)
    m = otmesh.solve(**FRONT_ONE_GRID, semi_coarsening=False)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    # the finest grid's plain Newton crawls at once (its steps count), and a 9 x 14 grid (half the
    # cells per axis, nested iteration's ratio) is solved first, by continuation in the strength;
    # the finest grid is reached from it without continuation: 13 Newton steps on it (measured;
    # 16 through three inserted grids before node values that fail after a grid that needed the
    # means gave way to them at once)
    assert tuple(m.levels[0].nodes) == (9, 14) and m.levels[0].converged
    assert tuple(m.levels[-1].nodes) == (17, 26) and m.levels[-1].continuation_steps == 0
    assert m.iterations < 20 and m.iterations == m.levels[-1].newton_iterations
    # the grid below is not itself given one below (5 x 8; that made chains of up to 25 grids)
    assert all(a >= b for level in m.levels for a, b in zip(level.nodes, (9, 14)))
    # the same discrete problem as the grid alone with the same sampling of rho: both residuals
    # <= 1e-10, the meshes agree to rounding (measured 6.8e-13 on a box 2.9 wide)
    points = m.levels[-1].density_points
    direct = otmesh.solve(**FRONT_ONE_GRID, nested=False, density_points=points)
    assert max(abs(a - b).max() for a, b in zip(m.nodes, direct.nodes)) < 1e-10


def test_no_grid_below_on_a_warm_start_or_a_grid_that_converges():
    solver = otmesh.MongeAmpereSolver(n=FRONT_ONE_GRID["n"], domain=FRONT_ONE_GRID["domain"])
    first = solver.solve(FRONT_ONE_GRID["rho"])
    again = solver.solve(FRONT_ONE_GRID["rho"])
    assert first.converged and again.converged and again.report.warm_started
    # the warm call runs on the finest grid alone, from the last mesh (no Newton step: unchanged)
    assert [tuple(level.nodes) for level in again.levels] == [(17, 26)] and again.iterations == 0
    # a density plain Newton solves on the grid alone gets no grid below
    m = otmesh.solve(otmesh.densities.ring(10, 100, 0.25), n=(17, 26))
    assert [tuple(level.nodes) for level in m.levels] == [(17, 26)]


def test_plain_newton_that_is_converging_when_its_allowance_ends_finishes():
    # Reliability campaign case 140: a bump of height 321, about 7 cells wide, on a 0.43 x 0.49
    # box with 82 x 81 nodes. From the 59 x 58 grid's solution, node values on the finest grid
    # took their 12 steps (max |F| 2.0 -> ... 0.42, 0.23, 0.031: the last two full steps that
    # shrank it) and were discarded; a 70 x 69 grid was inserted below, the same 12 steps ran out
    # at 0.036 again, and the means then converged: 30 finest-grid steps. A plain attempt whose
    # last step was a full one that halved max |F| or ||F||_2 now gets one more allowance: the
    # same 12 steps, then 6.3e-4, 2.3e-7, 3.6e-12 (measured): 15 steps, no grid inserted.
    rho = otmesh.densities.ring(320.753, 664.035, 0.0, centre=(1.66582, 2.05124))
    m = otmesh.solve(rho, n=(82, 81), domain=((1.554257, 1.98467), (1.663024, 2.153498)))
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    assert m.iterations < 30
    finest = m.levels[-1]
    assert tuple(finest.nodes) == (82, 81) and finest.continuation_steps == 0
    # node values' run of Newton on the finest grid: one history entry per step plus the start,
    # the allowance of 12 passed, and the steps after it converging quadratically (15 steps).
    # Their mesh then misses rho's mass (theta_h 25% off: see test_density_points'
    # test_node_values_whose_mesh_misses_rhos_mass_give_way_to_the_means), and the means' run
    # from the same start follows (7 steps, its own start entry)
    assert len(m.history) == m.iterations + 2 and m.iterations > 12
    h = m.history[:16]
    assert all(h[k + 1] < 0.5 * h[k] for k in range(11, len(h) - 1))
    # no grid inserted right below it: the grids before are nested iteration's 42 x 41 (81 x 80
    # cells halved) and the ones inserted between that and the finest, 59 x 58 (about the geometric
    # mean of the cells) and 50 x 49; before, a 70 x 69 grid went between 59 x 58 and the finest
    assert all(level.nodes[0] < 60 for level in m.levels[:-1])


def test_a_grid_below_the_finest_whose_continuation_falls_short_gets_a_grid_between():
    # Reliability campaign case 403: a periodic shock of height 172 on a 0.146 x 3.27 box (cells
    # of aspect 9), 35 x 88 nodes. The 18 x 23 and 18 x 45 grids below the finest stop short of
    # t = 1 (their steps in t halve without end: the path of their discrete solutions turns), and
    # the finest grid used to follow the 18 x 45 grid's path and go on alone: 32 Newton steps of
    # continuation on the finest grid. A grid between the two now follows that path instead (at
    # about half the cost a step), and the finest grid's plain Newton starts from its solution:
    # 7 finest-grid steps (measured), no continuation there.
    domain = ((0.29335099236167084, 0.4398165886525298), (-0.478491348500381, 2.786770086553992))
    period = (domain[0][1] - domain[0][0], domain[1][1] - domain[1][0])
    rho = otmesh.densities.linear_shock(171.861, 76.4933, (-1, -2), period=period)
    # (through the grids that coarsen every axis; the semi-coarsened ones solve the 18 x 88 grid
    # after the same two fall short, and the finest grid starts from its solution: 8 steps)
    m = otmesh.solve(rho, n=(35, 88), domain=domain, bc="periodic", semi_coarsening=False)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    assert m.iterations < 30
    *below, failed, between, finest = m.levels
    assert failed.skipped and not failed.converged and failed.continuation_steps > 0
    assert tuple(between.nodes) == (25, 63)  # the geometric mean of the two grids' cells per axis
    assert between.converged and between.continuation_steps > 0
    assert finest.continuation_steps == 0 and finest.newton_iterations == m.iterations


def test_the_finest_grid_strides_along_a_coarser_path_where_its_steps_are_cheap():
    # Reliability campaign seed 3, case 351: a sinusoid of height 164 on a 0.286 x 0.239 torus,
    # 58 x 34 nodes (not quite periodic in y: PeriodicityWarning). Every coarser grid's
    # continuation falls short near t = 0.987, and the finest grid followed the 49 x 29 grid's
    # path point by point: 23 continuation steps of 1-3 Newton steps each, 47 finest-grid steps.
    # A step along the path that takes at most 4 Newton steps now doubles the points of the path
    # the next one covers: 14 finest-grid steps (measured).
    rho = otmesh.densities.sinusoid(
        163.97122799385784,
        62.9177494545069,
        0.047837195889864126,
        period=0.28575293753402536,
        shift=-1.314728750985537,
        y0=-1.6719200975653137,
    )
    domain = ((-1.314728750985537, -1.0289758134515117), (-1.791513087289974, -1.5523271078406535))
    with pytest.warns(otmesh.errors.PeriodicityWarning):
        # (through the grids that coarsen every axis, whose coarser grids all fall short; the
        # semi-coarsened 30 x 34 and 42 x 34 grids converge, and the finest grid takes 5 steps)
        m = otmesh.solve(rho, n=(58, 34), domain=domain, bc="periodic", semi_coarsening=False)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    *coarser, finest = m.levels
    # the path it follows: every coarser grid fell short of full strength
    assert coarser and not any(level.converged for level in coarser)
    # fewer continuation steps than the 23 points of the path it follows, and under 30 in all
    assert finest.continuation_steps < 15 and m.iterations < 30


def test_a_solve_whose_semi_coarsened_grid_below_the_finest_fails_starts_again_through_the_others():
    # Reliability campaign seed 0, case 527: a ring of height 493 and width about 0.004 on a
    # 0.155 x 0.62 box, 92 x 120 nodes (cells 3 times longer along y). The semi-coarsened grids
    # coarsen x to 24 nodes, then y: their 24 x 120 and 47 x 120 grids' continuation in the
    # strength falls short (measured: 413 and 391 Newton steps), and the finest grid, started
    # from the identity, failed after 200 steps. The grids that coarsen every axis solve it (34 x
    # 43 ... 66 x 85, each from the last one's solution; 12 finest-grid steps, measured), and the
    # solve now starts again through them when the grid below the finest is dropped, before the
    # finest grid takes a step. (About 30 s: the first attempt's continuation.)
    rho = otmesh.densities.ring(
        492.97471758257063, 9040.822234696643, 0.027555014570610666, centre=(-0.1934273091262289, 1.4164213664795575)
    )
    domain = ((-0.20637697660455911, -0.05159743570672645), (0.818106996354139, 1.4379178411995173))
    m = otmesh.solve(rho, n=(92, 120), domain=domain)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    assert "semi-coarsened grids" in m.message
    levels = m.report.levels
    # the first attempt's grids are listed first, all skipped; the second's follow, from its
    # coarsest grid (the same 24 x 31 both chains start from) to the finest
    restart = max(i for i, level in enumerate(levels) if tuple(level.nodes) == (24, 31))
    assert restart > 0 and all(level.skipped for level in levels[:restart])
    assert any(tuple(level.nodes) == (47, 120) and not level.converged for level in levels[:restart])
    assert not any(level.skipped for level in levels[restart + 1 :] if level.converged)
    assert tuple(levels[-1].nodes) == (92, 120) and levels[-1].continuation_steps == 0
    # the finest grid took its steps in the second attempt alone (none before the restart), and
    # the second attempt is the solve through those grids alone: the same mesh and history
    assert m.iterations == levels[-1].newton_iterations <= 15
    alone = otmesh.solve(rho, n=(92, 120), domain=domain, semi_coarsening=False)
    assert [tuple(level.nodes) for level in alone.report.levels] == [tuple(level.nodes) for level in levels[restart:]]
    assert np.array_equal(m.x, alone.x) and np.array_equal(m.y, alone.y)
    assert np.array_equal(m.history, alone.history) and m.iterations == alone.iterations


def test_a_semi_coarsened_grid_below_a_single_grid_that_fails_gives_way_to_the_other():
    # Reliability campaign seed 0, case 110: a ring of height 417 about half a cell wide on a
    # 6.33 x 0.319 box, 22 x 29 nodes (cells 26 times longer along x): one grid, nothing coarser
    # in nested iteration. Plain Newton from the identity fails there (2 steps); the semi-coarsened
    # grid below (22 x 15) falls short of full strength in continuation (261 Newton steps), so
    # the solve starts again through the grids that coarsen every axis: the same 2 steps, the 12 x
    # 15 grid below and three inserted between, and 18 finest-grid steps (measured). The first
    # attempt's grid and the finest grid's 2 steps there are listed as skipped and counted
    rho = otmesh.densities.ring(
        417.2400822046547, 520.9237844331496, 0.0740434284825835, centre=(6.521705729945317, -1.5534307666106226)
    )
    domain = ((1.973712878326277, 8.29958767666997), (-1.8486052343485055, -1.5300122490661199))
    m = otmesh.solve(rho, n=(22, 29), domain=domain)
    assert m.converged and m.invalid_cells == 0 and "semi-coarsened grids" in m.message
    first, spent, *rest = m.report.levels
    assert tuple(first.nodes) == (22, 15) and first.skipped and not first.converged
    assert tuple(spent.nodes) == (22, 29) and spent.skipped and spent.newton_iterations > 0
    alone = otmesh.solve(rho, n=(22, 29), domain=domain, semi_coarsening=False)
    assert [tuple(level.nodes) for level in rest] == [tuple(level.nodes) for level in alone.report.levels]
    assert m.iterations == spent.newton_iterations + alone.iterations
    assert np.array_equal(m.x, alone.x) and np.array_equal(m.y, alone.y)


def test_a_single_grid_that_cannot_start_from_the_semi_coarsened_grids_tries_the_others():
    # Reliability campaign seed 0, case 720: a ring of height 335 narrower than the cells across
    # and along (about a quarter of a cell across) on a 2.09 x 0.548 box, 21 x 26 nodes of 5:1
    # cells: one grid, nothing coarser in nested iteration. Every grid below it needs continuation
    # in the strength, in either chain; through the semi-coarsened grids (21 x 14, then y refined
    # alone, grids inserted) the finest grid's plain Newton failed from the 21 x 22 grid's mesh
    # and its own continuation took 125 more steps (128 in all, measured). The solve now gives
    # that chain up there, before continuation on the finest grid, and starts again through the
    # grids that coarsen every axis, from whose 18 x 22 grid's mesh the means converge: 7 + 13 =
    # 20 steps (measured).
    rho = otmesh.densities.ring(
        335.05553114819105, 434.88674236720476, 0.1701674708032911, centre=(1.9290296857316402, -0.3982712218547483)
    )
    domain = ((0.001160787690520415, 2.0869219719110834), (-0.8312974583086596, -0.2833222062364742))
    m = otmesh.solve(rho, n=(21, 26), domain=domain)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    assert "the finest grid could not start from them" in m.message
    levels = m.report.levels
    # the first attempt's grids and the finest grid's steps there, listed first and skipped
    spent = max(i for i, level in enumerate(levels) if level.skipped)
    assert tuple(levels[0].nodes) == (21, 14) and tuple(levels[spent].nodes) == (21, 26)
    assert all(level.skipped for level in levels[: spent + 1]) and levels[spent].continuation_steps == 0
    # the second attempt is the solve through the other grids alone, and both attempts' steps count
    alone = otmesh.solve(rho, n=(21, 26), domain=domain, semi_coarsening=False)
    assert [tuple(level.nodes) for level in levels[spent + 1 :]] == [
        tuple(level.nodes) for level in alone.report.levels
    ]
    assert np.array_equal(m.x, alone.x) and np.array_equal(m.y, alone.y)
    assert m.iterations == levels[spent].newton_iterations + alone.iterations
    assert levels[-1].continuation_steps == 0 and m.iterations < 30
