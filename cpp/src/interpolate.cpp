#include "otmesh/interpolate.hpp"

#include <algorithm>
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

template <int D>
Vector interpolate_convex(const Grid<D>& from, const Vector& values, const Grid<D>& to) {
    if (values.size() != from.size())
        throw std::invalid_argument("interpolate_convex: values do not match the source grid");
    for (int a = 0; a < D; ++a)
        if (from.axis(a).bc != to.axis(a).bc)
            throw std::invalid_argument("interpolate_convex: grids have different boundary conditions");
    // axis by axis, as interpolate_cubic
    std::array<int, D> shape = from.unknowns();
    Vector cur = values, next;
    for (int a = 0; a < D; ++a) {
        const Axis& af = from.axis(a);
        const int mf = af.m(), mt = to.axis(a).m();
        const double hf = af.h(), ih2 = 1.0 / (hf * hf);
        std::vector<int> cell(static_cast<std::size_t>(mt));    // the interval [k, k + 1] of `from`
        std::vector<double> off(static_cast<std::size_t>(mt));  // the offset in it, in [0, 1]
        for (int t = 0; t < mt; ++t) {
            const double q = (to.axis(a).coord(t) - af.lo) / hf;
            const int k = std::clamp(int(std::floor(q)), 0, af.n - 2);
            cell[std::size_t(t)] = k;
            off[std::size_t(t)] = q - k;
        }
        std::size_t outer = 1, inner = 1;
        for (int b = 0; b < a; ++b) outer *= std::size_t(shape[std::size_t(b)]);
        for (int b = a + 1; b < D; ++b) inner *= std::size_t(shape[std::size_t(b)]);
        next.resize(outer * std::size_t(mt) * inner);
        const std::ptrdiff_t lines = std::ptrdiff_t(outer * inner);
#pragma omp parallel for schedule(static) if (std::size_t(lines) * std::size_t(mt) > 8192)
        for (std::ptrdiff_t L = 0; L < lines; ++L) {
            const std::size_t o = std::size_t(L) / inner, i = std::size_t(L) % inner;
            auto v = [&](int k) { return cur[(o * std::size_t(mf) + std::size_t(fold_index(af, k))) * inner + i]; };
            // P'' at node k: the second difference of P = x^2 / 2 + phi over h^2 (ghosts as the bc)
            auto curvature = [&](int k) { return 1.0 + (v(k - 1) - 2.0 * v(k) + v(k + 1)) * ih2; };
            for (int t = 0; t < mt; ++t) {
                const int k = cell[std::size_t(t)];
                const double u = off[std::size_t(t)];
                // on [x_k, x_k+1]: P = its chord - (c / 2)(x - x_k)(x_k+1 - x), P'' = c; with c the
                // smaller end curvature the slope's jump at each node, h (P''_k - (c_left + c_right)
                // / 2), is >= 0, so P stays convex along the axis
                const double c = std::max(0.0, std::min(curvature(k), curvature(k + 1)));
                next[(o * std::size_t(mt) + std::size_t(t)) * inner + i] =
                    (1.0 - u) * v(k) + u * v(k + 1) - 0.5 * (c - 1.0) * hf * hf * u * (1.0 - u);
            }
        }
        shape[std::size_t(a)] = mt;
        cur.swap(next);
    }
    return cur;
}

template Vector interpolate_convex<2>(const Grid<2>&, const Vector&, const Grid<2>&);
template Vector interpolate_convex<3>(const Grid<3>&, const Vector&, const Grid<3>&);

template Vector interpolate_cubic<2>(const Grid<2>&, const Vector&, const Grid<2>&);
template Vector interpolate_cubic<3>(const Grid<3>&, const Vector&, const Grid<3>&);

}  // namespace otmesh
