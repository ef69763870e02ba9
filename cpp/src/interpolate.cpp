#include "otmesh/interpolate.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace otmesh {
namespace {

struct Weights1D {
    std::vector<std::array<int, 4>> idx;
    std::vector<std::array<double, 4>> w;
};

/// Index of node k (possibly outside 0..n-1) after reflection or wrap.
int fold_index(const Axis& a, int k) {
    const int m = a.m();
    if (a.bc == Boundary::Periodic) return ((k % m) + m) % m;
    const int n = a.n;
    const int period = 2 * (n - 1);
    k = ((k % period) + period) % period;
    return k < n ? k : period - k;
}

Weights1D cubic_weights(const Axis& from, const Axis& to) {
    Weights1D out;
    const int mt = to.m();
    out.idx.resize(std::size_t(mt));
    out.w.resize(std::size_t(mt));
    const double hf = from.h();
    for (int t = 0; t < mt; ++t) {
        const double q = (to.coord(t) - from.lo) / hf;
        int k = int(std::floor(q));
        if (k >= from.n - 1) k = from.n - 2;
        if (k < 0) k = 0;
        const double u = q - k;  // in [0, 1]
        // Lagrange basis on nodes k-1, k, k+1, k+2 at offset u from node k
        const double a = u + 1, b = u, c = u - 1, d = u - 2;
        out.w[std::size_t(t)] = {-b * c * d / 6.0, a * c * d / 2.0, -a * b * d / 2.0, a * b * c / 6.0};
        for (int s = 0; s < 4; ++s) out.idx[std::size_t(t)][std::size_t(s)] = fold_index(from, k - 1 + s);
    }
    return out;
}

}  // namespace

template <int D>
Vector interpolate_cubic(const Grid<D>& from, const Vector& values, const Grid<D>& to) {
    if (values.size() != from.size())
        throw std::invalid_argument("interpolate_cubic: values do not match the source grid");
    for (int a = 0; a < D; ++a)
        if (from.axis(a).bc != to.axis(a).bc)
            throw std::invalid_argument("interpolate_cubic: grids have different boundary conditions");
    // axis by axis: the array has axes < a on `to`, axes >= a on `from`
    std::array<int, D> shape = from.unknowns();
    Vector cur = values, next;
    for (int a = 0; a < D; ++a) {
        const int mf = from.axis(a).m(), mt = to.axis(a).m();
        const Weights1D w = cubic_weights(from.axis(a), to.axis(a));
        std::size_t outer = 1, inner = 1;
        for (int b = 0; b < a; ++b) outer *= std::size_t(shape[std::size_t(b)]);
        for (int b = a + 1; b < D; ++b) inner *= std::size_t(shape[std::size_t(b)]);
        next.resize(outer * std::size_t(mt) * inner);
        const std::ptrdiff_t rows = std::ptrdiff_t(outer * std::size_t(mt));
#pragma omp parallel for schedule(static) if (std::size_t(rows) * inner > 8192)
        for (std::ptrdiff_t r = 0; r < rows; ++r) {
            const std::size_t o = std::size_t(r) / std::size_t(mt), t = std::size_t(r) % std::size_t(mt);
            double* dst = next.data() + (o * std::size_t(mt) + t) * inner;
            for (std::size_t i = 0; i < inner; ++i) dst[i] = 0.0;
            for (int q = 0; q < 4; ++q) {
                const double wq = w.w[t][std::size_t(q)];
                const double* src = cur.data() + (o * std::size_t(mf) + std::size_t(w.idx[t][std::size_t(q)])) * inner;
                for (std::size_t i = 0; i < inner; ++i) dst[i] += wq * src[i];
            }
        }
        shape[std::size_t(a)] = mt;
        cur.swap(next);
    }
    return cur;
}

template Vector interpolate_cubic<2>(const Grid<2>&, const Vector&, const Grid<2>&);
template Vector interpolate_cubic<3>(const Grid<3>&, const Vector&, const Grid<3>&);

}  // namespace otmesh
