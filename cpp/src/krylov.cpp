#include "otmesh/krylov.hpp"

#include "otmesh/reduce.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace otmesh {
namespace {

// Vector kernels threaded with OpenMP.
constexpr std::ptrdiff_t kParallelMin = 1 << 15;

double dot(const Vector& a, const Vector& b) {
    const double* pa = a.data();
    const double* pb = b.data();
    return blocked_sum(a.size(), [&](std::size_t k) { return pa[k] * pb[k]; });
}

void axpy(double alpha, const Vector& x, Vector& y) {
    const std::ptrdiff_t n = std::ptrdiff_t(x.size());
    const double* px = x.data();
    double* py = y.data();
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (std::ptrdiff_t k = 0; k < n; ++k) py[k] += alpha * px[k];
}

/// h[i] = <V[i], w> for i < count, in one pass over w (blocked as blocked_sum, so the result does
/// not depend on the number of threads).
void multi_dot(const std::vector<Vector>& V, int count, const Vector& w, double* h) {
    constexpr std::size_t kBlock = 4096;
    const std::size_t n = w.size(), nb = (n + kBlock - 1) / kBlock;
    std::vector<double> part(nb * std::size_t(count));
    const double* pw = w.data();
#pragma omp parallel for schedule(static) if (n > std::size_t(kParallelMin))
    for (std::ptrdiff_t b = 0; b < std::ptrdiff_t(nb); ++b) {
        const std::size_t k0 = std::size_t(b) * kBlock, k1 = std::min(n, k0 + kBlock);
        for (int i = 0; i < count; ++i) {
            const double* pv = V[std::size_t(i)].data();
            double s = 0.0;
            for (std::size_t k = k0; k < k1; ++k) s += pv[k] * pw[k];
            part[std::size_t(b) * std::size_t(count) + std::size_t(i)] = s;
        }
    }
    for (int i = 0; i < count; ++i) {
        double s = 0.0;
        for (std::size_t b = 0; b < nb; ++b) s += part[b * std::size_t(count) + std::size_t(i)];
        h[i] = s;
    }
}

/// w -= sum_i h[i] V[i] for i < count, in one pass over w.
void multi_axpy(const std::vector<Vector>& V, int count, const double* h, Vector& w) {
    const std::ptrdiff_t n = std::ptrdiff_t(w.size());
    double* pw = w.data();
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (std::ptrdiff_t k = 0; k < n; ++k) {
        double s = 0.0;
        for (int i = 0; i < count; ++i) s += h[i] * V[std::size_t(i)][std::size_t(k)];
        pw[k] -= s;
    }
}

void scaled(const Vector& x, double alpha, Vector& y) {
    const std::ptrdiff_t n = std::ptrdiff_t(x.size());
    const double* px = x.data();
    double* py = y.data();
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (std::ptrdiff_t k = 0; k < n; ++k) py[k] = alpha * px[k];
}

}  // namespace

KrylovResult fgmres(const LinearOperator& A, const LinearOperator& M, const Vector& b, Vector& x, double rtol,
                    const KrylovOptions& opt) {
    KrylovWorkspace work;
    return fgmres(A, M, b, x, rtol, opt, work);
}

KrylovResult fgmres(const LinearOperator& A, const LinearOperator& M, const Vector& b, Vector& x, double rtol,
                    const KrylovOptions& opt, KrylovWorkspace& work) {
    if (opt.restart < 1 || opt.max_iterations < 1) throw std::invalid_argument("krylov options out of range");
    if (x.size() != b.size()) throw std::invalid_argument("fgmres: x and b differ in size");
    KrylovResult res;
    const double bnorm = std::sqrt(dot(b, b));
    if (bnorm == 0.0) {
        std::fill(x.begin(), x.end(), 0.0);
        res.relative_residual = 0.0;
        res.converged = true;
        return res;
    }
    const int m = opt.restart;
    const std::size_t n = b.size();
    auto& V = work.V;
    auto& Z = work.Z;
    for (auto* vs : {&V, &Z})
        for (auto& v : *vs)
            if (v.size() != n) v.resize(n);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + 1, m);
    Eigen::VectorXd cs(m), sn(m), g(m + 1);
    std::vector<double> hcol(std::size_t(m) + 1);
    Vector& r = work.r;
    Vector& w = work.w;
    r.resize(n);
    w.resize(n);
    while (res.iterations < opt.max_iterations) {
        A(x.data(), r.data());
#pragma omp parallel for schedule(static) if (n > std::size_t(kParallelMin))
        for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k)
            r[std::size_t(k)] = b[std::size_t(k)] - r[std::size_t(k)];
        double beta = std::sqrt(dot(r, r));
        res.relative_residual = beta / bnorm;
        if (res.relative_residual <= rtol) {
            res.converged = true;
            return res;
        }
        if (V.empty()) V.emplace_back(n);
        scaled(r, 1.0 / beta, V[0]);
        g.setZero();
        g[0] = beta;
        int k = 0;
        for (; k < m && res.iterations < opt.max_iterations; ++k) {
            if (opt.poll) opt.poll();
            if (int(Z.size()) <= k) Z.emplace_back(n);
            M(V[std::size_t(k)].data(), Z[std::size_t(k)].data());
            A(Z[std::size_t(k)].data(), w.data());
            ++res.iterations;
            // classical Gram-Schmidt twice (CGS2: as stable as modified Gram-Schmidt, with each
            // pass one sweep of dot products and one of updates over the basis)
            for (int pass = 0; pass < 2; ++pass) {
                multi_dot(V, k + 1, w, hcol.data());
                multi_axpy(V, k + 1, hcol.data(), w);
                for (int i = 0; i <= k; ++i) H(i, k) += hcol[std::size_t(i)];
            }
            const double hn = std::sqrt(dot(w, w));
            H(k + 1, k) = hn;
            if (int(V.size()) <= k + 1) V.emplace_back(n);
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
