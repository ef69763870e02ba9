#include "otmesh/smoother.hpp"

#include <cstddef>
#include <type_traits>
#include <vector>

#include "stencil_kernel.hpp"

namespace otmesh {

namespace {

/// One line of a sweep (see gauss_seidel): the off-line residual, then the column classes.
template <int D, StencilPattern P, class T, class C>
OTMESH_KERNEL void relax_line(const Stencil<D, T>& A, const C* centre, std::size_t L, const double* inv_diag,
                              const double* b, double* x, double* r, bool reverse) {
    const Layout<D>& lay = A.layout();
    const int ml = lay.line_length();
    const int* jm_end = lay.neighbours(D - 1, 0).data();
    const int* jp_end = lay.neighbours(D - 1, 2).data();
    const auto& ccls = lay.column_colours();
    const std::size_t ncc = ccls.size();
    constexpr int qc = (Layout<D>::kLineOffsets - 1) / 2;
    const detail::RowKernel<D, P, T> k(A, L, x);
    const std::size_t base = L * std::size_t(ml);
    double* xr = x + base;
    const double* br = b + base;
    const double* dr = inv_diag ? inv_diag + base : nullptr;
    const T* cm = A.slot(3 * qc).data() + base;
    const C* c0 = centre + base;
    const T* cp = A.slot(3 * qc + 2).data() + base;
#pragma omp simd
    for (int j = 1; j < ml - 1; ++j) r[j] = br[j] - k.template sum<true>(j, j - 1, j + 1);
    r[0] = br[0] - k.template sum<true>(0, jm_end[0], jp_end[0]);
    r[ml - 1] = br[ml - 1] - k.template sum<true>(ml - 1, jm_end[ml - 1], jp_end[ml - 1]);
    auto update = [&](int j, int jm, int jp) {
        const double d = double(c0[j]);
        const double res = r[j] - double(cm[j]) * xr[jm] - d * xr[j] - double(cp[j]) * xr[jp];
        if constexpr (std::is_same_v<T, bfloat16>)
            xr[j] += res / d;  // the low-precision smoother: one array fewer to stream
        else
            xr[j] += res * dr[j];
    };
    for (std::size_t qq = 0; qq < ncc; ++qq) {
        // a class is every other index (or one index alone): its interior part is a stride-2
        // run, its ends use the neighbour tables
        const auto& cols = ccls[reverse ? ncc - 1 - qq : qq];
        if (cols.empty()) continue;
        int first = cols.front(), last = cols.back();
        if (first == 0) {
            update(0, jm_end[0], jp_end[0]);
            first += 2;
        }
        if (last == ml - 1 && last >= first) {
            update(last, jm_end[last], jp_end[last]);
            last -= 2;
        }
        if (cols.size() == 1) continue;
#pragma omp simd
        for (int j = first; j <= last; j += 2) update(j, j - 1, j + 1);
    }
}

template <int D, class T, class C>
void sweep(const Stencil<D, T>& A, const C* centre, const double* inv_diag, const double* b, double* x, bool reverse) {
    // Lines of one colour class never share a stencil, so they run in parallel. Within a line,
    // the slots on other lines see values this line's updates do not change: their part of the
    // residual, r = b - (off-line part of A) x, is one vectorised pass over the line. The column
    // classes are then visited in turn with the three in-line slots. This is exactly the
    // multicolour order (all nodes of one colour before the next) at the cost of a product.
    const Layout<D>& lay = A.layout();
    const std::size_t ml = std::size_t(lay.line_length());
    const auto& lcls = lay.line_colours();
    const std::size_t ncl = lcls.size();
    detail::with_pattern(A.pattern(), [&](auto P) {
        constexpr StencilPattern pat = decltype(P)::value;
        for (std::size_t q = 0; q < ncl; ++q) {
            const auto& lines = lcls[reverse ? ncl - 1 - q : q];
            const std::ptrdiff_t nr = std::ptrdiff_t(lines.size());
#pragma omp parallel if (lines.size() * ml > 2 * detail::kParallelWork)
            {
                std::vector<double> rbuf(ml);
#pragma omp for schedule(static)
                for (std::ptrdiff_t li = 0; li < nr; ++li)
                    relax_line<D, pat, T, C>(A, centre, lines[std::size_t(li)], inv_diag, b, x, rbuf.data(), reverse);
            }
        }
    });
}

}  // namespace

template <int D, class T>
void gauss_seidel(const Stencil<D, T>& A, const double* inv_diag, const double* b, double* x, bool reverse) {
    sweep(A, A.slot(Stencil<D, T>::kCentre).data(), inv_diag, b, x, reverse);
}

template <int D>
void gauss_seidel(const Stencil<D, bfloat16>& A, const float* centre, const double* inv_diag, const double* b,
                  double* x, bool reverse) {
    sweep(A, centre, inv_diag, b, x, reverse);
}

#define OTMESH_GS(D, T) \
    template void gauss_seidel<D, T>(const Stencil<D, T>&, const double*, const double*, double*, bool);
OTMESH_GS(2, double)
OTMESH_GS(2, float)
OTMESH_GS(3, double)
OTMESH_GS(3, float)
#undef OTMESH_GS
template void gauss_seidel<2>(const Stencil<2, bfloat16>&, const float*, const double*, const double*, double*, bool);
template void gauss_seidel<3>(const Stencil<3, bfloat16>&, const float*, const double*, const double*, double*, bool);

}  // namespace otmesh
