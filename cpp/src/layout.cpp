#include "otmesh/layout.hpp"

#include <cmath>

namespace otmesh {

std::vector<std::vector<int>> axis_colours(const Axis& a) {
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

template <int D>
Layout<D>::Layout(const Grid<D>& g) : grid_(g) {
    size_ = g.size();
    stride_[std::size_t(D - 1)] = 1;
    for (int a = D - 2; a >= 0; --a)
        stride_[std::size_t(a)] = stride_[std::size_t(a + 1)] * std::size_t(g.axis(a + 1).m());
    lines_ = size_ / std::size_t(g.axis(D - 1).m());
    for (int a = 0; a < D; ++a) {
        const Axis& ax = g.axis(a);
        const int m = ax.m();
        for (auto& v : nb_[std::size_t(a)]) v.resize(std::size_t(m));
        for (int i = 0; i < m; ++i) {
            nb_[std::size_t(a)][0][std::size_t(i)] = ax.prev(i);
            nb_[std::size_t(a)][1][std::size_t(i)] = i;
            nb_[std::size_t(a)][2][std::size_t(i)] = ax.next(i);
        }
    }
    // line neighbours: line strides are the unknown strides of axes 0..D-2 divided by the line length
    const std::size_t ml = std::size_t(g.axis(D - 1).m());
    line_nb_.resize(lines_ * std::size_t(kLineOffsets));
    for (std::size_t L = 0; L < lines_; ++L)
        for (int q = 0; q < kLineOffsets; ++q) {
            std::size_t idx = 0;
            int rest = q;
            for (int a = D - 2; a >= 0; --a) {
                const int d = rest % 3;
                rest /= 3;
                const int i = line_index(L, a);
                idx +=
                    std::size_t(nb_[std::size_t(a)][std::size_t(d)][std::size_t(i)]) * (stride_[std::size_t(a)] / ml);
            }
            line_nb_[L * std::size_t(kLineOffsets) + std::size_t(q)] = idx;
        }
    // colour classes: products of the axes' classes over the first D - 1 axes
    std::vector<std::vector<std::vector<int>>> axis_cls(static_cast<std::size_t>(D));
    for (int a = 0; a < D; ++a) axis_cls[std::size_t(a)] = axis_colours(g.axis(a));
    column_colours_ = axis_cls[std::size_t(D - 1)];
    line_colours_.assign(1, std::vector<std::size_t>{0});
    for (int a = 0; a < D - 1; ++a) {
        std::vector<std::vector<std::size_t>> next;
        const std::size_t ls = stride_[std::size_t(a)] / ml;
        for (const auto& base : line_colours_)
            for (const auto& cls : axis_cls[std::size_t(a)]) {
                if (cls.empty()) continue;
                std::vector<std::size_t> c;
                for (std::size_t b : base)
                    for (int i : cls) c.push_back(b + std::size_t(i) * ls);
                next.push_back(std::move(c));
            }
        line_colours_.swap(next);
    }
}

template <int D>
int Layout<D>::line_index(std::size_t L, int a) const {
    const std::size_t ml = std::size_t(grid_.axis(D - 1).m());
    const std::size_t ls = stride_[std::size_t(a)] / ml;
    return int((L / ls) % std::size_t(grid_.axis(a).m()));
}

template <int D>
double Layout<D>::wrap(int a, double v) const {
    const Axis& ax = grid_.axis(a);
    if (ax.bc != Boundary::Periodic) return v;
    const double L = ax.length();
    return ax.lo + (v - ax.lo) - L * std::floor((v - ax.lo) / L);
}

template <int D>
Vector Layout<D>::coordinates() const {
    Vector c(size_ * std::size_t(D));
    for (std::size_t k = 0; k < size_; ++k)
        for (int a = 0; a < D; ++a) {
            const int i = int((k / stride_[std::size_t(a)]) % std::size_t(grid_.axis(a).m()));
            c[k * std::size_t(D) + std::size_t(a)] = grid_.axis(a).coord(i);
        }
    return c;
}

namespace {

/// Visit every line of the full grid (all indices but the last): f(full line index, unknown line
/// index, which of the first D - 1 axes wrapped (bit a)). Lines are independent: threaded.
template <int D, class F>
void for_each_full_line(const Grid<D>& g, F&& f) {
    std::array<int, D> n = g.nodes(), m = g.unknowns();
    std::size_t lines = 1;
    for (int a = 0; a < D - 1; ++a) lines *= std::size_t(n[std::size_t(a)]);
#pragma omp parallel for schedule(static) if (lines * std::size_t(n[D - 1]) > 65536)
    for (std::ptrdiff_t L = 0; L < std::ptrdiff_t(lines); ++L) {
        std::size_t rest = std::size_t(L), u = 0, ustride = 1;
        unsigned wrapped = 0;
        for (int a = D - 2; a >= 0; --a) {
            int i = int(rest % std::size_t(n[std::size_t(a)]));
            rest /= std::size_t(n[std::size_t(a)]);
            if (i >= m[std::size_t(a)]) {
                i -= m[std::size_t(a)];
                wrapped |= 1u << a;
            }
            u += std::size_t(i) * ustride;
            ustride *= std::size_t(m[std::size_t(a)]);
        }
        f(std::size_t(L), u, wrapped);
    }
}

}  // namespace

template <int D>
void Layout<D>::to_full(const double* u, double* full) const {
    const std::size_t nl = std::size_t(grid_.axis(D - 1).n), ml = std::size_t(line_length());
    for_each_full_line<D>(grid_, [&](std::size_t L, std::size_t Lu, unsigned) {
        const double* src = u + Lu * ml;
        double* dst = full + L * nl;
        for (std::size_t j = 0; j < ml; ++j) dst[j] = src[j];
        if (nl > ml) dst[ml] = src[0];  // periodic last axis: the copy of node 0
    });
}

template <int D>
void Layout<D>::points_to_full(const double* points, const std::array<double*, D>& full) const {
    const std::size_t nl = std::size_t(grid_.axis(D - 1).n), ml = std::size_t(line_length());
    std::array<double, D> period{};
    for (int a = 0; a < D; ++a) period[std::size_t(a)] = grid_.axis(a).length();
    for_each_full_line<D>(grid_, [&](std::size_t L, std::size_t Lu, unsigned wrapped) {
        const double* src = points + Lu * ml * D;
        for (int a = 0; a < D; ++a) {
            const double shift = (wrapped >> a) & 1u ? period[std::size_t(a)] : 0.0;
            double* dst = full[std::size_t(a)] + L * nl;
            for (std::size_t j = 0; j < ml; ++j) dst[j] = src[j * D + std::size_t(a)] + shift;
            if (nl > ml) dst[ml] = src[std::size_t(a)] + shift + (a == D - 1 ? period[std::size_t(a)] : 0.0);
        }
    });
}

template <int D>
Vector Layout<D>::to_unknown(const double* full) const {
    Vector u(size_);
    const std::size_t nl = std::size_t(grid_.axis(D - 1).n), ml = std::size_t(line_length());
    for_each_full_line<D>(grid_, [&](std::size_t L, std::size_t Lu, unsigned wrapped) {
        if (wrapped) return;
        const double* src = full + L * nl;
        double* dst = u.data() + Lu * ml;
        for (std::size_t j = 0; j < ml; ++j) dst[j] = src[j];
    });
    return u;
}

template class Layout<2>;
template class Layout<3>;

}  // namespace otmesh
