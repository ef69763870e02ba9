#include "otmesh/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "otmesh/reduce.hpp"
#include "stencil_kernel.hpp"

namespace otmesh {
namespace {

/// det of the D x D matrix with columns e[0..D-1].
template <int D>
inline double det_columns(const double (&e)[D][D]) {
    if constexpr (D == 2) {
        return e[0][0] * e[1][1] - e[0][1] * e[1][0];
    } else {
        return e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) - e[1][0] * (e[0][1] * e[2][2] - e[0][2] * e[2][1]) +
               e[2][0] * (e[0][1] * e[1][2] - e[0][2] * e[1][1]);
    }
}

/// Line-offset index of the offsets (o_0, ..., o_{D-2}) given as a displacement from the centre.
template <int D>
constexpr int line_step(int a) {
    return pow3(D - 2 - a);  // q changes by this when o_a changes by one (a < D - 1)
}

}  // namespace

namespace {

/// The differencing pass of grid_derivatives and line_derivatives: per line L, the gradient
/// (when wanted) and Hessian of node j go to out.grad(L, j) and out.hess(L, j), then
/// out.done(L) runs.
template <int D, class Out>
void derivatives_by_line(const Layout<D>& lay, const double* f, bool want_grad, Out& out) {
    constexpr int NJ = sym_size(D);
    constexpr int NQ = Layout<D>::kLineOffsets;
    constexpr int qc = (NQ - 1) / 2;  // the line itself
    const Grid<D>& g = lay.grid();
    double i2h[D], ih2[D], i4h[D][D];
    for (int a = 0; a < D; ++a) {
        const double h = g.axis(a).h();
        i2h[a] = 0.5 / h;
        ih2[a] = 1.0 / (h * h);
        for (int b = 0; b < D; ++b) i4h[a][b] = 0.25 / (h * g.axis(b).h());
    }
    const int ml = lay.line_length();
    const int* jm_end = lay.neighbours(D - 1, 0).data();
    const int* jp_end = lay.neighbours(D - 1, 2).data();
    const std::ptrdiff_t nl = std::ptrdiff_t(lay.lines());
#pragma omp parallel for schedule(static) if (lay.size() > detail::kParallelWork)
    for (std::ptrdiff_t L = 0; L < nl; ++L) {
        const double* ln[NQ];
        for (int q = 0; q < NQ; ++q) ln[q] = f + lay.line_neighbour(std::size_t(L), q) * std::size_t(ml);
        double* gline = want_grad ? out.grad(std::size_t(L)) : nullptr;
        double* hline = out.hess(std::size_t(L));
        auto node = [&](int j, int jm, int jp) {
            double* gk = gline ? gline + std::size_t(j) * D : nullptr;
            double* hk = hline ? hline + std::size_t(j) * NJ : nullptr;
            const double f0 = ln[qc][j];
            // value at offset +-1 along axis a
            auto along = [&](int a, int s) -> double {
                if (a == D - 1) return ln[qc][s > 0 ? jp : jm];
                return ln[qc + s * line_step<D>(a)][j];
            };
            // value at offsets sa along a and sb along b (a < b)
            auto corner = [&](int a, int sa, int b, int sb) -> double {
                if (b == D - 1) return ln[qc + sa * line_step<D>(a)][sb > 0 ? jp : jm];
                return ln[qc + sa * line_step<D>(a) + sb * line_step<D>(b)][j];
            };
            // nested differences: each subtraction of close values is exact (Sterbenz), so the
            // rounding error is eps |first differences|, not eps |f|
            for (int a = 0; a < D; ++a) {
                const double fp = along(a, 1), fm = along(a, -1);
                if (gk) gk[a] = (fp - fm) * i2h[a];
                if (!hk) continue;
                hk[sym_index(D, a, a)] = ((fp - f0) - (f0 - fm)) * ih2[a];
                for (int b = a + 1; b < D; ++b)
                    hk[sym_index(D, a, b)] =
                        ((corner(a, 1, b, 1) - corner(a, 1, b, -1)) - (corner(a, -1, b, 1) - corner(a, -1, b, -1))) *
                        i4h[a][b];
            }
        };
        for (int j = 1; j < ml - 1; ++j) node(j, j - 1, j + 1);
        node(0, jm_end[0], jp_end[0]);
        node(ml - 1, jm_end[ml - 1], jp_end[ml - 1]);
        out.done(std::size_t(L));
    }
}

/// Output to arrays of the grid's size, with an optional hook per line.
template <int D>
struct GridOut {
    double* g;
    double* h;
    std::size_t ml;
    const LineHook* hook;
    double* grad(std::size_t L) const { return g ? g + L * ml * D : nullptr; }
    double* hess(std::size_t L) const { return h ? h + L * ml * sym_size(D) : nullptr; }
    void done(std::size_t L) const {
        if (hook && *hook) (*hook)(L, L* ml, (L + 1) * ml);
    }
};

/// Output to a scratch line of the calling thread, handed to the caller's function.
template <int D>
struct LineOut {
    std::size_t ml;
    bool want_grad;
    const LineDerivatives* use;
    static std::vector<double>& scratch() {
        thread_local std::vector<double> buf;
        return buf;
    }
    double* grad(std::size_t) const {
        auto& b = scratch();
        b.resize(ml * (D + sym_size(D)));
        return b.data();
    }
    double* hess(std::size_t) const {
        auto& b = scratch();
        b.resize(ml * (D + sym_size(D)));
        return b.data() + ml * D;
    }
    void done(std::size_t L) const {
        const auto& b = scratch();
        (*use)(L, L* ml, (L + 1) * ml, want_grad ? b.data() : nullptr, b.data() + ml * D);
    }
};

}  // namespace

