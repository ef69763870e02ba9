#include "otmesh/monge_ampere.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "continuation.hpp"
#include "level_solver.hpp"
#include "otmesh/interpolate.hpp"
#include "otmesh/ma_discretization.hpp"
#include "otmesh/seam.hpp"
#include "otmesh/symmetric.hpp"
#include "otmesh/transfer.hpp"

namespace otmesh {

std::string to_string(SolveStatus s) {
    switch (s) {
        case SolveStatus::Converged:
            return "converged";
        case SolveStatus::MaxIterations:
            return "max_iterations";
        case SolveStatus::LineSearchFailed:
            return "line_search_failed";
        case SolveStatus::ContinuationFailed:
            return "continuation_failed";
        case SolveStatus::NotAdmissible:
            return "not_admissible";
        case SolveStatus::Stagnated:
            return "stagnated";
    }
    return "unknown";
}

namespace {

/// Cells of a grid of nested iteration / cells of the next coarser one: `nested_ratio`, or
/// 2^(2/D), so that each coarser grid has a quarter of the next one's nodes in any dimension.
template <int D>
double nested_ratio(const NewtonOptions& opt) {
    return opt.nested_ratio > 0.0 ? opt.nested_ratio : std::pow(2.0, 2.0 / D);
}

/// Cells of an axis of g coarsened by `ratio` (halving keeps the grids nested: every other
/// node; other ratios round).
inline int coarsened_cells(const Axis& a, double ratio) {
    const int cells = a.n - 1;
    return ratio == 2.0 ? (cells + 1) / 2 : int(std::lround(cells / ratio));
}

/// g with its axes coarsened by `ratio` where that leaves at least floor_cells cells (none if no
/// axis can be); with `semi`, as multigrid semi-coarsens (semi_coarsened_axes): of the axes that can be
/// coarsened, only those whose spacing is within sqrt(2) of the smallest such spacing, so that a grid of
/// long cells keeps its nodes along the cells' long axis until the cells are square (or the
/// short axes reach floor_cells). Why: where a feature is narrower than the cells along their
/// long axis, the discrete solutions on grids with different nodes along that axis differ by
/// more than the feature, and no coarser grid's solution starts Newton on the finer one (seed
/// 0's case 697 in the README: refining the short axis alone started at max|F| 0.48 and took 4
/// steps, refining the long axis from 53 to 56 nodes started at 4.8 and needed continuation);
/// with the long axis' nodes shared, continuation in the strength runs on a grid coarser
/// across the cells, and the finer grids start from its solution.
template <int D>
std::optional<Grid<D>> coarsened(const Grid<D>& g, double ratio, int floor_cells, bool semi) {
    auto can = [&](const Axis& a) {
        const int coarse = coarsened_cells(a, ratio);
        return coarse >= floor_cells && coarse < a.n - 1;
    };
    std::array<bool, D> pick{};
    if (semi)
        pick = semi_coarsened_axes(g, can);
    else
        for (int a = 0; a < D; ++a) pick[std::size_t(a)] = can(g.axis(a));
    std::array<Axis, D> axes = g.axes;
    bool changed = false;
    for (int a = 0; a < D; ++a)
        if (pick[std::size_t(a)]) {
            axes[std::size_t(a)] = axes[std::size_t(a)].with_nodes(coarsened_cells(axes[std::size_t(a)], ratio) + 1);
            changed = true;
        }
    if (!changed) return std::nullopt;
    return Grid<D>(axes);
}

/// The grids of nested iteration, coarsest first: each coarsened from the next (semi: see
/// coarsened).
template <int D>
std::vector<Grid<D>> grid_chain(const Grid<D>& grid, const NewtonOptions& opt, bool semi) {
    std::vector<Grid<D>> out{grid};
    if (!opt.nested) return out;
    const int floor_cells = std::max(2, opt.coarsest_cells);
    const double ratio = nested_ratio<D>(opt);
    while (std::optional<Grid<D>> c = coarsened(out.back(), ratio, floor_cells, semi)) out.push_back(*c);
    std::reverse(out.begin(), out.end());
    return out;
}

/// Whether two grids of the same box have the same nodes per axis.
template <int D>
bool same_nodes(const Grid<D>& a, const Grid<D>& b) {
    for (int d = 0; d < D; ++d)
        if (a.axis(d).n != b.axis(d).n) return false;
    return true;
}

template <int D>
bool same_grids(const std::vector<Grid<D>>& a, const std::vector<Grid<D>>& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), same_nodes<D>);
}

}  // namespace

template <int D>
std::vector<Grid<D>> nested_grids(const Grid<D>& grid, const NewtonOptions& opt) {
    return grid_chain(grid, opt, opt.semi_coarsening);
}

template <int D>
std::size_t solver_memory_estimate(const Grid<D>& grid, const NewtonOptions& opt) {
    // bytes per unknown of the finest grid, counted from the data structures: two Newton states
    // (nodes, packed J, det, rho, grad rho, F), the split's base derivatives, the linearisation's
    // stencil, its Galerkin hierarchy (3^D slots on a grid 2^-D as large, summed) and multigrid
    // work vectors, the smoother's rounded copy, the FGMRES basis (restart + 1 vectors V and restart vectors Z), and a
    // dozen grid vectors of the Newton step (phi, delta, trial, right side, derivatives of delta).
    const double nj = D * (D + 1) / 2.0;
    const double state = 2.0 * (D + nj + 1 + 1 + D + 1);
    const double base = D + nj;
    const double edges = D == 2 ? 9.0 : 19.0;
    // the coarse levels' total size over the fine grid's, as multigrid coarsens (all axes of a
    // grid of square cells: 1 / (2^D - 1); semi-coarsened thin cells: up to about 1)
    double levels = 0.0;
    for (Grid<D> c = grid; c.size() > std::size_t(opt.multigrid.max_coarse);) {
        const std::array<bool, D> coarsen = coarsened_axes(c);
        std::array<Axis, D> axes = c.axes;
        bool any = false;
        for (int a = 0; a < D; ++a)
            if (coarsen[std::size_t(a)]) {
                axes[std::size_t(a)] = Prolongation1D(c.axis(a), true).coarse;
                any = true;
            }
        if (!any) break;
        c = Grid<D>(axes);
        levels += double(c.size()) / double(grid.size());
    }
    const double coarse = pow3(D) * levels + 3.0;
    const double krylov = 2.0 * opt.krylov.restart + 1.0;
    // the smoother's bfloat16 copy of every level's operator and its float diagonal (in doubles)
    const double smooth = (2.0 * edges + 4.0) / 8.0 + (2.0 * pow3(D) + 4.0) / 8.0 * levels;
    const double misc = 12.0 + D + nj;
    const double per_node = 8.0 * (state + base + edges + coarse + smooth + krylov + misc);
    return std::size_t(per_node * double(grid.size())) + (std::size_t(64) << 20);
}

