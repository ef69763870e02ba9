#include "otmesh/density.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "otmesh/vector.hpp"

namespace otmesh {
namespace {

constexpr std::ptrdiff_t kParallelMin = 1 << 14;  // below this, threads cost more than they save

/// sech^2(z) and tanh(z) from one exponential, without overflow: with e = exp(-2|z|),
/// sech^2 = 4 e / (1 + e)^2 (relative accuracy everywhere) and tanh = sign(z) (1 - e) / (1 + e)
/// (absolute accuracy; near z = 0 it is small anyway).
inline void sech2_tanh(double z, double& s2, double& t) {
    const double e = std::exp(-2.0 * std::fabs(z));
    const double d = 1.0 / (1.0 + e);
    s2 = 4.0 * e * d * d;
    t = std::copysign((1.0 - e) * d, z);
}

void require_finite(double v, const char* what) {
    if (!std::isfinite(v)) throw std::invalid_argument(std::string(what) + " must be finite");
}

}  // namespace

void require_dimension(const Density& rho, int d) {
    if (rho.dim() != 0 && rho.dim() != d)
        throw std::invalid_argument("the density takes points of dimension " + std::to_string(rho.dim()) +
                                    ", the grid has " + std::to_string(d) + " axes");
}

ConstantDensity::ConstantDensity(double value) : value_(value) {
    if (!(value > 0.0) || !std::isfinite(value))
        throw std::invalid_argument("a constant density must be finite and > 0");
}

void ConstantDensity::evaluate(std::size_t n, int d, const double*, double* rho, double* grad) const {
    for (std::size_t k = 0; k < n; ++k) rho[k] = value_;
    if (grad)
        for (std::size_t k = 0; k < n * std::size_t(d); ++k) grad[k] = 0.0;
}

RingDensity::RingDensity(double alpha1, double alpha2, double a, std::vector<double> centre)
    : alpha1_(alpha1), alpha2_(alpha2), a2_(a * a), centre_(std::move(centre)) {
    for (double v : {alpha1, alpha2, a}) require_finite(v, "ring parameters");
    for (double v : centre_) require_finite(v, "ring centre");
    if (!(alpha1 > -1.0)) throw std::invalid_argument("ring: alpha1 must be > -1 so that rho > 0");
    if (!(alpha2 >= 0.0)) throw std::invalid_argument("ring: alpha2 must be >= 0");
}

namespace {
/// f(std::integral_constant<int, d>) for the dimensions the kernels are unrolled for (2, 3);
/// other dimensions run the same kernel with a runtime loop (d = 0 in the constant).
template <class F>
inline void with_dim(int d, F&& f) {
    if (d == 2)
        f(std::integral_constant<int, 2>{});
    else if (d == 3)
        f(std::integral_constant<int, 3>{});
    else
        f(std::integral_constant<int, 0>{});
}
}  // namespace

void RingDensity::evaluate(std::size_t n, int d, const double* x, double* rho, double* grad) const {
    require_dimension(*this, d);
    const std::vector<double> origin(std::size_t(d), 0.0);
    const double* c = centre_.empty() ? origin.data() : centre_.data();
    with_dim(d, [&](auto DD) {
        constexpr int DC = decltype(DD)::value;
        const int dd = DC ? DC : d;
#pragma omp parallel for schedule(static) if (std::ptrdiff_t(n) > kParallelMin)
        for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
            const double* p = x + std::size_t(k) * std::size_t(dd);
            double r2 = 0.0;
            for (int a = 0; a < dd; ++a) r2 += (p[a] - c[a]) * (p[a] - c[a]);
            double s2, t;
            sech2_tanh(alpha2_ * (r2 - a2_), s2, t);
            rho[k] = 1.0 + alpha1_ * s2;
            if (grad) {
                const double g = -4.0 * alpha1_ * alpha2_ * s2 * t;  // d rho / d(R^2) times 2
                for (int a = 0; a < dd; ++a)
                    grad[std::size_t(k) * std::size_t(dd) + std::size_t(a)] = g * (p[a] - c[a]);
            }
        }
    });
}