template <int D>
void grid_derivatives(const Layout<D>& lay, const double* f, double* grad, double* hess) {
    GridOut<D> out{grad, hess, std::size_t(lay.line_length()), nullptr};
    derivatives_by_line(lay, f, grad != nullptr, out);
}

template <int D>
void grid_derivatives(const Layout<D>& lay, const double* f, double* grad, double* hess, const LineHook& done) {
    GridOut<D> out{grad, hess, std::size_t(lay.line_length()), &done};
    derivatives_by_line(lay, f, grad != nullptr, out);
}

template <int D>
void line_derivatives(const Layout<D>& lay, const double* f, bool gradient, const LineDerivatives& use) {
    LineOut<D> out{std::size_t(lay.line_length()), gradient, &use};
    derivatives_by_line(lay, f, gradient, out);
}

template <int D>
void map_on_unknowns(const Layout<D>& lay, const double* phi, double* points, double* jac) {
    constexpr int NJ = sym_size(D);
    grid_derivatives(lay, phi, points, jac);
    const Vector xi = lay.coordinates();
    const std::ptrdiff_t n = std::ptrdiff_t(lay.size());
#pragma omp parallel for schedule(static) if (std::size_t(n) > 16 * detail::kParallelWork)
    for (std::ptrdiff_t k = 0; k < n; ++k) {
        for (int a = 0; a < D; ++a) {
            points[std::size_t(k) * D + std::size_t(a)] += xi[std::size_t(k) * D + std::size_t(a)];
            if (jac) jac[std::size_t(k) * NJ + std::size_t(sym_index(D, a, a))] += 1.0;
        }
    }
}

