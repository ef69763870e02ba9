#pragma once
/// \file multigrid.hpp
/// Geometric multigrid for nine-point operators on a structured grid.
///
/// Coarse grids keep every other node of each axis (plus the last node of a Neumann axis, so any
/// node count coarsens); prolongation is linear interpolation along each axis and restriction its
/// transpose; coarse operators are Galerkin products R A P, which stay nine-point. The smoother is
/// multicolour Gauss-Seidel. The operators of otmesh annihilate constants, and so do all their
/// Galerkin coarse operators (P maps constants to constants); the coarsest level is solved
/// exactly in the bordered form [A 1; 1^T 0], which returns the mean-free solution of A x = b - mu.

#include <memory>
#include <vector>

#include "otmesh/stencil.hpp"

namespace otmesh {

struct MultigridOptions {
    int pre_smooth = 2;        ///< Gauss-Seidel sweeps before the coarse correction.
    int post_smooth = 2;       ///< Gauss-Seidel sweeps after it (colours in reverse order).
    int cycle = 1;             ///< 1 for a V-cycle, 2 for a W-cycle.
    int max_coarse = 150;      ///< coarsen until a level has at most this many unknowns.
};

/// Linear interpolation from a coarse axis to a fine one.
struct Prolongation1D {
    Axis coarse;                                   ///< the coarse axis (only its size and bc matter).
    std::vector<int> p0, p1;                       ///< coarse parents of each fine index (p1 = -1: none).
    std::vector<double> w0, w1;                    ///< their weights.
    std::vector<std::vector<std::pair<int, double>>> children;  ///< fine (index, weight) per coarse index.

    /// Coarsening of `fine`; identity when `coarsen` is false.
    Prolongation1D(const Axis& fine, bool coarsen);
    bool identity = false;
};

class Multigrid {
public:
    /// Set up the hierarchy for `fine` (which must outlive the object).
    Multigrid(const Stencil9& fine, const MultigridOptions& options);
    ~Multigrid();

    /// z = one cycle applied to r from a zero initial guess (the preconditioner).
    void precondition(const double* r, double* z);
    /// One cycle on A x = b from the current x.
    void cycle(const double* b, double* x);

    int levels() const { return int(levels_.size()); }
    /// Unknowns on level l (0 is the finest).
    std::size_t level_size(int l) const;

private:
    struct Level;
    void cycle_level(std::size_t l, const double* b, double* x);
    std::vector<std::unique_ptr<Level>> levels_;
    MultigridOptions opt_;
    struct Coarsest;
    std::unique_ptr<Coarsest> coarsest_;
};

/// The Galerkin coarse operator P^T A P for P = px (x) py.
Stencil9 galerkin(const Stencil9& fine, const Prolongation1D& px, const Prolongation1D& py);

}  // namespace otmesh
