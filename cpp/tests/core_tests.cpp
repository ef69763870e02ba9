// C++ tests of the core, run by ctest (and under AddressSanitizer and UndefinedBehaviorSanitizer
// by cpp/tests/run-sanitizers.sh): the Galerkin product against an explicitly formed R A P, the
// V-cycle's convergence factor, Newton solves of a few densities, continuation in the strength
// as a unit, and results that do not depend on the number of threads. Each check states its number's reason.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

#include "otmesh/density.hpp"
#include "otmesh/geometry.hpp"
#include "otmesh/interpolate.hpp"
#include "otmesh/ma_discretization.hpp"
#include "otmesh/monge_ampere.hpp"
#include "otmesh/multigrid.hpp"
#include "otmesh/reduce.hpp"
#include "otmesh/seam.hpp"
#include "otmesh/stencil.hpp"
#include "otmesh/transfer.hpp"
// the solver's internals, tested as units
#include "../src/continuation.hpp"
#include "../src/level_solver.hpp"

using namespace otmesh;

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
    std::printf("%s  %s\n", ok ? "ok  " : "FAIL", what.c_str());
    if (!ok) ++failures;
}

/// v in scientific notation (std::to_string's fixed 6 decimals print small errors as 0).
std::string sci(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2e", v);
    return buf;
}

using Dense = std::vector<std::vector<double>>;  // rows

/// The matrix of a linear map on R^n -> R^m from its action on unit vectors.
Dense dense(std::size_t m, std::size_t n, const std::function<void(const double*, double*)>& f) {
    Dense M(m, std::vector<double>(n, 0.0));
    std::vector<double> e(n, 0.0), y(m);
    for (std::size_t j = 0; j < n; ++j) {
        e[j] = 1.0;
        std::fill(y.begin(), y.end(), 0.0);
        f(e.data(), y.data());
        for (std::size_t i = 0; i < m; ++i) M[i][j] = y[i];
        e[j] = 0.0;
    }
    return M;
}

Dense product(const Dense& A, const Dense& B) {
    const std::size_t m = A.size(), k = B.size(), n = B[0].size();
    Dense C(m, std::vector<double>(n, 0.0));
    for (std::size_t i = 0; i < m; ++i)
        for (std::size_t l = 0; l < k; ++l)
            for (std::size_t j = 0; j < n; ++j) C[i][j] += A[i][l] * B[l][j];
    return C;
}

double max_diff(const Dense& A, const Dense& B) {
    double d = 0.0;
    for (std::size_t i = 0; i < A.size(); ++i)
        for (std::size_t j = 0; j < A[i].size(); ++j) d = std::max(d, std::abs(A[i][j] - B[i][j]));
    return d;
}

/// A box [0, 1 + 0.3 a] per axis a, or with spacing h on every axis when h > 0.
template <int D>
Grid<D> make_grid(const std::array<int, D>& n, const std::array<Boundary, D>& bc, double h = 0.0) {
    std::array<Axis, D> axes;
    for (int a = 0; a < D; ++a) {
        const int m = n[std::size_t(a)];
        const double width = h > 0.0 ? h * (m - 1) : 1.0 + 0.3 * a;
        axes[std::size_t(a)] = Axis(m, 0.0, width, bc[std::size_t(a)]);
    }
    return Grid<D>(axes);
}

template <int D>
void galerkin_against_dense(const Grid<D>& g, const std::string& name) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Stencil<D, double> A(g, StencilPattern::Full);
    for (int s = 0; s < Stencil<D, double>::kSlots; ++s)
        for (auto& c : A.slot(s)) c = u(rng);
    A.fold();
    Transfer<D> T(A.layout_ptr());
    Stencil<D, double> C;
    T.galerkin(A, C);
    const std::size_t nf = A.size(), nc = T.coarse()->size();
    const Dense Ad = dense(nf, nf, [&](const double* x, double* y) { A.apply(x, y); });
    const Dense Pd = dense(nf, nc, [&](const double* x, double* y) { T.prolong_add(x, y); });
    const Dense Rd = dense(nc, nf, [&](const double* x, double* y) { T.restrict_to(x, y); });
    const Dense Cd = dense(nc, nc, [&](const double* x, double* y) { C.apply(x, y); });
    Dense Pt(nc, std::vector<double>(nf));
    for (std::size_t i = 0; i < nf; ++i)
        for (std::size_t j = 0; j < nc; ++j) Pt[j][i] = Pd[i][j];
    // R is P^T exactly (the same weights); R A P and the slab-wise passes sum the same products
    // in other orders: rounding of O(27^2) terms of size 1, far below 1e-12
    check(max_diff(Rd, Pt) == 0.0, name + ": restriction is the transpose of prolongation");
    const double d = max_diff(Cd, product(product(Rd, Ad), Pd));
    check(d < 1e-12, name + ": Galerkin stencil equals R A P (max difference " + std::to_string(d) + ")");
}

