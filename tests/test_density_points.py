"""rho averaged over each node's dual cell (density_points): the same order, exact Newton, and a
mesh for features narrower than the cells."""

import numpy as np
import pytest

import otmesh
from conftest import UNIT, assert_untangled, observed_orders
from otmesh import densities as D
from test_exact import _front_exact


def _narrow_ring(n):
    # a ring a quarter of a uniform cell wide: point values see it at a few nodes only
    h, a = 1.0 / (n - 1), 0.3
    return D.ring(300.0, 1.0 / (2 * a * 0.25 * h), a, centre=(0.5, 0.5))


def test_front_second_order_with_dual_cell_means():
    # the mean over a cell of width h differs from the point value by (h^2 / 24) rho'': the
    # averaged scheme converges to the exact 1-D map at second order, like the point scheme
    alpha, beta = 10.0, 40.0
    rho = D.front(alpha, beta, normal=(1, 0), offset=0.5)
    errors, gaps = [], []
    for cells in (64, 128, 256):
        m = otmesh.solve(rho, n=cells + 1, domain=UNIT, density_points=3)
        p = otmesh.solve(rho, n=cells + 1, domain=UNIT, density_points=1)
        assert_untangled(m)
        assert m.report.levels[-1].density_points == 3
        xe, theta = _front_exact(m.xi, alpha, beta)
        errors.append(np.max(np.abs(m.x - xe[:, None])))
        gaps.append(np.max(np.abs(m.x - p.x)))
        assert m.theta == pytest.approx(theta, rel=1e-5)
    print("errors", errors, "orders", observed_orders(errors), "gap to point values", gaps)
    assert np.all(observed_orders(errors) >= 1.8), errors
    # and the two schemes' meshes differ by O(h^2)
    assert np.all(observed_orders(gaps) >= 1.8), gaps


def test_newton_stays_quadratic_with_dual_cell_means():
    # the linearisation includes d(mean)/dJ: the last steps square the residual (a Jacobian
    # missing that term would converge linearly, at a fixed ratio)
    m = otmesh.solve(D.ring(10, 200, 0.25), n=65, domain=((-0.5, 0.5),) * 2, density_points=3, rtol=1e-12)
    h = m.report.history
    k = np.flatnonzero(h < 1e-2)
    assert len(k) >= 2
    for i in k[:-1]:
        # r_{k+1} <= C r_k^2 with C = 20 (measured 0.5-3); rounding floors it near 1e-13
        assert h[i + 1] <= max(20 * h[i] ** 2, 1e-12), h


def test_sub_cell_ring_gets_a_mesh_with_auto_sampling():
    rho = _narrow_ring(33)
    point = otmesh.solve(rho, n=33, domain=UNIT, density_points=1, check=False)
    assert not point.converged  # the node-sampled problem: continuation stalls (measured)
    assert point.min_cell_area > 0  # but what it returns is a valid mesh, said to be unconverged
    m = otmesh.solve(rho, n=33, domain=UNIT)  # auto: switches to dual-cell means
    assert m.converged and m.residual <= 1e-10
    # the finest grid's means have sub-cells no longer than those of the 28 x 28 grid before it
    # (15 points per axis, cells 1/27): at least 15 * 27 / 32 = 12.7 points, so 13 (it took 3
    # before that rule, and 69 finest-grid Newton steps against 65 now: measured)
    below, finest = m.report.levels[-2], m.report.levels[-1]
    assert tuple(below.nodes) == (28, 28) and below.density_points == 15
    assert finest.density_points == 13
    assert_untangled(m)
    # the ring is centred in the square: the mesh has the square's symmetries (the sample
    # offsets are symmetric too), to the solver's tolerance
    assert np.max(np.abs(m.x + m.x[::-1, :] - 1.0)) < 1e-8
    assert np.max(np.abs(m.x - m.y.T)) < 1e-8
    # and it resolves the ring: the smallest cells sit on it, many times smaller than uniform
    areas = np.diff(m.x, axis=0)[:, :-1] * np.diff(m.y, axis=1)[:-1, :]
    assert areas.min() < 0.2 / 32**2