FrontDensity::FrontDensity(double alpha, double beta, std::vector<double> normal, double offset, bool periodic)
    : alpha_(alpha), beta_(beta), offset_(offset), normal_(std::move(normal)), periodic_(periodic) {
    for (double v : {alpha, beta, offset}) require_finite(v, "front parameters");
    for (double v : normal_) require_finite(v, "front normal");
    if (normal_.empty()) throw std::invalid_argument("front: the normal needs at least one component");
    if (!(alpha > -1.0)) throw std::invalid_argument("front: alpha must be > -1 so that rho > 0");
    if (!(beta > 0.0)) throw std::invalid_argument("front: beta must be > 0");
    // sech^2(z) < 4 exp(-2|z|) < 1e-17 once |z| > 20: images further than 20 / beta are dropped.
    half_width_ = int(std::ceil(20.0 / beta + 0.5));
    if (periodic && half_width_ > 100000) throw std::invalid_argument("front: beta too small for a periodic sum");
}

void FrontDensity::evaluate(std::size_t n, int d, const double* x, double* rho, double* grad) const {
    require_dimension(*this, d);
    const double* nv = normal_.data();
    with_dim(d, [&](auto DD) {
        constexpr int DC = decltype(DD)::value;
        const int dd = DC ? DC : d;
#pragma omp parallel for schedule(static) if (std::ptrdiff_t(n) > kParallelMin)
        for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
            const double* p = x + std::size_t(k) * std::size_t(dd);
            double s = -offset_;
            for (int a = 0; a < dd; ++a) s += nv[a] * p[a];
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
            if (grad)
                for (int a = 0; a < dd; ++a)
                    grad[std::size_t(k) * std::size_t(dd) + std::size_t(a)] = alpha_ * df * nv[a];
        }
    });
}

ProductDensity::ProductDensity(std::vector<DensityPtr> factors) : factors_(std::move(factors)) {
    if (factors_.empty()) throw std::invalid_argument("product: at least one density is required");
    for (const auto& f : factors_) {
        if (!f) throw std::invalid_argument("product: a factor is missing");
        if (f->dim() == 0) continue;
        if (dim_ != 0 && f->dim() != dim_)
            throw std::invalid_argument("product: the factors take points of different dimensions (" +
                                        std::to_string(dim_) + " and " + std::to_string(f->dim()) + ")");
        dim_ = f->dim();
    }
}

ScaledDensity::ScaledDensity(DensityPtr inner, double scale)
    : owner_(std::move(inner)), inner_(owner_.get()), scale_(scale) {
    if (!inner_) throw std::invalid_argument("ScaledDensity: no density");
    if (!(scale > 0.0) || !std::isfinite(scale)) throw std::invalid_argument("ScaledDensity: scale must be > 0");
}

ScaledDensity::ScaledDensity(const Density& inner, double scale) : inner_(&inner), scale_(scale) {
    if (!(scale > 0.0) || !std::isfinite(scale)) throw std::invalid_argument("ScaledDensity: scale must be > 0");
}

void ScaledDensity::evaluate(std::size_t n, int d, const double* x, double* rho, double* grad) const {
    if (scale_ == 1.0) return inner_->evaluate(n, d, x, rho, grad);
    const std::size_t nd = n * std::size_t(d);
    Vector xs(nd);
    for (std::size_t q = 0; q < nd; ++q) xs[q] = scale_ * x[q];
    inner_->evaluate(n, d, xs.data(), rho, grad);
    if (grad)
        for (std::size_t q = 0; q < nd; ++q) grad[q] *= scale_;
}

double box_scale(const double* widths, int d) {
    double w = 0.0;
    for (int a = 0; a < d; ++a) w = std::max(w, widths[a]);
    if (!(w > 0.0) || !std::isfinite(w)) return 1.0;
    const int e = std::ilogb(w);  // w = m 2^e, 1 <= m < 2
    return std::abs(e) <= 2 ? 1.0 : std::ldexp(1.0, e);
}

