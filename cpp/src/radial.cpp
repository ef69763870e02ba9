#include "otmesh/radial.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace otmesh {

RadialMap::RadialMap(ProfilePtr profile, int dim, double r_star, double R_star, CumulativeOptions options)
    : cumulative_(std::move(profile), dim, R_star, options),  // checks dim and R_star
      r_star_(r_star),
      R_star_(R_star) {
    if (!(r_star > 0.0) || !std::isfinite(r_star))
        throw std::invalid_argument("radial map: r_star must be finite and > 0");
    theta_ = dim * cumulative_.total() / std::pow(r_star, dim);
}

void RadialMap::map(std::size_t n, const double* r, double* R) {
    const int d = dim();
    std::vector<double> c(n);
    double cmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!(r[i] >= 0.0) || !std::isfinite(r[i]))
            throw std::invalid_argument("radial map: radii must be finite and >= 0");
        c[i] = theta_ * std::pow(r[i], d) / d;
        cmax = std::max(cmax, c[i]);
    }
    // beyond R_star: grow the interval until it holds every target (C grows at least like R^d
    // times min rho, and rho > 0 is checked on every sample)
    while (cumulative_.total() < cmax) {
        const double e = cumulative_.end();
        cumulative_.extend(2.0 * e);
        if (cumulative_.end() > 1e12 * R_star_)
            throw std::runtime_error("radial map: the cumulative integral does not reach the radii");
    }
    cumulative_.inverse(n, c.data(), R);
}

}  // namespace otmesh
