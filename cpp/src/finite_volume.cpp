#include "otmesh/finite_volume.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace otmesh {
namespace {

/// sqrt(x^2 + y^2): the mesh's lengths are far from overflow, and std::hypot is slow.
inline double norm2(double x, double y) { return std::sqrt(x * x + y * y); }

/// Signed area of the quadrilateral (p0, p1, p2, p3) (counter-clockwise positive).
inline double quad_area(double x0, double y0, double x1, double y1, double x2, double y2, double x3, double y3) {
    return 0.5 * ((x2 - x0) * (y3 - y1) - (x3 - x1) * (y2 - y0));
}

}  // namespace

MovingFV::MovingFV(int ncx, int ncy, FVOptions options) : ncx_(ncx), ncy_(ncy), opt_(options) {
    if (ncx < 1 || ncy < 1) throw std::invalid_argument("MovingFV: need at least one cell per axis");
    if (!(opt_.mu >= 0.0) || !std::isfinite(opt_.mu)) throw std::invalid_argument("MovingFV: mu must be >= 0");
    if (!(opt_.cfl > 0.0 && opt_.cfl <= 1.0)) throw std::invalid_argument("MovingFV: cfl must be in (0, 1]");
    if (!(opt_.remap_fraction > 0.0 && opt_.remap_fraction < 1.0))
        throw std::invalid_argument("MovingFV: remap_fraction must be in (0, 1)");
    const std::size_t nn = std::size_t(ncx + 1) * (ncy + 1), nc = std::size_t(ncx) * ncy;
    X_.assign(nn, 0.0);
    Y_.assign(nn, 0.0);
    u_.assign(nc, 0.0);
    for (int i = 0; i <= ncx; ++i)
        for (int j = 0; j <= ncy; ++j) {
            X_[node(i, j)] = double(i) / ncx;
            Y_[node(i, j)] = double(j) / ncy;
        }
    geometry(X_.data(), Y_.data(), area_, cx_, cy_);
}

void MovingFV::geometry(const double* X, const double* Y, std::vector<double>& area, std::vector<double>& cx,
                        std::vector<double>& cy) const {
    const std::size_t nc = std::size_t(ncx_) * ncy_;
    area.resize(nc);
    cx.resize(nc);
    cy.resize(nc);
    for (int i = 0; i < ncx_; ++i)
        for (int j = 0; j < ncy_; ++j) {
            const std::size_t a = node(i, j), b = node(i + 1, j), c = node(i + 1, j + 1), d = node(i, j + 1);
            const double A1 = 0.5 * ((X[b] - X[a]) * (Y[c] - Y[a]) - (X[c] - X[a]) * (Y[b] - Y[a]));
            const double A2 = 0.5 * ((X[c] - X[a]) * (Y[d] - Y[a]) - (X[d] - X[a]) * (Y[c] - Y[a]));
            const std::size_t k = cell(i, j);
            area[k] = quad_area(X[a], Y[a], X[b], Y[b], X[c], Y[c], X[d], Y[d]);
            const double At = A1 + A2;
            cx[k] = (A1 * (X[a] + X[b] + X[c]) + A2 * (X[a] + X[c] + X[d])) / (3.0 * At);
            cy[k] = (A1 * (Y[a] + Y[b] + Y[c]) + A2 * (Y[a] + Y[c] + Y[d])) / (3.0 * At);
        }
}

void MovingFV::set_mesh(const double* X, const double* Y) {
    std::vector<double> area, cx, cy;
    geometry(X, Y, area, cx, cy);
    for (std::size_t k = 0; k < area.size(); ++k)
        if (!(area[k] > 0.0)) {
            std::ostringstream msg;
            msg << "MovingFV: cell " << k / ncy_ << "," << k % ncy_ << " has area " << area[k]
                << " (the mesh is tangled)";
            throw std::domain_error(msg.str());
        }
    X_.assign(X, X + X_.size());
    Y_.assign(Y, Y + Y_.size());
    cached_dt_ = -1.0;
    area_ = std::move(area);
    cx_ = std::move(cx);
    cy_ = std::move(cy);
}

