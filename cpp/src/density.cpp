#include "otmesh/density.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace otmesh {
namespace {

constexpr std::ptrdiff_t kParallelMin = 1 << 14;  // below this, threads cost more than they save

/// sech^2(z) and tanh(z) without overflow.
inline void sech2_tanh(double z, double& s2, double& t) {
    t = std::tanh(z);
    const double az = std::fabs(z);
    if (az > 300.0) {
        s2 = 0.0;
    } else {
        const double c = std::cosh(z);
        s2 = 1.0 / (c * c);
    }
}

void require_finite(double v, const char* what) {
    if (!std::isfinite(v)) throw std::invalid_argument(std::string(what) + " must be finite");
}

}  // namespace

ConstantDensity::ConstantDensity(double value) : value_(value) {
    if (!(value > 0.0) || !std::isfinite(value))
        throw std::invalid_argument("a constant density must be finite and > 0");
}

void ConstantDensity::evaluate(std::size_t n, const double*, const double*, double* rho,
                               double* rho_x, double* rho_y) const {
    for (std::size_t k = 0; k < n; ++k) rho[k] = value_;
    if (rho_x && rho_y)
        for (std::size_t k = 0; k < n; ++k) rho_x[k] = rho_y[k] = 0.0;
}

RingDensity::RingDensity(double alpha1, double alpha2, double a, double cx, double cy)
    : alpha1_(alpha1), alpha2_(alpha2), a2_(a * a), cx_(cx), cy_(cy) {
    for (double v : {alpha1, alpha2, a, cx, cy}) require_finite(v, "ring parameters");
    if (!(alpha1 > -1.0)) throw std::invalid_argument("ring: alpha1 must be > -1 so that rho > 0");
    if (!(alpha2 >= 0.0)) throw std::invalid_argument("ring: alpha2 must be >= 0");
}

void RingDensity::evaluate(std::size_t n, const double* x, const double* y, double* rho,
                           double* rho_x, double* rho_y) const {
    const bool grad = rho_x && rho_y;
#pragma omp parallel for schedule(static) if (std::ptrdiff_t(n) > kParallelMin)
    for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
        const double dx = x[k] - cx_, dy = y[k] - cy_;
        double s2, t;
        sech2_tanh(alpha2_ * (dx * dx + dy * dy - a2_), s2, t);
        rho[k] = 1.0 + alpha1_ * s2;
        if (grad) {
            const double d = -4.0 * alpha1_ * alpha2_ * s2 * t;  // d rho / d(R^2) times 2
            rho_x[k] = d * dx;
            rho_y[k] = d * dy;
        }
    }
}

FrontDensity::FrontDensity(double alpha, double beta, double p, double q, double offset,
                           bool periodic)
    : alpha_(alpha), beta_(beta), p_(p), q_(q), offset_(offset), periodic_(periodic) {
    for (double v : {alpha, beta, p, q, offset}) require_finite(v, "front parameters");
    if (!(alpha > -1.0)) throw std::invalid_argument("front: alpha must be > -1 so that rho > 0");
    if (!(beta > 0.0)) throw std::invalid_argument("front: beta must be > 0");
    // sech^2(z) < 4 exp(-2|z|) < 1e-17 once |z| > 20: images further than 20 / beta are dropped.
    half_width_ = int(std::ceil(20.0 / beta + 0.5));
    if (periodic && half_width_ > 100000)
        throw std::invalid_argument("front: beta too small for a periodic sum");
}

void FrontDensity::evaluate(std::size_t n, const double* x, const double* y, double* rho,
                            double* rho_x, double* rho_y) const {
    const bool grad = rho_x && rho_y;
#pragma omp parallel for schedule(static) if (std::ptrdiff_t(n) > kParallelMin)
    for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
        double s = p_ * x[k] + q_ * y[k] - offset_;
        double f = 0.0, df = 0.0;  // sum of sech^2 and of its derivative in s
        if (periodic_) {
            s -= std::nearbyint(s);
            for (int m = -half_width_; m <= half_width_; ++m) {
                double s2, t;
                sech2_tanh(beta_ * (s - m), s2, t);
                f += s2;
                df += -2.0 * beta_ * s2 * t;
            }
        } else {
            double s2, t;
            sech2_tanh(beta_ * s, s2, t);
            f = s2;
            df = -2.0 * beta_ * s2 * t;
        }
        rho[k] = 1.0 + alpha_ * f;
        if (grad) {
            rho_x[k] = alpha_ * df * p_;
            rho_y[k] = alpha_ * df * q_;
        }
    }
}

