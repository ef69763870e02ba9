#include "otmesh/ma_discretization.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "otmesh/geometry.hpp"
#include "stencil_kernel.hpp"

namespace otmesh {

template <int D>
MADiscretization<D>::MADiscretization(const Grid<D>& grid, const Density& density, int points)
    : layout_(std::make_shared<const Layout<D>>(grid)), density_(density) {
    require_dimension(density, D);
    xi_ = layout_->coordinates();
    for (int a = 0; a < D; ++a) any_periodic_ = any_periodic_ || grid.axis(a).bc == Boundary::Periodic;
    set_points(points);
}

template <int D>
std::array<int, D> dual_cell_points(const Grid<D>& grid, int points) {
    std::array<int, D> m{};
    m.fill(points);
    if (double(grid.size()) * std::pow(double(points), D) <= kDensitySampleBudget) return m;
    const double hmax = grid.longest_h();
    for (int a = 0; a < D; ++a) {
        // (the small allowance keeps cubic cells at m on every axis despite rounding)
        const double need = points * grid.axis(a).h() / hmax - 1e-9;
        int ma = points;  // m, m - 2, ...: the sequence auto sampling tries, of m's parity
        while (ma - 2 >= std::min(points, 3) && ma - 2 >= need) ma -= 2;
        m[std::size_t(a)] = ma;
    }
    return m;
}

template <int D>
void MADiscretization<D>::set_points(int points) {
    if (points < 1 || points > 16)
        throw std::invalid_argument("density points per axis must be in [1, 16], got " + std::to_string(points));
    const Grid<D>& grid = layout_->grid();
    points_ = points;
    offsets_.clear();
    if (points_ > 1) {
        const std::array<int, D> m = dual_cell_points(grid, points_);
        std::size_t Q = 1;
        for (int a = 0; a < D; ++a) Q *= std::size_t(m[std::size_t(a)]);
        offsets_.resize(Q * D);
        for (std::size_t q = 0; q < Q; ++q) {
            std::size_t r = q;
            for (int a = D - 1; a >= 0; --a) {
                const int ma = m[std::size_t(a)];
                const int i = int(r % std::size_t(ma));
                r /= std::size_t(ma);
                offsets_[q * D + std::size_t(a)] = grid.axis(a).h() * ((i + 0.5) / ma - 0.5);
            }
        }
    }
}

namespace {

constexpr std::size_t kPointwiseParallel = 65536;

/// Every node of x (size() by D) within the box along the axes that are not periodic (to
/// rounding: a Neumann end's nodes stay on it).
template <int D>
bool nodes_in_box(const Grid<D>& g, const Vector& x) {
    const std::size_t n = x.size() / D;
    for (int a = 0; a < D; ++a) {
        const Axis& ax = g.axis(a);
        if (ax.bc == Boundary::Periodic) continue;
        const double lo = ax.lo - 1e-12 * ax.length(), hi = ax.hi + 1e-12 * ax.length();
        for (std::size_t k = 0; k < n; ++k) {
            const double v = x[k * D + std::size_t(a)];
            if (!(v >= lo && v <= hi)) return false;
        }
    }
    return true;
}

template <int D>
void check_density_values(const MAState<D>& st, std::size_t n) {
    std::size_t bad = 0, first = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const double r = st.rho[k];
        if (!(r > 0.0) || !std::isfinite(r)) {
            if (bad == 0) first = k;
            ++bad;
        }
    }
    if (bad) {
        std::ostringstream os;
        os << "density is not finite and positive at " << bad << " of " << n << " evaluation points; first at x = (";
        for (int a = 0; a < D; ++a) os << (a ? ", " : "") << st.x[first * D + std::size_t(a)];
        os << ") with value " << st.rho[first];
        throw std::invalid_argument(os.str());
    }
}

}  // namespace