void MovingFV::set_state(const double* u) {
    for (std::size_t k = 0; k < u_.size(); ++k)
        if (!std::isfinite(u[k])) throw std::invalid_argument("MovingFV: the state must be finite");
    u_.assign(u, u + u_.size());
    cached_dt_ = -1.0;
}

double MovingFV::mass() const {
    double m = 0.0;
    for (std::size_t k = 0; k < u_.size(); ++k) m += u_[k] * area_[k];
    return m;
}

void MovingFV::gradients(const std::vector<double>& u, std::vector<double>& gx, std::vector<double>& gy,
                         std::vector<double>* lx, std::vector<double>* ly) const {
    const std::size_t nc = u.size();
    gx.assign(nc, 0.0);
    gy.assign(nc, 0.0);
    if (lx) lx->assign(nc, 0.0), ly->assign(nc, 0.0);
    const int di[4] = {-1, 1, 0, 0}, dj[4] = {0, 0, -1, 1};
#pragma omp parallel for schedule(static) if (ncx_ * ncy_ > 4096)
    for (int i = 0; i < ncx_; ++i)
        for (int j = 0; j < ncy_; ++j) {
            const std::size_t k = cell(i, j);
            double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0, lo = u[k], hi = u[k];
            for (int q = 0; q < 4; ++q) {
                const int a = i + di[q], b = j + dj[q];
                if (a < 0 || a >= ncx_ || b < 0 || b >= ncy_) continue;
                const std::size_t n = cell(a, b);
                const double dx = cx_[n] - cx_[k], dy = cy_[n] - cy_[k], du = u[n] - u[k];
                const double w = 1.0 / (dx * dx + dy * dy);
                a11 += w * dx * dx;
                a12 += w * dx * dy;
                a22 += w * dy * dy;
                b1 += w * dx * du;
                b2 += w * dy * du;
                lo = std::min(lo, u[n]);
                hi = std::max(hi, u[n]);
            }
            const double det = a11 * a22 - a12 * a12;
            if (!(det > 1e-14 * (a11 * a22))) continue;  // degenerate stencil: first order here
            const double g1 = (a22 * b1 - a12 * b2) / det, g2 = (a11 * b2 - a12 * b1) / det;
            gx[k] = g1;
            gy[k] = g2;
            if (!lx) continue;
            // Barth-Jespersen: the reconstruction at the four face midpoints stays in [lo, hi]
            const std::size_t p[4] = {node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)};
            double phi = 1.0;
            for (int q = 0; q < 4; ++q) {
                const std::size_t s0 = p[q], t0 = p[(q + 1) % 4];
                const double mx = 0.5 * (X_[s0] + X_[t0]) - cx_[k], my = 0.5 * (Y_[s0] + Y_[t0]) - cy_[k];
                const double d = g1 * mx + g2 * my;
                if (d > 0)
                    phi = std::min(phi, (hi - u[k]) / d);
                else if (d < 0)
                    phi = std::min(phi, (lo - u[k]) / d);
            }
            phi = std::max(phi, 0.0);
            (*lx)[k] = phi * g1;
            (*ly)[k] = phi * g2;
        }
}

void MovingFV::bounds(const std::vector<double>& u, std::vector<double>& lo, std::vector<double>& hi) const {
    lo = u;
    hi = u;
#pragma omp parallel for schedule(static) if (ncx_ * ncy_ > 4096)
    for (int i = 0; i < ncx_; ++i)
        for (int j = 0; j < ncy_; ++j) {
            const std::size_t k = cell(i, j);
            for (int a = std::max(i - 1, 0); a <= std::min(i + 1, ncx_ - 1); ++a)
                for (int b = std::max(j - 1, 0); b <= std::min(j + 1, ncy_ - 1); ++b) {
                    lo[k] = std::min(lo[k], u[cell(a, b)]);
                    hi[k] = std::max(hi[k], u[cell(a, b)]);
                }
        }
}