/// The Neumann Laplacian (folded at the ends: it annihilates constants), as multigrid expects.
template <int D>
Stencil<D, double> laplacian(const Grid<D>& g) {
    Stencil<D, double> A(g, StencilPattern::Edges);
    const int kc = Stencil<D, double>::kCentre;
    for (int s = 0; s < Stencil<D, double>::kSlots; ++s) {
        if (!A.has_slot(s)) continue;
        int nonzero = 0, axis = 0;
        for (int a = 0; a < D; ++a)
            if (slot_offset(D, s, a) != 0) ++nonzero, axis = a;
        const double h = g.axis(axis).h();
        for (auto& c : A.slot(s)) c = (s == kc) ? 0.0 : (nonzero == 1 ? -1.0 / (h * h) : 0.0);
    }
    for (int s = 0; s < Stencil<D, double>::kSlots; ++s) {
        if (s == kc || !A.has_slot(s)) continue;
        for (std::size_t k = 0; k < A.size(); ++k) A.slot(kc)[k] -= A.slot(s)[k];
    }
    A.fold();
    return A;
}

template <int D>
void vcycle_factor(const Grid<D>& g, const std::string& name) {
    const Stencil<D, double> A = laplacian(g);
    const std::size_t n = A.size();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Vector xt(n), b(n), x(n, 0.0), r(n);
    for (auto& v : xt) v = u(rng);
    A.apply(xt.data(), b.data());  // consistent right side
    Multigrid<D, double> mg(A, MultigridOptions{});
    auto norm = [&] {
        A.residual(b.data(), x.data(), r.data());
        double s = 0.0;
        for (double v : r) s += v * v;
        return std::sqrt(s);
    };
    double r5 = 0.0;
    for (int c = 1; c <= 10; ++c) {
        mg.cycle(b.data(), x.data());
        if (c == 5) r5 = norm();
    }
    const double factor = std::pow(norm() / r5, 1.0 / 5.0);
    // V(2,2) with symmetric Gauss-Seidel on the isotropic Laplacian (equal spacing on every
    // axis): about 0.1 per cycle in 2-D and 0.15 in 3-D, independent of h (measured 0.08-0.16); 0.2
    // leaves room and still fails a broken cycle, which stalls near 1
    check(factor < 0.2, name + ": V(2,2) convergence factor " + std::to_string(factor));
}

template <int D>
MongeAmpereResult<D> newton(const Grid<D>& g, const Density& rho, const std::string& name) {
    const MongeAmpereResult<D> res = solve_monge_ampere(g, rho);
    // the solver's contract: converged to rtol 1e-10 with every cell valid
    check(res.converged() && res.residual <= 1e-10 && res.min_corner_jacobian > 0.0, name + ": " + res.message);
    return res;
}

