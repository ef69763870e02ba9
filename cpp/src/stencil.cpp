#include "otmesh/stencil.hpp"

#include <cstddef>
#include <stdexcept>

#include "stencil_kernel.hpp"

namespace otmesh {

template <int D, class T>
Stencil<D, T>::Stencil(std::shared_ptr<const Layout<D>> layout, StencilPattern pattern)
    : layout_(std::move(layout)), pattern_(pattern) {
    if (!layout_) throw std::invalid_argument("Stencil: no layout");
    for (int s = 0; s < kSlots; ++s)
        if (has_slot(s)) c_[std::size_t(s)] = filled<T>(layout_->size(), T(0));
}

template <int D, class T>
void Stencil<D, T>::fold() {
    const Layout<D>& lay = *layout_;
    const std::size_t n = size();
    for (int a = 0; a < D; ++a) {
        // the hyperplanes i = const of axis a: k = (o m + i) inner + t
        const std::size_t inner = lay.stride(a);
        const int m = lay.grid().axis(a).m();
        const std::size_t outer = n / (inner * std::size_t(m));
        int shift = 1;  // slot distance of one step along axis a
        for (int b = D - 1; b > a; --b) shift *= 3;
        for (int i = 0; i < m; ++i) {
            if (!lay.folded(a, i)) continue;
            for (int s = 0; s < kSlots; ++s) {
                if (slot_offset(D, s, a) != -1 || !has_slot(s)) continue;
                T* lo = c_[std::size_t(s)].data();
                T* hi = c_[std::size_t(s + 2 * shift)].data();
                for (std::size_t o = 0; o < outer; ++o)
                    for (std::size_t t = 0; t < inner; ++t) {
                        const std::size_t k = (o * std::size_t(m) + std::size_t(i)) * inner + t;
                        hi[k] += lo[k];
                        lo[k] = T(0);
                    }
            }
        }
    }
}

template <int D, class T>
void Stencil<D, T>::apply(const double* x, double* y) const {
    const Layout<D>& lay = *layout_;
    const int ml = lay.line_length();
    const std::ptrdiff_t nl = std::ptrdiff_t(lay.lines());
    const int* jm_end = lay.neighbours(D - 1, 0).data();
    const int* jp_end = lay.neighbours(D - 1, 2).data();
    detail::with_pattern(pattern_, [&](auto P) {
        constexpr StencilPattern pat = decltype(P)::value;
#pragma omp parallel for schedule(static) if (size() > detail::kParallelWork)
        for (std::ptrdiff_t L = 0; L < nl; ++L) {
            const detail::RowKernel<D, pat, T> k(*this, std::size_t(L), x);
            double* yr = y + std::size_t(L) * std::size_t(ml);
#pragma omp simd
            for (int j = 1; j < ml - 1; ++j) yr[j] = k.sum(j, j - 1, j + 1);
            yr[0] = k.sum(0, jm_end[0], jp_end[0]);
            yr[ml - 1] = k.sum(ml - 1, jm_end[ml - 1], jp_end[ml - 1]);
        }
    });
}

template <int D, class T>
void Stencil<D, T>::residual(const double* b, const double* x, double* r) const {
    const Layout<D>& lay = *layout_;
    const int ml = lay.line_length();
    const std::ptrdiff_t nl = std::ptrdiff_t(lay.lines());
    const int* jm_end = lay.neighbours(D - 1, 0).data();
    const int* jp_end = lay.neighbours(D - 1, 2).data();
    detail::with_pattern(pattern_, [&](auto P) {
        constexpr StencilPattern pat = decltype(P)::value;
#pragma omp parallel for schedule(static) if (size() > detail::kParallelWork)
        for (std::ptrdiff_t L = 0; L < nl; ++L) {
            const detail::RowKernel<D, pat, T> k(*this, std::size_t(L), x);
            const std::size_t base = std::size_t(L) * std::size_t(ml);
            double* rr = r + base;
            const double* br = b + base;
#pragma omp simd
            for (int j = 1; j < ml - 1; ++j) rr[j] = br[j] - k.sum(j, j - 1, j + 1);
            rr[0] = br[0] - k.sum(0, jm_end[0], jp_end[0]);
            rr[ml - 1] = br[ml - 1] - k.sum(ml - 1, jm_end[ml - 1], jp_end[ml - 1]);
        }
    });
}

template class Stencil<2, double>;
template class Stencil<2, float>;
template class Stencil<2, bfloat16>;
template class Stencil<3, double>;
template class Stencil<3, float>;
template class Stencil<3, bfloat16>;

}  // namespace otmesh