void MovingFV::limit_and_apply(std::vector<double>& m, const std::vector<double>& area_new,
                               const std::vector<double>& lo, const std::vector<double>& hi,
                               const std::vector<double>& Ax, const std::vector<double>& Ay) const {
    // Zalesak's limiter on antidiffusive face masses A (from the L cell to the R cell)
    const std::size_t nc = m.size();
    std::vector<double> Pp(nc, 0.0), Pm(nc, 0.0), Rp(nc, 1.0), Rm(nc, 1.0);
    auto gain = [&](std::size_t k, double v) {
        if (v > 0)
            Pp[k] += v;
        else
            Pm[k] += v;
    };
    for (int i = 1; i < ncx_; ++i)
        for (int j = 0; j < ncy_; ++j) {
            const double A = Ax[std::size_t(i) * ncy_ + j];
            gain(cell(i - 1, j), -A);
            gain(cell(i, j), A);
        }
    for (int i = 0; i < ncx_; ++i)
        for (int j = 1; j < ncy_; ++j) {
            const double A = Ay[std::size_t(i) * (ncy_ + 1) + j];
            gain(cell(i, j - 1), -A);
            gain(cell(i, j), A);
        }
    for (std::size_t k = 0; k < nc; ++k) {
        const double Qp = std::max(0.0, hi[k] * area_new[k] - m[k]);
        const double Qm = std::min(0.0, lo[k] * area_new[k] - m[k]);
        if (Pp[k] > 0) Rp[k] = std::min(1.0, Qp / Pp[k]);
        if (Pm[k] < 0) Rm[k] = std::min(1.0, Qm / Pm[k]);
    }
    auto alpha = [&](std::size_t L, std::size_t R, double A) {
        return A > 0 ? std::min(Rp[R], Rm[L]) : std::min(Rp[L], Rm[R]);
    };
    for (int i = 1; i < ncx_; ++i)
        for (int j = 0; j < ncy_; ++j) {
            const double A = Ax[std::size_t(i) * ncy_ + j];
            const std::size_t L = cell(i - 1, j), R = cell(i, j);
            const double f = alpha(L, R, A) * A;
            m[L] -= f;
            m[R] += f;
        }
    for (int i = 0; i < ncx_; ++i)
        for (int j = 1; j < ncy_; ++j) {
            const double A = Ay[std::size_t(i) * (ncy_ + 1) + j];
            const std::size_t L = cell(i, j - 1), R = cell(i, j);
            const double f = alpha(L, R, A) * A;
            m[L] -= f;
            m[R] += f;
        }
}

void MovingFV::ensure_table() const {
    const double lo = *std::min_element(u_.begin(), u_.end()), hi = *std::max_element(u_.begin(), u_.end());
    if (flux_.t_f.empty() || lo < flux_.t_lo || hi > flux_.t_hi) {
        flux_ = opt_.flux;
        const double pad = 0.05 * std::max(hi - lo, 1e-3);
        flux_.tabulate(lo - pad, hi + pad);
    }
}

double MovingFV::max_dt() const {
    // The first-order update is u_K + dt/|K| sum_faces c_e (u_N - u_K) with 0 <= c_e <= lambda_e |e|
    // (the boundary terms cancel: the wall flux uses u_K itself), so it is monotone when
    // dt sum lambda_e |e| <= |K|. lambda_e bounds |F'(u) . n| over the range of the 3 x 3
    // neighbourhoods of both cells: both SSP stages' inputs stay in that range (they are
    // flux-corrected to their neighbourhood's bounds), so the bound holds for the whole step.
    if (cached_dt_ > 0.0) return cached_dt_;
    ensure_table();
    std::vector<double> lo, hi;
    bounds(u_, lo, hi);
    std::vector<double> s(u_.size(), 0.0);
    for (int i = 1; i < ncx_; ++i)
        for (int j = 0; j < ncy_; ++j) {
            const std::size_t a = node(i, j), b = node(i, j + 1), L = cell(i - 1, j), R = cell(i, j);
            const double nx = Y_[b] - Y_[a], ny = -(X_[b] - X_[a]), len = norm2(nx, ny);
            const double lam = flux_.max_speed(std::min(lo[L], lo[R]), std::max(hi[L], hi[R]), nx / len, ny / len);
            s[L] += lam * len;
            s[R] += lam * len;
        }
    for (int i = 0; i < ncx_; ++i)
        for (int j = 1; j < ncy_; ++j) {
            const std::size_t a = node(i, j), b = node(i + 1, j), L = cell(i, j - 1), R = cell(i, j);
            const double nx = -(Y_[b] - Y_[a]), ny = X_[b] - X_[a], len = norm2(nx, ny);
            const double lam = flux_.max_speed(std::min(lo[L], lo[R]), std::max(hi[L], hi[R]), nx / len, ny / len);
            s[L] += lam * len;
            s[R] += lam * len;
        }
    double dt = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < s.size(); ++k)
        if (s[k] > 0) dt = std::min(dt, area_[k] / s[k]);
    cached_dt_ = opt_.cfl * dt;
    return cached_dt_;
}