/// interpolate_convex, the start nested iteration falls back on where the cubic interpolant of
/// the coarser map folds cells.
void convex_interpolation() {
    // a map compressed 20-fold beyond x = 0.5: P'' = 1 + phi'' drops from 1 to 0.05 at one node
    // (phi built from its second differences, the Neumann ghost at x = 0 included)
    const Grid<2> coarse = make_grid<2>({17, 9}, {Boundary::Neumann, Boundary::Neumann});
    const Grid<2> fine = make_grid<2>({33, 17}, {Boundary::Neumann, Boundary::Neumann});
    const double hc = coarse.axis(0).h(), hf = fine.axis(0).h();
    std::vector<double> line(17);
    line[0] = 0.0;
    line[1] = 0.0;  // P'' = 1 at the wall: phi's even ghost gives 2 (phi_1 - phi_0) / h^2 = 0
    for (int k = 1; k < 16; ++k)
        line[std::size_t(k + 1)] =
            2 * line[std::size_t(k)] - line[std::size_t(k - 1)] + ((k < 8 ? 1.0 : 0.05) - 1.0) * hc * hc;
    Vector phi(coarse.size());
    for (int i = 0; i < 17; ++i)
        for (int j = 0; j < 9; ++j) phi[std::size_t(i * 9 + j)] = line[std::size_t(i)];
    // min of P's second difference along x, per h^2, over the fine nodes of coarse nodes 1..13
    // (the far end's even ghost does not fit this phi, whose slope there is not 0)
    auto min_curvature = [&](const Vector& f) {
        double lo = INFINITY;
        for (int i = 2; i <= 26; ++i) {
            const std::size_t k = std::size_t(i * 17 + 8);
            lo = std::min(lo, 1.0 + (f[k - 17] - 2.0 * f[k] + f[k + 17]) / (hf * hf));
        }
        return lo;
    };
    const double cubic = min_curvature(interpolate_cubic(coarse, phi, fine));
    const double convex = min_curvature(interpolate_convex(coarse, phi, fine));
    // the cubic's second difference at the coarse node of the drop is (-1 + 6 (0.05) - 0.05) / 4
    // = -0.1875: it folds the map there; the convex interpolant's are >= 0.05 (its curvatures are
    // the smaller end's, and the kinks add)
    check(std::abs(cubic + 0.1875) < 1e-9,
          "convex interpolation: the cubic's second difference at a 20-fold drop is negative (" +
              std::to_string(cubic) + ")");
    check(convex >= 0.05 - 1e-12,
          "convex interpolation: its second differences stay >= 0.05 (" + std::to_string(convex) + ")");
    // exact for quadratics away from the ends (the even ghosts at x = 0 and y = 0 are those of
    // a quadratic symmetric about them; the far ends are left out)
    Vector q(coarse.size());
    auto quad = [](double x, double y) { return 0.1 * x * x - 0.07 * y * y; };
    for (int i = 0; i < 17; ++i)
        for (int j = 0; j < 9; ++j) q[std::size_t(i * 9 + j)] = quad(coarse.axis(0).coord(i), coarse.axis(1).coord(j));
    const Vector qf = interpolate_convex(coarse, q, fine);
    double qerr = 0.0;
    for (int i = 0; i < 29; ++i)
        for (int j = 0; j < 13; ++j)
            qerr = std::max(qerr,
                            std::abs(qf[std::size_t(i * 17 + j)] - quad(fine.axis(0).coord(i), fine.axis(1).coord(j))));
    check(qerr < 1e-14, "convex interpolation: exact for a quadratic (max error " + std::to_string(qerr) + ")");
    // third order on smooth data (the curvature of each interval is O(h) off P''): the error on
    // a smooth Neumann-compatible phi falls by about 8 per halving; asserted > 6
    double prev = 0.0, ratio = 0.0;
    for (int n : {17, 33, 65}) {
        const Grid<2> c = make_grid<2>({n, n}, {Boundary::Neumann, Boundary::Neumann});
        const Grid<2> f = make_grid<2>({2 * n - 1, 2 * n - 1}, {Boundary::Neumann, Boundary::Neumann});
        auto smooth = [&](const Grid<2>& g, int i, int j) {
            const double x = g.axis(0).coord(i) / g.axis(0).hi, y = g.axis(1).coord(j) / g.axis(1).hi;
            const double pi = std::acos(-1.0);
            return 0.03 * std::cos(pi * x) * std::cos(2 * pi * y);
        };
        Vector v(c.size());
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) v[std::size_t(i * n + j)] = smooth(c, i, j);
        const Vector vf = interpolate_convex(c, v, f);
        double err = 0.0;
        const int m = 2 * n - 1;
        for (int i = 0; i < m; ++i)
            for (int j = 0; j < m; ++j) err = std::max(err, std::abs(vf[std::size_t(i * m + j)] - smooth(f, i, j)));
        if (prev > 0.0) ratio = prev / err;
        prev = err;
    }
    check(ratio > 6.0, "convex interpolation: error ratio per halving " + std::to_string(ratio) + " (third order: 8)");
}

