#include "otmesh/stencil.hpp"

#include <cstddef>

namespace otmesh {
namespace {

std::array<std::vector<int>, 3> neighbours(const Axis& a) {
    std::array<std::vector<int>, 3> nb;
    const int m = a.m();
    for (auto& v : nb) v.resize(std::size_t(m));
    for (int i = 0; i < m; ++i) {
        nb[0][std::size_t(i)] = a.prev(i);
        nb[1][std::size_t(i)] = i;
        nb[2][std::size_t(i)] = a.next(i);
    }
    return nb;
}

/// Colour classes of one axis: indices of equal parity, except that the last index of an odd
/// periodic axis (a neighbour of index 0 through the wrap) gets a class of its own.
std::vector<std::vector<int>> colours(const Axis& a) {
    const int m = a.m();
    std::vector<std::vector<int>> cls(2);
    for (int i = 0; i < m; ++i) {
        if (a.bc == Boundary::Periodic && (m % 2 == 1) && i == m - 1 && m > 1)
            cls.push_back({i});
        else
            cls[std::size_t(i % 2)].push_back(i);
    }
    return cls;
}

constexpr std::ptrdiff_t kParallelRows = 64;

}  // namespace

Stencil9::Stencil9(const Grid& grid) : grid_(grid) {
    for (auto& v : c_) v.assign(grid.size(), 0.0);
    nbx_ = neighbours(grid.x);
    nby_ = neighbours(grid.y);
    colour_rows_ = colours(grid.x);
    colour_cols_ = colours(grid.y);
}

void Stencil9::fold() {
    const int mx = grid_.x.m(), my = grid_.y.m();
    for (int i = 0; i < mx; ++i) {
        const bool fx = nbx_[0][std::size_t(i)] == nbx_[2][std::size_t(i)];
        for (int j = 0; j < my; ++j) {
            const std::size_t k = std::size_t(i) * my + j;
            const bool fy = nby_[0][std::size_t(j)] == nby_[2][std::size_t(j)];
            if (fx)
                for (int dj = 0; dj < 3; ++dj) {
                    c_[std::size_t(6 + dj)][k] += c_[std::size_t(dj)][k];
                    c_[std::size_t(dj)][k] = 0.0;
                }
            if (fy)
                for (int di = 0; di < 3; ++di) {
                    c_[std::size_t(3 * di + 2)][k] += c_[std::size_t(3 * di)][k];
                    c_[std::size_t(3 * di)][k] = 0.0;
                }
        }
    }
}

// The row kernel: r[k] = b[k] - sum_s c_s[k] x[nb_s(k)] for every j of row i; interior columns
// use fixed offsets so the compiler can vectorise them.
namespace {
struct RowView {
    const double* xm;
    const double* x0;
    const double* xp;
};

/// The nine coefficient rows of grid row i.
struct RowCoeffs {
    const double* c[9];
    RowCoeffs(const std::array<std::vector<double>, 9>& all, std::size_t base) {
        for (int s = 0; s < 9; ++s) c[s] = all[std::size_t(s)].data() + base;
    }
    /// sum_s c_s[j] x[neighbour s], columns jm, j, jp.
    inline double sum(const RowView& r, int jm, int j, int jp) const {
        return c[0][j] * r.xm[jm] + c[1][j] * r.xm[j] + c[2][j] * r.xm[jp] + c[3][j] * r.x0[jm] +
               c[4][j] * r.x0[j] + c[5][j] * r.x0[jp] + c[6][j] * r.xp[jm] + c[7][j] * r.xp[j] +
               c[8][j] * r.xp[jp];
    }
};
}  // namespace

void Stencil9::apply(const double* x, double* y) const {
    const int mx = grid_.x.m(), my = grid_.y.m();
#pragma omp parallel for schedule(static) if (mx > kParallelRows)
    for (int i = 0; i < mx; ++i) {
        const RowView r{x + std::size_t(nbx_[0][std::size_t(i)]) * my, x + std::size_t(i) * my,
                        x + std::size_t(nbx_[2][std::size_t(i)]) * my};
        const std::size_t base = std::size_t(i) * my;
        const RowCoeffs rc(c_, base);
        double* yr = y + base;
#pragma omp simd
        for (int j = 1; j < my - 1; ++j) yr[j] = rc.sum(r, j - 1, j, j + 1);
        for (int j : {0, my - 1}) yr[j] = rc.sum(r, nby_[0][std::size_t(j)], j, nby_[2][std::size_t(j)]);
    }
}

void Stencil9::residual(const double* b, const double* x, double* r) const {
    apply(x, r);
    const std::ptrdiff_t n = std::ptrdiff_t(size());
#pragma omp parallel for schedule(static) if (n > 65536)
    for (std::ptrdiff_t k = 0; k < n; ++k) r[k] = b[k] - r[k];
}

void Stencil9::gauss_seidel(const double* b, double* x, bool reverse) const {
    // Rows of one colour class never share a stencil, so they run in parallel; within a row the
    // column classes are visited in turn. Because rows of equal colour do not couple, this is
    // exactly the multicolour order (all nodes of colour (p, q) before colour (p, q + 1)) while
    // each row's coefficients are read once per sweep.
    const int my = grid_.y.m();
    const std::size_t ncr = colour_rows_.size(), ncc = colour_cols_.size();
    for (std::size_t q = 0; q < ncr; ++q) {
        const auto& rows = colour_rows_[reverse ? ncr - 1 - q : q];
        const std::ptrdiff_t nr = std::ptrdiff_t(rows.size());
#pragma omp parallel for schedule(static) if (nr > kParallelRows)
        for (std::ptrdiff_t ri = 0; ri < nr; ++ri) {
            const int i = rows[std::size_t(ri)];
            const RowView r{x + std::size_t(nbx_[0][std::size_t(i)]) * my, x + std::size_t(i) * my,
                            x + std::size_t(nbx_[2][std::size_t(i)]) * my};
            const std::size_t base = std::size_t(i) * my;
            double* xr = x + base;
            const double* br = b + base;
            const RowCoeffs rc(c_, base);
            for (std::size_t qc = 0; qc < ncc; ++qc) {
                const auto& cols = colour_cols_[reverse ? ncc - 1 - qc : qc];
                for (int j : cols) {
                    const bool edge = j == 0 || j == my - 1;
                    const double ax = edge ? rc.sum(r, nby_[0][std::size_t(j)], j, nby_[2][std::size_t(j)])
                                           : rc.sum(r, j - 1, j, j + 1);
                    xr[j] += (br[j] - ax) / rc.c[4][j];
                }
            }
        }
    }
}

}  // namespace otmesh
