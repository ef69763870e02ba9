#pragma once
/// \file krylov.hpp
/// Restarted flexible GMRES (right preconditioned), for the nonsymmetric Newton systems.
/// Non-convergence is reported in the result, not thrown.

#include <functional>
#include <vector>

#include "otmesh/vector.hpp"

namespace otmesh {

struct KrylovOptions {
    int restart = 30;          ///< Krylov vectors kept before a restart.
    int max_iterations = 300;  ///< total iterations (preconditioner applications) allowed.
    /// Called before every iteration, outside any parallel region; it may throw to abandon the
    /// solve (the Python binding checks for Ctrl-C here, so a large solve stops within one
    /// multigrid cycle of it).
    std::function<void()> poll;
};

struct KrylovResult {
    int iterations = 0;              ///< iterations taken.
    double relative_residual = 1.0;  ///< ||b - A x|| / ||b|| (estimate from the Arnoldi process).
    bool converged = false;          ///< relative_residual <= rtol.
};

/// y = op(x) for arrays of the system's size.
using LinearOperator = std::function<void(const double* x, double* y)>;

/// Storage of the Krylov bases, kept between solves of the same size so that repeated solves
/// (one per Newton step) do not allocate.
struct KrylovWorkspace {
    std::vector<Vector> V, Z;
    Vector r, w;
};

/// Solve A x = b to ||b - A x|| <= rtol ||b|| with right preconditioner M (any operator that
/// approximates A^-1; it may change between calls). x holds the initial guess on entry.
KrylovResult fgmres(const LinearOperator& A, const LinearOperator& M, const Vector& b, Vector& x, double rtol,
                    const KrylovOptions& options, KrylovWorkspace& work);
/// The same with a workspace of its own.
KrylovResult fgmres(const LinearOperator& A, const LinearOperator& M, const Vector& b, Vector& x, double rtol,
                    const KrylovOptions& options);

}  // namespace otmesh
