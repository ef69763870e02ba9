#pragma once
/// \file geometry.hpp
/// The geometry of the map x = xi + grad_h phi and of its physical mesh, in any dimension: the
/// one kernel that turns phi into nodes and the Jacobian J = I + H_h phi (used by the solver, PMA
/// and the bindings), the validity and measures of the physical cells, and quadrature of a density
/// over the physical domain.
///
/// Derivatives are the Monge-Ampere discretisation's: central first differences and the compact
/// second differences (3 points along an axis, 4 corners for a mixed derivative), with ghost nodes
/// by even reflection (Neumann) or wrap (periodic). J is symmetric and stored packed
/// (symmetric.hpp).

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "otmesh/density.hpp"
#include "otmesh/grid.hpp"
#include "otmesh/layout.hpp"
#include "otmesh/symmetric.hpp"

namespace otmesh {

/// Central gradient (size() by D; skipped when grad is null) and packed Hessian (size() by
/// sym_size(D); skipped when hess is null) of a grid function on the unknowns. Differences are nested so that rounding
/// is eps |first differences|, not eps |f|.
template <int D>
void grid_derivatives(const Layout<D>& lay, const double* f, double* grad, double* hess);

/// Called by grid_derivatives for each grid line (0 <= line < Layout::lines()) once its nodes'
/// derivatives are written, with the line's unknowns [k0, k1), possibly from several threads at
/// once: a pass over the nodes fused into the differencing pass, while the line's results are in
/// cache (per-line results go to per-line slots, so reductions stay independent of threads).
using LineHook = std::function<void(std::size_t line, std::size_t k0, std::size_t k1)>;

/// grid_derivatives, then `done` on each line.
template <int D>
void grid_derivatives(const Layout<D>& lay, const double* f, double* grad, double* hess, const LineHook& done);

/// Called by line_derivatives for each grid line with its unknowns [k0, k1) and their
/// derivatives in scratch storage of the calling thread: grad ((k1 - k0) by D, null unless
/// asked for) and hess ((k1 - k0) by sym_size(D)), valid during the call only.
using LineDerivatives =
    std::function<void(std::size_t line, std::size_t k0, std::size_t k1, const double* grad, const double* hess)>;

/// The derivatives of grid_derivatives, line by line, without arrays of the grid's size (for a
/// pass that consumes them at once, as the admissible step does).
template <int D>
void line_derivatives(const Layout<D>& lay, const double* f, bool gradient, const LineDerivatives& use);

/// The map on the unknowns: points = xi + grad_h phi (size() by D) and jac = I + H_h phi (packed;
/// skipped when jac is null).
template <int D>
void map_on_unknowns(const Layout<D>& lay, const double* phi, double* points, double* jac);

/// What a pass over the corners of the physical cells found.
struct CellCheck {
    double min_corner = 0.0;  ///< min over cells and corners of the corner Jacobian.
    std::size_t invalid = 0;  ///< (cell, corner) pairs with a corner Jacobian <= 0.
};

/// Validity of the physical cells, from the points on the unknowns (size() by D): the corner
/// Jacobian of a cell at one of its 2^D corners is det[e_0 ... e_{D-1}], e_a the edge from that
/// corner along axis a, pointing into the cell; a cell is valid when all are > 0 (for a
/// quadrilateral: convex and positively oriented).
template <int D>
CellCheck check_cells(const Layout<D>& lay, const double* points);

/// Per-cell signed measures (the exact integral of det of the multilinear map: area, volume) and
/// minimum corner Jacobians ((n_a - 1) cells per axis, row-major) from full-grid node coordinate
/// arrays X[a]; either output may be null.
template <int D>
void cell_geometry(const Grid<D>& g, const std::array<const double*, D>& X, double* measure, double* min_corner);

/// Full-grid output of the map: node coordinates X[a] (all n_a nodes per axis, periodic copies
/// shifted by the period) and, if jac is not null, J as (full_size() by D by D).
template <int D>
void map_geometry(const Layout<D>& lay, const double* phi, const std::array<double*, D>& X, double* jac);

/// Integral of rho over the physical domain by Gauss quadrature per axis on each multilinear
/// cell of the mesh (X[a] full-grid nodes): 3 points (the default), or 1 (the midpoint rule, a
/// ninth of the density evaluations in 2-D). The cells tile the domain, and an adapted mesh
/// resolves rho's features, so this is accurate where a uniform rule is not. Throws
/// std::invalid_argument for other point counts.
template <int D>
double integrate_density(const Grid<D>& g, const std::array<const double*, D>& X, const Density& rho, int points = 3);

/// The same quadrature cell by cell: out[c] is the integral of rho over cell c (g.cells()
/// values, the cells in row-major order of their first node).
template <int D>
void integrate_density_cells(const Grid<D>& g, const std::array<const double*, D>& X, const Density& rho, double* out,
                             int points = 3);

}  // namespace otmesh
