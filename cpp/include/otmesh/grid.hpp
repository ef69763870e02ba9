#pragma once
/// \file grid.hpp
/// The structured computational grid: D axes, each with its nodes, spacing and boundary condition.
///
/// An axis has `n` nodes including both end nodes. On a `Neumann` axis every node is an unknown
/// and the ghost node outside each end is the even reflection of the first interior node
/// (phi_{-1} = phi_{1}), which makes the normal derivative of phi vanish: boundary nodes slide
/// along their side. On a `Periodic` axis the last node repeats the first, so the axis has n - 1
/// unknowns and neighbours wrap around.
///
/// Arrays on a grid are row-major over the axes in order ("ij" indexing): the last axis is
/// contiguous. "Unknown" arrays have m = n (Neumann) or n - 1 (periodic) entries per axis; "full"
/// arrays have all n nodes per axis (layout.hpp converts between them).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "otmesh/vector.hpp"

namespace otmesh {

/// Boundary condition of one axis of the computational domain.
enum class Boundary {
    Neumann,   ///< each side maps onto itself; phi has zero normal derivative (even reflection).
    Periodic,  ///< phi is periodic; the map x - xi is periodic.
};

/// Name of a boundary condition ("neumann" or "periodic").
std::string to_string(Boundary bc);

/// One axis of a structured grid.
struct Axis {
    int n = 0;                        ///< nodes including both end nodes (n >= 3).
    double lo = 0.0;                  ///< coordinate of the first node.
    double hi = 1.0;                  ///< coordinate of the last node.
    Boundary bc = Boundary::Neumann;  ///< boundary condition of this axis.

    Axis() = default;
    /// Validates n >= 3 and hi > lo (std::invalid_argument otherwise).
    Axis(int n, double lo, double hi, Boundary bc);

    /// Number of unknowns along the axis: n, or n - 1 when periodic.
    int m() const { return bc == Boundary::Periodic ? n - 1 : n; }
    /// Node spacing (hi - lo) / (n - 1).
    double h() const { return (hi - lo) / (n - 1); }
    /// Length of the axis.
    double length() const { return hi - lo; }
    /// Coordinate of node i (0 <= i < n).
    double coord(int i) const { return lo + (hi - lo) * double(i) / double(n - 1); }
    /// Index of the node before unknown i: the reflected node on a Neumann end, wrapped if periodic.
    int prev(int i) const;
    /// Index of the node after unknown i.
    int next(int i) const;
    /// The same axis with another node count.
    Axis with_nodes(int n_new) const { return Axis(n_new, lo, hi, bc); }
    /// Trapezoid quadrature weights of the unknowns (periodic axes: all equal to h).
    Vector weights() const;
};

/// A tensor-product grid of D axes.
template <int D>
struct Grid {
    static_assert(D >= 1 && D <= 3, "otmesh grids have 1, 2 or 3 axes");
    static constexpr int dim = D;
    std::array<Axis, D> axes;  ///< axis a is the a-th index of every array (xi, eta, zeta).

    Grid() = default;
    explicit Grid(const std::array<Axis, D>& a) : axes(a) {}

    const Axis& axis(int a) const { return axes[std::size_t(a)]; }
    /// Unknowns per axis.
    std::array<int, D> unknowns() const;
    /// Nodes per axis.
    std::array<int, D> nodes() const;
    /// Number of unknowns (product of the axes' m).
    std::size_t size() const;
    /// Number of nodes (product of the axes' n).
    std::size_t full_size() const;
    /// Number of cells (product of n - 1).
    std::size_t cells() const;
    /// Measure (length, area or volume) of the domain.
    double volume() const;
    /// The longest cell side (the largest of the axes' h).
    double longest_h() const;
    /// Quadrature weights of the unknowns: the tensor product of the axes' trapezoid weights.
    /// They sum to the measure of the domain.
    Vector weights() const;
    /// True when every axis has the same node count, bounds and bc as `other`'s.
    bool same_as(const Grid& other) const;
};

}  // namespace otmesh
