#pragma once
/// \file ma_discretization.hpp
/// Second-order finite differences for the log form of the Monge-Ampere equation (`pmaeqa1`)
/// with P = |xi|^2 / 2 + phi, at the nodes of a structured grid in D = 2 or 3 dimensions:
///
///     F(phi) = t log rho(xi + grad_h phi) + log det(I + H_h phi) - s = 0,
///
/// where grad_h and H_h are the central gradient and the compact Hessian (geometry.hpp; ghost
/// nodes by even reflection on Neumann ends, wrap on periodic axes), s = log theta_h, and t in
/// [0, 1] scales the density's strength (t = 1 is the equation; smaller t is the continuation
/// path). The linearisation in phi is the compact operator
///
///     L delta = A : H_h delta + b . grad_h delta,   A = (I + H_h phi)^-1,  b = t grad(log rho),
///
/// the exact derivative of F, so Newton converges quadratically.
///
/// With `points` = m >= 2, rho(xi + grad_h phi) is replaced by rho's mean over the node's
/// physical dual cell, approximated by the node's affine map: the midpoints s_q of the
/// m_1 x ... x m_D sub-cells of the computational dual cell prod_a [-h_a / 2, h_a / 2]
/// (dual_cell_points: m^D, or beyond a budget of samples fewer along the shorter cell axes)
/// are mapped to
/// x + J s_q and rho is averaged there (Neumann ends reflect the points into the box, the
/// even extension that the ghost nodes imply; periodic axes wrap them). A feature narrower than
/// the cells then still reaches every node whose cell it crosses (with point values only the
/// nodes on it see it), and a resolved density keeps its point values to O(h^2), so the scheme
/// stays second order. The mean depends on J too: the linearisation gains
/// A += t C / rho_bar with C = sym(sum_q w_q grad rho(x_q) s_q^T), and b = t sum_q w_q
/// grad rho(x_q) / rho_bar. Krylov applies it matrix-free
/// from its coefficient fields in double precision (NewtonOperator); multigrid smooths with the
/// same operator as an `Edges` stencil (9 points in 2-D, 19 in 3-D) stored in float.

#include <array>
#include <memory>
#include <vector>

#include "otmesh/density.hpp"
#include "otmesh/grid.hpp"
#include "otmesh/layout.hpp"
#include "otmesh/stencil.hpp"
#include "otmesh/symmetric.hpp"

namespace otmesh {

/// Quantities at the nodes for one phi (unknown-grid arrays).
template <int D>
struct MAState {
    static constexpr int NJ = sym_size(D);
    Vector x;                         ///< mesh nodes xi + grad_h phi (size() by D).
    Vector jac;                       ///< J = I + H_h phi, packed (size() by NJ).
    Vector det;                       ///< det J.
    Vector rho;                       ///< rho at the nodes (when admissible).
    Vector grad;                      ///< grad rho (size() by D; when admissible and asked for).
    Vector dcell;                     ///< d rho / d J, packed (size() by NJ; with the gradient, m >= 2 only).
    Vector F;                         ///< residual (after residual()).
    double min_det = 0.0;             ///< min over nodes of det J.
    bool positive = false;            ///< J positive definite at every node.
    double min_corner = 0.0;          ///< min corner Jacobian of the physical cells (when positive).
    bool admissible = false;          ///< positive and (unless relaxed: set_require_cells) every physical cell valid.
    std::size_t invalid_corners = 0;  ///< (cell, corner) pairs with a corner Jacobian <= 0 (when positive).
};

template <int D>
class MADiscretization;

/// The Newton operator L delta = A : H_h delta + b . grad_h delta at one state, applied
/// matrix-free in double precision from its coefficient fields A = J^-1 (packed) and
/// b = t grad(log rho): the operator FGMRES solves with.
template <int D>
class NewtonOperator {
public:
    static constexpr int NJ = sym_size(D);
    std::size_t size() const { return layout_ ? layout_->size() : 0; }
    /// y = L v.
    void apply(const double* v, double* y) const;

private:
    friend class MADiscretization<D>;
    std::shared_ptr<const Layout<D>> layout_;
    std::array<Vector, NJ> a_;  ///< entries of A, one array each.
    std::array<Vector, D> b_;   ///< components of b.
};

/// Samples of rho per evaluation over a grid that the dual-cell means keep to where they can
/// (2^22; a cost bound: the samples are evaluated in chunks of nodes, so memory does not grow
/// with it). Auto sampling's limit, and dual_cell_points'.
constexpr double kDensitySampleBudget = 4194304.0;

/// Sub-cells per axis of the dual-cell mean with `points` = m (m >= 1): m on every axis where
/// the grid's m^D samples a node fit kDensitySampleBudget; beyond it, m along the grid's longest
/// cell axis, and along a shorter one the fewest of m, m - 2, ... (m's parity, as auto
/// sampling's 3, 5, ...) whose sub-cells, h_a / m_a, are no longer than the longest axis'
/// h_max / m, never fewer than min(m, 3). Why: the midpoint rule aliases a feature narrower than
/// a sub-cell, and on long cells it needs short sub-cells along their long axis only. Measured
/// on the 3-D reliability campaign (seed 5, n = 17-32): its failures 72, 57 and 75, on cells
/// 38-70 times longer along one axis than across, converge with 13 points per axis (116, 8 and
/// 21 finest-grid steps) and fail with the 5 or 7 that 13^3 samples a node left affordable;
/// with fewer sub-cells along the short axes on every grid, not only beyond the budget, the
/// 2-D campaign (seed 0) lost 6 of its 995 converged cases.
template <int D>
std::array<int, D> dual_cell_points(const Grid<D>& grid, int points);

template <int D>
class MADiscretization {
public:
    static constexpr int NJ = sym_size(D);
    /// rho sampled at the nodes (points = 1) or averaged over each node's dual cell at
    /// dual_cell_points(grid, points) points per axis (points >= 2).
    MADiscretization(const Grid<D>& grid, const Density& density, int points = 1);

