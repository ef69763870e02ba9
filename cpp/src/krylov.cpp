#include "otmesh/krylov.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace otmesh {
namespace {

// Vector kernels threaded with OpenMP (Eigen's are serial under EIGEN_DONT_PARALLELIZE).
constexpr Eigen::Index kParallelMin = 1 << 15;

double dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    const Eigen::Index n = a.size();
    double s = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : s) if (n > kParallelMin)
    for (Eigen::Index k = 0; k < n; ++k) s += a[k] * b[k];
    return s;
}

void axpy(double alpha, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
    const Eigen::Index n = x.size();
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (Eigen::Index k = 0; k < n; ++k) y[k] += alpha * x[k];
}

void scaled(const Eigen::VectorXd& x, double alpha, Eigen::VectorXd& y) {
    const Eigen::Index n = x.size();
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (Eigen::Index k = 0; k < n; ++k) y[k] = alpha * x[k];
}

}  // namespace

KrylovResult fgmres(const LinearOperator& A, const LinearOperator& M, const Eigen::VectorXd& b,
                    Eigen::VectorXd& x, double rtol, const KrylovOptions& opt) {
    if (opt.restart < 1 || opt.max_iterations < 1)
        throw std::invalid_argument("krylov options out of range");
    KrylovResult res;
    const double bnorm = std::sqrt(dot(b, b));
    if (bnorm == 0.0) {
        x.setZero();
        res.relative_residual = 0.0;
        res.converged = true;
        return res;
    }
    const int m = opt.restart;
    std::vector<Eigen::VectorXd> V, Z;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + 1, m);
    Eigen::VectorXd cs(m), sn(m), g(m + 1);
    Eigen::VectorXd r(b.size()), w(b.size());
    while (res.iterations < opt.max_iterations) {
        A(x, r);
        r = b - r;
        double beta = std::sqrt(dot(r, r));
        res.relative_residual = beta / bnorm;
        if (res.relative_residual <= rtol) {
            res.converged = true;
            return res;
        }
        if (V.empty()) V.emplace_back(b.size());
        scaled(r, 1.0 / beta, V[0]);
        g.setZero();
        g[0] = beta;
        int k = 0;
        for (; k < m && res.iterations < opt.max_iterations; ++k) {
            if (int(Z.size()) <= k) Z.emplace_back(b.size());
            M(V[std::size_t(k)], Z[std::size_t(k)]);
            A(Z[std::size_t(k)], w);
            ++res.iterations;
            // modified Gram-Schmidt, twice for stability (cheap next to a multigrid cycle)
            for (int pass = 0; pass < 2; ++pass)
                for (int i = 0; i <= k; ++i) {
                    const double h = dot(V[std::size_t(i)], w);
                    H(i, k) += h;
                    axpy(-h, V[std::size_t(i)], w);
                }
            const double hn = std::sqrt(dot(w, w));
            H(k + 1, k) = hn;
            if (int(V.size()) <= k + 1) V.emplace_back(b.size());
            if (hn > 0) scaled(w, 1.0 / hn, V[std::size_t(k + 1)]);
            for (int i = 0; i < k; ++i) {
                const double t = cs[i] * H(i, k) + sn[i] * H(i + 1, k);
                H(i + 1, k) = -sn[i] * H(i, k) + cs[i] * H(i + 1, k);
                H(i, k) = t;
            }
            const double d = std::hypot(H(k, k), H(k + 1, k));
            cs[k] = d > 0 ? H(k, k) / d : 1.0;
            sn[k] = d > 0 ? H(k + 1, k) / d : 0.0;
            H(k, k) = d;
            H(k + 1, k) = 0.0;
            g[k + 1] = -sn[k] * g[k];
            g[k] = cs[k] * g[k];
            res.relative_residual = std::fabs(g[k + 1]) / bnorm;
            if (res.relative_residual <= rtol || hn == 0.0) {
                ++k;
                break;
            }
        }
        // x += Z y with H(0:k, 0:k) y = g(0:k)
        Eigen::VectorXd y = H.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(g.head(k));
        for (int i = 0; i < k; ++i) axpy(y[i], Z[std::size_t(i)], x);
        H.setZero();
        if (res.relative_residual <= rtol) {
            res.converged = true;
            return res;
        }
    }
    res.converged = res.relative_residual <= rtol;
    return res;
}

}  // namespace otmesh