def test_auto_sampling_averages_where_the_grid_does_not_resolve_rho():
    # the paper's ring (width ~1/100) on the nested grids of n = 257: the means over the start
    # mesh's dual cells differ from the node values by more than 5% on the 17-node grid (a cold
    # start from the identity), averaged. The finer grids start from the coarser grid's adapted
    # mesh: node values first, kept while every Newton step is a full one that halves max |F| or
    # ||F||_2 (here all of them). On the 17-node grid the 3- and 5-point means differ by more
    # than 5% as well (the ring is a fifth of a cell wide there), the 5- and 7-point ones less:
    # 5 points per axis
    m = otmesh.solve(D.ring(10, 200, 0.25), n=257, domain=((-0.5, 0.5),) * 2)
    assert [level.density_points for level in m.report.levels] == [5, 1, 1, 1, 1]
    assert m.converged and m.iterations <= 5
    # an explicit choice is kept on every grid
    m1 = otmesh.solve(D.ring(10, 200, 0.25), n=257, domain=((-0.5, 0.5),) * 2, density_points=1)
    assert all(level.density_points == 1 for level in m1.report.levels)
    # the finest grids solve the same discrete problem from different starts: the same mesh
    assert np.max(np.abs(m1.x - m.x)) < 1e-9


def test_dual_cell_means_on_periodic_and_3d_grids():
    # periodic axes wrap the samples: a shock along (1, 1) on the periodic square, solved with
    # means and with point values; the meshes differ by O(h^2) (measured gaps 7.9e-4, 2.2e-4,
    # 5.8e-5 for n = 33, 65, 129: orders 1.8, 1.9)
    rho = D.linear_shock(10, 20, (1, 1))
    gaps = []
    for n in (33, 65, 129):
        p = otmesh.solve(rho, n=n, bc="periodic", density_points=1)
        m = otmesh.solve(rho, n=n, bc="periodic", density_points=2)
        assert m.converged
        gaps.append(np.max(np.abs(m.x - p.x)))
    assert np.all(observed_orders(gaps) >= 1.6), gaps
    # 3-D, Neumann ends reflecting the samples: a centred ring gives a mesh symmetric in every
    # axis, and the gap to point values shrinks with h (1.3e-2, 5.7e-3 at n = 17, 33: this ring,
    # 0.1 wide, is not yet resolved at h = 1/16, so the ratio is below the asymptotic 4)
    r3 = D.ring(10, 20, 0.25, centre=(0, 0, 0))
    gaps = []
    for n in (17, 33):
        m3 = otmesh.solve(r3, n=n, domain=((-0.5, 0.5),) * 3, density_points=2)
        p3 = otmesh.solve(r3, n=n, domain=((-0.5, 0.5),) * 3, density_points=1)
        assert m3.converged and m3.report.levels[-1].density_points == 2
        assert np.max(np.abs(m3.z + m3.z[:, :, ::-1])) < 1e-9
        assert np.max(np.abs(m3.x - np.transpose(m3.z, (2, 1, 0)))) < 1e-9
        gaps.append(np.max(np.abs(m3.z - p3.z)))
    assert gaps[1] < 0.5 * gaps[0], gaps


@pytest.mark.parametrize("bad", [0, 17, 2.5, "3"])
def test_bad_density_points(bad):
    with pytest.raises((ValueError, TypeError), match="density_points"):
        otmesh.solve(D.constant(), n=9, density_points=bad)