    const Grid<D>& grid() const { return layout_->grid(); }
    /// Points per axis at which rho is sampled over a node's dual cell (1: at the node); along
    /// the longest cell axis, where dual_cell_points takes fewer along the others.
    int points() const { return points_; }
    /// Change how rho is sampled (states evaluated before describe the old discretisation).
    void set_points(int points);
    const std::shared_ptr<const Layout<D>>& layout() const { return layout_; }

    /// Split the unknown as phi = phi_ref + psi: evaluate() then takes psi and adds the
    /// derivatives of phi_ref (computed once). Newton's unknown psi stays small, so rounding
    /// (eps |psi| / h^2) does not floor the residual. An empty phi_ref removes the split.
    void set_base(const Vector& phi_ref);
    /// Whether an admissible state needs every physical cell valid (the default) or only J
    /// positive definite at every node. The mesh nodes are xi + grad_h phi (central
    /// differences), the equation's J the compact H_h phi: a cell's corner Jacobian mixes J of
    /// neighbouring nodes, and may be negative where J changes fast from node to node, though
    /// every J is positive definite. Continuation in the strength relaxes the cells: its
    /// intermediate meshes are never returned, and only its full-strength solution must be valid.
    void set_require_cells(bool on) { require_cells_ = on; }

    /// Map, Jacobian and admissibility for phi (psi after set_base); the density is evaluated
    /// only when the state is admissible (with its gradient when `gradient`).
    void evaluate(const double* phi, bool gradient, MAState<D>& st) const;
    /// st.F = t log rho + log det J - s (requires an admissible evaluated state).
    void residual(double t, double s, MAState<D>& st) const;
    /// The linearisation of F at st (evaluated with gradient): the exact operator into op, and
    /// (when `stencil`) the same operator as a folded float stencil into P (the
    /// preconditioner's fine level). upwind > 0 adds upwind * |b_a| h_a / 2 to A_aa (the
    /// artificial diffusion of upwinding b . grad): an approximate Jacobian for far from the
    /// solution, where the exact one's Newton step oscillates on a coarse mesh. density_scale
    /// (one factor per node, or null for ones) multiplies the density's terms at each node: b
    /// and the dual-cell mean's dependence on J.
    void linearize(const MAState<D>& st, double t, NewtonOperator<D>& op, Stencil<D, float>& P, bool stencil = true,
                   double upwind = 0.0, const double* density_scale = nullptr) const;
    /// out[k] = tr(J^-1 H_h delta) at each node: the linearised change of log det J along delta.
    void log_det_change(const MAState<D>& st, const double* delta, double* out) const;
    /// Largest alpha in (0, inf] with I + H_h(phi + a delta) positive definite at all nodes for
    /// all a in [0, alpha), given J at phi in st: at each node 1 / max(0, -mu_min), mu_min the
    /// smallest eigenvalue of J^-1 H_h delta (symmetric.hpp). Exact where it is below 1.25
    /// (the steps a line search takes): a larger result only says the step 1.25 is admissible
    /// (nodes where J + 1.25 H_h delta is positive definite are not solved for their root).
    double max_admissible_step(const MAState<D>& st, const double* delta) const;

private:
    std::shared_ptr<const Layout<D>> layout_;
    const Density& density_;
    mutable Vector wrapped_;                    ///< evaluation points wrapped into periodic boxes.
    mutable std::vector<double> line_min_det_;  ///< per grid line: min det J (evaluate).
    mutable std::vector<int> line_not_pd_;      ///< per grid line: nodes where J is not definite.
    mutable std::vector<double> line_amax_;     ///< per grid line: admissible step bound.
    Vector base_grad_, base_hess_;              ///< derivatives of phi_ref.
    Vector xi_;                                 ///< coordinates of the unknowns (size() by D).
    bool any_periodic_ = false;
    int points_ = 1;
    bool require_cells_ = true;               ///< see set_require_cells.
    Vector offsets_;                          ///< the dual cell's sample offsets s_q (Q by D).
    mutable Vector qx_, qrho_, qgrad_;        ///< sample points, values and gradients (one chunk).
    mutable std::vector<signed char> qsign_;  ///< -1 where a reflection flipped an axis.

    void evaluate_averaged(bool gradient, MAState<D>& st) const;
};

}  // namespace otmesh
