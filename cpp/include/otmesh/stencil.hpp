#pragma once
/// \file stencil.hpp
/// A linear operator on a structured grid with a 3 x 3 (nine-point) stencil per node.
///
/// Coefficient slot s = 3 (di + 1) + (dj + 1) multiplies the value at the neighbour (di, dj),
/// found through Axis::prev / Axis::next (reflected on Neumann ends, wrapped on periodic axes).
/// The stencil is kept "folded": where both neighbours of an axis are the same node (a Neumann
/// end, or a periodic axis of 2 unknowns) the whole coefficient sits in the +1 slot and the -1
/// slot is zero, so every slot of a row names a distinct column and slot 4 is the diagonal.

#include <array>
#include <vector>

#include "otmesh/grid.hpp"

namespace otmesh {

class Stencil9 {
public:
    Stencil9() = default;
    explicit Stencil9(const Grid& grid);

    const Grid& grid() const { return grid_; }
    std::size_t size() const { return grid_.size(); }
    /// Coefficients of slot s, one per unknown.
    std::vector<double>& slot(int s) { return c_[std::size_t(s)]; }
    const std::vector<double>& slot(int s) const { return c_[std::size_t(s)]; }

    /// Move coefficients that reach the same node twice into the +1 slot (see file comment).
    void fold();
    /// y = A x.
    void apply(const double* x, double* y) const;
    /// r = b - A x.
    void residual(const double* b, const double* x, double* r) const;
    /// One Gauss-Seidel sweep on A x = b over four (or, on odd periodic axes, up to nine)
    /// colour classes of nodes that share no stencil, parallel within a class;
    /// `reverse` visits the classes in the opposite order (for a symmetric smoother).
    void gauss_seidel(const double* b, double* x, bool reverse) const;

    /// Neighbour index tables of each axis: nb_x[d][i] is the neighbour of row i at offset d - 1.
    const std::array<std::vector<int>, 3>& nbx() const { return nbx_; }
    const std::array<std::vector<int>, 3>& nby() const { return nby_; }

private:
    Grid grid_;
    std::array<std::vector<double>, 9> c_;
    std::array<std::vector<int>, 3> nbx_, nby_;
    std::vector<std::vector<int>> colour_rows_, colour_cols_;
};

}  // namespace otmesh