def _dual_cell_means(m, counts):
    """rho averaged at the midpoints of counts[0] x ... x counts[d - 1] sub-cells of each node's
    dual cell (an int: that many on every axis), mapped by the node's J (numpy, independently of
    the C++; any dimension): Neumann ends reflect, periodic axes wrap."""
    d = m.dim
    counts = (counts,) * d if isinstance(counts, int) else tuple(counts)
    J = m.jacobian
    axes = [getattr(m, name) for name in ("xi", "eta", "zeta")[:d]]
    nodes = [getattr(m, name) for name in ("x", "y", "z")[:d]]
    offs = [((np.arange(c) + 0.5) / c - 0.5) * (ax[1] - ax[0]) for ax, c in zip(axes, counts)]
    total = np.zeros(m.shape)
    for s in np.stack(np.meshgrid(*offs, indexing="ij"), -1).reshape(-1, d):
        p = [nodes[a] + J[..., a, :] @ s for a in range(d)]
        for a, ax in enumerate(axes):
            lo, L = ax[0], ax[-1] - ax[0]
            if m.bc[a] == "periodic":
                p[a] = lo + np.mod(p[a] - lo, L)
            else:
                r = np.mod(p[a] - lo, 2 * L)
                p[a] = lo + np.where(r > L, 2 * L - r, r)
        total += m.density(*p)
    return total / np.prod(counts)


def test_beyond_the_sample_budget_the_short_axes_take_fewer_points():
    # 16 points per axis on 9 x 41 x 9 nodes would be 16^3 = 4096 samples a node, 1.4e7 over the
    # grid, beyond the 2^22 budget: the long axis (cells 0.1 long, 0.025 across) keeps 16 and the
    # short ones take the fewest of 16, 14, ... whose sub-cells are no longer, 4 (0.025 / 4 =
    # 0.1 / 16). rho_h is the mean at those 4 x 16 x 4 points, not at 16^3
    rho = D.ring(5.0, 20.0, 0.5, centre=(0.1, 2.0, 0.1))
    m = otmesh.solve(rho, n=(9, 41, 9), domain=((0, 0.2), (0, 4), (0, 0.2)), density_points=16)
    assert m.converged and m.report.density_points == 16
    assert np.max(np.abs(m.report.rho_h / _dual_cell_means(m, (4, 16, 4)) - 1)) < 1e-12
    # the 16^3 rule differs from it by the midpoint rule's error across, (0.025 / 4)^2 / 24 of
    # rho'' / rho against 16's (1.4e-4 measured): far above the 1e-12 rounding of the check above
    assert np.max(np.abs(m.report.rho_h / _dual_cell_means(m, (16, 16, 16)) - 1)) > 1e-6
    # within the budget (8^3 samples a node: 1.7e6) every axis keeps its points
    m8 = otmesh.solve(rho, n=(9, 41, 9), domain=((0, 0.2), (0, 4), (0, 0.2)), density_points=8)
    assert np.max(np.abs(m8.report.rho_h / _dual_cell_means(m8, (8, 8, 8)) - 1)) < 1e-12


@pytest.mark.parametrize("case", ["neumann ring", "periodic shock"])
def test_rho_h_is_the_dual_cell_mean_and_the_residual_is_the_meshs(case):
    if case == "neumann ring":
        m = otmesh.solve(_narrow_ring(33), n=33, domain=UNIT)
    else:
        m = otmesh.solve(D.linear_shock(10, 20, (1, 2)), n=(33, 25), bc="periodic", density_points=3)
    # (auto sampling takes 13 points per axis on the ring's finest grid: see
    # test_sub_cell_ring_gets_a_mesh_with_auto_sampling)
    p = m.report.density_points
    assert p == (13 if case == "neumann ring" else 3)
    means = _dual_cell_means(m, p)
    assert np.max(np.abs(m.report.rho_h / means - 1)) < 1e-12
    # the report's residual is that of rho_h det J = theta_h on the returned mesh
    F = np.log(means) + np.log(np.linalg.det(m.jacobian)) - np.log(m.theta_h)
    assert abs(np.max(np.abs(F)) - m.residual) < 1e-12 + m.report.rounding_level


