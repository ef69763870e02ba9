#include "otmesh/ma_discretization.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "otmesh/mesh.hpp"

namespace otmesh {

void grid_derivatives(const Grid& g, const double* f, double* fx, double* fy, double* fxx,
                      double* fxy, double* fyy) {
    const int mx = g.x.m(), my = g.y.m();
    const double hx = g.x.h(), hy = g.y.h();
    const double ihx2 = 1.0 / (hx * hx), ihy2 = 1.0 / (hy * hy), i2hx = 0.5 / hx,
                 i2hy = 0.5 / hy, i4hxy = 0.25 / (hx * hy);
#pragma omp parallel for schedule(static) if (mx > 64)
    for (int i = 0; i < mx; ++i) {
        const double* rm = f + std::size_t(g.x.prev(i)) * my;
        const double* r0 = f + std::size_t(i) * my;
        const double* rp = f + std::size_t(g.x.next(i)) * my;
        for (int j = 0; j < my; ++j) {
            const int jm = g.y.prev(j), jp = g.y.next(j);
            const std::size_t k = std::size_t(i) * my + j;
            // nested differences: each subtraction of close values is exact (Sterbenz), so the
            // rounding error is eps |first differences|, not eps |f|
            fx[k] = (rp[j] - rm[j]) * i2hx;
            fy[k] = (r0[jp] - r0[jm]) * i2hy;
            fxx[k] = ((rp[j] - r0[j]) - (r0[j] - rm[j])) * ihx2;
            fyy[k] = ((r0[jp] - r0[j]) - (r0[j] - r0[jm])) * ihy2;
            fxy[k] = ((rp[jp] - rp[jm]) - (rm[jp] - rm[jm])) * i4hxy;
        }
    }
}

MADiscretization::MADiscretization(const Grid& grid, const Density& density)
    : grid_(grid), density_(density) {
    const int mx = grid.x.m(), my = grid.y.m();
    xi_.resize(grid.size());
    eta_.resize(grid.size());
    for (int i = 0; i < mx; ++i)
        for (int j = 0; j < my; ++j) {
            xi_[std::size_t(i) * my + j] = grid.x.coord(i);
            eta_[std::size_t(i) * my + j] = grid.y.coord(j);
        }
}

namespace {
/// Coordinates wrapped into [lo, hi) on a periodic axis (densities are sampled in the domain).
inline double wrap(double v, const Axis& a) {
    if (a.bc != Boundary::Periodic) return v;
    const double L = a.length();
    return a.lo + (v - a.lo) - L * std::floor((v - a.lo) / L);
}

void check_density_values(const MAState& st, std::size_t n) {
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
        os << "density is not finite and positive at " << bad << " of " << n
           << " evaluation points; first at (x, y) = (" << st.x[first] << ", " << st.y[first]
           << ") with value " << st.rho[first];
        throw std::invalid_argument(os.str());
    }
}
}  // namespace

void MADiscretization::evaluate(const double* phi, bool gradient, MAState& st) const {
    const std::size_t n = grid_.size();
    st.x.resize(n);
    st.y.resize(n);
    st.j11.resize(n);
    st.j12.resize(n);
    st.j22.resize(n);
    grid_derivatives(grid_, phi, st.x.data(), st.y.data(), st.j11.data(), st.j12.data(),
                     st.j22.data());
    if (!base_[0].empty()) {
        for (std::size_t k = 0; k < n; ++k) {
            st.x[k] += base_[0][k];
            st.y[k] += base_[1][k];
            st.j11[k] += base_[2][k];
            st.j12[k] += base_[3][k];
            st.j22[k] += base_[4][k];
        }
    }
    double min_det = std::numeric_limits<double>::infinity(), min_j11 = min_det;
#pragma omp parallel for schedule(static) reduction(min : min_det, min_j11) if (n > 65536)
    for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
        st.x[k] += xi_[k];
        st.y[k] += eta_[k];
        st.j11[k] += 1.0;
        st.j22[k] += 1.0;
        const double det = st.j11[k] * st.j22[k] - st.j12[k] * st.j12[k];
        min_det = std::min(min_det, det);
        min_j11 = std::min(min_j11, st.j11[k]);
    }
    st.min_det = min_det;
    st.min_j11 = min_j11;
    const bool pd = min_det > 0.0 && min_j11 > 0.0 && std::isfinite(min_det);
    st.min_cell_area = pd ? min_cell_area(grid_, st.x.data(), st.y.data()) : -1.0;
    st.admissible = pd && st.min_cell_area > 0.0;
    if (!st.admissible) return;
    st.rho.resize(n);
    if (gradient) {
        st.rho_x.resize(n);
        st.rho_y.resize(n);
    }
    const bool wx = grid_.x.bc == Boundary::Periodic, wy = grid_.y.bc == Boundary::Periodic;
    const double* px = st.x.data();
    const double* py = st.y.data();
    if (wx || wy) {
        wx_.resize(n);
        wy_.resize(n);
        for (std::size_t k = 0; k < n; ++k) {
            wx_[k] = wrap(st.x[k], grid_.x);
            wy_[k] = wrap(st.y[k], grid_.y);
        }
        px = wx_.data();
        py = wy_.data();
    }
    density_.evaluate(n, px, py, st.rho.data(), gradient ? st.rho_x.data() : nullptr,
                      gradient ? st.rho_y.data() : nullptr);
    check_density_values(st, n);
}