// The cell quadratures (3-point Gauss and the midpoint rule) on an affine image of a grid: the
// multilinear cells are parallelograms, and both rules integrate a constant exactly (the cells'
// Jacobians are constant), to rounding; seam_jumps finds a ring cut by a periodic axis and no
// jump of a constant
void cell_quadrature_and_seams() {
    const Grid<2> g = make_grid<2>({9, 8}, {Boundary::Neumann, Boundary::Neumann});
    const std::size_t nf = g.full_size();
    std::vector<double> X0(nf), X1(nf);
    for (std::size_t k = 0; k < nf; ++k) {
        const double u = g.axis(0).coord(int(k / 8)), v = g.axis(1).coord(int(k % 8));
        X0[k] = 2.0 * u + 0.5 * v;  // det of the affine map: 2 * 3 - 0.5 * 0.25 = 5.875 (the box: 1 x 1.3)
        X1[k] = 0.25 * u + 3.0 * v;
    }
    const ConstantDensity two(2.0);
    for (const int points : {1, 3}) {
        const double I = integrate_density<2>(g, {X0.data(), X1.data()}, two, points);
        check(std::abs(I - 2.0 * 5.875 * 1.3) < 1e-12, "cell quadrature (" + std::to_string(points) +
                                                           " points per axis): a constant integrated exactly, " +
                                                           std::to_string(I));
    }
    // the same in 3-D: an affine map of determinant 2 * 3 * 0.5 = 3 on a 1 x 1.3 x 1.6 box
    const Grid<3> g3 = make_grid<3>({5, 4, 6}, {Boundary::Neumann, Boundary::Neumann, Boundary::Neumann});
    std::vector<double> Y0(g3.full_size()), Y1(g3.full_size()), Y2(g3.full_size());
    for (std::size_t k = 0; k < g3.full_size(); ++k) {
        const double u = g3.axis(0).coord(int(k / 24)), v = g3.axis(1).coord(int(k / 6 % 4));
        const double w = g3.axis(2).coord(int(k % 6));
        Y0[k] = 2.0 * u + 0.5 * w;
        Y1[k] = 3.0 * v;
        Y2[k] = 0.5 * w;
    }
    for (const int points : {1, 3}) {
        const double I = integrate_density<3>(g3, {Y0.data(), Y1.data(), Y2.data()}, two, points);
        check(std::abs(I - 2.0 * 3.0 * 1.3 * 1.6) < 1e-12, "3-D cell quadrature (" + std::to_string(points) +
                                                               " points per axis): a constant integrated exactly, " +
                                                               std::to_string(I));
    }
    const Grid<2> torus = make_grid<2>({17, 17}, {Boundary::Periodic, Boundary::Neumann});
    const auto cut = seam_jumps<2>(torus, RingDensity(10.0, 50.0, 0.2, {0.1, 0.5}));
    check(cut.size() == 1 && cut[0].axis == 0 && cut[0].jump > 1e-3 * cut[0].top,
          "seam_jumps: a ring centred near x = 0 is cut by the periodic axis 0");
    check(seam_jumps<2>(torus, two).empty(), "seam_jumps: a constant does not jump");
}

// The linearised change of log det J along delta, tr(J^-1 H_h delta), against central
// differences of log det at phi -/+ eps delta (H_h is linear in phi, so the difference's error
// is O(eps^2) relative: below 1e-6 at eps = 1e-4; 2.7e-9 and 2.2e-9 measured); and the Newton
// operator with every node's density terms scaled to zero is that change alone (node values:
// the density enters only through b)
template <int D>
void linearised_log_det(const Grid<D>& g, const Density& rho, const std::string& name) {
    const MADiscretization<D> disc(g, rho, 1);
    const std::size_t n = g.size();
    std::mt19937 gen(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Vector phi(n), delta(n), plus(n), minus(n);
    for (std::size_t k = 0; k < n; ++k) {
        phi[k] = 1e-4 * u(gen);  // J = I + H_h phi stays positive definite (|H| <~ 4e-4 / h^2 < 1)
        delta[k] = u(gen);
    }
    MAState<D> st, sp, sm;
    disc.evaluate(phi.data(), true, st);
    const double eps = 1e-4 / (max_abs(delta.data(), n) * 4.0 / (g.axis(0).h() * g.axis(0).h()));
    for (std::size_t k = 0; k < n; ++k) {
        plus[k] = phi[k] + eps * delta[k];
        minus[k] = phi[k] - eps * delta[k];
    }
    disc.evaluate(plus.data(), false, sp);
    disc.evaluate(minus.data(), false, sm);
    Vector change(n);
    disc.log_det_change(st, delta.data(), change.data());
    double err = 0.0, big = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const double fd = (std::log(sp.det[k]) - std::log(sm.det[k])) / (2.0 * eps);
        err = std::max(err, std::abs(fd - change[k]));
        big = std::max(big, std::abs(change[k]));
    }
    check(st.admissible && err < 1e-6 * big,
          name + ": tr(J^-1 H_h delta) against central differences of log det (relative " + sci(err / big) + ")");
    NewtonOperator<D> op;
    Stencil<D, float> P;
    const Vector zero(n, 0.0);
    disc.linearize(st, 1.0, op, P, false, 0.0, zero.data());
    Vector applied(n);
    op.apply(delta.data(), applied.data());
    double off = 0.0;
    for (std::size_t k = 0; k < n; ++k) off = std::max(off, std::abs(applied[k] - change[k]));
    check(off < 1e-12 * big,
          name + ": density terms scaled to zero leave log det's change alone (" + sci(off / big) + ")");
    disc.linearize(st, 1.0, op, P, false);
    op.apply(delta.data(), applied.data());
    off = 0.0;
    for (std::size_t k = 0; k < n; ++k) off = std::max(off, std::abs(applied[k] - change[k]));
    check(off > 1e-3 * big, name + ": unscaled, the density's gradient term adds to it (" + sci(off / big) + ")");
}