namespace {

using Clock = std::chrono::steady_clock;
using detail::continue_in_strength;
using detail::LevelSolver;
using detail::max_abs;
using detail::parallel_set;
using detail::PathPoint;
using detail::StrengthPath;

/// Points per axis of the dual-cell mean that auto sampling switches to (the error of the
/// midpoint rule in the mean is 1/9 of the one-point rule's).
constexpr int kAutoDensityPoints = 3;
/// A grid that averages takes 3, 5, ... points per axis: the first whose mean differs from the
/// next one's by at most kResolvedGap on the start's mesh (the midpoint rule aliases a feature
/// narrower than its sub-cells, h / points, and the discrete problem of an aliased mean may have
/// no solution continuation reaches). Measured on the reliability campaign (1000 cases, n <= 129):
/// converged 956 with 3 points always, 973 with at most 7, 974 with 9, 980 with 15. At most 15
/// (density_points' limit is 16), and at most kDensitySampleBudget samples per evaluation over
/// the grid (coarse grids, where a cold start meets the feature on uniform cells, take many; a
/// 257^2 grid 7 per axis; a 3-D grid of 33^3 nodes 3), counted as dual_cell_points samples (so
/// on long cells more along their long axis: the 3-D campaign's case 57, on 32 x 21 x 28 nodes
/// of cells 0.0091 x 0.295 x 0.023, takes 15 along y and 3 across, where 15^3 did not fit).
constexpr int kMaxAutoDensityPoints = 15;
/// Auto sampling averages rho on a grid whose start mesh has its dual-cell means and node values
/// of rho more than this apart (max |log(mean / value)|; 5%: the density varies that much
/// within a cell, the point values no longer stand for it).
constexpr double kResolvedGap = 0.05;
/// Node values that converge on a coarse grid after the means failed there are that grid's
/// solution only if they weigh rho's mass on their own mesh as the means do: within kMassGap
/// (|log| of the ratio of the two masses; 0.2: a fifth of the mass). Measured: a feature lying
/// between the nodes (the FEM user's L2 monitor at K = 200 on the 9 x 9 grid below
/// N = 17: 0.66; campaign case 110, a ring of height 417 half a cell wide on a 12 x 15 grid: 0.91)
/// against densities that jump across a periodic seam, whose node values converge where the
/// means cannot and carry the chain (campaign cases 199, 415, 731: 0.016-0.058).
constexpr double kMassGap = 0.2;
/// Node values that converged on a grid (auto sampling, cold) are kept only if the midpoint
/// rule's integral of rho over the cells of their mesh is within kMeshMassGap of theta_h |box|
/// (|log| of the ratio; one density evaluation per cell); else the means are solved from the
/// grid's adapted start (from the node values' mesh on a grid started from the identity); if
/// they do not converge, a coarser grid continues in the strength with the means, and the node
/// values stand if neither converges. Measured on the reliability campaign (seed 0):
/// resolved densities 0.0002-0.0013; the converged node values whose theta_h was 16-50% below
/// the mean of rho over their mesh (by 3-point Gauss quadrature; the feature between the nodes
/// of a mesh that adapted to the node values: cases 140, 418, 665, 73, 949, 920) 0.023-0.36;
/// their means' theta_h is within 0.1-7%. (The gap predicted for the finest grid from the
/// coarser grids, h^2 decay, was 0.007-0.05 on those, and the means' gap on their final meshes
/// 1.7-4.8: the prediction fails where the mesh adapts to a problem that does not see the
/// feature.) Not where rho jumps across a periodic seam (seam.hpp): there the node values'
/// theta_h is off by O(jump h) at the seam's nodes, the midpoint rule sees it, and the means'
/// Newton steps stall (campaign seed 7, cases 630, 813, 929, 337: 15-26 finest-grid steps became
/// 25-40 with the means tried and failing on every grid that measured more than kMeshMassGap,
/// 0.012-0.07). The gap falls as h^2 where the node values resolve rho: a grid after one whose
/// converged node values measured a gap that predicts less than kMeshMassGap / 10 is not
/// measured (it costs a density evaluation per cell: 0.13 s of a 2.5 s solve at 2049^2,
/// measured; the ring (10, 200, 0.25) there measures 2.4e-3 at 33^2, 1.8e-4 at 129^2, 1.3e-5
/// at 1025^2).
constexpr double kMeshMassGap = 0.01;
/// On a grid started from a coarser grid's adapted mesh that may not resolve rho (the coarser
/// grid's gap, times (h / h_coarse)^2, above kResolvedGap), auto sampling first tries node values
/// for as long as Newton is in its fast regime (every step a full one that halves max |F| or
/// ||F||_2), and switches to the means, with their full allowance from the same start, at the
/// first step that is not. An adapted start mostly converges so (measured on the 3-D ring (10, 200, 0.25) at
/// 129^3, start 6% apart: node values 3.3 s, 27-point means 10.5 s, the same 4 Newton steps),
/// and the means are kept for the starts that need them (issue 10's bump: node values stall
/// within 12 steps, the means converge in 23).

/// Newton steps after a stall at the rounding level, from a fresh split phi = base + psi.
constexpr int kPolishSteps = 4;

/// A coarse grid of nested iteration that started from the next coarser one's solution is
/// solved until max |F| is this fraction of the residual the finer grid will start from. That
/// residual is the difference of the two grids' truncation errors, O(h^2): predicted as this
/// grid's own starting residual times (h_fine / h)^2. Solving further would remove error the
/// interpolation to the finer grid brings back anyway; this fraction leaves at most a tenth of it.
constexpr double kNestedFraction = 0.1;

/// The share of max_iterations an inserted grid may use (measured on the
/// reliability campaign: the same 956 of 1000 converge with 0.75 as with 1, the cases needing 30
/// or more finest-grid steps 15 -> 14, the most 199 -> 174, the ten slowest 4-19 s -> 2.6-16 s:
/// inserted grids that need most of a grid's budget mostly fail, and so does what follows them).
constexpr double kInsertedShare = 0.75;

/// A grid with k times fewer nodes than the finest one may take min(k, kCoarseWork) times
/// max_iterations Newton steps (its steps cost about 1/k of the finest grid's: the same work, at
/// most kCoarseWork = 4 times the steps, the ratio of one nested-iteration level). A coarse
/// grid's continuation in the strength is what every finer grid starts from, and on thin boxes
/// with sub-cell features it took 176-349 Newton steps of 12 x 15 to 31 x 49 nodes (measured on
/// the reliability campaign: with max_iterations = 1000, 6 of the 15 failures then converge in
/// 8-27 finest-grid steps; with this budget 985 -> 992 of 1000 converge, none lost).
constexpr double kCoarseWork = 4.0;

/// Grids nested iteration may insert between two of its own grids (continuation in the grid, see
/// between_grids).
constexpr int kMaxInsertedGrids = 4;
/// between_grids splits an axis only if the finer grid has this many times the coarser one's
/// cells: twice from a grid of nested iteration (refinement 2, then sqrt 2), not down to
/// neighbours a cell apart, where a failed start is not the distance between the grids.
constexpr double kMinSplitRatio = 1.3;

/// A grid between a coarser and a finer one: each axis with at least two cells more on the finer
/// grid gets the geometric mean of the two cell counts, the others the finer grid's. Inserted
/// where Newton on the finer grid cannot start from the coarser grid's solution: a sharp feature
/// the coarser grid under-resolves makes its map's interpolant fold cells of the finer grid, and
/// the start that does not fold keeps only part of it (measured on the reliability campaign:
/// those starts crawl at 1-5% of the Newton step for 12-24 steps; from a grid with half the
/// refinement the same grids converge in a few). None if no axis can be split.
template <int D>
std::optional<Grid<D>> between_grids(const Grid<D>& coarse, const Grid<D>& fine) {
    std::array<Axis, D> axes = fine.axes;
    bool split = false;
    for (int a = 0; a < D; ++a) {
        const int cc = coarse.axis(a).n - 1, cf = fine.axis(a).n - 1;
        const int m = int(std::lround(std::sqrt(double(cc) * double(cf))));
        if (cf >= cc + 2 && double(cf) >= kMinSplitRatio * double(cc) && m > cc && m < cf) {
            axes[std::size_t(a)] = fine.axis(a).with_nodes(m + 1);
            split = true;
        }
    }
    if (!split) return std::nullopt;
    return Grid<D>(axes);
}

/// The fewest cells per axis of a grid below_grid makes.
constexpr int kBelowCells = 4;

/// A grid below a solve's only grid: its axes coarsened by the nested ratio, down to
/// kBelowCells cells (none if no axis can be), semi-coarsened or not as the grids of nested
/// iteration (`semi`; see coarsened). Measured, semi-coarsened against every axis: 3-D campaign
/// seed 5's case 24 (25 x 25 x 24 nodes of cells 35 times longer along y) 36 -> 17 finest-grid
/// steps, seed 6's 93 104 -> 18; 2-D seed 0's 720 (21 x 26 nodes of 5:1 cells, a ring narrower
/// than the cells across too) 13 -> 128, and 110's semi-coarsened grid below fails, where the
/// solve starts again through the other grids (solve_chains). Where nested iteration has no grid coarser than
/// the finest (no axis of twice `coarsest_cells` cells) and Newton from the identity fails or
/// crawls on it, this grid is solved first (continuation in the grid, downwards) and the finest
/// grid started from its solution, instead of continuing in the strength on the finest grid,
/// whose steps count. Measured on the 27 one-grid cases of the reliability campaign (n <= 31
/// per axis): the same 26 converge, the finest-grid steps of case 1 (a front of height 65 on a
/// 17 x 26 grid of 18:1 cells) 112 -> 18, 502 164 -> 70, 966 21 -> 14, 237 16 -> 10, 582 14 -> 8,
/// 720 187 -> 189, 772 12 -> 17, the others within one step. (Below every first grid, finest or
/// not, and recursively: the campaign lost a case, 980 -> 979, the chains of grids growing to 25.)
template <int D>
std::optional<Grid<D>> below_grid(const Grid<D>& g, const NewtonOptions& opt, bool semi) {
    if (!opt.nested) return std::nullopt;
    return coarsened(g, nested_ratio<D>(opt), kBelowCells, semi);
}

/// An estimate of the smallest max |F| double precision resolves on grid g at the state st
/// (pmax = max |psi| of the stored unknown), and the density's share from the last Newton state
/// ns (which has the gradient).
template <int D>
double rounding_level(const Grid<D>& g, const MAState<D>& st, const MAState<D>& ns, double pmax) {
    constexpr double eps = 2.2e-16;
    // eps |psi| / h^2 from the stored unknown, eps |grad phi| / h (|grad phi| ~ 1) from the
    // nested differences of the fixed part
    double inv_h2 = 0.0, inv_h = 0.0;
    for (int a = 0; a < D; ++a) {
        const double h = g.axis(a).h();
        inv_h2 += 1.0 / (h * h);
        inv_h += 1.0 / h;
    }
    // a rounding error dJ in J moves log det J by tr(J^-1 dJ): up to |dJ| tr(J^-1) (J is
    // positive definite), large where the mesh is nearly degenerate
    double amp = 1.0;
    if (st.admissible) {
        const std::ptrdiff_t n = std::ptrdiff_t(st.det.size());
        const double* jac = st.jac.data();
        const double* det = st.det.data();
#pragma omp parallel for schedule(static) reduction(max : amp) if (n > 65536)
        for (std::ptrdiff_t k = 0; k < n; ++k) {
            double adj[sym_size(D)];
            sym_adjugate<D>(jac + std::size_t(k) * std::size_t(sym_size(D)), adj);
            double tr = 0.0;
            for (int a = 0; a < D; ++a) tr += adj[sym_index(D, a, a)];
            amp = std::max(amp, tr / det[k]);
        }
    }
    double rounding = 8.0 * eps * (pmax * inv_h2 + inv_h) * amp;
    // the density itself resolves positions only to eps |x|: log rho is known to
    // eps |x| |grad log rho| (what limits a box far from the origin)
    if (ns.admissible && ns.grad.size() == ns.x.size() && ns.rho.size() * D == ns.x.size()) {
        const std::ptrdiff_t n = std::ptrdiff_t(ns.rho.size());
        double dens = 0.0;
#pragma omp parallel for schedule(static) reduction(max : dens) if (n > 65536)
        for (std::ptrdiff_t k = 0; k < n; ++k)
            for (int a = 0; a < D; ++a) {
                const std::size_t q = std::size_t(k) * D + std::size_t(a);
                dens = std::max(dens, std::abs(ns.x[q]) * std::abs(ns.grad[q] / ns.rho[std::size_t(k)]));
            }
        rounding += 4.0 * eps * dens;
    }
    return rounding;
}

/// The solve on a box of width about 1 (see solve_monge_ampere).
/// Where a warm solve starts: phi on the finest grid, and optionally on each coarser grid of
/// nested iteration (coarsest first; the previous solve's coarse_phi).
struct WarmStart {
    const Vector* phi = nullptr;
    const std::vector<Vector>* coarse = nullptr;
    const std::vector<double>* coarse_residual = nullptr;  ///< what each coarse grid ended at
    const std::vector<int>* points = nullptr;              ///< how each grid sampled rho (auto sampling keeps it)
    /// phi (on the finest grid alone) is only a guess (a predictor): the solve stops before any
    /// Newton step (status MaxIterations, no iterations) if its mesh folds or its max |F| exceeds
    /// guess_limit (otherwise phi is a start like any other, made admissible if it folds)
    bool guess = false;
    double guess_limit = INFINITY;
};

/// What solve_on_box returns for a predictor it does not start from (see WarmStart::guess).
template <int D>
MongeAmpereResult<D> abandoned(MongeAmpereResult<D>& res, double residual) {
    res.status = SolveStatus::MaxIterations;
    res.iterations = 0;
    res.residual = residual;
    res.message = "predictor not used";
    return std::move(res);
}

/// The one-line summary of a solve's outcome: the residual against rtol, the finest grid's Newton
/// steps and, when it did not converge, why (the rounding level, a tangled solution).
template <int D>
std::string result_message(const MongeAmpereResult<D>& res, double rtol) {
    std::ostringstream msg;
    if (res.status == SolveStatus::Converged) {
        msg << "converged: max|F| = " << res.residual << " <= rtol = " << rtol << " after " << res.iterations
            << " Newton steps on the finest grid";
    } else {
        msg << "not converged (" << to_string(res.status) << "): max|F| = " << res.residual << " > rtol = " << rtol
            << " after " << res.iterations << " Newton steps on the finest grid";
        if (res.status == SolveStatus::Stagnated)
            msg << "; the residual is at the rounding level of this grid (about " << res.rounding_level
                << "): ask for rtol above it";
        if (!res.levels.empty() && res.levels.back().tangled_solution > 0)
            msg << "; continuation in the strength reached a solution of this grid's equations whose mesh has "
                << res.levels.back().tangled_solution
                << " inverted cell corners (rho changes faster than this grid resolves: a finer grid or a smoother "
                   "rho)";
    }
    return msg.str();
}

/// Which grids a cold solve_on_box runs through: the semi-coarsened chain (nested_grids) or the
/// one that coarsens every axis. With give_up, the solve returns where the chain has not given
/// the finest grid a start, setting `given_up` to why, so that the other chain can be tried with
/// no more of the finest grid's steps spent than it had spent by then: the grid below the finest
/// is dropped (its continuation fell short), or the finest grid's plain Newton fails from the
/// grid below it where it would continue in the strength, its costliest resort. Measured:
/// campaign seed 0's case 720, a one-grid case whose every grid below needs continuation in
/// either chain, took 128 finest-grid steps, 125 of them in continuation after the
/// semi-coarsened 21 x 22 grid; the other chain's finest grid converges in 13. Tried: giving up
/// also where a grid would be inserted below the finest (at the first, or at the second): seed
/// 3's 300 (a sinusoid on a 0.518 x 0.117 torus whose three starts from semi-coarsened grids
/// fail, a former failure) converged in 15 or 34 finest-grid steps instead of 54, but seed
/// 11's 373 failed (its one inserted grid gives the start; the other chain's finest grid
/// fails) or seed 7's 929 took 36 steps instead of 21.
///
/// With `trial` (the other chain, tried where the semi-coarsened chain would insert a grid below
/// the finest for the first time), the finest grid gets one Newton call, ended once max |F| has not
/// halved in kHalvingSteps steps: if it does not converge, the solve returns (given_up FinestStart)
/// and the semi-coarsened chain goes on with its inserted grid, the trial's finest-grid steps
/// counted; if it does, that is the solve (given_up OtherChain for the semi-coarsened one). Why: a
/// grid inserted there refines only the semi-coarsened axes, and its start can fail as the first
/// did, while the other chain's grid below the finest is another start. Measured on campaigns 2-D
/// seeds 0, 7, 3, 11: seed 3's 300 (three starts from semi-coarsened grids failing, 45 finest-grid
/// steps, before the other chain's 9) 54 -> 22; the trials that fail cost 13 other cases 1-6 steps,
/// the slowest now 26. Without the halving rule on the trial's call, seed 7's 99 took 21 instead of
/// 18 (a trial crawling from 5.4 to 2.2 and back to 2.8, then converging in 13) and seed 3's 313
/// 26, not 22.
struct GridChain {
    enum class GaveUp { No, BelowDropped, FinestStart, OtherChain };
    bool semi = true;
    bool give_up = false;
    bool trial = false;
    bool tried = false;  // (the other chain has been tried: once per solve)
    GaveUp given_up = GaveUp::No;
};

/// The result of a solve through the other chain after the semi-coarsened one gave up: the
/// first attempt's grids listed first, as skipped, its finest-grid steps and Krylov iterations
/// counted, its history first, and the message saying why (`why`).
template <int D>
MongeAmpereResult<D> after_first_chain(MongeAmpereResult<D> first, MongeAmpereResult<D> res, const std::string& why,
                                       double rtol) {
    for (LevelReport& r : first.levels) r.skipped = true;
    res.levels.insert(res.levels.begin(), first.levels.begin(), first.levels.end());
    res.iterations += first.iterations;
    res.krylov_iterations += first.krylov_iterations;
    Vector history = std::move(first.history);
    history.insert(history.end(), res.history.begin(), res.history.end());
    res.history = std::move(history);
    res.message = result_message(res, rtol) + " (after " + std::to_string(first.levels.size()) +
                  " semi-coarsened grids, given up where " + why + ")";
    return res;
}

template <int D>
MongeAmpereResult<D> solve_on_box(const Grid<D>& grid, const Density& rho, const NewtonOptions& opt,
                                  const NewtonCallback& cb, const WarmStart& warm_start, GridChain& chain) {
    if (!(opt.rtol > 0.0) || opt.max_iterations < 1 || opt.max_continuation_steps < 0 || opt.continuation_newton < 1 ||
        !(opt.min_step > 0.0) || !(opt.forcing_max > 0.0) || !(opt.forcing_max < 1.0))
        throw std::invalid_argument("Newton options out of range");
    require_dimension(rho, D);
    // A warm start with the coarse grids' previous solutions runs nested iteration on the
    // correction: each grid starts from its own previous phi plus the change the coarser grid
    // just made, interpolated (the change is smoother and smaller than phi, so its
    // interpolation error, which sets the finer grid's starting residual, is too). Without
    // them a warm start solves on the finest grid alone.
    std::vector<Grid<D>> grids = grid_chain(grid, opt, chain.semi);
    auto fits_warm = [&](const std::vector<Grid<D>>& gs) {
        if (!warm_start.phi || !warm_start.coarse || warm_start.coarse->size() + 1 != gs.size()) return false;
        for (std::size_t l = 0; l + 1 < gs.size(); ++l)
            if ((*warm_start.coarse)[l].size() != gs[l].size()) return false;
        return true;
    };
    // (the previous solve's coarse grids are those of the chain it converged on)
    if (warm_start.phi && !fits_warm(grids))
        if (std::vector<Grid<D>> other = grid_chain(grid, opt, !chain.semi); fits_warm(other)) grids = other;
    const bool warm_nested = fits_warm(grids);
    if (warm_start.phi && !warm_nested) grids = {grid};
    int nl = int(grids.size());
    auto start_of = [&](int l) -> const Vector* {
        if (!warm_start.phi) return nullptr;
        return l == nl - 1 ? warm_start.phi : &(*warm_start.coarse)[std::size_t(l)];
    };
    Vector change;                    // the last grid's phi minus its start (warm nested iteration)
    double predicted_gap = INFINITY;  // auto sampling: the gap this grid is expected to have
    // auto sampling: the mesh-mass gap (kMeshMassGap) this grid's node values are expected to have
    double predicted_mass_gap = INFINITY;
    // rho jumps across a periodic seam (see kMeshMassGap)
    const bool seam_jump = opt.density_points == 0 && !seam_jumps<D>(grid, rho).empty();
    int coarser_points = 1;  // how the last grid that converged sampled rho at its end
    // the sub-cells' length along the longest cell axis of that grid's means (inf: node values),
    // or shorter, as a dropped grid's continuation asked (see retest_means)
    double coarser_sub_cell = INFINITY;
    MongeAmpereResult<D> res;
    res.grid = grid;
    Vector phi;
    double s = 0.0;
    bool have_guess = false;
    // the last grid's continuation path, when it needed one and converged: the next grid follows
    // it (its points interpolated are the predictors of the same steps) if plain Newton fails
    std::vector<PathPoint> path;
    // continuation in the grid: a grid between the last solved one and the next, inserted where
    // the next grid's Newton cannot start from the last one's solution (see between_grids);
    // Newton steps the finest grid spent before a grid was inserted below it stay counted
    std::optional<Grid<D>> pending;
    std::vector<bool> is_inserted(grids.size(), false);
    // the solution on each coarser grid of nested iteration itself, for the next warm start
    // (kept only if every one converged; own_residual < 0: not yet)
    std::vector<Vector> own_phi(grids.size() - 1);
    std::vector<double> own_residual(grids.size() - 1, -1.0);
    std::vector<int> own_points(grids.size() - 1, 1);
    int inserted = 0, carried = 0;  // (inserted: since the last grid of nested iteration itself)
    // the finest grid's means, at a seam jump with a grid to insert below it, ended short of
    // converging from an earlier start (they are not tried again from the next)
    bool finest_means_stalled = false;
    for (int l = 0; l < nl; ++l) {
        if (pending) {
            grids.insert(grids.begin() + l, *pending);
            is_inserted.insert(is_inserted.begin() + l, true);
            pending.reset();
            nl = int(grids.size());
        }
        const auto t0 = Clock::now();
        const Grid<D>& g = grids[std::size_t(l)];
        const bool finest = l == nl - 1;
        double tol = finest ? opt.rtol : std::max(opt.rtol, opt.coarse_rtol);
        // a warm coarse grid is solved as far as its previous solve went, no further: with an
        // unchanged density it does not move, and its change is the density's change alone
        // (twice as far: theta_h is refitted to the start, which moves max |F| by up to its size)
        if (warm_nested && !finest && warm_start.coarse_residual &&
            warm_start.coarse_residual->size() == warm_start.coarse->size())
            tol = std::max(tol, 2.0 * (*warm_start.coarse_residual)[std::size_t(l)]);
        LevelSolver<D> solver(g, rho, opt, l, nl, cb);
        LevelReport rep;
        for (int a = 0; a < D; ++a) rep.nodes.push_back(g.axis(a).n);
        if (finest) rep.newton_iterations = carried;
        // Newton steps this grid may take: a coarser grid's cost less (kCoarseWork); an inserted
        // grid is a step towards the next one, and gets kInsertedShare of them (the rest of the
        // time is the next grid's)
        const double work = std::min(kCoarseWork, std::max(1.0, double(grid.size()) / double(g.size())));
        const int budget =
            std::max(1, int(work * (is_inserted[std::size_t(l)] ? kInsertedShare : 1.0) * double(opt.max_iterations)));
        Vector* hist = finest ? &res.history : nullptr;
        typename LevelSolver<D>::Outcome o;
        bool unrepresented = false;  // node values converged on a mesh where they miss rho's mass
        std::vector<PathPoint> this_path;
        // (after a coarser grid whose continuation fell short of t = 1 this grid starts from the
        // identity, and its continuation follows that grid's path as far as it went)
        const bool follow = l > 0 && !path.empty();
        Vector base;  // phi = base + (Newton's unknown)
        // plain Newton that has not converged within twice a continuation step's allowance is
        // not going to: the rest of the grid's steps go to continuation
        const int plain_max = std::min(budget, 2 * opt.continuation_newton);
        // auto sampling: plain Newton from the grid's start with the sampling choose_points picked
        // (node values get one continuation step's allowance, means twice that); if it fails, the
        // other sampling from the same start (one allowance); if that fails too, continuation with
        // the means (it reaches sub-cell features that node values never do, while node values
        // converge where the means of long, thin cells tilted across a front make Newton stall:
        // both measured on the reliability campaign)
        const bool auto_points = opt.density_points == 0;
        bool resampled = false;
        auto first_max = [&] {
            const int m =
                auto_points && solver.points() == 1 ? std::min(plain_max, opt.continuation_newton) : plain_max;
            return std::min(m, budget - rep.newton_iterations);
        };
        // auto sampling's means on this grid: the points per axis, tested once, on the first
        // mesh they are needed at (0: not yet)
        int means_points = 0;
        // the most points per axis this grid affords (kDensitySampleBudget samples over it)
        auto most_points = [&] {
            int most = kAutoDensityPoints;
            auto samples = [&](int p) {
                double q = 1.0;
                for (int m : dual_cell_points(g, p)) q *= m;
                return double(g.size()) * q;
            };
            while (most + 2 <= kMaxAutoDensityPoints && samples(most + 2) <= kDensitySampleBudget) most += 2;
            return most;
        };
        auto means = [&](const Vector& at) {
            if (means_points == 0) {
                const int most = most_points();
                // no sub-cells longer than the coarser grid's means had (a finer grid's must not
                // sample coarser than it)
                int first = kAutoDensityPoints;
                while (first + 2 <= most && g.longest_h() / first > coarser_sub_cell * (1.0 + 1e-9)) first += 2;
                means_points = solver.converged_points(at, first, most, kResolvedGap);
            }
            return means_points;
        };
        auto resample = [&](Vector& phi0, double& s0, const Vector& start_phi, double start_s, bool cold) {
            if (!auto_points || resampled || rep.newton_iterations >= budget) return false;
            resampled = true;
            solver.set_points(solver.points() == 1 ? means(start_phi) : 1);
            phi0 = start_phi;
            s0 = cold ? solver.initial_s(phi0) : start_s;
            return true;
        };
        auto second_max = [&] { return std::min(opt.continuation_newton, budget - rep.newton_iterations); };
        // plain Newton whose allowance ran out just as its last step was a full one that halved
        // max |F| or ||F||_2 is converging: it gets one more allowance (a continuation step's)
        // to the same target rather than being discarded (campaign case 140, a bump of height
        // 321 seven cells wide: on its 82 x 81 grid node values ran out at 0.42, 0.23, 0.031 of
        // max |F|; a grid was inserted below, the same 12 steps ran out at 0.036 again, and the
        // means then converged: 30 finest-grid steps)
        auto finish = [&](typename LevelSolver<D>::Outcome out, Vector* h, bool fast_only, bool stop_crawling,
                          bool halve_within = false) {
            const int more = std::min(opt.continuation_newton, budget - rep.newton_iterations);
            if (out.status != SolveStatus::MaxIterations || !out.contracting || more <= 0) return out;
            if (h && !h->empty()) h->pop_back();  // (the next call records the same start again)
            const auto next =
                solver.newton(phi, s, 1.0, out.target, more, h, 0.0, fast_only, stop_crawling, halve_within);
            rep.newton_iterations += next.iterations;
            return next;
        };
        // the solve so far, returned with the finest grid's steps listed as a skipped level
        auto give_up_finest = [&](double residual) {
            chain.given_up = GridChain::GaveUp::FinestStart;
            rep.skipped = true;
            rep.krylov_iterations = solver.krylov_iterations();
            rep.density_points = solver.points();
            rep.residual = residual;
            rep.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
            res.krylov_iterations += rep.krylov_iterations;
            res.levels.push_back(rep);
            res.iterations = rep.newton_iterations;
            return std::move(res);
        };
        // a trial of this chain (see GridChain): the finest grid's first Newton call has failed
        const auto trial_failed = [&](const typename LevelSolver<D>::Outcome& out) {
            return chain.trial && finest && out.status != SolveStatus::Converged &&
                   out.status != SolveStatus::Stagnated;
        };
        // auto sampling: rho's means over the dual cells of the start's mesh are compared with its
        // node values; a grid where they differ by more than kResolvedGap averages. The gap falls
        // as h^2 on resolved densities, so a grid whose coarser neighbour predicts a gap below
        // that (its gap times (h / h_coarse)^2) is not tested (the test costs 3^D + 1 density
        // evaluations, most of a Newton step's on a fine grid)
        // (h_next / h)^2 of the coarsest axis refinement to the next grid (0 on the finest)
        double shrink = 0.0;
        if (!finest)
            for (int a = 0; a < D; ++a) {
                const double q = grids[std::size_t(l + 1)].axis(a).h() / g.axis(a).h();
                shrink = std::max(shrink, q * q);
            }
        // the start's state (make_admissible, node values) is kept unless the sampling changes
        auto use_points = [&](int p, const Vector& phi0) {
            if (p == solver.points()) return;
            solver.set_points(p);
            solver.refresh(phi0);
        };
        // (returns true for a trial of node values on an adapted start: see kResolvedGap)
        auto choose_points = [&](const Vector& phi0, bool adapted) {
            if (warm_start.points && !warm_start.points->empty() &&
                (!warm_nested || std::size_t(l) < warm_start.points->size())) {
                // a warm start solves the previous solve's discrete problems (on the finest grid
                // alone, the finest grid's: the last of the previous solve's levels)
                use_points((*warm_start.points)[warm_nested ? std::size_t(l) : warm_start.points->size() - 1], phi0);
                return false;
            }
            double gap = predicted_gap;
            if (adapted) {
                // not tested (a means evaluation, most of a Newton step's cost): predicted
                predicted_gap = gap * shrink;
                use_points(1, phi0);
                return !(gap <= kResolvedGap);
            }
            if (!(gap < kResolvedGap)) gap = solver.sampling_gap(phi0, kAutoDensityPoints).node;
            use_points(gap > kResolvedGap ? means(phi0) : 1, phi0);
            predicted_gap = gap * shrink;
            return false;
        };
        const Vector* start = start_of(l);
        if (start && l > 0 && !have_guess) start = nullptr;  // a coarser grid failed: cold from here
        // the last grid's solution, while a grid may still be inserted before this one
        Vector coarse;
        const double coarse_s = s, coarse_gap = predicted_gap;
        std::optional<Grid<D>> mid;
        if (have_guess && !start && !warm_start.phi && inserted < kMaxInsertedGrids)
            mid = between_grids(grids[std::size_t(l - 1)], g);
        // back to the last grid's solution, with a grid inserted before this one
        auto insert_mid = [&] {
            pending = std::move(mid);
            ++inserted;
            phi = std::move(coarse);
            s = coarse_s;
            predicted_gap = coarse_gap;
            predicted_mass_gap = INFINITY;  // (the inserted grid measures its own)
            --l;
        };
        // the adapted start's s, for auto sampling's means after node values that missed rho's
        // mass (the start's phi is `base`, which plain Newton does not change)
        double start_s = 0.0;
        if (have_guess || start) {
            const bool guess = start && warm_start.guess;
            if (guess) {
                // (sampled as the previous solve's finest grid, which choose_points keeps; the
                // state is tested below, not made admissible: a folding guess is abandoned)
                phi = *start;
                if (warm_start.points && !warm_start.points->empty()) solver.set_points(warm_start.points->back());
                solver.refresh(phi);
            } else if (start && l == 0) {
                phi = *start;
                solver.make_admissible(phi);
            } else if (start) {
                // the grid's previous phi plus the coarser grid's change, or the previous phi alone
                // if that starts closer (where the coarser grid does not resolve the density, its
                // change is not this grid's: a front 3 cells wide at 129^2 moved by 1/70 of the box
                // started the 33 and 65 grids at max |F| 3.2 and 3.7 with the change, 12 steps each)
                if (warm_start.points && std::size_t(l) < warm_start.points->size())
                    solver.set_points((*warm_start.points)[std::size_t(l)]);  // (as choose_points will)
                solver.refresh(*start);
                const double alone = solver.start_residual(solver.best_s());
                phi = interpolate_cubic(grids[std::size_t(l - 1)], change, g);
                parallel_set(phi.size(), phi.data(), [&](std::size_t k) { return phi[k] + (*start)[k]; });
                solver.refresh(phi);
                if (!(solver.start_residual(solver.best_s()) <= alone)) {
                    phi = *start;  // (its mesh is valid: a solve's, whatever the density)
                    solver.refresh(phi);
                }
            } else {
                // the cubic interpolant folds cells where the coarser map's compression changes
                // within a few cells; the convex one does not along the axes, and what of the
                // cubic's accuracy the folding cells allow is kept on top of it
                coarse = std::move(phi);
                phi = interpolate_cubic(grids[std::size_t(l - 1)], coarse, g);
                const bool kept = solver.make_admissible(
                    phi, [&] { return interpolate_convex(grids[std::size_t(l - 1)], coarse, g); });
                if (!kept && mid) {
                    // both interpolants fold cells of this grid: it is too far from the last one
                    // for this density (the start would keep only part of the coarser map)
                    insert_mid();
                    continue;
                }
            }
            const bool trial = auto_points && choose_points(phi, true);
            // s fitted to the start (a coarser grid's theta_h differs by its truncation error)
            if (start) s = solver.best_s();
            if (guess) {
                const double r0 = solver.start_residual(s);
                if (!(r0 <= warm_start.guess_limit)) return abandoned(res, r0);
            }
            base = phi;
            solver.set_base(base);
            start_s = s;
            phi = filled(g.size(), 0.0);
            const Vector phi_start = phi;
            const double s_start = s;
            const double rel = finest ? 0.0 : kNestedFraction * shrink;
            // (with a grid to insert before this one, Newton that crawls from here stops at once;
            // so do node values that auto sampling chose, for the means: campaign case 661 took
            // 12 node-value steps crawling at 0.17-0.5 of the step on its 85 x 116 grid, then
            // 7 with the means; at the first crawling step, 38 -> 11 finest-grid steps, 202
            // 31 -> 26, 140 21 -> 30; campaign: the same 983 converged, 30 or more finest steps 11 -> 10)
            // Where rho jumps across a periodic seam the means' Newton converges only linearly
            // (their quadrature sees the jump; see kMeshMassGap), so a trial of node values there
            // is not ended by its first step that is not a full one, only by a crawling one:
            // campaign seed 11's case 742 (a sinusoid on a 3.23 x 0.154 torus, 126 x 72 nodes):
            // the node values' first step was cut to 0.77 of the Newton step by the untangling
            // line search, the means stalled at max|F| 0.02-0.03 from each of three starts (two
            // grids inserted), and then node values converged in 5 steps (39 finest-grid steps);
            // now 8 (seed 7's 630 36 -> 10)
            const bool fast_only = trial && !seam_jump;
            const bool crawl =
                mid.has_value() || (auto_points && solver.points() == 1 && !trial && !follow) || (trial && seam_jump);
            o = solver.newton(phi, s, 1.0, tol, first_max(), hist, rel, fast_only, crawl, chain.trial && finest);
            rep.newton_iterations += o.iterations;
            o = finish(o, hist, fast_only, crawl, chain.trial && finest);
            if (trial_failed(o)) return give_up_finest(o.residual);
            // node values on a grid whose coarser neighbour converged only with the means (its
            // gap, measured on a mesh whose nodes straddled a sub-cell feature, predicted them
            // resolved) get the means from the same start when they fail, before a grid is
            // inserted: campaign case 348 (a bump of height 160 a third of a cell wide on a
            // 5.38 x 0.286 box): the 54 x 70 grid's node values failed after 4 steps from the
            // 39 x 50 grid's mesh, and every grid after it (an inserted one, then 54 x 70, 64 x
            // 83, 76 x 99) redid continuation in the strength with the means, 68-125 steps each;
            // with the means from that start, 9 steps, and 11 on the finest grid (measured)
            const bool means_after_means = auto_points && !trial && coarser_points > 1 && solver.points() == 1 &&
                                           o.status != SolveStatus::Converged && o.status != SolveStatus::Stagnated;
            // (once only from the finest grid's starts at a seam jump: see finest_means_stalled)
            const bool halving = finest && seam_jump && mid.has_value();
            if ((means_after_means || (trial && o.status != SolveStatus::Converged)) &&
                rep.newton_iterations < budget && !(halving && finest_means_stalled)) {
                // node values left Newton's fast regime (or failed): the means, as if chosen up front.
                // On the finest grid at a seam jump, with a grid to insert below it, they end once
                // max |F| has not halved in kHalvingSteps steps: their Newton converges only
                // linearly there (see kMeshMassGap). Campaign seed 7's case 99, a sinusoid on a
                // 0.999 x 0.126 torus, 84 x 114 nodes: from the 84 x 58 grid's mesh node values
                // crawled after 4 steps, the means took 22 down to a stall at max|F| 0.02-0.06
                // (2.6, 2.1, 1.9, 1.4, 1.3, 0.95, 1.2, ...), and node values converged in 7 from
                // the inserted 84 x 81 grid's mesh: 33 finest-grid steps, now 14. Tried: without
                // the means there, seed 11's 271 (means halving max |F| at every step) failed;
                // ending them at their first step that is not a full one halving it, its 438
                // (1.1, 1.0, 0.53, 0.073, ...) converged with node values, theta_h 20% off the
                // mass of rho over its mesh against 4%; that on every grid, seed 7's 210 carried
                // node values to the finest grid, 5.0% off against 0.85%.
                // Where they end so, short of converging, they are not tried from the finest
                // grid's later starts (those of grids inserted below it): a second stall costs as
                // many steps as the first, while node values from the next start that fail where
                // the means would have converged cost a few. Seed 22's case 866,
                // a sinusoid of height 64 on a 0.227 x 0.459 torus, 70 x 72 nodes: the means stalled
                // at max|F| 0.06-0.07 from the 36 x 72 grid's mesh (10 steps) and again at 0.059
                // from the inserted 50 x 72 grid's (9 steps) before node values converged from the
                // 59 x 72 grid's: 35 finest-grid steps, now 26. Campaign (six seeds of 1000 2-D
                // cases): the same cases converged; 866 35 -> 26, seed 7's 929 25 -> 19, and
                // three cases whose means converge from a later start 2-4 steps more (seed 11's
                // 373 19 -> 22, seed 3's 313 22 -> 26, seed 7's 64 18 -> 20).
                solver.set_points(means(phi_start));
                phi = phi_start;
                s = s_start;
                o = solver.newton(phi, s, 1.0, tol, std::min(plain_max, budget - rep.newton_iterations), hist, rel,
                                  false, mid.has_value(), halving);
                rep.newton_iterations += o.iterations;
                o = finish(o, hist, false, mid.has_value(), halving);
                if (halving && o.status != SolveStatus::Converged && o.status != SolveStatus::Stagnated)
                    finest_means_stalled = true;
            }
            if (mid && o.status != SolveStatus::Converged && o.status != SolveStatus::Stagnated) {
                // Newton does not get from the last grid's solution to this grid's: a grid between
                // them first, and this one from its solution (instead of the other sampling or
                // continuation here); the first time below the finest grid of the semi-coarsened
                // chain, a trial of the other chain first (see GridChain)
                if (finest && chain.semi && chain.give_up && !chain.tried) {
                    chain.tried = true;
                    GridChain other;
                    other.semi = false;
                    other.give_up = true;
                    other.trial = true;
                    MongeAmpereResult<D> alt = solve_on_box(grid, rho, opt, cb, warm_start, other);
                    if (other.given_up == GridChain::GaveUp::No && alt.status == SolveStatus::Converged) {
                        MongeAmpereResult<D> first = give_up_finest(o.residual);
                        chain.given_up = GridChain::GaveUp::OtherChain;
                        return after_first_chain(std::move(first), std::move(alt),
                                                 "a grid would be inserted below the finest; the finest grid "
                                                 "started from the other grids",
                                                 opt.rtol);
                    }
                    // (the trial's grids listed here as skipped; its finest-grid steps are this
                    // grid's, as the steps before an inserted grid are)
                    if (!alt.levels.empty() && alt.levels.back().nodes == rep.nodes) alt.levels.pop_back();
                    for (LevelReport& r : alt.levels) r.skipped = true;
                    res.levels.insert(res.levels.end(), alt.levels.begin(), alt.levels.end());
                    res.krylov_iterations += alt.krylov_iterations;
                    res.history.insert(res.history.end(), alt.history.begin(), alt.history.end());
                    rep.newton_iterations += alt.iterations;
                }
                if (finest) {
                    carried = rep.newton_iterations;
                } else {
                    rep.krylov_iterations = solver.krylov_iterations();
                    rep.density_points = solver.points();
                    rep.residual = o.residual;
                    rep.skipped = true;
                    rep.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
                    res.krylov_iterations += rep.krylov_iterations;
                    res.levels.push_back(rep);
                }
                insert_mid();
                continue;
            }
            // (a stall at the rounding level is retried too: the other sampling's level differs;
            // with a coarser path to follow, the path is cheaper than the other sampling)
            if (!follow && o.status != SolveStatus::Converged && resample(phi, s, phi_start, s_start, false)) {
                o = solver.newton(phi, s, 1.0, tol, second_max(), hist, rel);
                rep.newton_iterations += o.iterations;
                o = finish(o, hist, false, false);
            }
        } else {
            // a solve's only grid, cold: where Newton from the identity fails or crawls, a coarser
            // grid is solved first and this one started from it (see below_grid)
            const std::optional<Grid<D>> below =
                l == 0 && finest && !warm_start.phi ? below_grid(g, opt, chain.semi) : std::nullopt;
            phi = filled(g.size(), 0.0);
            if (auto_points) choose_points(phi, false);
            s = solver.initial_s(phi);
            const Vector phi_start = phi;
            // plain Newton that crawls stops at once with a grid below to solve (on the finest grid,
            // whose steps count) or a coarser path to follow, and the other sampling is then not
            // tried (the path is cheaper)
            const bool quit = below.has_value() || follow;
            o = solver.newton(phi, s, 1.0, tol, first_max(), hist, 0.0, false, quit, chain.trial && finest);
            rep.newton_iterations += o.iterations;
            o = finish(o, hist, false, quit, chain.trial && finest);
            if (trial_failed(o)) return give_up_finest(o.residual);
            // (a stall at the rounding level is retried too: the other sampling's level differs)
            if (!follow && o.status != SolveStatus::Converged && resample(phi, s, phi_start, 0.0, true)) {
                o = solver.newton(phi, s, 1.0, tol, second_max(), hist, 0.0, false, quit);
                rep.newton_iterations += o.iterations;
                o = finish(o, hist, false, quit);
            }
            // node values that converge on a coarse grid after the means failed, on a mesh where
            // they miss (or overweight) the mass of rho by more than kMassGap, solved another
            // problem than rho's: the feature lies between the nodes, and the next grid would start
            // from a map that does not see it. Continuation with the means instead (see kMassGap;
            // means() rather than means_points: a warm start's sampling may have been the means)
            if (auto_points && !finest && resampled && solver.points() == 1 && o.status == SolveStatus::Converged &&
                rep.newton_iterations < budget && solver.sampling_gap(phi, means(phi_start)).mass > kMassGap) {
                unrepresented = true;
                o.status = SolveStatus::MaxIterations;
            }
            if (below && o.status != SolveStatus::Converged && o.status != SolveStatus::Stagnated) {
                carried = rep.newton_iterations;  // (below: this is the finest grid)
                grids.insert(grids.begin(), *below);
                is_inserted.insert(is_inserted.begin(), true);
                nl = int(grids.size());
                // (the finest grid predicted no gap for a next grid: the grid below is tested.
                // Carried over, it sampled rho at the nodes untested: campaign case 110, a ring of
                // height 417 half a cell wide on a 22 x 29 grid, converged in 16 steps to a mesh
                // whose theta_h was 57% below the mean of rho, the ring between the nodes)
                predicted_gap = INFINITY;
                predicted_mass_gap = INFINITY;
                l = -1;
                continue;
            }
        }
        const bool continues = o.status != SolveStatus::Converged && o.status != SolveStatus::Stagnated &&
                               opt.max_continuation_steps > 0 && rep.newton_iterations < budget;
        // the finest grid does not start from this chain's grid below it: the solve returns for
        // the other chain (solve_chains), the finest grid's steps listed as a skipped level
        if (continues && finest && l > 0 && chain.give_up) return give_up_finest(o.residual);
        // continuation in the strength t from the identity map (t = 0, phi = 0, s = 0), with the
        // means (auto sampling), within what is left of this grid's Newton steps; adopt takes its
        // solution at t = 1
        auto continue_with_means = [&] {
            if (auto_points) solver.set_points(means(filled(g.size(), 0.0)));
            solver.set_base({});
            return continue_in_strength(solver, g, opt, tol, budget, rep.newton_iterations,
                                        follow ? &grids[std::size_t(l - 1)] : nullptr, path);
        };
        auto adopt = [&](StrengthPath<D>& cont) {
            phi = std::move(cont.phi);
            s = cont.s;
            base.clear();
            o = cont.last;
        };
        if (continues) {
            // The plain iterate (phi, s) at full strength is kept: it is returned if continuation
            // does not reach t = 1.
            const int plain_points = solver.points();
            StrengthPath<D> cont = continue_with_means();
            if (!finest && !cont.reached && auto_points && solver.points() > 1 && !cont.phi.empty()) {
                // retest_means: the means' points were tested on the first mesh they were needed
                // at; continuation that falls short on a grid below the finest is tested again
                // on its last mesh, whose cells moved towards the feature, and the next grid's
                // means take at least the points that mesh asks for (sub-cells no longer than
                // its). Campaign seed 23's case 968, a bump of height 334 a tenth of a cell wide
                // along y on a 0.203 x 3.41 box, 50 x 20 nodes: 7 points were resolved on the
                // uniform mesh, continuation with them stalled on every grid below the finest
                // (150-220 Newton steps each) and the finest grid ran its own, 161 steps; the
                // last mesh of the 26 x 20 grid's path asks for 15, with which the 36 x 20 grid's
                // continuation converges and the finest grid in 8. Campaigns (seven seeds of
                // 1000 2-D cases): the same number converged on each (seed 22 gained 708, lost
                // 484, whose finest grid's 11-point means stall at max|F| 5e-9), 720 23 -> 21.
                // (the grid is dropped below: continuation fell short)
                const int p = solver.points();
                const int q = solver.converged_points(cont.phi, p, std::max(p, most_points()), kResolvedGap);
                if (q > p) coarser_sub_cell = std::min(coarser_sub_cell, g.longest_h() / q);
            }
            this_path = std::move(cont.path);
            if (cont.tangled > 0) rep.tangled_solution = cont.tangled;
            rep.continuation_steps = cont.steps;
            if (cont.reached && (unrepresented || !(cont.last.residual > o.residual))) {
                adopt(cont);
            } else {
                // keep the plain iterate, whose residual at t = 1 is known (o.residual), with the
                // sampling it was computed with
                if (solver.points() != plain_points) solver.set_points(plain_points);
                solver.set_base(base);
                o.status = SolveStatus::ContinuationFailed;
            }
        }
        const double mass_prediction = predicted_mass_gap;
        predicted_mass_gap = INFINITY;  // (for the next grid, unless this one's is measured or predicted below)
        const bool node_values_converged =
            auto_points && !seam_jump && solver.points() == 1 && o.status == SolveStatus::Converged;
        if (node_values_converged && mass_prediction < kMeshMassGap / 10.0) {
            // not measured (a density evaluation per cell, 5% of a 2049^2 solve): predicted
            predicted_mass_gap = mass_prediction * shrink;
        } else if (node_values_converged && !(warm_start.points && !warm_start.points->empty()) &&
                   rep.newton_iterations < budget) {
            // node values that converged are the grid's solution only if their mesh weighs rho's
            // mass as theta_h says (kMeshMassGap); else the means, from the grid's adapted start
            // (the node values' mesh adapted to a problem that does not see the feature: campaign
            // case 140, 15 Newton steps from there, 6 from the start) or, started from the
            // identity, from the node values' mesh; and the next grid tests its own sampling (the
            // gap predicted for it came from a mesh that did not see the feature)
            Vector whole = phi;
            if (!base.empty())
                parallel_set(whole.size(), whole.data(), [&](std::size_t k) { return phi[k] + base[k]; });
            const double mass_gap = solver.mesh_mass_gap(whole, std::exp(s) * g.volume());
            if (!(mass_gap > kMeshMassGap)) predicted_mass_gap = mass_gap * shrink;
            if (mass_gap > kMeshMassGap) {
                predicted_gap = INFINITY;
                // (node values that converged came from plain Newton: a non-empty base is the
                // grid's adapted start, an empty one the identity's grid)
                const bool adapted = !base.empty();
                Vector kept_phi = phi;
                const double kept_s = s;
                const auto kept = o;
                if (adapted)
                    s = start_s;
                else
                    base = std::move(whole);
                solver.set_base(base);
                phi = filled(g.size(), 0.0);
                solver.set_points(means(phi));
                // (ended at its first crawling step: a start too far for the means is not tried
                // further, and the node values stand)
                o = solver.newton(phi, s, 1.0, tol, std::min(plain_max, budget - rep.newton_iterations), hist, 0.0,
                                  false, true);
                rep.newton_iterations += o.iterations;
                o = finish(o, hist, false, true);
                // On a coarser grid, node values that miss rho's mass are no start for the next
                // grids (their map does not see the feature): where the means do not start from
                // their mesh either, continuation in the strength with the means, kept if it
                // reaches t = 1. Campaign seed 21's case 385, a bump of height 164 a sixth of a
                // cell wide along x on a 4.25 x 0.186 box, 37 x 27 nodes: the 19 x 27 grid's node
                // values converged with a mass gap of 0.026, the means failed from their mesh at
                // once, and the finest grid, which needs the means, took 81 steps, 76 of them in
                // continuation; with the 19 x 27 grid's continuation (4 steps, 36 coarse Newton
                // steps), 9.
                bool replaced = false;
                if (o.status != SolveStatus::Converged && !finest && opt.max_continuation_steps > 0 &&
                    rep.newton_iterations < budget) {
                    StrengthPath<D> cont = continue_with_means();
                    if (cont.reached) {
                        adopt(cont);
                        this_path = std::move(cont.path);
                        rep.continuation_steps += cont.steps;
                        replaced = true;
                    }
                }
                if (o.status != SolveStatus::Converged && !replaced) {
                    // the node values' solution stands (converged, valid; theta_h as it was)
                    solver.set_points(1);
                    phi = std::move(kept_phi);
                    if (!adapted) base.clear();
                    solver.set_base(base);
                    s = kept_s;
                    o = kept;
                    solver.forget_state();
                }
            }
        }
        if (o.status == SolveStatus::Stagnated && o.residual > tol && rep.newton_iterations < budget) {
            // a stall at the rounding level: that level is eps |psi| / h^2 for the unknown psi of
            // phi = base + psi, so a fresh split at the current iterate (base + psi, psi = 0) lowers
            // it; a few more steps from there
            Vector nb(phi.size());
            parallel_set(nb.size(), nb.data(), [&](std::size_t k) { return phi[k] + (base.empty() ? 0.0 : base[k]); });
            base = std::move(nb);
            solver.set_base(base);
            phi = filled(g.size(), 0.0);
            const int more = std::min(budget - rep.newton_iterations, kPolishSteps);
            auto po = solver.newton(phi, s, 1.0, tol, more, hist);
            rep.newton_iterations += po.iterations;
            o = po;
        }
        rep.krylov_iterations = solver.krylov_iterations();
        rep.density_points = solver.points();
        rep.residual = o.residual;
        rep.converged = o.status == SolveStatus::Converged;
        rep.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        res.krylov_iterations += rep.krylov_iterations;
        // the returned mesh's state and rounding level (finest grid only): evaluated with the
        // split phi = base + psi, before they are summed
        double rounding = 0.0;
        const MAState<D>* final_state = nullptr;
        if (finest) {
            final_state = &solver.final_state(phi, s);
            res.rho_h = final_state->rho;
            rounding = rounding_level(g, *final_state, solver.state(), max_abs(phi));
        }
        if (!base.empty()) parallel_set(phi.size(), phi.data(), [&](std::size_t k) { return phi[k] + base[k]; });
        if (const Vector* st = start_of(l); st && !finest)
            change = [&] {
                Vector c(phi.size());
                parallel_set(c.size(), c.data(), [&](std::size_t k) { return phi[k] - (*st)[k]; });
                return c;
            }();
        if (!finest && rep.converged && !is_inserted[std::size_t(l)]) {
            // (by the grid's place among nested iteration's own grids: a grid retried after an
            // inserted one keeps its last solve)
            const auto k = std::size_t(std::count(is_inserted.begin(), is_inserted.begin() + l, false));
            own_phi[k] = phi;
            own_residual[k] = o.residual;
            own_points[k] = rep.density_points;
        }
        // (a grid that converged without continuation leaves no path: the next one's plain
        // Newton from its solution is then the usual start)
        // A coarse grid whose continuation fell short leaves the path it made: the next grid,
        // started from the identity, follows it that far before stepping on its own (measured on
        // the reliability campaign: 983 -> 985 converged, 220 546 269 gained, 56 lost (its next
        // grid's plain Newton had converged in 24 steps); 30 or more finest-grid steps 10 -> 11;
        // with plain Newton and the other sampling tried before the path as usual: 985 and 12)
        path =
            (rep.converged || !finest) && rep.continuation_steps > 0 ? std::move(this_path) : std::vector<PathPoint>{};
        if (!rep.converged && !finest) {
            // an unresolved coarse grid: drop it, the next grid starts from the identity (with
            // the means its continuation's last mesh asked for: see retest_means)
            rep.skipped = true;
            have_guess = false;
            predicted_gap = INFINITY;
            res.levels.push_back(rep);
            if (chain.give_up && l + 2 == nl) {
                chain.given_up = GridChain::GaveUp::BelowDropped;
                res.iterations = carried;
                if (carried > 0) {  // the finest grid's steps before this grid was inserted below it
                    LevelReport spent;
                    for (int a = 0; a < D; ++a) spent.nodes.push_back(grid.axis(a).n);
                    spent.newton_iterations = carried;
                    spent.skipped = true;
                    res.levels.push_back(spent);
                }
                return res;
            }
            // below the finest grid, a grid between the two follows this one's path instead of
            // the finest grid, which then starts from that grid's solution: the path's steps at
            // about half the cost, and the finest grid's Newton from an adapted start (campaign
            // case 969, a ring of height 55 on a 7.4 x 0.193 box: the 37 x 40 grid's continuation
            // stops at t = 0.9988, where its steps halve without end; the 72 x 78 grid followed
            // it and went on alone, 60 Newton steps; now a 52 x 56 grid does that in 84, a 61 x 66
            // grid is inserted after it as usual (8 steps), and the finest converges in 14.
            // Campaign: the same 993 of 1000, cases with 30 or more finest-grid steps 5 -> 0,
            // its wall time unchanged)
            if (l + 2 == nl && !warm_start.phi && !path.empty() && inserted < kMaxInsertedGrids) {
                pending = between_grids(g, grids[std::size_t(l + 1)]);
                if (pending) ++inserted;
            }
            continue;
        }
        res.levels.push_back(rep);
        have_guess = true;
        coarser_points = rep.density_points;
        coarser_sub_cell = rep.density_points > 1 ? g.longest_h() / rep.density_points : INFINITY;
        if (!is_inserted[std::size_t(l)]) inserted = 0;
        if (finest) {
            res.status = o.status;
            res.iterations = rep.newton_iterations;
            const MAState<D>& st = *final_state;
            res.min_det = st.min_det;
            res.min_corner_jacobian = st.min_corner;
            if (st.admissible) {
                res.residual = max_abs(st.F);
            } else {
                res.residual = INFINITY;
            }
            // the history ends with the returned mesh's residual
            if (res.history.empty() || res.history.back() != res.residual) res.history.push_back(res.residual);
            res.rounding_level = rounding;
        }
    }
    if (std::all_of(own_residual.begin(), own_residual.end(), [](double r) { return r >= 0.0; })) {
        res.coarse_phi = std::move(own_phi);
        res.coarse_residual = std::move(own_residual);
        res.coarse_points = std::move(own_points);
    }
    res.phi = std::move(phi);
    res.log_theta_h = s;
    res.message = result_message(res, opt.rtol);
    return res;
}

/// solve_on_box through the semi-coarsened grids; a cold solve whose grid below the finest is
/// dropped there, or whose finest grid's plain Newton fails from that grid's solution, runs again
/// through the grids that coarsen every axis, where the two differ (see GridChain). Its result
/// counts the first attempt's finest-grid steps and lists its grids first, as skipped. Why: the
/// semi-coarsened chain leaves fewer cases to continuation on the finest grid (measured in the
/// README's reliability section), but where the cells are long along an axis that is at its
/// fewest cells, its coarse grids can be ones no continuation solves while the other chain's
/// are (campaign seed 0: cases 110 and 527).
template <int D>
MongeAmpereResult<D> solve_chains(const Grid<D>& grid, const Density& rho, const NewtonOptions& opt,
                                  const NewtonCallback& cb, const WarmStart& warm) {
    GridChain semi;
    semi.semi = opt.semi_coarsening;
    // (the two differ in their grids of nested iteration, or, where there is only the finest,
    // in the grid below it)
    const std::vector<Grid<D>> chain = grid_chain(grid, opt, true);
    const std::optional<Grid<D>> below = below_grid(grid, opt, true), below_all = below_grid(grid, opt, false);
    const bool differ = !same_grids(chain, grid_chain(grid, opt, false)) ||
                        (chain.size() == 1 && below && below_all && !same_nodes(*below, *below_all));
    semi.give_up = opt.semi_coarsening && !warm.phi && differ;
    MongeAmpereResult<D> first = solve_on_box(grid, rho, opt, cb, warm, semi);
    if (semi.given_up == GridChain::GaveUp::No || semi.given_up == GridChain::GaveUp::OtherChain) return first;
    GridChain all;
    all.semi = false;
    MongeAmpereResult<D> res = solve_on_box(grid, rho, opt, cb, warm, all);
    return after_first_chain(std::move(first), std::move(res),
                             semi.given_up == GridChain::GaveUp::BelowDropped
                                 ? "the grid below the finest fell short"
                                 : "the finest grid could not start from them",
                             opt.rtol);
}

template <int D>
MongeAmpereResult<D> solve_scaled(const Grid<D>& grid, const Density& rho, const NewtonOptions& opt,
                                  const NewtonCallback& cb, const WarmStart& warm) {
    // The equation is invariant under scaling the box by s (x -> x / s, phi -> phi / s^2, rho
    // evaluated at s x): solve on a box of width about 1, scaled by a power of two so that every
    // coordinate stays exact, whatever the user's units (h^2 would under- or overflow at widths
    // of 1e-160 or 1e300).
    double widths[D];
    for (int a = 0; a < D; ++a) widths[a] = grid.axis(a).hi - grid.axis(a).lo;
    const double s = box_scale(widths, D);
    if (s == 1.0) return solve_chains(grid, rho, opt, cb, warm);
    std::array<Axis, D> axes;
    for (int a = 0; a < D; ++a) {
        const Axis& ax = grid.axis(a);
        axes[std::size_t(a)] = Axis(ax.n, ax.lo / s, ax.hi / s, ax.bc);
    }
    const ScaledDensity scaled(rho, s);
    const double s2 = s * s;
    auto down = [&](const Vector& v) {
        Vector out = v;
        for (double& x : out) x /= s2;
        return out;
    };
    Vector phi_scaled;
    std::vector<Vector> coarse_scaled;
    WarmStart w;
    if (warm.phi) {
        phi_scaled = down(*warm.phi);
        w.phi = &phi_scaled;
    }
    if (warm.coarse) {
        for (const Vector& v : *warm.coarse) coarse_scaled.push_back(down(v));
        w.coarse = &coarse_scaled;
    }
    w.coarse_residual = warm.coarse_residual;  // F is scale invariant
    w.points = warm.points;
    w.guess = warm.guess;
    w.guess_limit = warm.guess_limit;
    MongeAmpereResult<D> res = solve_chains(Grid<D>(axes), scaled, opt, cb, w);
    res.grid = grid;
    for (double& v : res.phi) v *= s2;
    for (Vector& c : res.coarse_phi)
        for (double& v : c) v *= s2;
    return res;
}

}  // namespace

