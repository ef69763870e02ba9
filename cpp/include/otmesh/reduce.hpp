#pragma once
/// \file reduce.hpp
/// Threaded reductions whose result does not depend on the number of threads: the sum is formed
/// over fixed blocks of indices (in parallel) and the block sums are added in order, so a solve
/// gives bit-identical results with 1 or many threads.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace otmesh {

/// sum over k < n of f(k), in blocks of 4096 indices.
template <class F>
double blocked_sum(std::size_t n, F&& f) {
    constexpr std::size_t kBlock = 4096;
    const std::size_t nb = (n + kBlock - 1) / kBlock;
    if (nb <= 1) {
        double s = 0.0;
        for (std::size_t k = 0; k < n; ++k) s += f(k);
        return s;
    }
    std::vector<double> part(nb);
#pragma omp parallel for schedule(static) if (nb > 8)
    for (std::ptrdiff_t b = 0; b < std::ptrdiff_t(nb); ++b) {
        const std::size_t k0 = std::size_t(b) * kBlock, k1 = std::min(n, k0 + kBlock);
        double s = 0.0;
        for (std::size_t k = k0; k < k1; ++k) s += f(k);
        part[std::size_t(b)] = s;
    }
    double s = 0.0;
    for (double v : part) s += v;
    return s;
}

/// max over k < n of |v[k]| (order-independent, so simply threaded).
inline double max_abs(const double* v, std::size_t n) {
    double m = 0.0;
#pragma omp parallel for schedule(static) reduction(max : m) if (n > 65536)
    for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) m = std::max(m, std::fabs(v[k]));
    return m;
}

}  // namespace otmesh
