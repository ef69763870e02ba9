#include "otmesh/grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace otmesh {

std::string to_string(Boundary bc) { return bc == Boundary::Periodic ? "periodic" : "neumann"; }

Axis::Axis(int n_, double lo_, double hi_, Boundary bc_) : n(n_), lo(lo_), hi(hi_), bc(bc_) {
    if (n < 3) throw std::invalid_argument("an axis needs at least 3 nodes, got " + std::to_string(n));
    if (!(std::isfinite(lo) && std::isfinite(hi)) || !(hi > lo))
        throw std::invalid_argument("an axis needs finite ends with hi > lo");
}

int Axis::prev(int i) const {
    if (i > 0) return i - 1;
    return bc == Boundary::Periodic ? m() - 1 : 1;
}

int Axis::next(int i) const {
    if (i < m() - 1) return i + 1;
    return bc == Boundary::Periodic ? 0 : m() - 2;
}

Vector Axis::weights() const {
    Vector w(std::size_t(m()), h());
    if (bc == Boundary::Neumann) {
        w.front() *= 0.5;
        w.back() *= 0.5;
    }
    return w;
}

template <int D>
std::array<int, D> Grid<D>::unknowns() const {
    std::array<int, D> m{};
    for (int a = 0; a < D; ++a) m[std::size_t(a)] = axis(a).m();
    return m;
}

template <int D>
std::array<int, D> Grid<D>::nodes() const {
    std::array<int, D> n{};
    for (int a = 0; a < D; ++a) n[std::size_t(a)] = axis(a).n;
    return n;
}

template <int D>
std::size_t Grid<D>::size() const {
    std::size_t s = 1;
    for (const Axis& a : axes) s *= std::size_t(a.m());
    return s;
}

template <int D>
std::size_t Grid<D>::full_size() const {
    std::size_t s = 1;
    for (const Axis& a : axes) s *= std::size_t(a.n);
    return s;
}

template <int D>
std::size_t Grid<D>::cells() const {
    std::size_t s = 1;
    for (const Axis& a : axes) s *= std::size_t(a.n - 1);
    return s;
}

template <int D>
double Grid<D>::longest_h() const {
    double h = 0.0;
    for (const Axis& ax : axes) h = std::max(h, ax.h());
    return h;
}

template <int D>
double Grid<D>::volume() const {
    double v = 1.0;
    for (const Axis& a : axes) v *= a.length();
    return v;
}

template <int D>
Vector Grid<D>::weights() const {
    Vector w(1, 1.0);
    for (const Axis& ax : axes) {
        const auto wa = ax.weights();
        Vector next(w.size() * wa.size());
        for (std::size_t i = 0; i < w.size(); ++i)
            for (std::size_t j = 0; j < wa.size(); ++j) next[i * wa.size() + j] = w[i] * wa[j];
        w.swap(next);
    }
    return w;
}

template <int D>
bool Grid<D>::same_as(const Grid& o) const {
    for (int a = 0; a < D; ++a) {
        const Axis &p = axis(a), &q = o.axis(a);
        if (p.n != q.n || p.lo != q.lo || p.hi != q.hi || p.bc != q.bc) return false;
    }
    return true;
}

template struct Grid<1>;
template struct Grid<2>;
template struct Grid<3>;

}  // namespace otmesh
