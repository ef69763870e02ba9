#include "otmesh/profile.hpp"

#include <cmath>
#include <stdexcept>

namespace otmesh {
namespace {

/// sech^2(z) without overflow (it is below 1e-260 once |z| > 300).
inline double sech2(double z) {
    if (std::fabs(z) > 300.0) return 0.0;
    const double c = std::cosh(z);
    return 1.0 / (c * c);
}

void require_finite(double v, const char* what) {
    if (!std::isfinite(v)) throw std::invalid_argument(std::string(what) + " must be finite");
}

}  // namespace

SechProfile::SechProfile(double alpha1, double alpha2, double a) : alpha1_(alpha1), alpha2_(alpha2), a2_(a * a) {
    for (double v : {alpha1, alpha2, a}) require_finite(v, "rho_sech parameters");
    if (!(alpha1 > -1.0)) throw std::invalid_argument("rho_sech: alpha1 must be > -1 so rho > 0");
    if (!(alpha2 >= 0.0)) throw std::invalid_argument("rho_sech: alpha2 must be >= 0");
}

void SechProfile::evaluate(std::size_t n, const double* s, double* rho) const {
    for (std::size_t k = 0; k < n; ++k) rho[k] = 1.0 + alpha1_ * sech2(alpha2_ * (s[k] * s[k] - a2_));
}

PeriodicSechProfile::PeriodicSechProfile(double amplitude, double alpha, double period, double offset)
    : amplitude_(amplitude), alpha_(alpha), period_(period), offset_(offset) {
    for (double v : {amplitude, alpha, period, offset}) require_finite(v, "shock parameters");
    if (!(amplitude > -1.0)) throw std::invalid_argument("shock: amplitude must be > -1 so rho > 0");
    if (!(alpha > 0.0)) throw std::invalid_argument("shock: alpha must be > 0");
    if (!(period > 0.0)) throw std::invalid_argument("shock: period must be > 0");
    // sech^2(z) < 4 exp(-2|z|) < 1e-17 once |z| > 20: images further than 20/alpha are dropped.
    half_width_ = int(std::ceil(20.0 / alpha + 0.5));
    if (half_width_ > 100000) throw std::invalid_argument("shock: alpha too small for a periodic sum");
}

void PeriodicSechProfile::evaluate(std::size_t n, const double* s, double* rho) const {
    for (std::size_t k = 0; k < n; ++k) {
        const double u = s[k] / period_ - offset_;
        const double c = std::floor(u + 0.5);  // nearest image first
        double sum = 0.0;
        for (int j = -half_width_; j <= half_width_; ++j) sum += sech2(alpha_ * (u - c - j));
        rho[k] = 1.0 + amplitude_ * sum;
    }
}

}  // namespace otmesh