ProductDensity::ProductDensity(DensityPtr first, DensityPtr second)
    : first_(std::move(first)), second_(std::move(second)) {
    if (!first_ || !second_) throw std::invalid_argument("product: both densities are required");
}

void ProductDensity::evaluate(std::size_t n, const double* x, const double* y, double* rho,
                              double* rho_x, double* rho_y) const {
    const bool grad = rho_x && rho_y;
    std::vector<double> r2(n), gx2(grad ? n : 0), gy2(grad ? n : 0);
    first_->evaluate(n, x, y, rho, rho_x, rho_y);
    second_->evaluate(n, x, y, r2.data(), grad ? gx2.data() : nullptr,
                      grad ? gy2.data() : nullptr);
    for (std::size_t k = 0; k < n; ++k) {
        if (grad) {
            rho_x[k] = rho_x[k] * r2[k] + rho[k] * gx2[k];
            rho_y[k] = rho_y[k] * r2[k] + rho[k] * gy2[k];
        }
        rho[k] *= r2[k];
    }
}

SinusoidDensity::SinusoidDensity(double alpha1, double alpha2, double amplitude, double period,
                                 double shift, double y0)
    : alpha1_(alpha1), alpha2_(alpha2), amplitude_(amplitude), k_(0.0), shift_(shift), y0_(y0) {
    for (double v : {alpha1, alpha2, amplitude, period, shift, y0})
        require_finite(v, "sinusoid parameters");
    if (!(alpha1 > -1.0)) throw std::invalid_argument("sinusoid: alpha1 must be > -1");
    if (!(alpha2 >= 0.0)) throw std::invalid_argument("sinusoid: alpha2 must be >= 0");
    if (!(period > 0.0)) throw std::invalid_argument("sinusoid: period must be > 0");
    k_ = 2.0 * M_PI / period;
}