double MovingFV::euler_stage(const std::vector<double>& u, double dt, std::vector<double>& out) const {
    const ScalarFlux& F = flux_;
    const double mu = opt_.mu;
    const bool ho = opt_.second_order;
    std::vector<double> hx, hy, gx, gy;  // raw and limited gradients
    gradients(u, hx, hy, &gx, &gy);
    const std::size_t nc = u.size();
    std::vector<double> m(nc);
    for (std::size_t k = 0; k < nc; ++k) m[k] = u[k] * area_[k];
    std::vector<double> Ax(std::size_t(ncx_ + 1) * ncy_, 0.0), Ay(std::size_t(ncx_) * (ncy_ + 1), 0.0);
    double boundary = 0.0;
    // one face: nodes a -> b, normal nA (length |e|) from L to R; returns (low, high) masses L -> R
    auto face = [&](std::size_t L, std::size_t R, std::size_t a, std::size_t b, double nAx, double nAy, double& low,
                    double& high) {
        const double len = norm2(nAx, nAy), nx = nAx / len, ny = nAy / len;
        const double uL = u[L], uR = u[R];
        double fL, gL, fR, gR;
        F.eval(uL, fL, gL);
        F.eval(uR, fR, gR);
        const double lam = F.max_speed(uL, uR, nx, ny);
        const double dx = cx_[R] - cx_[L], dy = cy_[R] - cy_[L], d = norm2(dx, dy);
        low = dt * len * (0.5 * ((fL + fR) * nx + (gL + gR) * ny) - 0.5 * lam * (uR - uL));
        // the two-point part of diffusion, mu |e| (uR - uL) / d, is implicit (diffuse()); only
        // the non-orthogonal correction of the consistent face gradient is explicit, below
        if (!ho) {
            high = low;
            return;
        }
        const double mx = 0.5 * (X_[a] + X_[b]), my = 0.5 * (Y_[a] + Y_[b]);
        const double uLf = uL + gx[L] * (mx - cx_[L]) + gy[L] * (my - cy_[L]);
        const double uRf = uR + gx[R] * (mx - cx_[R]) + gy[R] * (my - cy_[R]);
        F.eval(uLf, fL, gL);
        F.eval(uRf, fR, gR);
        const double lamh = F.max_speed(uLf, uRf, nx, ny);
        high = dt * len * (0.5 * ((fL + fR) * nx + (gL + gR) * ny) - 0.5 * lamh * (uRf - uLf));
        if (mu > 0) {
            const double ex = dx / d, ey = dy / d;
            double gfx = 0.5 * (hx[L] + hx[R]), gfy = 0.5 * (hy[L] + hy[R]);
            const double corr = (uR - uL) / d - (gfx * ex + gfy * ey);
            gfx += corr * ex;
            gfy += corr * ey;
            high -= dt * mu * (gfx * nAx + gfy * nAy - len * (uR - uL) / d);
        }
    };
    auto wall = [&](std::size_t K, double nOx, double nOy) {  // outward normal (length |e|)
        double f, g;
        F.eval(u[K], f, g);
        const double out_mass = dt * (f * nOx + g * nOy);
        m[K] -= out_mass;
        boundary += out_mass;
    };
    std::vector<double> Lx(Ax.size(), 0.0), Ly(Ay.size(), 0.0);  // low-order face masses
#pragma omp parallel for schedule(static) if (ncx_ * ncy_ > 4096)
    for (int i = 1; i < ncx_; ++i)
        for (int j = 0; j < ncy_; ++j) {
            const std::size_t a = node(i, j), b = node(i, j + 1), f = std::size_t(i) * ncy_ + j;
            double lo, hi;
            face(cell(i - 1, j), cell(i, j), a, b, Y_[b] - Y_[a], -(X_[b] - X_[a]), lo, hi);
            Lx[f] = lo;
            Ax[f] = hi - lo;
        }
#pragma omp parallel for schedule(static) if (ncx_ * ncy_ > 4096)
    for (int i = 0; i < ncx_; ++i)
        for (int j = 1; j < ncy_; ++j) {
            const std::size_t a = node(i, j), b = node(i + 1, j), f = std::size_t(i) * (ncy_ + 1) + j;
            double lo, hi;
            face(cell(i, j - 1), cell(i, j), a, b, -(Y_[b] - Y_[a]), X_[b] - X_[a], lo, hi);
            Ly[f] = lo;
            Ay[f] = hi - lo;
        }
    for (int i = 0; i <= ncx_; ++i)
        for (int j = 0; j < ncy_; ++j) {
            const std::size_t a = node(i, j), b = node(i, j + 1), f = std::size_t(i) * ncy_ + j;
            const double nAx = Y_[b] - Y_[a], nAy = -(X_[b] - X_[a]);
            if (i == 0) {
                wall(cell(0, j), -nAx, -nAy);
            } else if (i == ncx_) {
                wall(cell(ncx_ - 1, j), nAx, nAy);
            } else {
                m[cell(i - 1, j)] -= Lx[f];
                m[cell(i, j)] += Lx[f];
            }
        }
    for (int i = 0; i < ncx_; ++i)
        for (int j = 0; j <= ncy_; ++j) {
            const std::size_t a = node(i, j), b = node(i + 1, j), f = std::size_t(i) * (ncy_ + 1) + j;
            const double nAx = -(Y_[b] - Y_[a]), nAy = X_[b] - X_[a];
            if (j == 0) {
                wall(cell(i, 0), -nAx, -nAy);
            } else if (j == ncy_) {
                wall(cell(i, ncy_ - 1), nAx, nAy);
            } else {
                m[cell(i, j - 1)] -= Ly[f];
                m[cell(i, j)] += Ly[f];
            }
        }
    if (ho) {
        std::vector<double> lo, hi;
        bounds(u, lo, hi);
        limit_and_apply(m, area_, lo, hi, Ax, Ay);
    }
    out.resize(nc);
    for (std::size_t k = 0; k < nc; ++k) out[k] = m[k] / area_[k];
    return boundary;
}