template <int D>
void MADiscretization<D>::evaluate(const double* phi, bool gradient, MAState<D>& st) const {
    const Layout<D>& lay = *layout_;
    const std::size_t n = lay.size();
    st.x.resize(n * D);
    st.jac.resize(n * NJ);
    st.det.resize(n);
    const bool split = !base_grad_.empty();
    // xi + base gradient and I + base Hessian added, det and definiteness taken, line by line
    // while grid_derivatives has the line in cache
    line_min_det_.resize(lay.lines());
    line_not_pd_.resize(lay.lines());
    grid_derivatives(lay, phi, st.x.data(), st.jac.data(), [&](std::size_t L, std::size_t k0, std::size_t k1) {
        double md = std::numeric_limits<double>::infinity();
        int bad = 0;
        for (std::size_t k = k0; k < k1; ++k) {
            double* xk = st.x.data() + k * D;
            double* jk = st.jac.data() + k * NJ;
            for (int a = 0; a < D; ++a) {
                if (split) xk[a] += base_grad_[k * D + std::size_t(a)];
                xk[a] += xi_[k * D + std::size_t(a)];
            }
            if (split)
                for (int c = 0; c < NJ; ++c) jk[c] += base_hess_[k * NJ + std::size_t(c)];
            for (int a = 0; a < D; ++a) jk[sym_index(D, a, a)] += 1.0;
            const double det = sym_det<D>(jk);
            st.det[k] = det;
            md = std::min(md, det);
            bad += sym_positive_definite<D>(jk) ? 0 : 1;
        }
        line_min_det_[L] = md;
        line_not_pd_[L] = bad;
    });
    double min_det = std::numeric_limits<double>::infinity();
    int not_pd = 0;
    for (std::size_t L = 0; L < line_min_det_.size(); ++L) {
        min_det = std::min(min_det, line_min_det_[L]);
        not_pd += line_not_pd_[L];
    }
    st.min_det = min_det;
    st.positive = not_pd == 0 && std::isfinite(min_det);
    st.min_corner = -1.0;
    st.admissible = false;
    st.invalid_corners = 0;
    if (!st.positive) return;
    const CellCheck cells = check_cells(lay, st.x.data());
    st.min_corner = cells.min_corner;
    st.invalid_corners = cells.invalid;
    // (relaxed: rho is sampled as on any mesh, but only inside the domain, where a user's
    // density is defined; a valid mesh is)
    st.admissible =
        std::isfinite(cells.min_corner) && (cells.invalid == 0 || (!require_cells_ && nodes_in_box(lay.grid(), st.x)));
    if (!st.admissible) return;
    if (points_ > 1) {
        evaluate_averaged(gradient, st);
        return;
    }
    st.dcell.clear();
    st.rho.resize(n);
    if (gradient) st.grad.resize(n * D);
    const double* pts = st.x.data();
    if (any_periodic_) {
        wrapped_.resize(n * D);
        for (std::size_t k = 0; k < n; ++k)
            for (int a = 0; a < D; ++a) wrapped_[k * D + std::size_t(a)] = lay.wrap(a, st.x[k * D + std::size_t(a)]);
        pts = wrapped_.data();
    }
    density_.evaluate(n, D, pts, st.rho.data(), gradient ? st.grad.data() : nullptr);
    check_density_values(st, n);
}

