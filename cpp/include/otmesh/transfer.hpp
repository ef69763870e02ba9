#pragma once
/// \file transfer.hpp
/// Grid transfers of geometric multigrid, one axis at a time.
///
/// A coarse axis keeps every other node (plus the last node of a Neumann axis, so any node count
/// coarsens); an axis with fewer than 5 unknowns is not coarsened. Prolongation P is linear
/// interpolation along each coarsened axis (the tensor product of the 1-D interpolations),
/// restriction is its transpose R = P^T, and the coarse operator is the Galerkin product R A P,
/// formed as one pass per axis: R A P = (R_0 ... R_{D-1}) A (P_{D-1} ... P_0), each pass
/// turning a stencil fine along one axis into one coarse along it, slab by slab of the first
/// axis so that no intermediate stencil is stored whole. The passes keep the stencil compact
/// (offsets in {-1, 0, 1}^D) and folded.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "otmesh/grid.hpp"
#include "otmesh/layout.hpp"
#include "otmesh/stencil.hpp"

namespace otmesh {

/// Linear interpolation from a coarse axis to a fine one.
struct Prolongation1D {
    Axis coarse;                                                ///< the coarse axis (the fine one when not coarsened).
    bool identity = false;                                      ///< the axis is not coarsened.
    std::vector<int> p0, p1;                                    ///< coarse parents of each fine index (p1 = -1: none).
    std::vector<double> w0, w1;                                 ///< their weights.
    std::vector<std::vector<std::pair<int, double>>> children;  ///< fine (index, weight) per coarse index.

    Prolongation1D() = default;
    /// Coarsening of `fine`; identity when `coarsen` is false.
    Prolongation1D(const Axis& fine, bool coarsen);
};

/// Whether multigrid coarsens an axis (it has at least 5 unknowns).
inline bool can_coarsen(const Axis& a) { return a.m() >= 5; }

/// Semi-coarsening: of the axes of g that `eligible` accepts, those whose spacing is within
/// sqrt(2) of the smallest such spacing (multigrid's levels, and nested iteration's grids with
/// NewtonOptions::semi_coarsening).
template <int D, class Eligible>
std::array<bool, D> semi_coarsened_axes(const Grid<D>& g, Eligible&& eligible) {
    double hmin = std::numeric_limits<double>::infinity();
    for (int a = 0; a < D; ++a)
        if (eligible(g.axis(a))) hmin = std::min(hmin, g.axis(a).h());
    std::array<bool, D> out{};
    for (int a = 0; a < D; ++a)
        out[std::size_t(a)] = eligible(g.axis(a)) && g.axis(a).h() <= std::sqrt(2.0) * hmin * (1.0 + 1e-12);
    return out;
}

/// The axes multigrid coarsens from grid g: semi_coarsened_axes of those that can be coarsened.
/// On a grid of long, thin cells the operator couples the nodes along the short side
/// h^2 / h_min^2 times more strongly; point smoothing then leaves error that oscillates along
/// the long side, which a coarse grid must still resolve, so only the short side is coarsened
/// until the cells are square.
template <int D>
std::array<bool, D> coarsened_axes(const Grid<D>& g) {
    return semi_coarsened_axes(g, [](const Axis& a) { return can_coarsen(a); });
}

/// How one Galerkin pass along an axis combines fine stencil entries: per coarse index J its
/// children j and, per child, w[3 d + e]: the weight of the fine entry at offset digit d (0, 1, 2
/// for -1, 0, +1) in the coarse entry at offset digit e (the child's weight included).
/// `regular[J]`: J's children are 2J - 1, 2J, 2J + 1 with the weights of an interior index.
struct PassWeights {
    std::vector<std::vector<int>> child;
    std::vector<std::vector<std::array<double, 9>>> w;
    std::vector<char> regular;
};

/// The transfers between a grid and its coarsening.
template <int D>
class Transfer {
public:
    explicit Transfer(std::shared_ptr<const Layout<D>> fine);

    /// Whether any axis is coarsened.
    bool coarsens() const;
    const Layout<D>& fine() const { return *fine_; }
    const std::shared_ptr<const Layout<D>>& coarse() const { return coarse_; }
    const Prolongation1D& axis(int a) const { return p_[std::size_t(a)]; }

    /// coarse = R fine.
    void restrict_to(const double* fine, double* coarse) const;
    /// fine += P coarse.
    void prolong_add(const double* coarse, double* fine) const;
    /// The Galerkin coarse operator R A P of an operator on the fine grid, into `out` (whose
    /// storage is reused when it already has the coarse grid's size). Sums are in double.
    template <class T>
    void galerkin(const Stencil<D, T>& A, Stencil<D, T>& out) const;

private:
    std::shared_ptr<const Layout<D>> fine_;
    std::array<Prolongation1D, D> p_;
    std::shared_ptr<const Layout<D>> coarse_;
    std::array<PassWeights, D> pass_;  ///< the Galerkin pass of each axis (a copy if not coarsened).
};

}  // namespace otmesh