// The Newton operator continuation uses (the exact linearisation: no upwinding, no density
// scaling) against central differences of F = t log rho_k + log det J - s at phi -/+ eps delta,
// with rho the means over the nodes' dual cells (points^D samples placed by each node's affine
// map, so rho_k depends on the node's position and on its J: the operator's b and its
// second-order coefficient J^-1 + t dcell / rho). F is smooth in phi (the samples move
// smoothly), so the central difference's error is O(eps^2): relative 3e-10 to 1.2e-8 at
// eps = 1e-5 h^2 / max|delta| (measured), asserted below 1e-6; without the dcell term the
// operator is off by 78% (2-D) and 108% (3-D), upwinded by 45-51% (measured). The same check on
// 3-D campaign case 72 (seed 5) in a debugging build: continuation's operator agrees to 1e-5
// (one-sided differences at 1e-4 of the step). Returns the nodes whose second-order coefficient
// is not positive definite: where the mean changes faster with the cell's shape than log det
// does, the discrete equation is not elliptic there.
template <int D>
int linearised_residual_with_means(const Grid<D>& g, const Density& rho, int points, const std::string& name) {
    const MADiscretization<D> disc(g, rho, points);
    const std::size_t n = g.size();
    std::mt19937 gen(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Vector phi(n), delta(n), plus(n), minus(n);
    const double h = g.axis(0).h();
    for (std::size_t k = 0; k < n; ++k) {
        phi[k] = 0.02 * h * h * u(gen);  // |H_h phi| <~ 0.1: J stays positive definite
        delta[k] = u(gen);
    }
    const double t = 0.8, s = 0.3;
    MAState<D> st, sp, sm;
    disc.evaluate(phi.data(), true, st);
    disc.residual(t, s, st);
    NewtonOperator<D> op;
    Stencil<D, float> P;
    disc.linearize(st, t, op, P, false);
    Vector applied(n);
    op.apply(delta.data(), applied.data());
    const double eps = 1e-5 * h * h / max_abs(delta.data(), n);
    for (std::size_t k = 0; k < n; ++k) {
        plus[k] = phi[k] + eps * delta[k];
        minus[k] = phi[k] - eps * delta[k];
    }
    disc.evaluate(plus.data(), false, sp);
    disc.evaluate(minus.data(), false, sm);
    disc.residual(t, s, sp);
    disc.residual(t, s, sm);
    double err = 0.0, big = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const double fd = (sp.F[k] - sm.F[k]) / (2.0 * eps);
        err = std::max(err, std::abs(fd - applied[k]));
        big = std::max(big, std::abs(applied[k]));
    }
    check(st.admissible && sp.admissible && sm.admissible && !st.dcell.empty() && err < 1e-6 * big,
          name + ": the Newton operator with the dual-cell means against central differences of F (relative " +
              sci(err / big) + ")");
    constexpr int NJ = sym_size(D);
    int indefinite = 0;
    for (std::size_t k = 0; k < n; ++k) {
        double A[NJ];
        sym_inverse<D>(st.jac.data() + k * NJ, st.det[k], A);
        for (int q = 0; q < NJ; ++q) A[q] += t / st.rho[k] * st.dcell[k * NJ + std::size_t(q)];
        indefinite += sym_positive_definite<D>(A) ? 0 : 1;
    }
    return indefinite;
}