template <int D>
CellCheck check_cells(const Layout<D>& lay, const double* points) {
    // Node-based: the corner of a cell at node N is one of N's 2^D octants s in {-1, +1}^D, with
    // corner Jacobian (prod s_a) det[X(N + s_a e_a) - X(N)]; every (cell, corner) pair is one
    // (node, octant) pair whose neighbours exist (a Neumann end has one side only). A neighbour
    // across a periodic wrap is the node's periodic copy, shifted by the period.
    constexpr int NQ = Layout<D>::kLineOffsets;
    constexpr int qc = (NQ - 1) / 2;
    const Grid<D>& g = lay.grid();
    const int ml = lay.line_length();
    const Axis& last = g.axis(D - 1);
    const bool last_periodic = last.bc == Boundary::Periodic;
    double min_corner = std::numeric_limits<double>::infinity();
    std::size_t invalid = 0;
    const std::ptrdiff_t nl = std::ptrdiff_t(lay.lines());
#pragma omp parallel for schedule(static) reduction(min : min_corner) \
    reduction(+ : invalid) if (lay.size() > detail::kParallelWork)
    for (std::ptrdiff_t L = 0; L < nl; ++L) {
        const double* line = points + std::size_t(L) * std::size_t(ml) * D;
        const double* nb[2][D];  // neighbouring lines along axes a < D - 1 (side 0: -, 1: +)
        bool has[2][D];
        double shift[2][D];
        for (int a = 0; a < D - 1; ++a) {
            const Axis& ax = g.axis(a);
            const int i = lay.line_index(std::size_t(L), a);
            const bool per = ax.bc == Boundary::Periodic;
            for (int side = 0; side < 2; ++side) {
                const int step = side ? 1 : -1;
                has[side][a] = per || (i + step >= 0 && i + step < ax.m());
                shift[side][a] = per && (i + step < 0 || i + step >= ax.m()) ? step * ax.length() : 0.0;
                nb[side][a] =
                    points + lay.line_neighbour(std::size_t(L), qc + step * line_step<D>(a)) * std::size_t(ml) * D;
            }
        }
        // the 2^D corner Jacobians at a node from its edge vectors e[side][a]
        auto octants = [&](const double (&e)[2][D][D], const bool (&hv)[2][D]) {
            detail::unroll<(1 << D)>([&](auto O) {
                constexpr int oct = decltype(O)::value;
                for (int a = 0; a < D; ++a)
                    if (!hv[(oct >> a) & 1][a]) return;
                double cols[D][D];
                for (int a = 0; a < D; ++a)
                    for (int c = 0; c < D; ++c) cols[a][c] = e[(oct >> a) & 1][a][c];
                // (prod s_a): one sign flip per axis on its minus side
                constexpr bool negative = (D - __builtin_popcount(unsigned(oct))) % 2 == 1;
                const double J = negative ? -det_columns<D>(cols) : det_columns<D>(cols);
                min_corner = std::min(min_corner, J);
                if (!(J > 0.0)) ++invalid;
            });
        };
        bool inner_line = true;
        for (int a = 0; a < D - 1; ++a)
            inner_line = inner_line && has[0][a] && has[1][a] && shift[0][a] == 0.0 && shift[1][a] == 0.0;
        auto node = [&](int j, bool interior) {
            const double* X0 = line + std::size_t(j) * D;
            double e[2][D][D] = {};  // e[side][a]: X(N -+ e_a) - X(N)
            for (int a = 0; a < D - 1; ++a)
                for (int side = 0; side < 2; ++side) {
                    if (!has[side][a]) continue;
                    const double* X1 = nb[side][a] + std::size_t(j) * D;
                    for (int c = 0; c < D; ++c) e[side][a][c] = X1[c] - X0[c];
                    e[side][a][a] += shift[side][a];
                }
            if (interior) {
                for (int c = 0; c < D; ++c) {
                    e[0][D - 1][c] = X0[c - D] - X0[c];
                    e[1][D - 1][c] = X0[c + D] - X0[c];
                }
                has[0][D - 1] = has[1][D - 1] = true;
            } else {
                for (int side = 0; side < 2; ++side) {
                    const int step = side ? 1 : -1;
                    int jn = j + step;
                    double sh = 0.0;
                    has[side][D - 1] = last_periodic || (jn >= 0 && jn < ml);
                    if (!has[side][D - 1]) continue;
                    if (jn < 0 || jn >= ml) {
                        jn -= step * ml;
                        sh = step * last.length();
                    }
                    const double* X1 = line + std::size_t(jn) * D;
                    for (int c = 0; c < D; ++c) e[side][D - 1][c] = X1[c] - X0[c];
                    e[side][D - 1][D - 1] += sh;
                }
            }
            octants(e, has);
        };
        if (inner_line && ml > 2) {
            for (int j = 1; j < ml - 1; ++j) node(j, true);
            node(0, false);
            node(ml - 1, false);
        } else {
            for (int j = 0; j < ml; ++j) node(j, false);
        }
    }
    return CellCheck{min_corner, invalid};
}

