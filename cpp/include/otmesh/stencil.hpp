#pragma once
/// \file stencil.hpp
/// A linear operator on a Grid<D> with a compact stencil: one coefficient array per offset in
/// {-1, 0, 1}^D (slot numbering in layout.hpp; the diagonal is the centre slot).
///
/// Neighbours are found through the Layout (reflected on Neumann ends, wrapped on periodic axes).
/// The stencil is kept "folded": where both neighbours along an axis are the same node, the whole
/// coefficient sits in the +1 slot and the -1 slot is zero, so every slot of a row names a
/// distinct column.
///
/// `StencilPattern::Edges` keeps only the offsets with at most two nonzero components: the slots
/// the second-order operator a : H_h + b . grad_h really uses (all 9 in 2-D, 19 of 27 in 3-D).
/// Galerkin coarse operators fill every slot (`Full`). Slots outside the pattern hold no storage.
///
/// Coefficients are stored as T: double, or float for a multigrid preconditioner (half the
/// memory traffic of a smoothing sweep), or bfloat16 for that preconditioner's smoother;
/// products accumulate in double either way.

#include <array>
#include <memory>
#include <vector>

#include "otmesh/bfloat16.hpp"
#include "otmesh/grid.hpp"
#include "otmesh/layout.hpp"

namespace otmesh {

enum class StencilPattern {
    Full,   ///< all 3^D offsets.
    Edges,  ///< offsets with at most two nonzero components.
};

/// Whether slot s of a D-dimensional stencil belongs to the pattern.
constexpr bool in_pattern(int D, StencilPattern p, int s) {
    if (p == StencilPattern::Full) return true;
    int nonzero = 0;
    for (int a = 0; a < D; ++a) nonzero += slot_offset(D, s, a) != 0;
    return nonzero <= 2;
}

template <int D, class T = double>
class Stencil {
public:
    using value_type = T;
    static constexpr int kSlots = Layout<D>::kSlots;
    static constexpr int kCentre = (kSlots - 1) / 2;  ///< the diagonal slot.

    Stencil() = default;
    /// All coefficients zero; shares `layout` with other operators on the same grid.
    Stencil(std::shared_ptr<const Layout<D>> layout, StencilPattern pattern);
    explicit Stencil(const Grid<D>& grid, StencilPattern pattern = StencilPattern::Full)
        : Stencil(std::make_shared<const Layout<D>>(grid), pattern) {}

    const Grid<D>& grid() const { return layout_->grid(); }
    const Layout<D>& layout() const { return *layout_; }
    const std::shared_ptr<const Layout<D>>& layout_ptr() const { return layout_; }
    StencilPattern pattern() const { return pattern_; }
    std::size_t size() const { return layout_ ? layout_->size() : 0; }
    /// Whether slot s has storage (belongs to the pattern).
    bool has_slot(int s) const { return in_pattern(D, pattern_, s); }
    /// Coefficients of slot s, one per unknown (the slot must belong to the pattern).
    Array<T>& slot(int s) { return c_[std::size_t(s)]; }
    const Array<T>& slot(int s) const { return c_[std::size_t(s)]; }

    /// Move coefficients that reach the same node twice into the +1 slot (see file comment).
    void fold();
    /// y = A x.
    void apply(const double* x, double* y) const;
    /// r = b - A x.
    void residual(const double* b, const double* x, double* r) const;

private:
    std::shared_ptr<const Layout<D>> layout_;
    StencilPattern pattern_ = StencilPattern::Full;
    std::array<Array<T>, kSlots> c_;
};

}  // namespace otmesh