void MADiscretization::residual(double t, double s, MAState& st) const {
    const std::size_t n = grid_.size();
    st.F.resize(n);
#pragma omp parallel for schedule(static) if (n > 65536)
    for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
        const double det = st.j11[k] * st.j22[k] - st.j12[k] * st.j12[k];
        st.F[k] = t * std::log(st.rho[k]) + std::log(det) - s;
    }
}

void MADiscretization::linearize(const MAState& st, double t, Stencil9& L) const {
    if (L.size() != grid_.size()) L = Stencil9(grid_);
    const std::size_t n = grid_.size();
    const double hx = grid_.x.h(), hy = grid_.y.h();
    const double ihx2 = 1.0 / (hx * hx), ihy2 = 1.0 / (hy * hy), i2hx = 0.5 / hx,
                 i2hy = 0.5 / hy, i2hxy = 0.5 / (hx * hy);
    double* c[9];
    for (int q = 0; q < 9; ++q) c[q] = L.slot(q).data();
#pragma omp parallel for schedule(static) if (n > 65536)
    for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
        const double det = st.j11[k] * st.j22[k] - st.j12[k] * st.j12[k];
        const double a11 = st.j22[k] / det, a12 = -st.j12[k] / det, a22 = st.j11[k] / det;
        const double b1 = t * st.rho_x[k] / st.rho[k], b2 = t * st.rho_y[k] / st.rho[k];
        // slot 3 (di+1) + (dj+1)
        c[0][k] = a12 * i2hxy;                 // (-1,-1)
        c[1][k] = a11 * ihx2 - b1 * i2hx;      // (-1, 0)
        c[2][k] = -a12 * i2hxy;                // (-1,+1)
        c[3][k] = a22 * ihy2 - b2 * i2hy;      // ( 0,-1)
        c[4][k] = -2.0 * (a11 * ihx2 + a22 * ihy2);
        c[5][k] = a22 * ihy2 + b2 * i2hy;      // ( 0,+1)
        c[6][k] = -a12 * i2hxy;                // (+1,-1)
        c[7][k] = a11 * ihx2 + b1 * i2hx;      // (+1, 0)
        c[8][k] = a12 * i2hxy;                 // (+1,+1)
    }
    L.fold();
}

void MADiscretization::set_base(const std::vector<double>& phi_ref) {
    const std::size_t n = grid_.size();
    if (phi_ref.empty()) {
        for (auto& b : base_) b.clear();
        return;
    }
    if (phi_ref.size() != n) throw std::invalid_argument("set_base: size does not match the grid");
    for (auto& b : base_) b.resize(n);
    grid_derivatives(grid_, phi_ref.data(), base_[0].data(), base_[1].data(), base_[2].data(),
                     base_[3].data(), base_[4].data());
}

double MADiscretization::max_admissible_step(const MAState& st, const double* delta) const {
    const std::size_t n = grid_.size();
    std::vector<double> dx(n), dy(n), d11(n), d12(n), d22(n);
    grid_derivatives(grid_, delta, dx.data(), dy.data(), d11.data(), d12.data(), d22.data());
    double amax = std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(static) reduction(min : amax) if (n > 65536)
    for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
        double a = std::numeric_limits<double>::infinity();
        if (d11[k] < 0.0) a = std::min(a, -st.j11[k] / d11[k]);
        const double det0 = st.j11[k] * st.j22[k] - st.j12[k] * st.j12[k];
        const double c1 = st.j11[k] * d22[k] + st.j22[k] * d11[k] - 2.0 * st.j12[k] * d12[k];
        const double c2 = d11[k] * d22[k] - d12[k] * d12[k];
        // smallest positive root of det0 + c1 a + c2 a^2 (det0 > 0)
        if (std::fabs(c2) < 1e-300) {
            if (c1 < 0.0) a = std::min(a, -det0 / c1);
        } else {
            const double disc = c1 * c1 - 4.0 * c2 * det0;
            if (disc >= 0.0) {
                const double sq = std::sqrt(disc);
                const double q = -0.5 * (c1 + (c1 >= 0 ? sq : -sq));
                const double r1 = q / c2, r2 = q != 0.0 ? det0 / q : -1.0;
                if (r1 > 0.0) a = std::min(a, r1);
                if (r2 > 0.0) a = std::min(a, r2);
            }
        }
        amax = std::min(amax, a);
    }
    return amax;
}

}  // namespace otmesh
