#pragma once
/// \file monge_ampere.hpp
/// The nonlinear solver for the Monge-Ampere mesh equation (`pmaeqa1`) in log form
/// (ma_discretization.hpp), in D = 2 or 3 dimensions: Newton's method on the unknowns
/// (phi, s = log theta_h), with
///  - each Newton system [L -1; w^T 0] solved by flexible GMRES preconditioned by geometric
///    multigrid on L (multigrid.hpp), to a tolerance that tightens as F falls (inexact Newton);
///    close to the solution the hierarchy of the previous step is reused;
///  - a line search that keeps I + H_h phi positive definite at every node and every physical
///    cell valid (all corner Jacobians positive: the mesh never tangles) and decreases ||F||_2;
///  - continuation in the density's strength t (F_t = t log rho + log det - s) when a plain
///    Newton solve fails;
///  - nested iteration: solve on coarser grids first and interpolate (cubic), so the Newton steps
///    on the finest grid are few and do not grow with n.
/// Non-convergence is a status of the result, never an exception; bad input throws
/// std::invalid_argument.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "otmesh/density.hpp"
#include "otmesh/grid.hpp"
#include "otmesh/krylov.hpp"
#include "otmesh/multigrid.hpp"

namespace otmesh {

struct NewtonOptions {
    int max_iterations = 200;           ///< Newton steps allowed on the finest grid, continuation
                                        ///< included; a grid with k times fewer nodes may take
                                        ///< min(k, 4) times as many (about the same work).
    double rtol = 1e-10;                ///< target for max |F| on the finest grid.
    bool nested = true;                 ///< nested iteration from coarser grids.
    int coarsest_cells = 16;            ///< nested iteration never coarsens an axis below this.
    bool semi_coarsening = true;        ///< nested iteration coarsens only the axes whose spacing is
                                        ///< within sqrt(2) of the smallest (as multigrid does), and
                                        ///< falls back to coarsening every axis where the grid below
                                        ///< the finest fails (monge_ampere.cpp: coarsened).
    double nested_ratio = 0.0;          ///< cells of a grid / cells of the next coarser one; 0: 2^(2/D),
                                        ///< so each coarser grid has a quarter of the nodes (2 in 2-D;
                                        ///< in 3-D 1.59 starts the finest grid 2 Newton steps closer
                                        ///< than halving, at a fraction of the cost).
    double coarse_rtol = 1e-4;          ///< target on the coarser grids (never below rtol): far below the
                                        ///< O(1) to O(h^2) difference between consecutive grids'
                                        ///< solutions, which the finer grid's first steps remove anyway
                                        ///< (measured: the finest grid's Newton and Krylov counts are
                                        ///< the same as with 1e-7, the coarse grids' 20-30% lower).
                                        ///< A grid that starts from a coarser one's solution stops
                                        ///< earlier, at a tenth of the residual the next grid is
                                        ///< predicted to start from, when that is larger.
    int density_points = 0;             ///< rho at the nodes (1) or its mean over each node's dual cell
                                        ///< at density_points^D points (>= 2; beyond 2^22 samples
                                        ///< a grid, fewer along the shorter cell axes:
                                        ///< dual_cell_points; MADiscretization);
                                        ///< 0 (auto): the mean on a grid started from the identity
                                        ///< whose mesh does not resolve rho (means and node values
                                        ///< more than 5% apart somewhere); on a grid started from a
                                        ///< coarser one, node values while Newton converges fast
                                        ///< with them, else the mean; the other sampling if plain
                                        ///< Newton with the first fails (after a coarser grid that
                                        ///< needed the mean, before a grid is inserted). The mean
                                        ///< takes 3, 5, ...
                                        ///< (up to 15) points per axis, the first within 5% of the
                                        ///< next on the start's mesh, at most 2^22 samples a grid.
    int max_continuation_steps = 200;   ///< continuation steps in t before giving up.
    int continuation_newton = 12;       ///< Newton steps allowed per continuation step.
    double armijo = 1e-4;               ///< sufficient-decrease constant of the line search.
    double min_step = 1e-6;             ///< a line search shorter than this fails the Newton step.
    double forcing_max = 0.1;           ///< largest relative tolerance of a linear solve.
    double reuse_preconditioner = 0.1;  ///< below this max |F| a Newton step keeps the previous
                                        ///< step's multigrid hierarchy (the operator has changed
                                        ///< by O(max |F|); measured at 129^3: one more Krylov
                                        ///< iteration on the finest grid, one setup fewer there,
                                        ///< 3-5% faster; at 1e-2 one more setup); 0: rebuild
                                        ///< every step.
    MultigridOptions multigrid;         ///< smoothing, cycle and coarsest size of the preconditioner.
    KrylovOptions krylov;               ///< restart length and iteration cap of FGMRES.
};

enum class SolveStatus {
    Converged,           ///< max |F| <= rtol on the finest grid.
    MaxIterations,       ///< Newton steps ran out.
    LineSearchFailed,    ///< no admissible step decreased the residual.
    ContinuationFailed,  ///< the continuation in t stalled.
    NotAdmissible,       ///< the starting map is tangled (I + H phi not positive definite).
    Stagnated,           ///< Newton stalled close to the solution: max |F| is at the rounding
                         ///< level of this grid (about eps max|phi| / h^2), above rtol.
};

std::string to_string(SolveStatus s);

/// What happened on one grid of the nested iteration.
struct LevelReport {
    std::vector<int> nodes;      ///< nodes per axis of the grid.
    int newton_iterations = 0;   ///< Newton steps taken (all attempts).
    int krylov_iterations = 0;   ///< FGMRES iterations (multigrid cycles) taken.
    int continuation_steps = 0;  ///< accepted continuation steps (0: plain Newton sufficed).
    double residual = 0.0;       ///< final max |F|.
    double seconds = 0.0;        ///< wall time on this grid.
    bool converged = false;      ///< reached its target.
    bool skipped = false;        ///< could not be solved and was dropped from nested iteration, or
                                 ///< belongs to the semi-coarsened grids given up for the others
                                 ///< (NewtonOptions::semi_coarsening).
    int density_points = 1;      ///< how rho was sampled on this grid at the end (see NewtonOptions).
    /// Continuation in the strength reached full strength at a solution of this grid's equations
    /// whose mesh has this many inverted (cell, corner) pairs, and it was not kept (0: it did
    /// not reach one).
    std::size_t tangled_solution = 0;
};

template <int D>
struct MongeAmpereResult {
    Grid<D> grid;                     ///< the finest grid.
    Vector phi;                       ///< phi at the unknowns of grid (weighted mean zero).
    double log_theta_h = 0.0;         ///< s = log theta_h, the discrete equidistribution constant.
    Vector rho_h;                     ///< rho as the finest grid sampled it (node values or dual-cell
                                      ///< means, levels.back().density_points) at phi's mesh.
    double residual = 0.0;            ///< max |F| at the returned phi.
    int iterations = 0;               ///< Newton steps on the finest grid.
    int krylov_iterations = 0;        ///< FGMRES iterations over all grids.
    Vector history;                   ///< max |F| before each Newton step on the finest grid, and at the end.
    std::vector<LevelReport> levels;  ///< coarsest first.
    SolveStatus status = SolveStatus::MaxIterations;
    std::string message;                  ///< why it stopped, in words.
    double min_corner_jacobian = 0.0;     ///< min corner Jacobian of the physical cells (> 0: valid).
    double min_det = 0.0;                 ///< min det(I + H phi) over nodes.
    double rounding_level = 0.0;          ///< estimate of the smallest max |F| double precision resolves.
    bool warm_started = false;            ///< the mesh came from Newton started at a given phi0.
    bool predicted = false;               ///< ... started at the given predictor (finest grid alone).
    std::vector<Vector> coarse_phi;       ///< phi on each coarser grid of nested iteration (coarsest
                                          ///< first; for warm-starting the next solve), when all converged.
    std::vector<double> coarse_residual;  ///< the max |F| each of those grids ended at.
    std::vector<int> coarse_points;       ///< how each of them sampled rho (density_points).
    bool converged() const { return status == SolveStatus::Converged; }
};

/// Called after each Newton step: (grid index in `levels`, number of grids, step, max |F|).
using NewtonCallback = std::function<void(int, int, int, double)>;

/// Solve rho(xi + grad phi) det(I + H phi) = theta_h on `grid`.
template <int D>
MongeAmpereResult<D> solve_monge_ampere(const Grid<D>& grid, const Density& rho,
                                        const NewtonOptions& options = NewtonOptions(),
                                        const NewtonCallback& callback = NewtonCallback());

/// The same, warm-started from phi0 (the unknowns of `grid`, say the previous solve's phi in a
/// time loop), made admissible first (scaled towards the identity where it would fold) and
/// with s fitted to it. With `coarse_phi0` (the previous solve's coarse_phi) nested iteration
/// runs on the change: each grid starts from its previous phi plus the coarser grid's change,
/// interpolated, each coarse grid solved to the residual of its previous solve
/// (`coarse_residual0`, the previous coarse_residual); without them Newton runs on the finest
/// grid alone. `points0` (the previous levels' density_points) keeps auto sampling's choice
/// per grid, so that an unchanged density is the same discrete problem. With `predictor` (say
/// phi extrapolated in time from the previous solves) Newton first runs on the finest grid alone
/// from it, if its mesh is untangled and its max |F| (s fitted) is at most `predictor_limit`;
/// otherwise, or if that does not converge, from phi0 as above. If that does not converge
/// within `continuation_newton` steps per grid the cold solve runs instead, and its message
/// says so; `warm_started` and `predicted` tell which mesh came back.
template <int D>
MongeAmpereResult<D> solve_monge_ampere(const Grid<D>& grid, const Density& rho, const Vector& phi0,
                                        const NewtonOptions& options = NewtonOptions(),
                                        const NewtonCallback& callback = NewtonCallback(),
                                        const std::vector<Vector>* coarse_phi0 = nullptr,
                                        const std::vector<double>* coarse_residual0 = nullptr,
                                        const std::vector<int>* points0 = nullptr, const Vector* predictor = nullptr,
                                        double predictor_limit = 0.0);

/// The grids of nested iteration for `grid`, coarsest first (the last is `grid`).
template <int D>
std::vector<Grid<D>> nested_grids(const Grid<D>& grid, const NewtonOptions& options);

/// Estimated peak memory of solve_monge_ampere on `grid`, in bytes (the finest grid dominates:
/// its Newton states, the stencil and Galerkin hierarchy, and the FGMRES basis).
template <int D>
std::size_t solver_memory_estimate(const Grid<D>& grid, const NewtonOptions& options);

}  // namespace otmesh