def test_the_mean_takes_the_points_it_needs():
    # Reliability campaign case 428: a ring a twentieth of a cell wide across x (alpha2 = 6888,
    # a = 0.0217: width ~0.0034 against cells 0.071 x 0.0047) on a 1.78 x 0.205 box, 26 x 45
    # nodes. The 3-point mean aliases it (sub-cells 7 times wider than the ring) and its discrete
    # problem is not reached: continuation_failed. Auto sampling raises the points per axis
    # until the mean is within 5% of the next one's on the grid's start mesh: 15 and 13 here
    # (measured), and the solve converges in 9 finest-grid Newton steps
    rho = D.ring(156.878, 6888.45, 0.0216723, centre=(1.85454, -0.965874))
    kw = dict(n=(26, 45), domain=((1.342081638170363, 3.1201600112082106), (-1.0698248266958839, -0.86531057771418)))
    with pytest.raises(otmesh.ConvergenceError, match="continuation_failed"):
        otmesh.solve(rho, density_points=3, **kw)
    m = otmesh.solve(rho, **kw)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    assert all(level.density_points > 3 for level in m.report.levels)
    assert m.iterations < 30
    # rho_h is the mean at the points the finest grid took
    p = m.report.density_points
    assert np.max(np.abs(m.report.rho_h / _dual_cell_means(m, p) - 1)) < 1e-12


def test_node_values_that_crawl_give_way_to_the_means_at_once():
    # Reliability campaign case 661: a ring of height 399 on a 0.785 x 2.93 box, 85 x 116 nodes.
    # On its 85 x 116 grid, started from the 71 x 98 grid's adapted mesh, auto sampling chose node
    # values (the gap predicted from the coarser grid was under 5%), and Newton with them took 12
    # steps cut to 0.17-0.5 by the line search before the means converged in 7 (38 finest-grid
    # steps in all, with the attempts before an inserted grid). Node values now end at their
    # first step cut below 1/4 (kCrawlingStep): 11 finest-grid steps (measured), the means'.
    rho = D.ring(399.373, 12.346, 0.184296, centre=(0.791687, -0.595711))
    kw = dict(n=(85, 116), domain=((0.10308749790140093, 0.8877081514815761), (-0.9480586077883011, 1.982611040081808)))
    m = otmesh.solve(rho, **kw)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    assert m.iterations < 30
    assert m.levels[-1].density_points > 1 and m.levels[-1].continuation_steps == 0


def test_node_values_after_a_grid_that_needed_the_means_fall_back_to_them_at_once():
    # Reliability campaign case 502: a ring of height 409 about a cell wide on a 1.14 x 4.4 box,
    # 19 x 29 nodes. The 10 x 15 grid below it converges only with the means (continuation in the
    # strength). The 14 x 21 grid's start, that grid's adapted mesh, was predicted resolved, so
    # auto sampling took node values; they failed after one step, a 12 x 18 grid was inserted, and
    # it and every grid after it redid continuation with the means (70-75 Newton steps each, 70 on
    # the finest). Node values that fail after a grid that needed the means now give way to the
    # means from the same start, before a grid is inserted: the 14 x 21 grid converges in 6 steps,
    # the finest in 11 (measured), no grid inserted and no continuation above the coarsest.
    rho = D.ring(409.485, 87.9875, 0.145102, centre=(-0.748424, 1.23969))
    domain = ((-1.3348375259279641, -0.19487268516363532), (0.07268560536059177, 4.476134413161281))
    # (through the grids that coarsen every axis, where this was measured)
    m = otmesh.solve(rho, n=(19, 29), domain=domain, semi_coarsening=False)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    assert m.iterations < 30
    coarsest, *finer = m.levels
    assert coarsest.density_points > 1 and coarsest.continuation_steps > 0
    assert [tuple(level.nodes) for level in finer] == [(14, 21), (19, 29)]
    assert all(level.density_points > 1 and level.continuation_steps == 0 for level in finer)


