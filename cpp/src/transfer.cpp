#include "otmesh/transfer.hpp"

#include <algorithm>
#include <stdexcept>

#include "stencil_kernel.hpp"

namespace otmesh {

Prolongation1D::Prolongation1D(const Axis& fine, bool coarsen) {
    const int m = fine.m();
    p0.assign(std::size_t(m), -1);
    p1.assign(std::size_t(m), -1);
    w0.assign(std::size_t(m), 0.0);
    w1.assign(std::size_t(m), 0.0);
    if (!coarsen) {
        identity = true;
        coarse = fine;
        children.resize(std::size_t(m));
        for (int k = 0; k < m; ++k) {
            p0[std::size_t(k)] = k;
            w0[std::size_t(k)] = 1.0;
            children[std::size_t(k)] = {{k, 1.0}};
        }
        return;
    }
    int mc;
    if (fine.bc == Boundary::Neumann) {
        mc = (m % 2 == 1) ? (m + 1) / 2 : m / 2 + 1;
        coarse = Axis(mc, fine.lo, fine.hi, Boundary::Neumann);
    } else {
        mc = (m + 1) / 2;
        coarse = Axis(mc + 1, fine.lo, fine.hi, Boundary::Periodic);
    }
    for (int k = 0; k < m; ++k) {
        const std::size_t u = std::size_t(k);
        if (fine.bc == Boundary::Neumann && k == m - 1) {
            p0[u] = mc - 1;
            w0[u] = 1.0;
        } else if (k % 2 == 0) {
            p0[u] = k / 2;
            w0[u] = 1.0;
        } else {
            p0[u] = (k - 1) / 2;
            p1[u] = ((k + 1) / 2) % mc;  // wraps to 0 on a periodic axis
            w0[u] = w1[u] = 0.5;
        }
    }
    children.resize(std::size_t(mc));
    for (int k = 0; k < m; ++k) {
        const std::size_t u = std::size_t(k);
        children[std::size_t(p0[u])].push_back({k, w0[u]});
        if (p1[u] >= 0) children[std::size_t(p1[u])].push_back({k, w1[u]});
    }
}

namespace {

/// Offset digit (0, 1, 2 for -1, 0, +1) of coarse index K seen from coarse index I.
template <class Nb>
inline int offset_digit(const Nb& prev, const Nb& next, int I, int K) {
    if (K == I) return 1;
    if (K == next[std::size_t(I)]) return 2;  // folded stencils keep duplicates at +1
    if (K == prev[std::size_t(I)]) return 0;
    return -1;
}

/// The weights of an interior coarse index J (children 2J - 1, 2J, 2J + 1 of linear
/// interpolation): kInterior[c][3 d + e] for child 2J - 1 + c.
constexpr double kInterior[3][9] = {
    {0.5, 0.0, 0.0, 0.25, 0.25, 0.0, 0.0, 0.5, 0.0},
    {0.5, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.5, 0.5},
    {0.0, 0.5, 0.0, 0.0, 0.25, 0.25, 0.0, 0.0, 0.5},
};

/// Neighbour tables (prev, self, next) of an axis' unknowns.
std::array<std::vector<int>, 3> axis_neighbours(const Axis& a) {
    std::array<std::vector<int>, 3> nb;
    for (int i = 0; i < a.m(); ++i) {
        nb[0].push_back(a.prev(i));
        nb[1].push_back(i);
        nb[2].push_back(a.next(i));
    }
    return nb;
}

PassWeights pass_weights(const Prolongation1D& p, const Axis& fine) {
    const auto fine_nb = axis_neighbours(fine);
    const auto coarse_nb = axis_neighbours(p.coarse);
    const std::vector<int>& cprev = coarse_nb[0];
    const std::vector<int>& cnext = coarse_nb[2];
    PassWeights out;
    out.child.resize(p.children.size());
    out.w.resize(p.children.size());
    for (std::size_t J = 0; J < p.children.size(); ++J)
        for (const auto& [j, wj] : p.children[J]) {
            std::array<double, 9> w{};
            for (int d = 0; d < 3; ++d) {
                const std::size_t l = std::size_t(fine_nb[std::size_t(d)][std::size_t(j)]);
                for (int pp = 0; pp < 2; ++pp) {
                    const int L = pp ? p.p1[l] : p.p0[l];
                    if (L < 0) continue;
                    const int e = offset_digit(cprev, cnext, int(J), L);
                    if (e < 0) throw std::logic_error("galerkin: coarse stencil wider than 3 points");
                    w[std::size_t(3 * d + e)] += wj * (pp ? p.w1[l] : p.w0[l]);
                }
            }
            out.child[J].push_back(j);
            out.w[J].push_back(w);
        }
    out.regular.assign(p.children.size(), 0);
    for (std::size_t J = 0; J < p.children.size(); ++J) {
        bool reg = out.child[J].size() == 3;
        for (int c = 0; reg && c < 3; ++c) {
            reg = out.child[J][std::size_t(c)] == int(2 * J) - 1 + c;
            for (int q = 0; reg && q < 9; ++q) reg = out.w[J][std::size_t(c)][std::size_t(q)] == kInterior[c][q];
        }
        out.regular[J] = reg ? 1 : 0;
    }
    return out;
}

}  // namespace

template <int D>
Transfer<D>::Transfer(std::shared_ptr<const Layout<D>> fine) : fine_(std::move(fine)) {
    const Grid<D>& g = fine_->grid();
    std::array<Axis, D> axes = g.axes;
    const std::array<bool, D> coarsen = coarsened_axes(g);
    for (int a = 0; a < D; ++a) {
        p_[std::size_t(a)] = Prolongation1D(g.axis(a), coarsen[std::size_t(a)]);
        axes[std::size_t(a)] = p_[std::size_t(a)].coarse;
        pass_[std::size_t(a)] = pass_weights(p_[std::size_t(a)], g.axis(a));
    }
    coarse_ = coarsens() ? std::make_shared<const Layout<D>>(Grid<D>(axes)) : fine_;
}

template <int D>
bool Transfer<D>::coarsens() const {
    for (const auto& p : p_)
        if (!p.identity) return true;
    return false;
}

namespace {

/// Index and weight pairs: how one line of the output combines lines of the input, as the
/// tensor product over the axes before the last of the per-axis (index, weight) lists.
template <int D, class PerAxis>
void line_combination(const std::array<int, D>& idx, const std::array<std::size_t, D>& in_line_stride,
                      PerAxis&& per_axis, std::vector<std::pair<std::size_t, double>>& out) {
    out.assign(1, {0, 1.0});
    for (int a = 0; a < D - 1; ++a) {
        std::vector<std::pair<std::size_t, double>> next;
        for (const auto& [k, w] : out)
            per_axis(a, idx[std::size_t(a)], [&](int i, double wi) {
                next.push_back({k + std::size_t(i) * in_line_stride[std::size_t(a)], w * wi});
            });
        out.swap(next);
    }
}

}  // namespace

template <int D>
void Transfer<D>::restrict_to(const double* fine, double* coarse) const {
    const Layout<D>& lf = *fine_;
    const Layout<D>& lc = *coarse_;
    const Prolongation1D& pl = p_[D - 1];
    const std::size_t mlf = std::size_t(lf.line_length()), mlc = std::size_t(lc.line_length());
    std::array<std::size_t, D> fstride{};
    for (int a = 0; a < D - 1; ++a) fstride[std::size_t(a)] = lf.stride(a) / mlf;
    const std::ptrdiff_t nl = std::ptrdiff_t(lc.lines());
#pragma omp parallel for schedule(static) if (lc.size() > detail::kParallelWork)
    for (std::ptrdiff_t L = 0; L < nl; ++L) {
        std::array<int, D> idx{};
        for (int a = 0; a < D - 1; ++a) idx[std::size_t(a)] = lc.line_index(std::size_t(L), a);
        std::vector<std::pair<std::size_t, double>> lines;
        line_combination<D>(
            idx, fstride,
            [&](int a, int I, auto&& emit) {
                for (const auto& [i, w] : p_[std::size_t(a)].children[std::size_t(I)]) emit(i, w);
            },
            lines);
        double* dst = coarse + std::size_t(L) * mlc;
        for (std::size_t J = 0; J < mlc; ++J) {
            double sum = 0.0;
            for (const auto& [line, w] : lines) {
                const double* src = fine + line * mlf;
                double t = 0.0;
                for (const auto& [j, wj] : pl.children[J]) t += wj * src[j];
                sum += w * t;
            }
            dst[J] = sum;
        }
    }
}

template <int D>
void Transfer<D>::prolong_add(const double* coarse, double* fine) const {
    const Layout<D>& lf = *fine_;
    const Layout<D>& lc = *coarse_;
    const Prolongation1D& pl = p_[D - 1];
    const std::size_t mlf = std::size_t(lf.line_length()), mlc = std::size_t(lc.line_length());
    std::array<std::size_t, D> cstride{};
    for (int a = 0; a < D - 1; ++a) cstride[std::size_t(a)] = lc.stride(a) / mlc;
    const std::ptrdiff_t nl = std::ptrdiff_t(lf.lines());
#pragma omp parallel for schedule(static) if (lf.size() > detail::kParallelWork)
    for (std::ptrdiff_t L = 0; L < nl; ++L) {
        std::array<int, D> idx{};
        for (int a = 0; a < D - 1; ++a) idx[std::size_t(a)] = lf.line_index(std::size_t(L), a);
        std::vector<std::pair<std::size_t, double>> lines;
        line_combination<D>(
            idx, cstride,
            [&](int a, int i, auto&& emit) {
                const Prolongation1D& p = p_[std::size_t(a)];
                emit(p.p0[std::size_t(i)], p.w0[std::size_t(i)]);
                if (p.p1[std::size_t(i)] >= 0) emit(p.p1[std::size_t(i)], p.w1[std::size_t(i)]);
            },
            lines);
        double* dst = fine + std::size_t(L) * mlf;
        for (const auto& [line, w] : lines) {
            const double* src = coarse + line * mlc;
            for (std::size_t j = 0; j < mlf; ++j) {
                const int q0 = pl.p0[j], q1 = pl.p1[j];
                dst[j] += w * (pl.w0[j] * src[q0] + (q1 >= 0 ? pl.w1[j] * src[q1] : 0.0));
            }
        }
    }
}

namespace {

/// Rows J in [J0, J1) of one Galerkin pass along axis A (compile-time, so the accumulators of
/// every output slot stay in registers, and interior rows use the constant weights kInterior):
/// for o < outer, t < inner, the output entry (o, J - J0, t) of every slot s' sums the input
/// entries (o, child of J, t) of the slots s whose digit along A maps to that of s'.
template <int D, int A, StencilPattern P, class Tin, class Tout>
void galerkin_rows(const Tin* const* cin, Tout* const* cout, const PassWeights& pw, std::size_t outer, std::size_t J0,
                   std::size_t J1, std::size_t mf, std::size_t inner) {
    constexpr int kSlots = Layout<D>::kSlots;
    constexpr int shift = pow3(D - 1 - A);
    const std::size_t mo = J1 - J0;
    for (std::size_t o = 0; o < outer; ++o)
        for (std::size_t J = J0; J < J1; ++J) {
            const std::size_t nch = pw.child[J].size();
            const bool regular = pw.regular[J] != 0;
            const std::size_t kout0 = (o * mo + (J - J0)) * inner;
            for (std::size_t t = 0; t < inner; ++t) {
                double acc[kSlots] = {};
                if (regular) {
                    const std::size_t k0 = (o * mf + 2 * J - 1) * inner + t;
                    detail::unroll<3>([&](auto C) OTMESH_LAMBDA_INLINE {
                        constexpr int c = decltype(C)::value;
                        const std::size_t kin = k0 + std::size_t(c) * inner;
                        detail::unroll<kSlots>([&](auto S) OTMESH_LAMBDA_INLINE {
                            constexpr int s = decltype(S)::value;
                            if constexpr (in_pattern(D, P, s)) {
                                constexpr int d = slot_offset(D, s, A) + 1;
                                const double val = double(cin[s][kin]);
                                detail::unroll<3>([&](auto E) OTMESH_LAMBDA_INLINE {
                                    constexpr int e = decltype(E)::value;
                                    constexpr double w = kInterior[c][3 * d + e];
                                    if constexpr (w != 0.0) acc[s + (e - d) * shift] += w * val;
                                });
                            }
                        });
                    });
                } else {
                    for (std::size_t c = 0; c < nch; ++c) {
                        const std::size_t kin = (o * mf + std::size_t(pw.child[J][c])) * inner + t;
                        const double* w = pw.w[J][c].data();
                        detail::unroll<kSlots>([&](auto S) OTMESH_LAMBDA_INLINE {
                            constexpr int s = decltype(S)::value;
                            if constexpr (in_pattern(D, P, s)) {
                                constexpr int d = slot_offset(D, s, A) + 1;
                                const double val = double(cin[s][kin]);
                                acc[s - d * shift] += val * w[3 * d];
                                acc[s + (1 - d) * shift] += val * w[3 * d + 1];
                                acc[s + (2 - d) * shift] += val * w[3 * d + 2];
                            }
                        });
                    }
                }
                for (int s = 0; s < kSlots; ++s) cout[s][kout0 + t] = Tout(acc[s]);
            }
        }
}

/// Dispatch an axis known at run time to galerkin_rows.
template <int D, StencilPattern P, class Tin, class Tout>
void galerkin_rows_axis(int a, const Tin* const* cin, Tout* const* cout, const PassWeights& pw, std::size_t outer,
                        std::size_t J0, std::size_t J1, std::size_t mf, std::size_t inner) {
    detail::unroll<D>([&](auto Ax) {
        if (decltype(Ax)::value == a) galerkin_rows<D, decltype(Ax)::value, P>(cin, cout, pw, outer, J0, J1, mf, inner);
    });
}

}  // namespace

template <int D>
template <class T>
void Transfer<D>::galerkin(const Stencil<D, T>& A, Stencil<D, T>& out) const {
    // Slab by slab: for each coarse index I of axis 0, the pass along axis 0 gives the stencil of
    // the fine hyperplane of coarse row I (all other axes fine), and the passes along axes
    // 1, ..., D-1 coarsen it in a buffer of the thread's own, the last writing row I of `out`.
    // The intermediate stencils never exist for the whole grid.
    constexpr int K = Layout<D>::kSlots;
    if (out.size() != coarse_->size() || out.pattern() != StencilPattern::Full || &out.layout() != coarse_.get())
        out = Stencil<D, T>(coarse_, StencilPattern::Full);
    const Grid<D>& g = fine_->grid();
    std::array<std::size_t, D> mf{}, mc{};
    for (int a = 0; a < D; ++a) {
        mf[std::size_t(a)] = std::size_t(g.axis(a).m());
        mc[std::size_t(a)] = p_[std::size_t(a)].children.size();
    }
    // plane sizes: after the pass along axis a the plane (axes 1..D-1) has axes <= a coarse
    std::array<std::size_t, D> plane{};
    for (int a = 0; a < D; ++a) {
        std::size_t s = 1;
        for (int b = 1; b < D; ++b) s *= b <= a ? mc[std::size_t(b)] : mf[std::size_t(b)];
        plane[std::size_t(a)] = s;
    }
    const T* cin[K];
    T* cout[K];
    for (int s = 0; s < K; ++s) {
        cin[s] = A.has_slot(s) ? A.slot(s).data() : nullptr;
        cout[s] = out.slot(s).data();
    }
    const std::ptrdiff_t rows = std::ptrdiff_t(mc[0]);
#pragma omp parallel if (out.size() > detail::kParallelWork)
    {
        // the thread's buffers (kept between calls): buf[a] holds the plane after the pass along
        // axis a (a < D - 1)
        thread_local std::array<std::vector<double>, 2> buf;
        for (int a = 0; a + 1 < D; ++a)
            if (buf[std::size_t(a)].size() < plane[std::size_t(a)] * K)
                buf[std::size_t(a)].resize(plane[std::size_t(a)] * K);
#pragma omp for schedule(dynamic, 1)
        for (std::ptrdiff_t I = 0; I < rows; ++I) {
            for (int a = 0; a < D; ++a) {
                const bool last = a == D - 1;
                const std::size_t inner = [&] {
                    std::size_t s = 1;
                    for (int b = a + 1; b < D; ++b) s *= mf[std::size_t(b)];
                    return s;
                }();
                std::size_t outer = 1;
                for (int b = 1; b < a; ++b) outer *= mc[std::size_t(b)];
                double* dst_d[K];
                T* dst_t[K];
                for (int s = 0; s < K; ++s) {
                    if (last)
                        dst_t[s] = cout[s] + std::size_t(I) * plane[std::size_t(D - 1)];
                    else
                        dst_d[s] = buf[std::size_t(a)].data() + std::size_t(s) * plane[std::size_t(a)];
                }
                if (a == 0) {
                    // input: the whole fine operator, rows J = I only
                    detail::with_pattern(A.pattern(), [&](auto P) {
                        constexpr StencilPattern pat = decltype(P)::value;
                        if (last)
                            galerkin_rows_axis<D, pat>(0, cin, dst_t, pass_[0], 1, std::size_t(I), std::size_t(I) + 1,
                                                       mf[0], inner);
                        else
                            galerkin_rows_axis<D, pat>(0, cin, dst_d, pass_[0], 1, std::size_t(I), std::size_t(I) + 1,
                                                       mf[0], inner);
                    });
                } else {
                    const double* src[K];
                    for (int s = 0; s < K; ++s)
                        src[s] = buf[std::size_t(a - 1)].data() + std::size_t(s) * plane[std::size_t(a - 1)];
                    if (last)
                        galerkin_rows_axis<D, StencilPattern::Full>(a, src, dst_t, pass_[std::size_t(a)], outer, 0,
                                                                    mc[std::size_t(a)], mf[std::size_t(a)], inner);
                    else
                        galerkin_rows_axis<D, StencilPattern::Full>(a, src, dst_d, pass_[std::size_t(a)], outer, 0,
                                                                    mc[std::size_t(a)], mf[std::size_t(a)], inner);
                }
            }
        }
    }
}

template class Transfer<2>;
template class Transfer<3>;
template void Transfer<2>::galerkin<double>(const Stencil<2, double>&, Stencil<2, double>&) const;
template void Transfer<2>::galerkin<float>(const Stencil<2, float>&, Stencil<2, float>&) const;
template void Transfer<3>::galerkin<double>(const Stencil<3, double>&, Stencil<3, double>&) const;
template void Transfer<3>::galerkin<float>(const Stencil<3, float>&, Stencil<3, float>&) const;

}  // namespace otmesh