template <int D>
void MADiscretization<D>::evaluate_averaged(bool gradient, MAState<D>& st) const {
    const Layout<D>& lay = *layout_;
    const Grid<D>& g = lay.grid();
    const std::size_t n = lay.size();
    const std::size_t Q = offsets_.size() / std::size_t(D);
    const double wq = 1.0 / double(Q);
    st.rho.resize(n);
    if (gradient) {
        st.grad.resize(n * D);
        st.dcell.resize(n * NJ);
    } else {
        st.dcell.clear();
    }
    // chunks of nodes whose samples fit in a few MB; the density threads each batch itself
    const std::size_t chunk = std::max<std::size_t>(64, (std::size_t(1) << 17) / Q);
    const std::size_t cn = std::min(chunk, n);
    qx_.resize(cn * Q * D);
    qrho_.resize(cn * Q);
    qsign_.resize(cn * Q * D);
    if (gradient) qgrad_.resize(cn * Q * D);
    double lo[D], len[D];
    bool periodic[D];
    for (int a = 0; a < D; ++a) {
        lo[a] = g.axis(a).lo;
        len[a] = g.axis(a).length();
        periodic[a] = g.axis(a).bc == Boundary::Periodic;
    }
    for (std::size_t k0 = 0; k0 < n; k0 += chunk) {
        const std::size_t k1 = std::min(n, k0 + chunk);
        const std::ptrdiff_t m = std::ptrdiff_t(k1 - k0);
#pragma omp parallel for schedule(static) if (m * std::ptrdiff_t(Q) > std::ptrdiff_t(kPointwiseParallel))
        for (std::ptrdiff_t i = 0; i < m; ++i) {
            const std::size_t k = k0 + std::size_t(i);
            const double* xk = st.x.data() + k * D;
            const double* jk = st.jac.data() + k * NJ;
            for (std::size_t q = 0; q < Q; ++q) {
                const double* s = offsets_.data() + q * D;
                double* p = qx_.data() + (std::size_t(i) * Q + q) * D;
                signed char* sg = qsign_.data() + (std::size_t(i) * Q + q) * D;
                for (int a = 0; a < D; ++a) {
                    double v = xk[a];
                    for (int b = 0; b < D; ++b) v += jk[sym_index(D, a, b)] * s[b];
                    // periodic: wrap; Neumann: fold into the box by reflections (period 2 L)
                    const double L = periodic[a] ? len[a] : 2.0 * len[a];
                    double r = (v - lo[a]) - L * std::floor((v - lo[a]) / L);
                    signed char sign = 1;
                    if (!periodic[a] && r > len[a]) {
                        r = L - r;
                        sign = -1;
                    }
                    p[a] = lo[a] + r;
                    sg[a] = sign;
                }
            }
        }
        density_.evaluate(std::size_t(m) * Q, D, qx_.data(), qrho_.data(), gradient ? qgrad_.data() : nullptr);
        for (std::size_t q = 0; q < std::size_t(m) * Q; ++q) {
            const double r = qrho_[q];
            if (!(r > 0.0) || !std::isfinite(r)) {
                std::ostringstream os;
                os << "density is not finite and positive at a sample point of a node's dual cell: x = (";
                for (int a = 0; a < D; ++a) os << (a ? ", " : "") << qx_[q * D + std::size_t(a)];
                os << ") with value " << r;
                throw std::invalid_argument(os.str());
            }
        }
#pragma omp parallel for schedule(static) if (m * std::ptrdiff_t(Q) > std::ptrdiff_t(kPointwiseParallel))
        for (std::ptrdiff_t i = 0; i < m; ++i) {
            const std::size_t k = k0 + std::size_t(i);
            const std::size_t b0 = std::size_t(i) * Q;
            double r = 0.0;
            for (std::size_t q = 0; q < Q; ++q) r += qrho_[b0 + q];
            st.rho[k] = r * wq;
            if (!gradient) continue;
            double gk[D] = {};
            double C[D][D] = {};
            for (std::size_t q = 0; q < Q; ++q) {
                const double* s = offsets_.data() + q * D;
                for (int a = 0; a < D; ++a) {
                    const double ga = qsign_[(b0 + q) * D + std::size_t(a)] * qgrad_[(b0 + q) * D + std::size_t(a)];
                    gk[a] += ga;
                    for (int b = 0; b < D; ++b) C[a][b] += ga * s[b];
                }
            }
            for (int a = 0; a < D; ++a) {
                st.grad[k * D + std::size_t(a)] = gk[a] * wq;
                for (int b = a; b < D; ++b)
                    st.dcell[k * NJ + std::size_t(sym_index(D, a, b))] = 0.5 * (C[a][b] + C[b][a]) * wq;
            }
        }
    }
}

template <int D>
void MADiscretization<D>::residual(double t, double s, MAState<D>& st) const {
    const std::size_t n = layout_->size();
    st.F.resize(n);
    const double* rho = st.rho.data();
    const double* det = st.det.data();
    double* F = st.F.data();
    if (t == 1.0) {
        // one logarithm where rho det is a normal double (log(rho det) differs from the sum of
        // the logarithms by rounding), the sum where the product would overflow or underflow
#pragma omp parallel for schedule(static) if (n > kPointwiseParallel)
        for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
            const double p = rho[k] * det[k];
            F[k] = (std::isnormal(p) ? std::log(p) : std::log(rho[k]) + std::log(det[k])) - s;
        }
        return;
    }
#pragma omp parallel for schedule(static) if (n > kPointwiseParallel)
    for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) F[k] = t * std::log(rho[k]) + std::log(det[k]) - s;
}

