#pragma once
/// \file pma.hpp
/// The parabolic Monge-Ampere equation (PMA, Budd & Williams) that relaxes a mesh in time, in D =
/// 2 or 3 dimensions:
///     eps (I - gamma Lap_xi) Q_t = (rho(grad Q) det Hess Q)^(1/D),   Q = |xi|^2/2 + phi,
/// with phi's boundary conditions per axis as in the core solver (Neumann: boundary nodes slide
/// along their side; periodic). A step is implicit in (I - gamma Lap) and explicit in the right
/// side, with the same nodal finite differences as the Monge-Ampere solver, so its steady states
/// (rho det(I + H_h phi) = const) are that solver's discrete solutions. (I - gamma Lap) is
/// inverted exactly by fast diagonalisation (the grid is a tensor product: the 1-D second
/// difference of each axis, with its reflection or wrap, is diagonalised once), or by flexible
/// GMRES preconditioned by the core's multigrid. Every step checks the new mesh:
/// det(I + H_h phi) > 0 at every node and every physical cell valid (all corner Jacobians
/// positive), else the step is refused and the previous state kept.

#include <memory>
#include <string>
#include <vector>

#include "otmesh/grid.hpp"
#include "otmesh/krylov.hpp"
#include "otmesh/layout.hpp"
#include "otmesh/multigrid.hpp"
#include "otmesh/stencil.hpp"

namespace otmesh {

enum class PMASolver {
    Transform,  ///< fast diagonalisation: exact, the 1-D operators' eigenvectors along each axis.
    Multigrid,  ///< flexible GMRES preconditioned by the core's multigrid, to rtol.
};

struct PMAOptions {
    double eps = 1.0;                         ///< relaxation time scale (smaller: the mesh follows rho faster).
    double gamma = 0.1;                       ///< smoothing length^2 of the mesh velocity (I - gamma Lap).
    PMASolver solver = PMASolver::Transform;  ///< how (I - gamma Lap) is inverted.
    double rtol = 1e-10;                      ///< relative residual of the multigrid solve.
    MultigridOptions multigrid;               ///< its preconditioner.
    KrylovOptions krylov;                     ///< its FGMRES.
};

struct PMAStep {
    bool accepted = false;      ///< false: the step would tangle the mesh; the state is unchanged.
    double min_det = 0.0;       ///< min det(I + H_h phi) over the nodes after the step.
    double min_corner = 0.0;    ///< min corner Jacobian of the physical cells after the step.
    double max_rhs = 0.0;       ///< max (rho det)^(1/D) before the step.
    int krylov_iterations = 0;  ///< FGMRES iterations of the multigrid solver (0 for the transform).
    std::string message;        ///< why a step was refused.
};

template <int D>
class PMA {
public:
    explicit PMA(const Grid<D>& grid, PMAOptions options = {});
    ~PMA();
    PMA(PMA&&) noexcept;

    const Grid<D>& grid() const { return layout_->grid(); }
    const Layout<D>& layout() const { return *layout_; }
    const PMAOptions& options() const { return opt_; }
    /// phi on the unknowns (weighted mean zero).
    const Vector& phi() const { return phi_; }
    void set_phi(const Vector& phi);
    /// det(I + H_h phi) on the unknowns.
    Vector det() const;
    /// One step of length dt with rho given at the current full-grid nodes (full_size() values, > 0).
    PMAStep step(const double* rho_full, double dt);

private:
    std::shared_ptr<const Layout<D>> layout_;
    PMAOptions opt_;
    std::unique_ptr<Stencil<D>> H_;
    std::unique_ptr<Multigrid<D>> mg_;
    struct Transform;
    std::unique_ptr<Transform> tr_;
    Vector phi_, w_;
};

/// `passes` sweeps of the normalised filter (1/4, 1/2, 1/4) along each axis in turn (in 2-D the
/// nine-point [1 2 1; 2 4 2; 1 2 1] / 16) on full-grid node values, with the grid's boundary
/// conditions (even reflection / wrap): the monitor smoothing of moving-mesh methods. Positive
/// values stay positive; constants are unchanged.
template <int D>
void smooth_nodes(const Grid<D>& grid, double* values_full, int passes);

}  // namespace otmesh