void ProductDensity::evaluate(std::size_t n, int d, const double* x, double* rho, double* grad) const {
    require_dimension(*this, d);
    const std::size_t nd = n * std::size_t(d);
    std::vector<double> r(n), g(grad ? nd : 0);
    factors_[0]->evaluate(n, d, x, rho, grad);
    for (std::size_t f = 1; f < factors_.size(); ++f) {
        factors_[f]->evaluate(n, d, x, r.data(), grad ? g.data() : nullptr);
        for (std::size_t k = 0; k < n; ++k) {
            if (grad)
                for (std::size_t a = 0; a < std::size_t(d); ++a) {
                    const std::size_t q = k * std::size_t(d) + a;
                    grad[q] = grad[q] * r[k] + rho[k] * g[q];
                }
            rho[k] *= r[k];
        }
    }
}

SinusoidDensity::SinusoidDensity(double alpha1, double alpha2, double amplitude, double period, double shift, double y0)
    : alpha1_(alpha1), alpha2_(alpha2), amplitude_(amplitude), k_(0.0), shift_(shift), y0_(y0) {
    for (double v : {alpha1, alpha2, amplitude, period, shift, y0}) require_finite(v, "sinusoid parameters");
    if (!(alpha1 > -1.0)) throw std::invalid_argument("sinusoid: alpha1 must be > -1");
    if (!(alpha2 >= 0.0)) throw std::invalid_argument("sinusoid: alpha2 must be >= 0");
    if (!(period > 0.0)) throw std::invalid_argument("sinusoid: period must be > 0");
    k_ = 2.0 * M_PI / period;
}

