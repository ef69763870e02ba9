#pragma once
/// \file finite_volume.hpp
/// A conservative finite-volume solver for u_t + f(u)_x + g(u)_y = mu Lap u on a moving
/// structured quadrilateral mesh (the quasi-Lagrangian form `BL1`, integrated as mesh motion
/// followed by the PDE on the new mesh).
///
/// - Mesh motion: the term xdot . grad u of `BL1` is integrated conservatively as a remap: each
///   face sweeps a quadrilateral from its old to its new position, and that area, with the donor
///   cell's reconstructed value, moves between the two cells. The swept areas tile the change of
///   each cell's area, so the geometric conservation law holds exactly (a constant stays constant)
///   and mass moves only between neighbours. Large motions are split into substeps.
/// - PDE step: cell averages, least-squares gradients with the Barth-Jespersen limiter at face
///   midpoints, the Rusanov (local Lax-Friedrichs) flux, SSP-RK2 in time for advection; diffusion
///   split off: its two-point part mu |e| (u_N - u_K) / d implicit (backward Euler, an M-matrix, so
///   the moving mesh's tiny cells do not limit the step), the non-orthogonal correction of the
///   consistent face gradient explicit inside the flux-corrected advection.
/// - Bounds: every forward-Euler stage and every remap substep is flux-corrected (Zalesak): the
///   first-order scheme (Rusanov on averages, donor-cell remap) is monotone under the step bound,
///   and the second-order corrections are limited so each cell stays within the range of its
///   neighbourhood; the implicit diffusion is a convex combination. u therefore stays in its
///   physical range (e.g. [0, 1]).
/// - Boundaries are the fixed sides of the domain: no diffusive flux; the advective flux leaves
///   with the boundary cell's value (F(u) . n), and is accounted in boundary_outflow().

#include <cstddef>
#include <vector>

#include "otmesh/scalar_flux.hpp"

namespace otmesh {

struct FVOptions {
    double mu = 0.0;              ///< diffusion coefficient (>= 0).
    ScalarFlux flux;              ///< f and g.
    double cfl = 0.9;             ///< fraction of the first-order scheme's monotone step bound.
    bool second_order = true;     ///< false: the first-order scheme alone.
    double remap_fraction = 0.4;  ///< max share of a cell's area swept out per remap substep.
};

struct FVStepInfo {
    double dt = 0.0;
    double max_dt = 0.0;         ///< the step bound for the state before the step.
    double boundary_mass = 0.0;  ///< mass that left through the boundary in this step.
    double min_u = 0.0, max_u = 0.0;
};

class MovingFV {
public:
    /// ncx x ncy cells; nodes are (ncx + 1) x (ncy + 1), row-major "ij".
    MovingFV(int ncx, int ncy, FVOptions options);

    int ncx() const { return ncx_; }
    int ncy() const { return ncy_; }
    const FVOptions& options() const { return opt_; }

    /// Set the nodes (resets the cell areas to the geometric ones). Throws if a cell is not
    /// positively oriented.
    void set_mesh(const double* X, const double* Y);
    void set_state(const double* u);
    const std::vector<double>& u() const { return u_; }
    const std::vector<double>& areas() const { return area_; }
    const std::vector<double>& X() const { return X_; }
    const std::vector<double>& Y() const { return Y_; }
    /// sum of u |K|.
    double mass() const;
    /// total mass that has left through the boundary since construction.
    double boundary_outflow() const { return outflow_; }

    /// The monotone step bound for the current mesh and state (times options().cfl).
    double max_dt() const;
    /// One SSP-RK2 step of length dt on the current mesh; throws std::domain_error if dt exceeds
    /// max_dt() (naming both), leaving the state unchanged.
    FVStepInfo step(double dt);
    /// Move the mesh to new nodes, remapping u conservatively; returns the substeps used. Throws
    /// if the new mesh has a non-positive cell (state unchanged).
    int remap(const double* Xnew, const double* Ynew);

    /// grad u at the nodes (average of the adjacent cells' least-squares gradients).
    void node_gradient(double* ux, double* uy) const;

private:
    int ncx_, ncy_;
    FVOptions opt_;
    mutable ScalarFlux flux_;  ///< opt_.flux, tabulated on the state's range (ensure_table())
    void ensure_table() const;
    std::vector<double> X_, Y_, u_, area_, cx_, cy_;
    double outflow_ = 0.0;
    mutable double cached_dt_ = -1.0;  ///< max_dt() until the mesh or state changes

    std::size_t node(int i, int j) const { return std::size_t(i) * (ncy_ + 1) + j; }
    std::size_t cell(int i, int j) const { return std::size_t(i) * ncy_ + j; }
    void geometry(const double* X, const double* Y, std::vector<double>& area, std::vector<double>& cx,
                  std::vector<double>& cy) const;
    /// least-squares gradients; when lx, ly are given also the Barth-Jespersen limited ones.
    void gradients(const std::vector<double>& u, std::vector<double>& gx, std::vector<double>& gy,
                   std::vector<double>* lx, std::vector<double>* ly) const;
    /// one backward-Euler step of the two-point diffusion (see the .cpp).
    void diffuse(double dt);
    void bounds(const std::vector<double>& u, std::vector<double>& lo, std::vector<double>& hi) const;
    double euler_stage(const std::vector<double>& u, double dt, std::vector<double>& out) const;
    void limit_and_apply(std::vector<double>& mass, const std::vector<double>& area_new, const std::vector<double>& lo,
                         const std::vector<double>& hi, const std::vector<double>& Ax,
                         const std::vector<double>& Ay) const;
};

}  // namespace otmesh
