#pragma once
/// \file mesh.hpp
/// Geometry of the physical mesh (the image of the grid under the map): all nodes including the
/// periodic copies, signed cell areas, and quadrature of a density over the physical domain.

#include <vector>

#include "otmesh/density.hpp"
#include "otmesh/grid.hpp"

namespace otmesh {

/// Nodes on all n_x by n_y grid nodes from unknown-grid coordinates: on a periodic axis the last
/// node repeats the first, shifted by the period in its own coordinate.
void full_nodes(const Grid& g, const double* xu, const double* yu, double* X, double* Y);

/// Same, for a scalar grid function (periodic copies repeat the value).
void full_values(const Grid& g, const double* fu, double* F);

/// The unknown-grid values of full (n_x, n_y) values: the inverse of full_values (periodic axes
/// drop their repeated last node).
std::vector<double> unknown_values(const Grid& g, const double* F);

/// The map x = xi + grad_h phi of a potential phi on the unknowns: full nodes X, Y and, when the
/// pointers are not null, the Jacobian J = I + H_h phi on the full grid (j11, j12 = j21, j22), all
/// with the Monge-Ampere solver's finite differences.
void map_geometry(const Grid& g, const double* phi, double* X, double* Y, double* j11 = nullptr,
                  double* j12 = nullptr, double* j22 = nullptr);

/// Minimum over the (n_x - 1)(n_y - 1) cells of the signed area of the quadrilateral
/// (i,j), (i+1,j), (i+1,j+1), (i,j+1) of the physical mesh (unknown-grid coordinates).
double min_cell_area(const Grid& g, const double* xu, const double* yu);

/// Signed areas of all cells, (n_x - 1) by (n_y - 1), from full-node coordinates.
std::vector<double> cell_areas(const Grid& g, const double* X, const double* Y);

/// Integral of rho over the physical domain by 3 x 3 Gauss quadrature on each bilinear cell of
/// the mesh (X, Y full nodes). The cells tile the domain, and an adapted mesh resolves rho's
/// features, so this is accurate where a uniform rule is not.
double integrate_density(const Grid& g, const double* X, const double* Y, const Density& rho);

}  // namespace otmesh