def test_newton_that_converges_only_linearly_ends_after_three_full_steps():
    # Reliability campaign seed 7, case 337: a sinusoid of height 172 on a 5.19 x 4.81 box,
    # periodic in y though it jumps by 70 across the seam there (PeriodicityWarning), 124 x 93
    # nodes. Its means, whose quadrature points jump rho as they cross the seam, took full Newton
    # steps at max|F| 0.0216, 0.0191, 0.0189, 0.019, 0.0189 and then halved ones to 0.006 on the
    # finest grid, 15 steps before a grid was inserted below it and 12 after: 39 finest-grid
    # steps. Three full steps in a row below max|F| 0.1 that halve neither max|F| nor ||F||_2
    # now end Newton there (kSlowSteps): 26 (measured), the same grids inserted.
    rho = D.sinusoid(
        171.806973169855,
        0.6603897786731181,
        0.962436342721054,
        period=5.193624068792737,
        shift=1.7379678050543075,
        y0=1.9649697196073448,
    )
    domain = ((1.7379678050543075, 6.931591873847044), (-0.4411211371952901, 4.371060576409979))
    with pytest.warns(otmesh.errors.PeriodicityWarning):
        m = otmesh.solve(rho, n=(124, 93), domain=domain, bc="periodic")
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    assert m.iterations < 30
    assert m.levels[-1].continuation_steps == 0


def test_the_grid_below_a_solves_only_grid_tests_its_own_sampling():
    # Reliability campaign case 110: a ring of height 417, half a cell across and a 23rd of a cell
    # wide along x, on a 6.33 x 0.319 box, 22 x 29 nodes (a solve's only grid: the 12 x 15 grid
    # below it is solved first when Newton from the identity fails). The grid below inherited the
    # finest grid's prediction of its own next grid (none: no gap), so it sampled rho at its nodes
    # untested; they and then the finest grid's node values converged (16 steps) to a mesh that
    # does not see the ring: theta_h 57% below the mean of rho over the mesh (measured). The grid
    # below now tests its gap like any first grid: the means on every grid, theta_h within 6.9%
    # of it (measured; the finest grid's 15-point means still alias the ring a little). Every
    # coarser grid runs continuation in the strength; the finest grid, which ran it too (181
    # finest-grid steps, crawling at 3-10% of the Newton step: see the README's slow cases), now
    # converges from the last grid's solution in 18 steps (measured), since the density model is
    # limited inside continuation (kDensityTrust) and the coarser grids' solutions changed with it.
    # Fewer than 30 is issue 10's step target.
    rho = D.ring(417.24, 520.924, 0.0740434, centre=(6.52171, -1.55343))
    domain = ((1.973712878326277, 8.29958767666997), (-1.8486052343485055, -1.5300122490661199))
    m = otmesh.solve(rho, n=(22, 29), domain=domain)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    assert all(level.density_points > 1 for level in m.levels if level.converged)
    assert abs(m.theta_h / m.theta - 1.0) < 0.1  # (0.069 measured, 0.57 before)
    assert m.iterations < 30


