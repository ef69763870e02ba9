#pragma once
/// \file interpolate.hpp
/// Cubic (four-point Lagrange) interpolation of grid functions from one uniform grid to another
/// over the same domain, one axis at a time, honouring each axis' boundary condition (even
/// reflection on Neumann ends, wrap on periodic axes). Fourth order for smooth data; used by
/// nested iteration.

#include <vector>

#include "otmesh/grid.hpp"

namespace otmesh {

/// Interpolate `values` (unknowns of `from`) to the unknowns of `to`.
template <int D>
Vector interpolate_cubic(const Grid<D>& from, const Vector& values, const Grid<D>& to);

}  // namespace otmesh
