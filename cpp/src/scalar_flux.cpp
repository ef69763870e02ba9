#include "otmesh/scalar_flux.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace otmesh {

void ScalarFlux::eval(double u, double& f, double& g) const {
    switch (kind) {
        case FluxKind::BuckleyLeverett: {
            const double v = 1.0 - u, F = u * u / (u * u + v * v);
            f = a * F;
            g = a * F * (1.0 - b * v * v);
            return;
        }
        case FluxKind::Burgers:
            f = g = 0.5 * u * u;
            return;
        case FluxKind::Linear:
            f = a * u;
            g = b * u;
            return;
    }
}

void ScalarFlux::derivative(double u, double& fp, double& gp) const {
    switch (kind) {
        case FluxKind::BuckleyLeverett: {
            const double v = 1.0 - u, D = u * u + v * v;
            const double F = u * u / D, Fp = 2.0 * u * v / (D * D);
            fp = a * Fp;
            gp = a * (Fp * (1.0 - b * v * v) + F * 2.0 * b * v);
            return;
        }
        case FluxKind::Burgers:
            fp = gp = u;
            return;
        case FluxKind::Linear:
            fp = a;
            gp = b;
            return;
    }
}

double ScalarFlux::max_speed_sampled(double lo, double hi, double nx, double ny) const {
    if (lo > hi) std::swap(lo, hi);
    if (kind == FluxKind::Linear) return std::fabs(a * nx + b * ny);
    double s = 0.0;
    for (int i = 0; i <= 16; ++i) {
        const double u = lo + (hi - lo) * i / 16.0;
        double fp, gp;
        derivative(u, fp, gp);
        s = std::max(s, std::fabs(fp) * std::fabs(nx) + std::fabs(gp) * std::fabs(ny));
    }
    return 1.05 * s;
}

void ScalarFlux::tabulate(double lo, double hi, int bins) {
    if (!(hi > lo)) hi = lo + 1e-12;
    t_lo = lo;
    t_hi = hi;
    t_h = (hi - lo) / bins;
    t_f.assign(std::size_t(bins), 0.0);
    t_g.assign(std::size_t(bins), 0.0);
    for (int i = 0; i < bins; ++i)
        for (int k = 0; k <= 8; ++k) {
            double fp, gp;
            derivative(lo + t_h * (i + k / 8.0), fp, gp);
            t_f[i] = std::max(t_f[i], 1.05 * std::fabs(fp));
            t_g[i] = std::max(t_g[i], 1.05 * std::fabs(gp));
        }
}

FluxKind flux_kind_from_string(const std::string& name) {
    if (name == "buckley_leverett") return FluxKind::BuckleyLeverett;
    if (name == "burgers") return FluxKind::Burgers;
    if (name == "linear") return FluxKind::Linear;
    throw std::invalid_argument("flux '" + name + "' not recognised; choose from buckley_leverett, burgers, linear");
}

}  // namespace otmesh