template <int D>
void cell_geometry(const Grid<D>& g, const std::array<const double*, D>& X, double* measure, double* min_corner) {
    // Gauss points of the exact rule for det of a multilinear map (degree <= D - 1 per variable)
    const double gp[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};
    std::array<int, D> n = g.nodes();
    std::array<std::size_t, D> fstride{}, cstride{};
    fstride[D - 1] = cstride[D - 1] = 1;
    for (int a = D - 2; a >= 0; --a) {
        fstride[std::size_t(a)] = fstride[std::size_t(a + 1)] * std::size_t(n[std::size_t(a + 1)]);
        cstride[std::size_t(a)] = cstride[std::size_t(a + 1)] * std::size_t(n[std::size_t(a + 1)] - 1);
    }
    const std::size_t cells = g.cells();
    constexpr int NC = 1 << D;
#pragma omp parallel for schedule(static) if (cells > detail::kParallelWork)
    for (std::ptrdiff_t cc = 0; cc < std::ptrdiff_t(cells); ++cc) {
        std::size_t base = 0;
        for (int a = 0; a < D; ++a) {
            const std::size_t i = (std::size_t(cc) / cstride[std::size_t(a)]) % std::size_t(n[std::size_t(a)] - 1);
            base += i * fstride[std::size_t(a)];
        }
        double P[NC][D];  // corner c: bit a of c is the offset along axis a
        for (int c = 0; c < NC; ++c) {
            std::size_t k = base;
            for (int a = 0; a < D; ++a)
                if ((c >> a) & 1) k += fstride[std::size_t(a)];
            for (int q = 0; q < D; ++q) P[c][q] = X[std::size_t(q)][k];
        }
        if (min_corner) {
            double mc = std::numeric_limits<double>::infinity();
            for (int c = 0; c < NC; ++c) {
                double cols[D][D];
                double sign = 1.0;
                for (int a = 0; a < D; ++a) {
                    const int other = c ^ (1 << a);
                    const bool back = (c >> a) & 1;
                    if (back) sign = -sign;
                    for (int q = 0; q < D; ++q) cols[a][q] = P[other][q] - P[c][q];
                }
                mc = std::min(mc, sign * det_columns<D>(cols));
            }
            min_corner[cc] = mc;
        }
        if (measure) {
            double vol = 0.0;
            for (int gpi = 0; gpi < NC; ++gpi) {
                double u[D];
                for (int a = 0; a < D; ++a) u[a] = gp[(gpi >> a) & 1];
                double cols[D][D] = {};
                for (int c = 0; c < NC; ++c)
                    for (int a = 0; a < D; ++a) {
                        double w = ((c >> a) & 1) ? 1.0 : -1.0;  // d/du_a of the corner's weight
                        for (int b = 0; b < D; ++b)
                            if (b != a) w *= ((c >> b) & 1) ? u[b] : 1.0 - u[b];
                        for (int q = 0; q < D; ++q) cols[a][q] += w * P[c][q];
                    }
                vol += det_columns<D>(cols);
            }
            measure[cc] = vol / NC;
        }
    }
}

template <int D>
void map_geometry(const Layout<D>& lay, const double* phi, const std::array<double*, D>& X, double* jac) {
    constexpr int NJ = sym_size(D);
    const std::size_t n = lay.size();
    Vector pts(n * D), J(jac ? n * NJ : 0);
    map_on_unknowns(lay, phi, pts.data(), jac ? J.data() : nullptr);
    lay.points_to_full(pts.data(), X);
    if (!jac) return;
    // the full (D x D) Jacobian of every node: unknown nodes' entries, periodic copies repeated
    const Grid<D>& g = lay.grid();
    const std::size_t nf = g.full_size();
    std::array<int, D> nn = g.nodes(), mm = g.unknowns();
#pragma omp parallel for schedule(static) if (nf > 65536)
    for (std::ptrdiff_t kf = 0; kf < std::ptrdiff_t(nf); ++kf) {
        std::size_t rest = std::size_t(kf), ku = 0, stride = 1;
        for (int a = D - 1; a >= 0; --a) {
            const int i = int(rest % std::size_t(nn[std::size_t(a)])) % mm[std::size_t(a)];
            rest /= std::size_t(nn[std::size_t(a)]);
            ku += std::size_t(i) * stride;
            stride *= std::size_t(mm[std::size_t(a)]);
        }
        const double* src = J.data() + ku * NJ;
        double* dst = jac + std::size_t(kf) * D * D;
        for (int a = 0; a < D; ++a)
            for (int b = 0; b < D; ++b) dst[a * D + b] = src[sym_index(D, a, b)];
    }
}

