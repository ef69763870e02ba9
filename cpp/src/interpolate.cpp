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
        out.w[std::size_t(t)] = {-b * c * d / 6.0, a * c * d / 2.0, -a * b * d / 2.0,
                                 a * b * c / 6.0};
        for (int s = 0; s < 4; ++s) out.idx[std::size_t(t)][std::size_t(s)] = fold_index(from, k - 1 + s);
    }
    return out;
}

}  // namespace

std::vector<double> interpolate_cubic(const Grid& from, const std::vector<double>& values,
                                      const Grid& to) {
    if (values.size() != from.size())
        throw std::invalid_argument("interpolate_cubic: values do not match the source grid");
    if (from.x.bc != to.x.bc || from.y.bc != to.y.bc)
        throw std::invalid_argument("interpolate_cubic: grids have different boundary conditions");
    const auto wx = cubic_weights(from.x, to.x), wy = cubic_weights(from.y, to.y);
    const int mxf = from.x.m(), myf = from.y.m(), mxt = to.x.m(), myt = to.y.m();
    // along y first: (mxf, myt), then along x: (mxt, myt)
    std::vector<double> tmp(std::size_t(mxf) * myt), out(std::size_t(mxt) * myt);
#pragma omp parallel for schedule(static) if (mxf > 64)
    for (int i = 0; i < mxf; ++i)
        for (int j = 0; j < myt; ++j) {
            double s = 0;
            for (int q = 0; q < 4; ++q)
                s += wy.w[std::size_t(j)][std::size_t(q)] *
                     values[std::size_t(i) * myf + std::size_t(wy.idx[std::size_t(j)][std::size_t(q)])];
            tmp[std::size_t(i) * myt + j] = s;
        }
#pragma omp parallel for schedule(static) if (mxt > 64)
    for (int i = 0; i < mxt; ++i)
        for (int j = 0; j < myt; ++j) {
            double s = 0;
            for (int q = 0; q < 4; ++q)
                s += wx.w[std::size_t(i)][std::size_t(q)] *
                     tmp[std::size_t(wx.idx[std::size_t(i)][std::size_t(q)]) * myt + j];
            out[std::size_t(i) * myt + j] = s;
        }
    return out;
}

}  // namespace otmesh