template <int D>
void MADiscretization<D>::linearize(const MAState<D>& st, double t, NewtonOperator<D>& op, Stencil<D, float>& P,
                                    bool stencil, double upwind, const double* density_scale) const {
    if (P.size() != layout_->size() || P.pattern() != StencilPattern::Edges)
        P = Stencil<D, float>(layout_, StencilPattern::Edges);
    const std::size_t n = layout_->size();
    if (op.layout_ != layout_) {
        op.layout_ = layout_;
        for (auto& v : op.a_) v.resize(n);
        for (auto& v : op.b_) v.resize(n);
    }
    const Grid<D>& g = layout_->grid();
    double ih2[D], i2h[D], i2hh[D][D];
    for (int a = 0; a < D; ++a) {
        const double h = g.axis(a).h();
        ih2[a] = 1.0 / (h * h);
        i2h[a] = 0.5 / h;
        for (int b = 0; b < D; ++b) i2hh[a][b] = 0.5 / (h * g.axis(b).h());
    }
    constexpr int K = Stencil<D>::kSlots;
    float* c[K];
    for (int s = 0; s < K; ++s) c[s] = P.has_slot(s) ? P.slot(s).data() : nullptr;
    // slot of the offset +-1 along a (and +-1 along b)
    auto slot1 = [](int a, int sa) {
        std::array<int, D> o{};
        o[std::size_t(a)] = sa;
        return slot_of<D>(o);
    };
    auto slot2 = [](int a, int sa, int b, int sb) {
        std::array<int, D> o{};
        o[std::size_t(a)] = sa;
        o[std::size_t(b)] = sb;
        return slot_of<D>(o);
    };
    int s1[D][2], s2[D][D][2][2];
    for (int a = 0; a < D; ++a) {
        s1[a][0] = slot1(a, -1);
        s1[a][1] = slot1(a, 1);
        for (int b = 0; b < D; ++b)
            if (a != b)
                for (int p = 0; p < 2; ++p)
                    for (int q = 0; q < 2; ++q) s2[a][b][p][q] = slot2(a, 2 * p - 1, b, 2 * q - 1);
    }
    constexpr int centre = Stencil<D>::kCentre;
#pragma omp parallel for schedule(static) if (n > kPointwiseParallel)
    for (std::ptrdiff_t kk = 0; kk < std::ptrdiff_t(n); ++kk) {
        const std::size_t k = std::size_t(kk);
        double A[NJ];
        sym_inverse<D>(st.jac.data() + k * NJ, st.det[k], A);
        const double tr = (density_scale ? t * density_scale[k] : t) / st.rho[k];
        if (!st.dcell.empty()) {
            // the dual-cell mean's dependence on J; the preconditioner keeps J^-1 where the
            // sum would not be positive definite (FGMRES corrects for it)
            double Af[NJ];
            for (int q = 0; q < NJ; ++q) Af[q] = A[q] + tr * st.dcell[k * NJ + std::size_t(q)];
            for (int q = 0; q < NJ; ++q) op.a_[std::size_t(q)][k] = Af[q];
            if (sym_positive_definite<D>(Af))
                for (int q = 0; q < NJ; ++q) A[q] = Af[q];
        } else {
            for (int q = 0; q < NJ; ++q) op.a_[std::size_t(q)][k] = A[q];
        }
        double diag = 0.0;
        for (int a = 0; a < D; ++a) op.b_[std::size_t(a)][k] = tr * st.grad[k * D + std::size_t(a)];
        if (upwind > 0.0)
            for (int a = 0; a < D; ++a) {
                const double add = upwind * 0.5 * std::abs(op.b_[std::size_t(a)][k]) * g.axis(a).h();
                A[sym_index(D, a, a)] += add;
                op.a_[std::size_t(sym_index(D, a, a))][k] += add;
            }
        if (!stencil) continue;
        for (int a = 0; a < D; ++a) {
            const double bk = op.b_[std::size_t(a)][k];
            const double aa = A[sym_index(D, a, a)] * ih2[a];
            const double ba = bk * i2h[a];
            c[s1[a][0]][k] = float(aa - ba);
            c[s1[a][1]][k] = float(aa + ba);
            diag -= 2.0 * aa;
            for (int b = a + 1; b < D; ++b) {
                const double ab = A[sym_index(D, a, b)] * i2hh[a][b];
                c[s2[a][b][1][1]][k] = float(ab);
                c[s2[a][b][0][0]][k] = float(ab);
                c[s2[a][b][1][0]][k] = float(-ab);
                c[s2[a][b][0][1]][k] = float(-ab);
            }
        }
        c[centre][k] = float(diag);
    }
    if (stencil) P.fold();
}