def test_node_values_that_miss_rhos_mass_on_a_coarse_grid_give_way_to_the_means():
    # The FEM user: the L2 monitor of u = tanh(200 (r^2 - 0.09)) on [-1, 1]^2 at N = 17, a
    # layer a fifteenth of a cell wide. On the 9 x 9 grid below the only grid the means fail in
    # plain Newton and node values converge, but on their own mesh they weigh rho's mass 0.66
    # (|log| of the ratio) below the means: the layer lies between the nodes (densities that jump
    # across a periodic seam, whose node values carry the chain, measured 0.016-0.058; kMassGap
    # 0.2). Kept, they started 12 x 12 and 14 x 14 grids that converged at the nodes too, and the
    # finest grid ran continuation in the strength: 51 steps. Now the 9 x 9 grid continues with
    # the means (it falls short and is dropped), the 12 x 12 grid follows its path with the means,
    # and the finest grid converges from its solution in 17 steps (measured).
    box = ((-1.0, 1.0), (-1.0, 1.0))
    rho = otmesh.monitors.interpolation_error(lambda x, y: np.tanh(200 * (x**2 + y**2 - 0.09)), "L2", domain=box)
    m = otmesh.solve(rho, n=17, domain=box)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    below, *rest = m.levels
    assert tuple(below.nodes) == (9, 9) and not below.converged
    assert all(level.density_points > 1 for level in rest)
    assert m.iterations < 30
    assert m.levels[-1].continuation_steps == 0


def test_node_values_whose_mesh_misses_rhos_mass_give_way_to_the_means():
    # Reliability campaign case 140: a bump of height 321 seven cells wide on a 0.43 x 0.49 box,
    # 82 x 81 nodes. The coarse grids needed the means; the finest grid's gap, predicted from theirs
    # as falling with h^2 (0.0066), chose node values, which converged in 15 steps to a mesh that
    # adapted to a problem that does not see the bump: theta_h 25% below the mean of rho over the
    # mesh (3-point Gauss). Converged node values are now kept only if the midpoint rule over their
    # mesh's cells weighs rho's mass within 1% of theta_h |box| (0.055 measured here; resolved
    # densities measure 0.0002-0.0013); else the means are solved from the grid's adapted start:
    # theta_h within 0.5% (measured 0.4%), 22 finest-grid steps (15 node values, 7 means).
    rho = D.ring(320.753, 664.035, 0.0, centre=(1.66582, 2.05124))
    domain = ((1.5542569328238098, 1.9846703854863164), (1.6630239213744984, 2.153497877237418))
    m = otmesh.solve(rho, n=(82, 81), domain=domain)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    assert m.levels[-1].density_points > 1
    assert abs(m.theta_h / m.theta - 1.0) < 0.02  # (0.0042 measured, 0.25 before)
    assert m.iterations < 30


def test_a_coarse_grids_node_values_that_miss_rhos_mass_give_way_to_continuation_with_the_means():
    # Reliability campaign seed 21, case 385: a bump of height 164, a sixth of a cell wide along x,
    # on a 4.25 x 0.186 box, 37 x 27 nodes (cells 17:1). The semi-coarsened 19 x 27 grid's node
    # values converged, weighing rho's mass 2.6% off theta_h |box| on their mesh; the means failed
    # from that mesh at once, the node values stood, and the finest grid, which needs the means,
    # started from a map that does not see the bump: 81 finest-grid steps, 76 of them in
    # continuation (measured). That grid now continues in the strength with the means (coarse
    # steps, a quarter of the finest grid's cost each), and the finest grid converges from the
    # chain in 9 (measured).
    rho = D.ring(163.89144470804928, 2916.9018425329414, 0.0, centre=(3.7735485347065274, -0.22904857257358688))
    domain = ((-0.023376817214965318, 4.230199773416873), (-0.24822925349792913, -0.062435602591801115))
    m = otmesh.solve(rho, n=(37, 27), domain=domain)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    first = m.levels[0]
    assert tuple(first.nodes) == (19, 27) and first.density_points > 1 and first.continuation_steps > 0
    assert m.levels[-1].continuation_steps == 0 and m.iterations < 15
    # the means' solution weighs rho's mass over its mesh as theta_h says (0.7% measured)
    assert abs(m.theta_h / m.theta - 1.0) < 0.02


