#pragma once
/// \file krylov.hpp
/// Restarted flexible GMRES (right preconditioned), for the nonsymmetric Newton systems.
/// Non-convergence is reported in the result, not thrown.

#include <Eigen/Core>
#include <functional>

namespace otmesh {

struct KrylovOptions {
    int restart = 30;          ///< Krylov vectors kept before a restart.
    int max_iterations = 300;  ///< total iterations (preconditioner applications) allowed.
};

struct KrylovResult {
    int iterations = 0;              ///< iterations taken.
    double relative_residual = 1.0;  ///< ||b - A x|| / ||b|| (estimate from the Arnoldi process).
    bool converged = false;          ///< relative_residual <= rtol.
};

/// y = op(x).
using LinearOperator = std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)>;

/// Solve A x = b to ||b - A x|| <= rtol ||b|| with right preconditioner M (any operator that
/// approximates A^-1; it may change between calls). x holds the initial guess on entry.
KrylovResult fgmres(const LinearOperator& A, const LinearOperator& M, const Eigen::VectorXd& b,
                    Eigen::VectorXd& x, double rtol, const KrylovOptions& options);

}  // namespace otmesh