FVStepInfo MovingFV::step(double dt) {
    FVStepInfo info;
    info.max_dt = max_dt();
    if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("MovingFV: dt must be finite and > 0");
    if (dt > info.max_dt * (1.0 + 1e-12)) {
        std::ostringstream msg;
        msg << "MovingFV: dt = " << dt << " exceeds the step bound max_dt = " << info.max_dt << " (CFL " << opt_.cfl
            << " of the monotone first-order scheme on this mesh)";
        throw std::domain_error(msg.str());
    }
    std::vector<double> u1, u2;
    const double b1 = euler_stage(u_, dt, u1);
    const double b2 = euler_stage(u1, dt, u2);
    for (std::size_t k = 0; k < u_.size(); ++k) u_[k] = 0.5 * (u_[k] + u2[k]);
    if (opt_.mu > 0) diffuse(dt);
    cached_dt_ = -1.0;
    info.dt = dt;
    info.boundary_mass = 0.5 * (b1 + b2);
    outflow_ += info.boundary_mass;
    info.min_u = *std::min_element(u_.begin(), u_.end());
    info.max_u = *std::max_element(u_.begin(), u_.end());
    return info;
}

int MovingFV::remap(const double* Xn, const double* Yn) {
    {
        std::vector<double> a, cx, cy;
        geometry(Xn, Yn, a, cx, cy);
        for (std::size_t k = 0; k < a.size(); ++k)
            if (!(a[k] > 0.0)) {
                std::ostringstream msg;
                msg << "MovingFV: the new mesh has cell " << k / ncy_ << "," << k % ncy_ << " of area " << a[k];
                throw std::domain_error(msg.str());
            }
    }
    const std::size_t nn = X_.size(), nc = u_.size();
    const std::vector<double> X0 = X_, Y0 = Y_;
    // swept area of each interior face over the whole motion, as loss of the losing cell
    auto swept = [&](const double* Xa, const double* Ya, const double* Xb, const double* Yb, std::vector<double>& sx,
                     std::vector<double>& sy) {
        sx.assign(std::size_t(ncx_ + 1) * ncy_, 0.0);
        sy.assign(std::size_t(ncx_) * (ncy_ + 1), 0.0);
        for (int i = 1; i < ncx_; ++i)
            for (int j = 0; j < ncy_; ++j) {
                const std::size_t a = node(i, j), b = node(i, j + 1);
                // x-face: a -> b along +eta, normal to the right; swept area in +n is -S
                sx[std::size_t(i) * ncy_ + j] = -quad_area(Xa[a], Ya[a], Xa[b], Ya[b], Xb[b], Yb[b], Xb[a], Yb[a]);
            }
        for (int i = 0; i < ncx_; ++i)
            for (int j = 1; j < ncy_; ++j) {
                const std::size_t a = node(i, j), b = node(i + 1, j);
                sy[std::size_t(i) * (ncy_ + 1) + j] = quad_area(Xa[a], Ya[a], Xa[b], Ya[b], Xb[b], Yb[b], Xb[a], Yb[a]);
            }
    };
    std::vector<double> sx, sy;
    swept(X0.data(), Y0.data(), Xn, Yn, sx, sy);
    std::vector<double> loss(nc, 0.0);  // area each cell gives away
    for (int i = 1; i < ncx_; ++i)
        for (int j = 0; j < ncy_; ++j) {
            const double s = sx[std::size_t(i) * ncy_ + j];  // L gains s, R loses s
            if (s > 0)
                loss[cell(i, j)] += s;
            else
                loss[cell(i - 1, j)] -= s;
        }
    for (int i = 0; i < ncx_; ++i)
        for (int j = 1; j < ncy_; ++j) {
            const double s = sy[std::size_t(i) * (ncy_ + 1) + j];
            if (s > 0)
                loss[cell(i, j)] += s;
            else
                loss[cell(i, j - 1)] -= s;
        }
    double worst = 0.0;
    for (std::size_t k = 0; k < nc; ++k) worst = std::max(worst, loss[k] / area_[k]);
    const int substeps = std::max(1, int(std::ceil(worst / opt_.remap_fraction)));
    std::vector<double> Xa(nn), Ya(nn), Xb(nn), Yb(nn), gx, gy, lo, hi, m(nc), an(nc), Ax, Ay;
    for (int q = 0; q < substeps; ++q) {
        const double s0 = double(q) / substeps, s1 = double(q + 1) / substeps;
        for (std::size_t p = 0; p < nn; ++p) {
            Xa[p] = X0[p] + s0 * (Xn[p] - X0[p]);
            Ya[p] = Y0[p] + s0 * (Yn[p] - Y0[p]);
            Xb[p] = q + 1 == substeps ? Xn[p] : X0[p] + s1 * (Xn[p] - X0[p]);
            Yb[p] = q + 1 == substeps ? Yn[p] : Y0[p] + s1 * (Yn[p] - Y0[p]);
        }
        X_ = Xa;
        Y_ = Ya;
        {
            std::vector<double> a_geo;
            geometry(Xa.data(), Ya.data(), a_geo, cx_, cy_);  // centroids of the substep's start mesh
        }
        {
            std::vector<double> rx, ry;
            gradients(u_, rx, ry, &gx, &gy);
        }
        bounds(u_, lo, hi);
        swept(Xa.data(), Ya.data(), Xb.data(), Yb.data(), sx, sy);
        for (std::size_t k = 0; k < nc; ++k) {
            m[k] = u_[k] * area_[k];
            an[k] = area_[k];
        }
        Ax.assign(sx.size(), 0.0);
        Ay.assign(sy.size(), 0.0);
        auto face = [&](std::size_t L, std::size_t R, double s, const std::size_t* pts, double& A) {
            // s > 0: the region (area s) passes from R to L with R's values
            const std::size_t D = s > 0 ? R : L;
            double mx = 0, my = 0;
            for (int t = 0; t < 2; ++t) {
                mx += Xa[pts[t]] + Xb[pts[t]];
                my += Ya[pts[t]] + Yb[pts[t]];
            }
            mx *= 0.25;
            my *= 0.25;
            const double urec = u_[D] + gx[D] * (mx - cx_[D]) + gy[D] * (my - cy_[D]);
            const double flow_low = -s * u_[D];  // mass L -> R
            m[L] -= flow_low;
            m[R] += flow_low;
            an[L] += s;
            an[R] -= s;
            A = opt_.second_order ? -s * urec - flow_low : 0.0;
        };
        for (int i = 1; i < ncx_; ++i)
            for (int j = 0; j < ncy_; ++j) {
                const std::size_t f = std::size_t(i) * ncy_ + j, pts[2] = {node(i, j), node(i, j + 1)};
                face(cell(i - 1, j), cell(i, j), sx[f], pts, Ax[f]);
            }
        for (int i = 0; i < ncx_; ++i)
            for (int j = 1; j < ncy_; ++j) {
                const std::size_t f = std::size_t(i) * (ncy_ + 1) + j, pts[2] = {node(i, j), node(i + 1, j)};
                face(cell(i, j - 1), cell(i, j), sy[f], pts, Ay[f]);
            }
        if (opt_.second_order) limit_and_apply(m, an, lo, hi, Ax, Ay);
        for (std::size_t k = 0; k < nc; ++k) {
            if (!(an[k] > 0.0)) throw std::runtime_error("MovingFV: remap substep produced a non-positive area");
            u_[k] = m[k] / an[k];
            area_[k] = an[k];  // the GCL area: old area plus swept areas, exactly
        }
    }
    X_.assign(Xn, Xn + nn);
    Y_.assign(Yn, Yn + nn);
    cached_dt_ = -1.0;
    std::vector<double> a_geo;
    geometry(X_.data(), Y_.data(), a_geo, cx_, cy_);
    return substeps;
}

