#pragma once
/// \file seam.hpp
/// Where a density is not periodic on a grid's periodic axes. The solver samples rho's periodic
/// extension there, which jumps across the box's seam when rho(lo side) != rho(hi side): the
/// node values then weigh the seam's nodes by one side, and the dual-cell means' samples jump rho
/// as the mesh moves them across it (their Newton steps stall).

#include <vector>

#include "otmesh/density.hpp"
#include "otmesh/grid.hpp"

namespace otmesh {

/// rho's jump across one periodic axis's seam.
struct SeamJump {
    int axis = 0;       ///< the periodic axis.
    double jump = 0.0;  ///< the largest |rho(lo side) - rho(hi side)| over the side's nodes.
    double top = 0.0;   ///< the largest |rho| there.
};

/// The periodic axes of g where rho, evaluated at the grid's nodes of the two sides, differs
/// across the seam by more than `relative` times its largest value there.
template <int D>
std::vector<SeamJump> seam_jumps(const Grid<D>& g, const Density& rho, double relative = 1e-3);

}  // namespace otmesh