def test_a_coarse_grids_failed_continuation_retests_the_means_on_its_last_mesh():
    # Reliability campaign seed 23, case 968: a bump of height 334 whose width (0.019) is a tenth
    # of a cell along y, 0.044 from the box's side, on a 0.203 x 3.41 box, 50 x 20 nodes (cells
    # 43:1). The means' 7 points per axis were resolved on the uniform mesh (the 7- and 9-point
    # means of rho over each cell differ by at most 0.4%, kResolvedGap 5%), but continuation with
    # them stalled on every grid below the finest (26 x 20, 36 x 20, 42 x 20; 150-220 Newton steps
    # each), and the finest grid ran its own: 161 finest-grid steps (measured). On the last mesh
    # of the 26 x 20 grid's path, its cells moved towards the bump, the test asks for 15 points;
    # the next grid's means take them, its continuation converges, and the finest grid converges
    # from it in 8 steps (measured).
    rho = D.ring(333.7402301234217, 2716.3226206992317, 0.0, centre=(1.6683602476247243, 0.3652226012798361))
    domain = ((1.546923743913736, 1.7500503629012538), (0.32104104729500804, 3.735498755950439))
    m = otmesh.solve(rho, n=(50, 20), domain=domain)
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    first, below = m.levels[0], m.levels[-2]
    assert tuple(first.nodes) == (26, 20) and first.skipped and first.continuation_steps > 0
    # the next grid's means take at least the retested points (sub-cells no longer than theirs)
    assert below.converged and below.density_points > 7
    assert m.levels[-1].continuation_steps == 0 and m.iterations < 15


def test_node_values_that_weigh_rhos_mass_are_kept():
    # The other side of the same test: a ring the grid resolves (height 10, 1/200 of the box
    # wide at radius 0.25, 129^2) keeps node values on its finest grid (the midpoint rule over the
    # mesh's cells agrees with theta_h |box| to O(h^2): 1.8e-4 on this grid, kMeshMassGap 0.01),
    # and theta_h agrees with the 3-point quadrature of rho over the mesh to the scheme's O(h^2)
    # error (8.9e-4 measured)
    m = otmesh.solve(D.ring(10.0, 200.0, 0.25), n=129, domain=((-0.5, 0.5), (-0.5, 0.5)))
    assert m.converged and m.levels[-1].density_points == 1
    assert abs(m.theta_h / m.theta - 1.0) < 3e-3


def test_a_density_that_jumps_across_a_periodic_seam_keeps_its_node_values():
    # Campaign seed 7, case 813: a sinusoid of height 51 on a 2.41 x 1.32 torus that jumps across
    # its seam in y, 22 x 31 nodes. The midpoint rule over the node values' mesh sees the seam's
    # jump (theta_h 4.5% off it, 0.034 |log|: the seam's nodes weigh one side), but the means,
    # whose samples jump rho as the mesh moves them across the seam, do not converge there: tried,
    # they failed after 6-15 steps (25-34 finest-grid steps in all). The mesh-mass test is not
    # applied where rho jumps across a periodic seam (otmesh._core.seam_jumps): 19 steps, node
    # values (measured).
    rho = D.sinusoid(
        51.32235999866199,
        3.8308042644847964,
        0.2643572497098614,
        period=2.4131226811870277,
        shift=-0.6988400361699569,
        y0=1.8488699532903246,
    )
    domain = ((-0.6988400361699569, 1.7142826450170707), (1.1879768290156711, 2.509763077564978))
    grid, _, _ = otmesh.solver.make_grid((22, 31), domain, "periodic")
    ((axis, jump, top),) = otmesh._core.seam_jumps(grid, rho.core_for(2))
    assert axis == 1 and jump > 1e-3 * top
    with pytest.warns(otmesh.errors.PeriodicityWarning):
        m = otmesh.solve(rho, n=(22, 31), domain=domain, bc="periodic")
    assert m.converged and m.residual <= 1e-10 and m.invalid_cells == 0
    assert m.levels[-1].density_points == 1
    assert m.iterations < 22  # (19 measured; 25 with the means tried, 34 without their crawl stop)
