#pragma once
/// \file ma_discretization.hpp
/// Second-order finite differences for the log form of the Monge-Ampere equation (`pmaeqa1`)
/// with P = |xi|^2 / 2 + phi, at the nodes of a structured grid:
///
///     F(phi) = t log rho(xi + grad_h phi) + log det(I + H_h phi) - s = 0,
///
/// where grad_h and H_h are the central gradient and the nine-point Hessian (ghost nodes by even
/// reflection on Neumann ends, wrap on periodic axes), s = log theta_h, and t in [0, 1] scales
/// the density's strength (t = 1 is the equation; smaller t is the continuation path).
/// The linearisation in phi is the nine-point operator
///
///     L delta = A : H_h delta + b . grad_h delta,   A = (I + H_h phi)^-1,  b = t grad(log rho),
///
/// the exact derivative of F, so Newton converges quadratically.

#include <array>
#include <vector>

#include "otmesh/density.hpp"
#include "otmesh/grid.hpp"
#include "otmesh/stencil.hpp"

namespace otmesh {

/// Quantities at the nodes for one phi (unknown-grid arrays).
struct MAState {
    std::vector<double> x, y;          ///< mesh node: xi + phi_xi, eta + phi_eta.
    std::vector<double> j11, j12, j22; ///< the Jacobian J = I + H_h phi of the map.
    std::vector<double> rho, rho_x, rho_y;
    std::vector<double> F;             ///< residual (after residual()).
    double min_det = 0.0;              ///< min over nodes of det J.
    double min_j11 = 0.0;              ///< min over nodes of J11.
    bool admissible = false;           ///< J positive definite at every node and all cells positive.
    double min_cell_area = 0.0;        ///< min over cells of the signed area of the physical cell.
};

/// Central gradient and Hessian of a grid function (unknown-grid arrays).
void grid_derivatives(const Grid& g, const double* f, double* fx, double* fy, double* fxx,
                      double* fxy, double* fyy);

class MADiscretization {
public:
    MADiscretization(const Grid& grid, const Density& density);

    const Grid& grid() const { return grid_; }

    /// Split the unknown as phi = phi_ref + psi: evaluate() then takes psi and adds the
    /// derivatives of phi_ref (computed once). Newton's unknown psi stays small, so rounding
    /// (eps |psi| / h^2) does not floor the residual. An empty phi_ref removes the split.
    void set_base(const std::vector<double>& phi_ref);

    /// Map, Jacobian and admissibility for phi (psi after set_base); the density is evaluated only when the state is
    /// admissible (with its gradient when `gradient`).
    void evaluate(const double* phi, bool gradient, MAState& st) const;
    /// st.F = t log rho + log det J - s (requires an admissible evaluated state).
    void residual(double t, double s, MAState& st) const;
    /// The linearisation of F at st (evaluated with gradient) into L (same grid), folded.
    void linearize(const MAState& st, double t, Stencil9& L) const;
    /// Largest alpha in (0, inf] with I + H_h(phi + a delta) positive definite at all nodes for
    /// all a in [0, alpha), given J at phi in st.
    double max_admissible_step(const MAState& st, const double* delta) const;

private:
    Grid grid_;
    const Density& density_;
    std::vector<double> xi_, eta_;  ///< node coordinates of the unknowns
    mutable std::vector<double> wx_, wy_;  ///< wrapped evaluation points
    std::array<std::vector<double>, 5> base_;  ///< derivatives of phi_ref: x, y, xx, xy, yy
};

}  // namespace otmesh