void SinusoidDensity::evaluate(std::size_t n, const double* x, const double* y, double* rho,
                               double* rho_x, double* rho_y) const {
    const bool grad = rho_x && rho_y;
#pragma omp parallel for schedule(static) if (std::ptrdiff_t(n) > kParallelMin)
    for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
        const double ph = k_ * (x[k] - shift_);
        const double psi = y[k] - y0_ - amplitude_ * std::sin(ph);
        double s2, t;
        sech2_tanh(alpha2_ * psi, s2, t);
        rho[k] = 1.0 + alpha1_ * s2;
        if (grad) {
            const double d = -2.0 * alpha1_ * alpha2_ * s2 * t;  // d rho / d Psi
            rho_x[k] = d * (-amplitude_ * k_ * std::cos(ph));
            rho_y[k] = d;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Sampled density: Keys cubic convolution of log(rho) on a padded copy of the samples.

SampledDensity::SampledDensity(std::vector<double> values, int nx, int ny, double x0, double x1,
                               double y0, double y1, bool periodic_x, bool periodic_y)
    : nx_(nx), ny_(ny), x0_(x0), y0_(y0), px_(periodic_x), py_(periodic_y) {
    if (nx < 3 || ny < 3) throw std::invalid_argument("sampled: need at least 3 x 3 samples");
    if (values.size() != std::size_t(nx) * std::size_t(ny))
        throw std::invalid_argument("sampled: values size does not match nx * ny");
    if (!(x1 > x0) || !(y1 > y0)) throw std::invalid_argument("sampled: empty domain");
    for (double v : values)
        if (!(v > 0.0) || !std::isfinite(v))
            throw std::invalid_argument("sampled: every value must be finite and > 0");
    lx_ = x1 - x0;
    ly_ = y1 - y0;
    hx_ = lx_ / (nx - 1);
    hy_ = ly_ / (ny - 1);
    const int NX = nx + 2, NY = ny + 2;
    logv_.assign(std::size_t(NX) * NY, 0.0);
    auto L = [&](int i, int j) -> double& { return logv_[std::size_t(i + 1) * NY + (j + 1)]; };
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) L(i, j) = std::log(values[std::size_t(i) * ny + j]);
    // ghost columns (j = -1, ny) then ghost rows (i = -1, nx), corners included by the second pass
    for (int i = 0; i < nx; ++i) {
        if (py_) {
            L(i, -1) = L(i, ny - 2);
            L(i, ny) = L(i, 1);
        } else {
            L(i, -1) = 3 * L(i, 0) - 3 * L(i, 1) + L(i, 2);
            L(i, ny) = 3 * L(i, ny - 1) - 3 * L(i, ny - 2) + L(i, ny - 3);
        }
    }
    for (int j = -1; j <= ny; ++j) {
        if (px_) {
            L(-1, j) = L(nx - 2, j);
            L(nx, j) = L(1, j);
        } else {
            L(-1, j) = 3 * L(0, j) - 3 * L(1, j) + L(2, j);
            L(nx, j) = 3 * L(nx - 1, j) - 3 * L(nx - 2, j) + L(nx - 3, j);
        }
    }
}

double SampledDensity::at(int i, int j) const {
    return logv_[std::size_t(i + 1) * std::size_t(ny_ + 2) + std::size_t(j + 1)];
}

namespace {
/// Keys (a = -1/2) weights of the nodes k-1, k, k+1, k+2 at fraction t in [0, 1], and their
/// derivatives in t.
inline void keys_weights(double t, double w[4], double dw[4]) {
    const double t2 = t * t, t3 = t2 * t;
    w[0] = 0.5 * (-t3 + 2 * t2 - t);
    w[1] = 0.5 * (3 * t3 - 5 * t2 + 2);
    w[2] = 0.5 * (-3 * t3 + 4 * t2 + t);
    w[3] = 0.5 * (t3 - t2);
    dw[0] = 0.5 * (-3 * t2 + 4 * t - 1);
    dw[1] = 0.5 * (9 * t2 - 10 * t);
    dw[2] = 0.5 * (-9 * t2 + 8 * t + 1);
    dw[3] = 0.5 * (3 * t2 - 2 * t);
}

/// Cell index and fraction of coordinate u on an axis of n samples, spacing h, start lo.
inline void locate(double u, double lo, double len, double h, int n, bool periodic, int& k,
                   double& t) {
    double s = u - lo;
    if (periodic) {
        s -= len * std::floor(s / len);
    } else {
        s = std::min(std::max(s, 0.0), len);
    }
    double q = s / h;
    k = int(std::floor(q));
    if (k > n - 2) k = n - 2;
    if (k < 0) k = 0;
    t = q - k;
}
}  // namespace

void SampledDensity::evaluate(std::size_t n, const double* x, const double* y, double* rho,
                              double* rho_x, double* rho_y) const {
    const bool grad = rho_x && rho_y;
#pragma omp parallel for schedule(static) if (std::ptrdiff_t(n) > kParallelMin)
    for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
        int ix, iy;
        double tx, ty, wx[4], dwx[4], wy[4], dwy[4];
        locate(x[k], x0_, lx_, hx_, nx_, px_, ix, tx);
        locate(y[k], y0_, ly_, hy_, ny_, py_, iy, ty);
        keys_weights(tx, wx, dwx);
        keys_weights(ty, wy, dwy);
        double v = 0, vx = 0, vy = 0;
        for (int a = 0; a < 4; ++a) {
            double row = 0, rowy = 0;
            for (int b = 0; b < 4; ++b) {
                const double f = at(ix - 1 + a, iy - 1 + b);
                row += wy[b] * f;
                rowy += dwy[b] * f;
            }
            v += wx[a] * row;
            vx += dwx[a] * row;
            vy += wx[a] * rowy;
        }
        const double r = std::exp(v);
        rho[k] = r;
        if (grad) {
            rho_x[k] = r * vx / hx_;
            rho_y[k] = r * vy / hy_;
        }
    }
}

}  // namespace otmesh
