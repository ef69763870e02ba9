#pragma once
/// \file multigrid.hpp
/// Geometric multigrid for compact-stencil operators on a Grid<D>.
///
/// The hierarchy coarsens every axis with at least 5 unknowns (transfer.hpp) until a level has at
/// most `max_coarse` unknowns; coarse operators are Galerkin products R A P; the smoother is
/// multicolour Gauss-Seidel (smoother.hpp). The operators of otmesh annihilate constants, and so
/// do all their Galerkin coarse operators (P maps constants to constants); the coarsest level is
/// solved exactly in the bordered form [A 1; 1^T 0], which returns the mean-free solution of
/// A x = b - mu.

#include <memory>
#include <vector>

#include "otmesh/stencil.hpp"
#include "otmesh/transfer.hpp"

namespace otmesh {

struct MultigridOptions {
    int pre_smooth = 2;    ///< Gauss-Seidel sweeps before the coarse correction.
    int post_smooth = 2;   ///< Gauss-Seidel sweeps after it (colours in reverse order).
    int cycle = 1;         ///< 1 for a V-cycle, 2 for a W-cycle.
    int max_coarse = 150;  ///< coarsen until a level has at most this many unknowns.
};

/// The hierarchy keeps its operators' coefficients as T (the fine operator's type): float for
/// the Newton solver's preconditioner, double elsewhere.
template <int D, class T = double>
class Multigrid {
public:
    /// Set up the hierarchy for `fine` (which must outlive the object, or the next compute()).
    Multigrid(const Stencil<D, T>& fine, const MultigridOptions& options);
    ~Multigrid();

    /// Recompute the coarse operators for a new operator on the same grid, reusing all storage
    /// (a Newton solve calls this once per step).
    void compute(const Stencil<D, T>& fine);

    /// z = one cycle applied to r from a zero initial guess (the preconditioner).
    void precondition(const double* r, double* z);
    /// One cycle on A x = b from the current x.
    void cycle(const double* b, double* x);

    int levels() const { return int(levels_.size()); }
    /// Unknowns on level l (0 is the finest).
    std::size_t level_size(int l) const;
    /// The operator of level l.
    const Stencil<D, T>& level_operator(int l) const;

private:
    struct Level;
    struct Coarsest;
    void cycle_level(std::size_t l, const double* b, double* x);
    std::vector<std::unique_ptr<Level>> levels_;
    MultigridOptions opt_;
    std::unique_ptr<Coarsest> coarsest_;
};

}  // namespace otmesh
