#pragma once
/// \file layout.hpp
/// Index arithmetic of arrays on a Grid<D>, shared by every kernel: strides, the lines along the
/// last (contiguous) axis, neighbours under each axis' boundary rule (even reflection on Neumann
/// ends, wrap on periodic axes), the colour classes of multicolour Gauss-Seidel, wrapping of
/// physical coordinates into a periodic box, and conversion between unknown and full arrays.
///
/// Kernels work line by line: a node is (line L, column j); its neighbour at offset
/// (o_0, ..., o_{D-1}) in {-1, 0, 1}^D lies on line `line_neighbour(L, q)` with
/// q = sum_{a < D-1} (o_a + 1) 3^(D-2-a), in column `neighbours(D-1, o_{D-1} + 1)[j]` (j + o_{D-1}
/// inside the line). Stencil slot s = 3 q + (o_{D-1} + 1) numbers the 3^D offsets the same way.

#include <array>
#include <cstddef>
#include <vector>

#include "otmesh/grid.hpp"

namespace otmesh {

/// 3^k at compile time.
constexpr int pow3(int k) { return k <= 0 ? 1 : 3 * pow3(k - 1); }

/// Offset (-1, 0 or +1) along axis a of stencil slot s in D dimensions.
constexpr int slot_offset(int D, int s, int a) {
    int v = s;
    for (int b = D - 1; b > a; --b) v /= 3;
    return v % 3 - 1;
}

/// The slot of the offsets o (each -1, 0 or +1).
template <int D>
constexpr int slot_of(const std::array<int, D>& o) {
    int s = 0;
    for (int a = 0; a < D; ++a) s = 3 * s + (o[std::size_t(a)] + 1);
    return s;
}

template <int D>
class Layout {
public:
    static constexpr int kSlots = pow3(D);            ///< offsets in {-1, 0, 1}^D.
    static constexpr int kLineOffsets = pow3(D - 1);  ///< offsets of the first D - 1 axes.

    Layout() = default;
    explicit Layout(const Grid<D>& g);

    const Grid<D>& grid() const { return grid_; }
    /// Unknowns in all.
    std::size_t size() const { return size_; }
    /// Unknowns along the last axis (the length of a line).
    int line_length() const { return grid_.axis(D - 1).m(); }
    /// Number of lines along the last axis.
    std::size_t lines() const { return lines_; }
    /// Stride of axis a in unknown arrays.
    std::size_t stride(int a) const { return stride_[std::size_t(a)]; }

    /// Neighbour table of axis a: entry i of neighbours(a, d) is the index at offset d - 1 from i.
    const std::vector<int>& neighbours(int a, int d) const { return nb_[std::size_t(a)][std::size_t(d)]; }
    /// True when both neighbours of index i along axis a are the same node (a Neumann end, or a
    /// periodic axis of two unknowns): the -1 and +1 entries of a stencil then meet.
    bool folded(int a, int i) const {
        return nb_[std::size_t(a)][0][std::size_t(i)] == nb_[std::size_t(a)][2][std::size_t(i)];
    }
    /// The line at line-offset q of line L.
    std::size_t line_neighbour(std::size_t L, int q) const {
        return line_nb_[L * std::size_t(kLineOffsets) + std::size_t(q)];
    }
    /// Index of line L along axis a < D - 1.
    int line_index(std::size_t L, int a) const;

    /// Classes of lines that share no stencil (parity along each of the first D - 1 axes; the last
    /// index of an odd periodic axis alone, as it neighbours index 0).
    const std::vector<std::vector<std::size_t>>& line_colours() const { return line_colours_; }
    /// The same classes for the columns of a line.
    const std::vector<std::vector<int>>& column_colours() const { return column_colours_; }

    /// A physical coordinate along axis a wrapped into [lo, hi) if the axis is periodic.
    double wrap(int a, double v) const;
    /// Coordinates of the unknowns, interleaved (size() by D).
    Vector coordinates() const;

    /// Full-grid values of a scalar on the unknowns (periodic copies repeat the value).
    void to_full(const double* u, double* full) const;
    /// Full-grid coordinate arrays of points given on the unknowns (size() by D, interleaved):
    /// on a periodic axis the last node repeats the first, shifted by the period along that axis.
    void points_to_full(const double* points, const std::array<double*, D>& full) const;
    /// Unknown values of a full-grid scalar (periodic axes drop their repeated last node).
    Vector to_unknown(const double* full) const;

private:
    Grid<D> grid_;
    std::size_t size_ = 0, lines_ = 0;
    std::array<std::size_t, D> stride_{};
    std::array<std::array<std::vector<int>, 3>, D> nb_;
    std::vector<std::size_t> line_nb_;
    std::vector<std::vector<std::size_t>> line_colours_;
    std::vector<std::vector<int>> column_colours_;
};

/// Classes of indices of one axis that share no three-point stencil (see Layout::line_colours).
std::vector<std::vector<int>> axis_colours(const Axis& a);

}  // namespace otmesh
