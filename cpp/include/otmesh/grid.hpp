#pragma once
/// \file grid.hpp
/// The structured computational grid: nodes, spacings and the boundary condition of each axis.
///
/// A grid has `n` nodes per axis including both end nodes. On a `Neumann` axis every node is an
/// unknown and the ghost node outside each end is the even reflection of the first interior node
/// (phi_{-1} = phi_{1}), which makes the normal derivative of phi vanish: boundary nodes slide along
/// their side. On a `Periodic` axis the last node repeats the first, so the axis has n - 1 unknowns
/// and neighbours wrap around.

#include <cstddef>
#include <string>
#include <vector>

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
    int n = 0;                          ///< nodes including both end nodes (n >= 3).
    double lo = 0.0;                    ///< coordinate of the first node.
    double hi = 1.0;                    ///< coordinate of the last node.
    Boundary bc = Boundary::Neumann;    ///< boundary condition of this axis.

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
};

/// A tensor-product grid of two axes; arrays on it are stored row-major with index i * my + j
/// ("ij" indexing: i along x, j along y).
struct Grid {
    Axis x;  ///< the first axis (xi).
    Axis y;  ///< the second axis (eta).

    Grid() = default;
    Grid(const Axis& ax, const Axis& ay) : x(ax), y(ay) {}

    /// Number of unknowns, x.m() * y.m().
    std::size_t size() const { return std::size_t(x.m()) * std::size_t(y.m()); }
    /// Area of the domain.
    double area() const { return x.length() * y.length(); }
    /// Quadrature weights of the unknowns (trapezoid rule; periodic axes have equal weights).
    /// They sum to the area of the domain.
    std::vector<double> weights() const;
};

}  // namespace otmesh
