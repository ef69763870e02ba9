#include "otmesh/grid.hpp"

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

static std::vector<double> axis_weights(const Axis& a) {
    std::vector<double> w(std::size_t(a.m()), a.h());
    if (a.bc == Boundary::Neumann) {
        w.front() *= 0.5;
        w.back() *= 0.5;
    }
    return w;
}

std::vector<double> Grid::weights() const {
    const auto wx = axis_weights(x), wy = axis_weights(y);
    std::vector<double> w(size());
    for (std::size_t i = 0; i < wx.size(); ++i)
        for (std::size_t j = 0; j < wy.size(); ++j) w[i * wy.size() + j] = wx[i] * wy[j];
    return w;
}

}  // namespace otmesh
