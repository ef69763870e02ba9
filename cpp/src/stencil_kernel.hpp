#pragma once
// The row kernel shared by the stencil's products and the smoother (private to the library):
// the stencil sum at one node of a line, unrolled at compile time over the slots of the pattern.

#include <cstddef>
#include <type_traits>
#include <utility>

#include "otmesh/stencil.hpp"

namespace otmesh::detail {

// Kernels also compiled for AVX2 + FMA (x86-64-v3), chosen at load time where the CPU has them.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && !defined(OTMESH_NO_CLONES)
#define OTMESH_KERNEL __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define OTMESH_KERNEL
#endif

#if defined(__GNUC__)
#define OTMESH_INLINE inline __attribute__((always_inline))
#define OTMESH_LAMBDA_INLINE __attribute__((always_inline))
#else
#define OTMESH_INLINE inline
#define OTMESH_LAMBDA_INLINE
#endif

template <class F, std::size_t... I>
OTMESH_INLINE void unroll_impl(F&& f, std::index_sequence<I...>) {
    (f(std::integral_constant<int, int(I)>{}), ...);
}

/// f(std::integral_constant<int, 0>) ... f(std::integral_constant<int, N - 1>).
template <int N, class F>
OTMESH_INLINE void unroll(F&& f) {
    unroll_impl(std::forward<F>(f), std::make_index_sequence<std::size_t(N)>{});
}

/// Call f(std::integral_constant<StencilPattern, P>) with the stencil's pattern as a constant.
template <class F>
inline void with_pattern(StencilPattern p, F&& f) {
    if (p == StencilPattern::Edges)
        f(std::integral_constant<StencilPattern, StencilPattern::Edges>{});
    else
        f(std::integral_constant<StencilPattern, StencilPattern::Full>{});
}

/// The coefficient rows and neighbouring lines of one line of a stencil.
template <int D, StencilPattern P, class T>
struct RowKernel {
    static constexpr int kSlots = Layout<D>::kSlots;
    static constexpr int kLineOffsets = Layout<D>::kLineOffsets;
    const T* c[kSlots];
    const double* x[kLineOffsets];

    RowKernel(const Stencil<D, T>& A, std::size_t line, const double* xv) {
        const Layout<D>& lay = A.layout();
        const std::size_t ml = std::size_t(lay.line_length());
        const std::size_t base = line * ml;
        for (int s = 0; s < kSlots; ++s) c[s] = A.has_slot(s) ? A.slot(s).data() + base : nullptr;
        for (int q = 0; q < kLineOffsets; ++q) x[q] = xv + lay.line_neighbour(line, q) * ml;
    }

    /// sum_s c_s[j] x[neighbour s of j]; jm, jp are the columns before and after j. With
    /// `OffLine` only the slots on other lines (those a line's own updates do not change).
    template <bool OffLine = false>
    OTMESH_INLINE double sum(int j, int jm, int jp) const {
        constexpr int qc = (kLineOffsets - 1) / 2;
        double s = 0.0;
        unroll<kSlots>([&](auto S) OTMESH_LAMBDA_INLINE {
            constexpr int slot = decltype(S)::value;
            if constexpr (in_pattern(D, P, slot) && !(OffLine && slot / 3 == qc)) {
                constexpr int q = slot / 3, dl = slot % 3;
                const int col = dl == 0 ? jm : (dl == 1 ? j : jp);
                s += double(c[slot][j]) * x[q][col];
            }
        });
        return s;
    }
};

/// Units of work (unknowns) above which a loop is worth threading.
constexpr std::size_t kParallelWork = 4096;

}  // namespace otmesh::detail
