#include "otmesh/interpolate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace otmesh {
namespace {

/// Index of node k (possibly outside 0..n-1) after reflection or wrap.
int fold_index(const Axis& a, int k) {
    const int m = a.m();
    if (a.bc == Boundary::Periodic) return ((k % m) + m) % m;
    const int n = a.n;
    const int period = 2 * (n - 1);
    k = ((k % period) + period) % period;
    return k < n ? k : period - k;
}

/// The interval [x_k, x_k+1] of `from` holding node t of `to`, and t's offset in it (in [0, 1]).
struct Located {
    int k;
    double u;
};

Located locate(const Axis& from, const Axis& to, int t) {
    const double q = (to.coord(t) - from.lo) / from.h();
    const int k = std::clamp(int(std::floor(q)), 0, from.n - 2);
    return {k, q - k};
}

/// Interpolate from `from` to `to` one axis at a time: after pass a the array has axes <= a on
/// `to`, the others on `from`. pass(a, cur, next, outer, inner) fills next (outer x m_to x inner,
/// row-major) from cur (outer x m_from x inner) along axis a.
template <int D, class Pass>
Vector by_axis(const char* name, const Grid<D>& from, const Vector& values, const Grid<D>& to, Pass&& pass) {
    if (values.size() != from.size())
        throw std::invalid_argument(std::string(name) + ": values do not match the source grid");
    for (int a = 0; a < D; ++a)
        if (from.axis(a).bc != to.axis(a).bc)
            throw std::invalid_argument(std::string(name) + ": grids have different boundary conditions");
    std::array<int, D> shape = from.unknowns();
    Vector cur = values, next;
    for (int a = 0; a < D; ++a) {
        std::size_t outer = 1, inner = 1;
        for (int b = 0; b < a; ++b) outer *= std::size_t(shape[std::size_t(b)]);
        for (int b = a + 1; b < D; ++b) inner *= std::size_t(shape[std::size_t(b)]);
        next.resize(outer * std::size_t(to.axis(a).m()) * inner);
        pass(a, cur, next, outer, inner);
        shape[std::size_t(a)] = to.axis(a).m();
        cur.swap(next);
    }
    return cur;
}

}  // namespace

template <int D>
Vector interpolate_cubic(const Grid<D>& from, const Vector& values, const Grid<D>& to) {
    return by_axis("interpolate_cubic", from, values, to,
                   [&](int a, const Vector& cur, Vector& next, std::size_t outer, std::size_t inner) {
                       const Axis& af = from.axis(a);
                       const int mf = af.m(), mt = to.axis(a).m();
                       // Lagrange basis on nodes k-1 .. k+2 at offset u from node k
                       std::vector<std::array<int, 4>> idx(static_cast<std::size_t>(mt));
                       std::vector<std::array<double, 4>> w(static_cast<std::size_t>(mt));
                       for (int t = 0; t < mt; ++t) {
                           const auto [k, u] = locate(af, to.axis(a), t);
                           const double p = u + 1, b = u, c = u - 1, d = u - 2;
                           w[std::size_t(t)] = {-b * c * d / 6.0, p * c * d / 2.0, -p * b * d / 2.0, p * b * c / 6.0};
                           for (int s = 0; s < 4; ++s) idx[std::size_t(t)][std::size_t(s)] = fold_index(af, k - 1 + s);
                       }
                       const std::ptrdiff_t rows = std::ptrdiff_t(outer * std::size_t(mt));
#pragma omp parallel for schedule(static) if (std::size_t(rows) * inner > 8192)
                       for (std::ptrdiff_t r = 0; r < rows; ++r) {
                           const std::size_t o = std::size_t(r) / std::size_t(mt), t = std::size_t(r) % std::size_t(mt);
                           double* dst = next.data() + (o * std::size_t(mt) + t) * inner;
                           for (std::size_t i = 0; i < inner; ++i) dst[i] = 0.0;
                           for (int q = 0; q < 4; ++q) {
                               const double wq = w[t][std::size_t(q)];
                               const double* src =
                                   cur.data() + (o * std::size_t(mf) + std::size_t(idx[t][std::size_t(q)])) * inner;
                               for (std::size_t i = 0; i < inner; ++i) dst[i] += wq * src[i];
                           }
                       }
                   });
}

template <int D>
Vector interpolate_convex(const Grid<D>& from, const Vector& values, const Grid<D>& to) {
    return by_axis("interpolate_convex", from, values, to,
                   [&](int a, const Vector& cur, Vector& next, std::size_t outer, std::size_t inner) {
                       const Axis& af = from.axis(a);
                       const int mf = af.m(), mt = to.axis(a).m();
                       const double hf = af.h(), ih2 = 1.0 / (hf * hf);
                       std::vector<Located> at(static_cast<std::size_t>(mt));
                       for (int t = 0; t < mt; ++t) at[std::size_t(t)] = locate(af, to.axis(a), t);
                       const std::ptrdiff_t lines = std::ptrdiff_t(outer * inner);
#pragma omp parallel for schedule(static) if (std::size_t(lines) * std::size_t(mt) > 8192)
                       for (std::ptrdiff_t L = 0; L < lines; ++L) {
                           const std::size_t o = std::size_t(L) / inner, i = std::size_t(L) % inner;
                           auto v = [&](int k) {
                               return cur[(o * std::size_t(mf) + std::size_t(fold_index(af, k))) * inner + i];
                           };
                           // P'' at node k: the second difference of P = x^2 / 2 + phi over h^2
                           // (ghosts as the bc)
                           auto curvature = [&](int k) { return 1.0 + (v(k - 1) - 2.0 * v(k) + v(k + 1)) * ih2; };
                           for (int t = 0; t < mt; ++t) {
                               const auto [k, u] = at[std::size_t(t)];
                               // on [x_k, x_k+1]: P = its chord - (c / 2)(x - x_k)(x_k+1 - x), P'' = c;
                               // with c the smaller end curvature the slope's jump at each node,
                               // h (P''_k - (c_left + c_right) / 2), is >= 0: P stays convex along the axis
                               const double c = std::max(0.0, std::min(curvature(k), curvature(k + 1)));
                               next[(o * std::size_t(mt) + std::size_t(t)) * inner + i] =
                                   (1.0 - u) * v(k) + u * v(k + 1) - 0.5 * (c - 1.0) * hf * hf * u * (1.0 - u);
                           }
                       }
                   });
}

template Vector interpolate_cubic<2>(const Grid<2>&, const Vector&, const Grid<2>&);
template Vector interpolate_cubic<3>(const Grid<3>&, const Vector&, const Grid<3>&);
template Vector interpolate_convex<2>(const Grid<2>&, const Vector&, const Grid<2>&);
template Vector interpolate_convex<3>(const Grid<3>&, const Vector&, const Grid<3>&);

}  // namespace otmesh
