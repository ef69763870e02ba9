#pragma once
/// \file interpolate.hpp
/// Interpolation of grid functions from one uniform grid to another over the same domain, one
/// axis at a time, honouring each axis' boundary condition (even reflection on Neumann ends, wrap
/// on periodic axes): cubic (fourth order for smooth data) and convexity-preserving (for the
/// potential phi of a map whose cubic interpolant folds cells). Used by nested iteration.

#include <vector>

#include "otmesh/grid.hpp"

namespace otmesh {

/// Interpolate `values` (unknowns of `from`) to the unknowns of `to`.
template <int D>
Vector interpolate_cubic(const Grid<D>& from, const Vector& values, const Grid<D>& to);

/// Interpolate phi (unknowns of `from`) to the unknowns of `to` with P = |x|^2 / 2 + phi kept
/// convex along the lines it interpolates: on each interval of a line a quadratic whose P'' is the
/// smaller of P's second differences at the interval's ends (clipped at 0). Exact for quadratics,
/// O(h^3) where P'' is smooth (the curvature is O(h) off). Where P's second differences along a
/// line are >= 0, the interpolant's are too, on any finer grid; the cubic's at the coarse nodes of
/// a halved grid, (-P''_{k-1} + 6 P''_k - P''_{k+1}) / 4, are negative wherever P''_k is below a
/// sixth of the sum of its neighbours' (a compression changing within a cell). Axes are done one
/// after the other, so the later axes see the earlier passes' values, whose convexity is not
/// guaranteed; nor do convex lines make the D x D Hessian positive definite: the caller checks.
template <int D>
Vector interpolate_convex(const Grid<D>& from, const Vector& phi, const Grid<D>& to);

}  // namespace otmesh