template <int D>
MongeAmpereResult<D> solve_monge_ampere(const Grid<D>& grid, const Density& rho, const NewtonOptions& opt,
                                        const NewtonCallback& cb) {
    return solve_scaled(grid, rho, opt, cb, WarmStart());
}

template <int D>
MongeAmpereResult<D> solve_monge_ampere(const Grid<D>& grid, const Density& rho, const Vector& phi0,
                                        const NewtonOptions& opt, const NewtonCallback& cb,
                                        const std::vector<Vector>* coarse_phi0,
                                        const std::vector<double>* coarse_residual0, const std::vector<int>* points0,
                                        const Vector* predictor, double predictor_limit) {
    if (phi0.size() != grid.size()) throw std::invalid_argument("phi0: size does not match the grid's unknowns");
    for (double v : phi0)
        if (!std::isfinite(v)) throw std::invalid_argument("phi0 has non-finite values");
    if (predictor) {
        if (predictor->size() != grid.size())
            throw std::invalid_argument("predictor: size does not match the grid's unknowns");
        for (double v : *predictor)
            if (!std::isfinite(v)) throw std::invalid_argument("predictor has non-finite values");
        if (!(predictor_limit >= 0.0)) throw std::invalid_argument("predictor_limit must be >= 0");
    }
    // the warm attempt: plain Newton from the starts, as many steps per grid as one
    // continuation step gets; no continuation (which restarts from the identity anyway)
    NewtonOptions warm = opt;
    warm.max_continuation_steps = 0;
    warm.max_iterations = std::min(opt.max_iterations, opt.continuation_newton);
    WarmStart w;
    w.phi = &phi0;
    w.coarse = coarse_phi0;
    w.coarse_residual = coarse_residual0;
    if (points0)
        for (int p : *points0)
            if (p < 1 || p > 16) throw std::invalid_argument("points0: density points per axis must be in [1, 16]");
    w.points = points0;
    if (predictor) {
        // the predictor on the finest grid alone, if it is as good a start as the caller expects
        WarmStart p;
        p.phi = predictor;
        p.points = points0;
        p.guess = true;
        p.guess_limit = predictor_limit;
        MongeAmpereResult<D> res = solve_scaled(grid, rho, warm, cb, p);
        if (res.status == SolveStatus::Converged || res.status == SolveStatus::Stagnated) {
            res.warm_started = true;
            res.predicted = true;
            res.message += " (warm start from the predictor)";
            return res;
        }
    }
    MongeAmpereResult<D> res = solve_scaled(grid, rho, warm, cb, w);
    if (res.status == SolveStatus::Converged || res.status == SolveStatus::Stagnated) {
        res.warm_started = true;
        res.message += " (warm start)";
        return res;
    }
    // the density moved too far from phi0's: the cold solve, which says so
    const std::string why = to_string(res.status);
    const int spent = res.iterations;
    MongeAmpereResult<D> cold = solve_scaled(grid, rho, opt, cb, WarmStart());
    cold.message +=
        " (after a warm start from phi0 that ended " + why + " in " + std::to_string(spent) + " Newton steps)";
    return cold;
}

#define OTMESH_SOLVER(D)                                                                                         \
    template struct MongeAmpereResult<D>;                                                                        \
    template MongeAmpereResult<D> solve_monge_ampere<D>(                                                         \
        const Grid<D>&, const Density&, const Vector&, const NewtonOptions&, const NewtonCallback&,              \
        const std::vector<Vector>*, const std::vector<double>*, const std::vector<int>*, const Vector*, double); \
    template MongeAmpereResult<D> solve_monge_ampere<D>(const Grid<D>&, const Density&, const NewtonOptions&,    \
                                                        const NewtonCallback&);                                  \
    template std::vector<Grid<D>> nested_grids<D>(const Grid<D>&, const NewtonOptions&);                         \
    template std::size_t solver_memory_estimate<D>(const Grid<D>&, const NewtonOptions&);
OTMESH_SOLVER(2)
OTMESH_SOLVER(3)
#undef OTMESH_SOLVER

}  // namespace otmesh