template <int D>
OTMESH_KERNEL void newton_apply_line(const Layout<D>& lay, std::size_t L, const std::array<Vector, sym_size(D)>& A,
                                     const std::array<Vector, D>& B, const double* v, double* y) {
    constexpr int NJ = sym_size(D);
    constexpr int NQ = Layout<D>::kLineOffsets;
    constexpr int qc = (NQ - 1) / 2;
    const Grid<D>& g = lay.grid();
    double ih2[D], i2h[D], i4h[D][D];
    for (int a = 0; a < D; ++a) {
        const double h = g.axis(a).h();
        i2h[a] = 0.5 / h;
        ih2[a] = 1.0 / (h * h);
        for (int b = 0; b < D; ++b) i4h[a][b] = 0.25 / (h * g.axis(b).h());
    }
    const int ml = lay.line_length();
    const std::size_t base = L * std::size_t(ml);
    const double* ln[NQ];
    for (int q = 0; q < NQ; ++q) ln[q] = v + lay.line_neighbour(L, q) * std::size_t(ml);
    const double* a[NJ];
    const double* b[D];
    for (int q = 0; q < NJ; ++q) a[q] = A[std::size_t(q)].data() + base;
    for (int q = 0; q < D; ++q) b[q] = B[std::size_t(q)].data() + base;
    double* yr = y + base;
    auto node = [&](int j, int jm, int jp) OTMESH_LAMBDA_INLINE {
        const double f0 = ln[qc][j];
        double sum = 0.0;
        detail::unroll<D>([&](auto Aa) OTMESH_LAMBDA_INLINE {
            constexpr int x = decltype(Aa)::value;
            constexpr int step = x == D - 1 ? 0 : pow3(D - 2 - x);
            const double fp = x == D - 1 ? ln[qc][jp] : ln[qc + step][j];
            const double fm = x == D - 1 ? ln[qc][jm] : ln[qc - step][j];
            sum += a[sym_index(D, x, x)][j] * (((fp - f0) - (f0 - fm)) * ih2[x]) + b[x][j] * ((fp - fm) * i2h[x]);
            detail::unroll<D>([&](auto Bb) OTMESH_LAMBDA_INLINE {
                constexpr int z = decltype(Bb)::value;
                if constexpr (z > x) {
                    constexpr int sx = pow3(D - 2 - x);
                    auto at = [&](int px, int pz) {
                        if constexpr (z == D - 1)
                            return ln[qc + px * sx][pz > 0 ? jp : jm];
                        else
                            return ln[qc + px * sx + pz * pow3(D - 2 - z)][j];
                    };
                    const double mixed = ((at(1, 1) - at(1, -1)) - (at(-1, 1) - at(-1, -1))) * i4h[x][z];
                    sum += 2.0 * a[sym_index(D, x, z)][j] * mixed;
                }
            });
        });
        yr[j] = sum;
    };
#pragma omp simd
    for (int j = 1; j < ml - 1; ++j) node(j, j - 1, j + 1);
    const int* jm_end = lay.neighbours(D - 1, 0).data();
    const int* jp_end = lay.neighbours(D - 1, 2).data();
    node(0, jm_end[0], jp_end[0]);
    node(ml - 1, jm_end[ml - 1], jp_end[ml - 1]);
}

template <int D>
void NewtonOperator<D>::apply(const double* v, double* y) const {
    const Layout<D>& lay = *layout_;
    const std::ptrdiff_t nl = std::ptrdiff_t(lay.lines());
#pragma omp parallel for schedule(static) if (lay.size() > detail::kParallelWork)
    for (std::ptrdiff_t L = 0; L < nl; ++L) newton_apply_line<D>(lay, std::size_t(L), a_, b_, v, y);
}