/// The dual-cell mean's sub-cells per axis (dual_cell_points): m on every axis while the grid's
/// m^D samples a node fit the budget; beyond it, on long cells, m along the long axis only, and
/// no shorter axis' sub-cells longer than the long axis' ones.
void dual_cell_sub_cells() {
    const auto cube =
        dual_cell_points<3>(make_grid<3>({9, 9, 9}, {Boundary::Neumann, Boundary::Neumann, Boundary::Neumann}, 0.1), 7);
    check(cube == std::array<int, 3>{7, 7, 7}, "dual-cell sub-cells: 7 per axis on cubic cells");
    // cells 0.28 long along y and 0.0074, 0.0045 across (the 3-D campaign's case 72)
    std::array<Axis, 3> axes{Axis(19, 0.0, 0.133, Boundary::Neumann), Axis(29, 0.0, 7.87, Boundary::Neumann),
                             Axis(31, 0.0, 0.136, Boundary::Neumann)};
    const Grid<3> slab(axes);
    check(dual_cell_points<3>(slab, 5) == std::array<int, 3>{5, 5, 5},
          "dual-cell sub-cells: 5 per axis on long cells, within the budget (2.1e6 samples)");
    const auto m = dual_cell_points<3>(slab, 13);
    check(m == std::array<int, 3>{3, 13, 3},
          "dual-cell sub-cells: 3 x 13 x 3 on cells 38-62 times longer along y, beyond the budget");
    bool no_longer = true;
    for (int p = 1; p <= 16; ++p) {
        const auto q = dual_cell_points<3>(slab, p);
        for (int a = 0; a < 3; ++a) {
            const int qa = q[std::size_t(a)];
            no_longer = no_longer && qa <= p && qa >= std::min(p, 3) && (p - qa) % 2 == 0 &&
                        (qa == p || slab.axis(a).h() / qa <= slab.axis(1).h() / p);
        }
    }
    check(no_longer, "dual-cell sub-cells: m, m - 2, ... >= min(m, 3) per axis, none longer than the long axis'");
    const auto pair = dual_cell_points<2>(make_grid<2>({17, 13}, {Boundary::Neumann, Boundary::Periodic}), 2);
    check(pair == std::array<int, 2>{2, 2}, "dual-cell sub-cells: 2 stays 2 on every axis");
}