void SinusoidDensity::evaluate(std::size_t n, int d, const double* x, double* rho, double* grad) const {
    require_dimension(*this, d);
#pragma omp parallel for schedule(static) if (std::ptrdiff_t(n) > kParallelMin)
    for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
        const double px = x[2 * k], py = x[2 * k + 1];
        const double ph = k_ * (px - shift_);
        const double psi = py - y0_ - amplitude_ * std::sin(ph);
        double s2, t;
        sech2_tanh(alpha2_ * psi, s2, t);
        rho[k] = 1.0 + alpha1_ * s2;
        if (grad) {
            const double g = -2.0 * alpha1_ * alpha2_ * s2 * t;  // d rho / d Psi
            grad[2 * k] = g * (-amplitude_ * k_ * std::cos(ph));
            grad[2 * k + 1] = g;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Sampled density: Keys cubic convolution of log(rho) on a padded copy of the samples.

SampledDensity::SampledDensity(std::vector<double> values, std::vector<int> shape, std::vector<double> lo,
                               std::vector<double> hi, std::vector<bool> periodic)
    : shape_(std::move(shape)), lo_(std::move(lo)), periodic_(std::move(periodic)) {
    const std::size_t d = shape_.size();
    if (d < 2 || d > 3) throw std::invalid_argument("sampled: data must have 2 or 3 axes");
    if (lo_.size() != d || hi.size() != d || periodic_.size() != d)
        throw std::invalid_argument("sampled: the box and the periodic flags must have one entry per axis");
    std::size_t total = 1;
    for (std::size_t a = 0; a < d; ++a) {
        if (shape_[a] < 3) throw std::invalid_argument("sampled: need at least 3 samples per axis");
        if (!(hi[a] > lo_[a])) throw std::invalid_argument("sampled: empty box");
        total *= std::size_t(shape_[a]);
        len_.push_back(hi[a] - lo_[a]);
        h_.push_back(len_[a] / (shape_[a] - 1));
    }
    if (values.size() != total) throw std::invalid_argument("sampled: values size does not match the shape");
    for (double v : values)
        if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument("sampled: every value must be finite and > 0");
    // padded array: one ghost layer each side of every axis
    pstride_.assign(d, 1);
    for (std::size_t a = d - 1; a > 0; --a) pstride_[a - 1] = pstride_[a] * std::size_t(shape_[a] + 2);
    std::size_t ptotal = pstride_[0] * std::size_t(shape_[0] + 2);
    logv_.assign(ptotal, 0.0);
    // copy the samples into the interior
    std::vector<int> idx(d, 0);
    for (std::size_t k = 0; k < total; ++k) {
        std::size_t p = 0;
        for (std::size_t a = 0; a < d; ++a) p += std::size_t(idx[a] + 1) * pstride_[a];
        logv_[p] = std::log(values[k]);
        for (std::size_t a = d; a-- > 0;) {
            if (++idx[a] < shape_[a]) break;
            idx[a] = 0;
        }
    }
    // ghosts, one axis at a time over the whole padded range of the other axes: the last pass that
    // touches a corner computes it from values the earlier passes made valid
    for (std::size_t a = 0; a < d; ++a) {
        const int s = shape_[a];
        const std::size_t st = pstride_[a];
        for (std::size_t p = 0; p < ptotal; ++p) {
            if ((p / st) % std::size_t(s + 2) != 0) continue;  // p: the -1 ghost of its line along a
            auto L = [&](int i) -> double& { return logv_[p + std::size_t(i + 1) * st]; };
            if (periodic_[a]) {
                L(-1) = L(s - 2);
                L(s) = L(1);
            } else {
                L(-1) = 3 * L(0) - 3 * L(1) + L(2);
                L(s) = 3 * L(s - 1) - 3 * L(s - 2) + L(s - 3);
            }
        }
    }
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
inline void locate(double u, double lo, double len, double h, int n, bool periodic, int& k, double& t) {
    double s = u - lo;
    if (periodic) {
        s -= len * std::floor(s / len);
    } else {
        s = std::min(std::max(s, 0.0), len);
    }
    const double q = s / h;
    k = int(std::floor(q));
    if (k > n - 2) k = n - 2;
    if (k < 0) k = 0;
    t = q - k;
}
}  // namespace

template <int D>
void SampledDensity::evaluate_d(std::size_t n, const double* x, double* rho, double* grad) const {
    constexpr int kTerms = D == 2 ? 16 : 64;
#pragma omp parallel for schedule(static) if (std::ptrdiff_t(n) > kParallelMin)
    for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
        int cell[D];
        double w[D][4], dw[D][4];
        std::size_t base = 0;
        for (int a = 0; a < D; ++a) {
            double t;
            locate(x[std::size_t(k) * D + std::size_t(a)], lo_[std::size_t(a)], len_[std::size_t(a)],
                   h_[std::size_t(a)], shape_[std::size_t(a)], periodic_[std::size_t(a)], cell[a], t);
            keys_weights(t, w[a], dw[a]);
            base += std::size_t(cell[a]) * pstride_[std::size_t(a)];  // padded index of node cell - 1
        }
        double v = 0.0, g[D] = {};
        for (int term = 0; term < kTerms; ++term) {
            int rest = term;
            std::size_t p = base;
            int o[D];
            for (int a = D - 1; a >= 0; --a) {
                o[a] = rest % 4;
                rest /= 4;
                p += std::size_t(o[a]) * pstride_[std::size_t(a)];
            }
            const double f = logv_[p];
            double prod = 1.0;
            for (int a = 0; a < D; ++a) prod *= w[a][o[a]];
            v += prod * f;
            for (int a = 0; a < D; ++a) {
                double pa = dw[a][o[a]];
                for (int b = 0; b < D; ++b)
                    if (b != a) pa *= w[b][o[b]];
                g[a] += pa * f;
            }
        }
        const double r = std::exp(v);
        rho[k] = r;
        if (grad)
            for (int a = 0; a < D; ++a) grad[std::size_t(k) * D + std::size_t(a)] = r * g[a] / h_[std::size_t(a)];
    }
}

void SampledDensity::evaluate(std::size_t n, int d, const double* x, double* rho, double* grad) const {
    require_dimension(*this, d);
    if (d == 2)
        evaluate_d<2>(n, x, rho, grad);
    else
        evaluate_d<3>(n, x, rho, grad);
}

}  // namespace otmesh