template <int D>
void MADiscretization<D>::set_base(const Vector& phi_ref) {
    const std::size_t n = layout_->size();
    if (phi_ref.empty()) {
        base_grad_.clear();
        base_hess_.clear();
        return;
    }
    if (phi_ref.size() != n) throw std::invalid_argument("set_base: size does not match the grid");
    base_grad_.resize(n * D);
    base_hess_.resize(n * NJ);
    grid_derivatives(*layout_, phi_ref.data(), base_grad_.data(), base_hess_.data());
}

template <int D>
void MADiscretization<D>::log_det_change(const MAState<D>& st, const double* delta, double* out) const {
    line_derivatives(*layout_, delta, false,
                     [&](std::size_t, std::size_t k0, std::size_t k1, const double*, const double* hline) {
                         for (std::size_t k = k0; k < k1; ++k) {
                             double adj[NJ];
                             sym_adjugate<D>(st.jac.data() + k * NJ, adj);
                             out[k] = sym_dot<D>(adj, hline + (k - k0) * NJ) / st.det[k];
                         }
                     });
}

/// max_admissible_step is exact below this step; callers use min(1, 0.9 alpha).
constexpr double kExactBelow = 1.25;

template <int D>
double MADiscretization<D>::max_admissible_step(const MAState<D>& st, const double* delta) const {
    // the second differences of delta line by line, consumed at once (no array of them)
    line_amax_.resize(layout_->lines());
    line_derivatives(*layout_, delta, false,
                     [&](std::size_t L, std::size_t k0, std::size_t k1, const double*, const double* hline) {
                         double amax = std::numeric_limits<double>::infinity();
                         for (std::size_t k = k0; k < k1; ++k) {
                             const double* J = st.jac.data() + k * NJ;
                             const double* H = hline + (k - k0) * NJ;
                             // J + c dH positive definite (with J) means the first crossing is beyond c: only
                             // steps below kExactBelow are asked for exactly, so such a node sets no bound
                             double Jc[NJ];
                             for (int q = 0; q < NJ; ++q) Jc[q] = J[q] + kExactBelow * H[q];
                             if (sym_positive_definite<D>(Jc)) continue;
                             // Samuelson's bound: every eigenvalue of the (similar to symmetric) J^-1 dH lies
                             // within sqrt(D - 1) standard deviations of their mean. Only nodes whose bound could
                             // set a smaller step than the best so far need the exact root.
                             double adj[NJ];
                             sym_adjugate<D>(J, adj);
                             const double e1 = sym_dot<D>(adj, H) / st.det[k];  // sum of the eigenvalues
                             // sum of their squares: tr((J^-1 dH)^2) = |J^-1/2 dH J^-1/2|_F^2 = tr(J^-1 dH J^-1 dH)
                             double M[D][D];
                             for (int a = 0; a < D; ++a)
                                 for (int b = 0; b < D; ++b) {
                                     double v = 0.0;
                                     for (int c = 0; c < D; ++c) v += adj[sym_index(D, a, c)] * H[sym_index(D, c, b)];
                                     M[a][b] = v / st.det[k];
                                 }
                             double sq = 0.0;
                             for (int a = 0; a < D; ++a)
                                 for (int b = 0; b < D; ++b) sq += M[a][b] * M[b][a];
                             const double mean = e1 / D, var = std::max(0.0, sq / D - mean * mean);
                             // (the margin covers the rounding of the variance's difference of squares)
                             const double lower = mean - std::sqrt(var * (D - 1)) - 1e-8 * std::sqrt(sq);
                             if (!(lower < 0.0) || -1.0 / lower >= amax) continue;
                             const double mu = sym_min_pencil_eigenvalue<D>(J, st.det[k], H);
                             if (mu < 0.0) amax = std::min(amax, -1.0 / mu);
                         }
                         line_amax_[L] = amax;
                     });
    double amax = std::numeric_limits<double>::infinity();
    for (double v : line_amax_) amax = std::min(amax, v);
    return amax;
}

template class NewtonOperator<2>;
template class NewtonOperator<3>;
template struct MAState<2>;
template struct MAState<3>;
template class MADiscretization<2>;
template class MADiscretization<3>;
template std::array<int, 2> dual_cell_points<2>(const Grid<2>&, int);
template std::array<int, 3> dual_cell_points<3>(const Grid<3>&, int);

}  // namespace otmesh