// The mesh's cells are built from central gradients, J from compact second differences: a phi
// with J positive definite at every node can still invert a corner of a cell. The strict
// evaluation (plain Newton's) rejects such a state; the relaxed one (continuation's, see
// MADiscretization::set_require_cells) accepts it and counts the inverted corners. Such a phi
// is found by scaling random ones to just inside the nodes' positive definite range (on an
// 8 x 8 torus about 1 draw in 3000 inverts a corner there: measured with the same formulas)
void relaxed_cells() {
    const Grid<2> g = make_grid<2>({9, 9}, {Boundary::Periodic, Boundary::Periodic});
    const ConstantDensity one(1.0);
    MADiscretization<2> disc(g, one, 1);
    const std::size_t n = g.size();
    std::mt19937 gen(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Vector phi(n), scaled(n);
    MAState<2> st;
    auto positive_at = [&](double c) {
        for (std::size_t k = 0; k < n; ++k) scaled[k] = c * phi[k];
        disc.evaluate(scaled.data(), false, st);
        return st.positive;
    };
    bool found = false;
    int draws = 0;
    for (; !found && draws < 100000; ++draws) {
        for (std::size_t k = 0; k < n; ++k) phi[k] = u(gen);
        double lo = 0.0, hi = 1e-3;
        while (positive_at(hi)) hi *= 2.0;
        for (int it = 0; it < 40; ++it) (positive_at(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
        found = positive_at(0.999 * lo) && st.invalid_corners > 0;
    }
    check(found, "relaxed cells: a phi with J positive definite at every node and an inverted cell corner (" +
                     std::to_string(draws) + " draws)");
    if (!found) return;
    check(!st.admissible && st.invalid_corners > 0, "relaxed cells: the strict evaluation rejects it (" +
                                                        std::to_string(st.invalid_corners) + " inverted corners)");
    const std::size_t corners = st.invalid_corners;
    disc.set_require_cells(false);
    disc.evaluate(scaled.data(), true, st);
    check(st.admissible && st.invalid_corners == corners && st.rho.size() == n,
          "relaxed cells: the relaxed evaluation accepts it, with the same inverted corners and rho sampled");
    disc.set_require_cells(true);
    disc.evaluate(scaled.data(), true, st);
    check(!st.admissible, "relaxed cells: strict again, rejected again");
}

}  // namespace

/// Continuation in the strength (cpp/src/continuation.hpp) as a unit, on a density plain Newton
/// also solves from the identity: the discrete equation's solution is unique (phi up to its
/// constant, which both pin to a weighted mean of zero), so the path's end must be plain Newton's
/// solution; the path's strengths rise to 1; cut after one step, it stops at the first strength.
template <int D>
void strength_continuation(const Grid<D>& g, const Density& rho, const std::string& name) {
    NewtonOptions opt;
    opt.density_points = 1;
    const NewtonCallback none;
    const double tol = 1e-11;
    const Grid<D>* no_coarser = nullptr;  // (from the identity, no coarser path to follow)
    const std::vector<detail::PathPoint> no_path;
    detail::LevelSolver<D> on_path(g, rho, opt, 0, 1, none);
    int iterations = 0;
    const auto path = detail::continue_in_strength(on_path, g, opt, tol, 200, iterations, no_coarser, no_path);
    bool rising = !path.path.empty() && path.path.back().t == 1.0;
    for (std::size_t k = 1; k < path.path.size(); ++k) rising = rising && path.path[k].t > path.path[k - 1].t;
    check(path.reached && path.tangled == 0 && path.steps == int(path.path.size()) && rising &&
              path.last.residual <= tol && iterations > 0,
          name + ": continuation reaches t = 1 in " + std::to_string(path.steps) + " steps, " +
              std::to_string(iterations) + " Newton steps, max|F| " + sci(path.last.residual));
    detail::LevelSolver<D> plain(g, rho, opt, 0, 1, none);
    Vector phi = filled(g.size(), 0.0);
    double s = plain.initial_s(phi);
    const auto o = plain.newton(phi, s, 1.0, tol, 60, nullptr);
    double diff = 0.0, size = 0.0;
    for (std::size_t k = 0; k < phi.size() && k < path.phi.size(); ++k) {
        diff = std::max(diff, std::abs(phi[k] - path.phi[k]));
        size = std::max(size, std::abs(phi[k]));
    }
    // both satisfy the same equations to 1e-11, and the linearised operator's inverse is O(1) on
    // a unit box: their difference is rounding (measured 8e-15 and 1.5e-14 of max|phi|); another solution,
    // or the path's end at a smaller strength, differs by percents
    check(o.status == SolveStatus::Converged && phi.size() == path.phi.size() && diff < 1e-8 * size,
          name + ": the path's end is plain Newton's solution (max difference " + sci(diff / size) +
              " of max|phi|; plain Newton: " + to_string(o.status) + " at max|F| " + sci(o.residual) + ")");
    opt.max_continuation_steps = 1;
    detail::LevelSolver<D> cut(g, rho, opt, 0, 1, none);
    iterations = 0;
    const auto one = detail::continue_in_strength(cut, g, opt, tol, 200, iterations, no_coarser, no_path);
    // the first step is to t = 0.25 (continuation's first step length)
    check(!one.reached && one.steps == 1 && one.path.size() == 1 && one.path[0].t == 0.25,
          name + ": cut after one step, the path ends at t = 0.25, not reached");
}

int main() {
    relaxed_cells();
    linearised_log_det<2>(make_grid<2>({17, 13}, {Boundary::Neumann, Boundary::Periodic}),
                          RingDensity(10.0, 50.0, 0.3, {0.5, 0.6}), "2-D linearisation");
    linearised_log_det<3>(make_grid<3>({9, 8, 7}, {Boundary::Neumann, Boundary::Neumann, Boundary::Periodic}),
                          RingDensity(10.0, 50.0, 0.3, {0.5, 0.6, 0.7}), "3-D linearisation");
    // a ring of height 50 about two cells wide (h = 1/16): the means make the equation
    // non-elliptic at a few nodes near it, even at a map this close to the identity (6 of 204
    // nodes in 2-D, 2 of 432 in 3-D: measured); five cells wide, or of height 5, at none. The
    // continuation path in the strength may turn back where such nodes make the Jacobian
    // singular (README, Method: what 3-D cases 72, 57 and 75 stall at; not confirmed)
    const Grid<2> g17 = make_grid<2>({17, 13}, {Boundary::Neumann, Boundary::Periodic});
    const int sharp2 = linearised_residual_with_means<2>(g17, RingDensity(50.0, 400.0, 0.3, {0.5, 0.6}), 5,
                                                         "2-D linearisation, means, sharp ring");
    const int wide2 = linearised_residual_with_means<2>(g17, RingDensity(50.0, 25.0, 0.3, {0.5, 0.6}), 5,
                                                        "2-D linearisation, means, wide ring");
    const int low2 = linearised_residual_with_means<2>(g17, RingDensity(5.0, 400.0, 0.3, {0.5, 0.6}), 5,
                                                       "2-D linearisation, means, low ring");
    const int sharp3 = linearised_residual_with_means<3>(
        make_grid<3>({9, 8, 7}, {Boundary::Neumann, Boundary::Neumann, Boundary::Periodic}),
        RingDensity(50.0, 100.0, 0.3, {0.5, 0.6, 0.7}), 3, "3-D linearisation, means, sharp ring");
    check(sharp2 > 0 && sharp3 > 0 && wide2 == 0 && low2 == 0,
          "the means' second-order coefficient J^-1 + t dcell / rho: not positive definite at " +
              std::to_string(sharp2) + " (2-D) and " + std::to_string(sharp3) +
              " (3-D) nodes next to a sharp ring, at none next to a wide or a low one");
    convex_interpolation();
    dual_cell_sub_cells();
    cell_quadrature_and_seams();
    galerkin_against_dense<2>(make_grid<2>({9, 8}, {Boundary::Neumann, Boundary::Periodic}), "2-D galerkin");
    galerkin_against_dense<3>(make_grid<3>({7, 6, 9}, {Boundary::Periodic, Boundary::Neumann, Boundary::Neumann}),
                              "3-D galerkin");
    vcycle_factor<2>(make_grid<2>({65, 49}, {Boundary::Neumann, Boundary::Neumann}, 1.0 / 64), "2-D Laplacian 65 x 49");
    vcycle_factor<2>(make_grid<2>({129, 128}, {Boundary::Neumann, Boundary::Periodic}, 1.0 / 128),
                     "2-D Laplacian 129 x 128 periodic in y");
    vcycle_factor<3>(make_grid<3>({33, 25, 29}, {Boundary::Neumann, Boundary::Neumann, Boundary::Neumann}, 1.0 / 32),
                     "3-D Laplacian 33 x 25 x 29");
    // cells 20 times longer than wide (a thin box): semi-coarsening keeps the factor of the
    // isotropic case (coarsening every axis, 0.86 here and in the 3-D case below: measured)
    vcycle_factor<2>(Grid<2>({Axis(129, 0.0, 1.0, Boundary::Neumann), Axis(33, 0.0, 5.0, Boundary::Neumann)}),
                     "2-D Laplacian 129 x 33, cells 20:1");
    vcycle_factor<3>(Grid<3>({Axis(9, 0.0, 8.0, Boundary::Neumann), Axis(65, 0.0, 1.0, Boundary::Neumann),
                              Axis(17, 0.0, 4.0, Boundary::Periodic)}),
                     "3-D Laplacian 9 x 65 x 17, cells 64:1:16");

    const Grid<2> g2 = make_grid<2>({65, 65}, {Boundary::Neumann, Boundary::Neumann});
    const RingDensity ring2(10.0, 200.0, 0.25, {0.5, 0.65});
    const auto a = newton(g2, ring2, "2-D ring 65^2");
    newton(g2, FrontDensity(5.0, 20.0, {0.6, 0.8}, 0.7, false), "2-D front 65^2");
    newton(make_grid<3>({17, 19, 21}, {Boundary::Neumann, Boundary::Periodic, Boundary::Neumann}),
           RingDensity(10.0, 50.0, 0.3, {0.5, 0.6, 0.8}), "3-D ring 17 x 19 x 21");
    strength_continuation<2>(make_grid<2>({33, 29}, {Boundary::Neumann, Boundary::Neumann}),
                             RingDensity(10.0, 50.0, 0.3, {0.5, 0.6}), "2-D ring 33 x 29");
    strength_continuation<3>(make_grid<3>({17, 15, 13}, {Boundary::Neumann, Boundary::Periodic, Boundary::Neumann}),
                             RingDensity(10.0, 50.0, 0.3, {0.5, 0.6, 0.8}), "3-D ring 17 x 15 x 13");
#if defined(_OPENMP)
    // blocked reductions and colour-ordered sweeps: the same bits on any number of threads
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const auto one = solve_monge_ampere(g2, ring2);
    omp_set_num_threads(threads);
    bool same = one.phi.size() == a.phi.size();
    for (std::size_t k = 0; same && k < a.phi.size(); ++k) same = one.phi[k] == a.phi[k];
    check(same, "2-D ring: phi bit-identical on 1 and " + std::to_string(threads) + " threads");
#endif
    std::printf("%d failure(s)\n", failures);
    return failures == 0 ? 0 : 1;
}