template <int D>
void integrate_density_cells(const Grid<D>& g, const std::array<const double*, D>& X, const Density& rho, double* out,
                             int points) {
    require_dimension(rho, D);
    if (points != 1 && points != 3)
        throw std::invalid_argument("cell quadrature takes 1 or 3 points per axis, got " + std::to_string(points));
    // Gauss-Legendre on [0, 1]: the midpoint, or 3 points
    const double g3[3] = {0.5 - 0.5 * std::sqrt(0.6), 0.5, 0.5 + 0.5 * std::sqrt(0.6)};
    const double w3[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
    const double g1[1] = {0.5}, w1[1] = {1.0};
    const double* gq = points == 3 ? g3 : g1;
    const double* gw = points == 3 ? w3 : w1;
    constexpr int NC = 1 << D;
    const int NG = points == 3 ? (D == 2 ? 9 : 27) : 1;
    const Layout<D> lay(g);
    std::array<int, D> n = g.nodes();
    std::array<std::size_t, D> fstride{}, cstride{};
    fstride[D - 1] = cstride[D - 1] = 1;
    for (int a = D - 2; a >= 0; --a) {
        fstride[std::size_t(a)] = fstride[std::size_t(a + 1)] * std::size_t(n[std::size_t(a + 1)]);
        cstride[std::size_t(a)] = cstride[std::size_t(a + 1)] * std::size_t(n[std::size_t(a + 1)] - 1);
    }
    const std::size_t cells = g.cells();
    const std::size_t batch = std::max<std::size_t>(1, (std::size_t(1) << 21) / NG);
    Vector pts, w, r;
    for (std::size_t c0 = 0; c0 < cells; c0 += batch) {
        const std::size_t c1 = std::min(cells, c0 + batch);
        pts.resize((c1 - c0) * NG * D);
        w.resize((c1 - c0) * NG);
#pragma omp parallel for schedule(static) if (c1 - c0 > detail::kParallelWork)
        for (std::ptrdiff_t cc = std::ptrdiff_t(c0); cc < std::ptrdiff_t(c1); ++cc) {
            std::size_t base = 0;
            for (int a = 0; a < D; ++a)
                base += ((std::size_t(cc) / cstride[std::size_t(a)]) % std::size_t(n[std::size_t(a)] - 1)) *
                        fstride[std::size_t(a)];
            double P[NC][D];
            for (int c = 0; c < NC; ++c) {
                std::size_t k = base;
                for (int a = 0; a < D; ++a)
                    if ((c >> a) & 1) k += fstride[std::size_t(a)];
                for (int q = 0; q < D; ++q) P[c][q] = X[std::size_t(q)][k];
            }
            for (int gi = 0; gi < NG; ++gi) {
                int idx[D];
                int rest = gi;
                for (int a = 0; a < D; ++a) {
                    idx[a] = rest % points;
                    rest /= points;
                }
                double u[D], x[D] = {}, cols[D][D] = {}, wt = 1.0;
                for (int a = 0; a < D; ++a) {
                    u[a] = gq[idx[a]];
                    wt *= gw[idx[a]];
                }
                for (int c = 0; c < NC; ++c) {
                    double wc = 1.0;
                    for (int a = 0; a < D; ++a) wc *= ((c >> a) & 1) ? u[a] : 1.0 - u[a];
                    for (int q = 0; q < D; ++q) x[q] += wc * P[c][q];
                    for (int a = 0; a < D; ++a) {
                        double wd = ((c >> a) & 1) ? 1.0 : -1.0;
                        for (int b = 0; b < D; ++b)
                            if (b != a) wd *= ((c >> b) & 1) ? u[b] : 1.0 - u[b];
                        for (int q = 0; q < D; ++q) cols[a][q] += wd * P[c][q];
                    }
                }
                const std::size_t p = (std::size_t(cc) - c0) * NG + std::size_t(gi);
                for (int q = 0; q < D; ++q) pts[p * D + std::size_t(q)] = lay.wrap(q, x[q]);
                w[p] = wt * std::fabs(det_columns<D>(cols));
            }
        }
        r.resize(w.size());
        rho.evaluate(w.size(), D, pts.data(), r.data(), nullptr);
        for (std::size_t cc = c0; cc < c1; ++cc) {
            double sum = 0.0;
            for (int gi = 0; gi < NG; ++gi) {
                const std::size_t p = (cc - c0) * NG + std::size_t(gi);
                sum += w[p] * r[p];
            }
            out[cc] = sum;
        }
    }
}

template <int D>
double integrate_density(const Grid<D>& g, const std::array<const double*, D>& X, const Density& rho, int points) {
    Vector cells(g.cells());
    integrate_density_cells<D>(g, X, rho, cells.data(), points);
    const double* c = cells.data();
    return blocked_sum(cells.size(), [&](std::size_t k) { return c[k]; });
}

#define OTMESH_GEOMETRY(D)                                                                                          \
    template void grid_derivatives<D>(const Layout<D>&, const double*, double*, double*);                           \
    template void grid_derivatives<D>(const Layout<D>&, const double*, double*, double*, const LineHook&);          \
    template void line_derivatives<D>(const Layout<D>&, const double*, bool, const LineDerivatives&);               \
    template void map_on_unknowns<D>(const Layout<D>&, const double*, double*, double*);                            \
    template CellCheck check_cells<D>(const Layout<D>&, const double*);                                             \
    template void cell_geometry<D>(const Grid<D>&, const std::array<const double*, D>&, double*, double*);          \
    template void map_geometry<D>(const Layout<D>&, const double*, const std::array<double*, D>&, double*);         \
    template double integrate_density<D>(const Grid<D>&, const std::array<const double*, D>&, const Density&, int); \
    template void integrate_density_cells<D>(const Grid<D>&, const std::array<const double*, D>&, const Density&,   \
                                             double*, int);
OTMESH_GEOMETRY(2)
OTMESH_GEOMETRY(3)
#undef OTMESH_GEOMETRY

}  // namespace otmesh