void MovingFV::diffuse(double dt) {
    // backward Euler for the two-point flux T (u_N - u_K), T = mu |e| / d: (|K| + dt sum T) u_K -
    // dt sum T u_N = |K| u*_K. The matrix is symmetric positive definite and an M-matrix, so the
    // solution is a convex combination of u* (no new extrema). Jacobi-preconditioned CG solves it;
    // the update is then applied in flux form from that solution, so mass is conserved exactly
    // whatever the solver's residual.
    const std::size_t nc = u_.size();
    std::vector<double> Tx(std::size_t(ncx_ + 1) * ncy_, 0.0), Ty(std::size_t(ncx_) * (ncy_ + 1), 0.0);
    for (int i = 1; i < ncx_; ++i)
        for (int j = 0; j < ncy_; ++j) {
            const std::size_t a = node(i, j), b = node(i, j + 1), L = cell(i - 1, j), R = cell(i, j);
            Tx[std::size_t(i) * ncy_ + j] =
                opt_.mu * norm2(X_[b] - X_[a], Y_[b] - Y_[a]) / norm2(cx_[R] - cx_[L], cy_[R] - cy_[L]);
        }
    for (int i = 0; i < ncx_; ++i)
        for (int j = 1; j < ncy_; ++j) {
            const std::size_t a = node(i, j), b = node(i + 1, j), L = cell(i, j - 1), R = cell(i, j);
            Ty[std::size_t(i) * (ncy_ + 1) + j] =
                opt_.mu * norm2(X_[b] - X_[a], Y_[b] - Y_[a]) / norm2(cx_[R] - cx_[L], cy_[R] - cy_[L]);
        }
    // y = L v (the two-point Laplacian's flux divergence, sum T (v_K - v_N))
    auto lap = [&](const std::vector<double>& v, std::vector<double>& y) {
        std::fill(y.begin(), y.end(), 0.0);
        for (int i = 1; i < ncx_; ++i)
            for (int j = 0; j < ncy_; ++j) {
                const std::size_t L = cell(i - 1, j), R = cell(i, j);
                const double f = Tx[std::size_t(i) * ncy_ + j] * (v[L] - v[R]);
                y[L] += f;
                y[R] -= f;
            }
        for (int i = 0; i < ncx_; ++i)
            for (int j = 1; j < ncy_; ++j) {
                const std::size_t L = cell(i, j - 1), R = cell(i, j);
                const double f = Ty[std::size_t(i) * (ncy_ + 1) + j] * (v[L] - v[R]);
                y[L] += f;
                y[R] -= f;
            }
    };
    std::vector<double> diag(nc), tmp(nc);
    {
        // diagonal of L: sum of T over the faces of K
        std::fill(diag.begin(), diag.end(), 0.0);
        for (int i = 1; i < ncx_; ++i)
            for (int j = 0; j < ncy_; ++j) {
                const double T = Tx[std::size_t(i) * ncy_ + j];
                diag[cell(i - 1, j)] += T;
                diag[cell(i, j)] += T;
            }
        for (int i = 0; i < ncx_; ++i)
            for (int j = 1; j < ncy_; ++j) {
                const double T = Ty[std::size_t(i) * (ncy_ + 1) + j];
                diag[cell(i, j - 1)] += T;
                diag[cell(i, j)] += T;
            }
    }
    std::vector<double> x = u_, b(nc), r(nc), z(nc), p(nc), q(nc);
    for (std::size_t k = 0; k < nc; ++k) b[k] = area_[k] * u_[k];
    auto A = [&](const std::vector<double>& v, std::vector<double>& y) {
        lap(v, y);
        for (std::size_t k = 0; k < nc; ++k) y[k] = area_[k] * v[k] + dt * y[k];
    };
    A(x, q);
    double bnorm = 0.0, rz = 0.0;
    for (std::size_t k = 0; k < nc; ++k) {
        r[k] = b[k] - q[k];
        z[k] = r[k] / (area_[k] + dt * diag[k]);
        p[k] = z[k];
        rz += r[k] * z[k];
        bnorm = std::max(bnorm, std::fabs(b[k]));
    }
    for (int it = 0; it < 500; ++it) {
        double rmax = 0.0;
        for (double v : r) rmax = std::max(rmax, std::fabs(v));
        if (rmax <= 1e-11 * bnorm) break;  // bounds hold to ~1e-11; mass exactly (flux form)
        A(p, q);
        double pq = 0.0;
        for (std::size_t k = 0; k < nc; ++k) pq += p[k] * q[k];
        const double alpha = rz / pq;
        double rz_new = 0.0;
        for (std::size_t k = 0; k < nc; ++k) {
            x[k] += alpha * p[k];
            r[k] -= alpha * q[k];
            z[k] = r[k] / (area_[k] + dt * diag[k]);
            rz_new += r[k] * z[k];
        }
        const double beta = rz_new / rz;
        rz = rz_new;
        for (std::size_t k = 0; k < nc; ++k) p[k] = z[k] + beta * p[k];
    }
    lap(x, tmp);  // fluxes from the implicit solution, applied conservatively
    for (std::size_t k = 0; k < nc; ++k) u_[k] -= dt * tmp[k] / area_[k];
}

void MovingFV::node_gradient(double* ux, double* uy) const {
    std::vector<double> gx, gy;
    gradients(u_, gx, gy, nullptr, nullptr);
    for (int i = 0; i <= ncx_; ++i)
        for (int j = 0; j <= ncy_; ++j) {
            double sx = 0, sy = 0;
            int c = 0;
            for (int a = i - 1; a <= i; ++a)
                for (int b = j - 1; b <= j; ++b)
                    if (a >= 0 && a < ncx_ && b >= 0 && b < ncy_) {
                        sx += gx[cell(a, b)];
                        sy += gy[cell(a, b)];
                        ++c;
                    }
            ux[node(i, j)] = sx / c;
            uy[node(i, j)] = sy / c;
        }
}

}  // namespace otmesh
