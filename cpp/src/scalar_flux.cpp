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

double ScalarFlux::max_speed(double lo, double hi, double nx, double ny) const {
    if (lo > hi) std::swap(lo, hi);
    double s = 0.0;
    const int k = (kind == FluxKind::Linear) ? 1 : (hi > lo ? 6 : 1);
    for (int i = 0; i <= k; ++i) {
        const double u = lo + (hi - lo) * i / k;
        double fp, gp;
        derivative(u, fp, gp);
        s = std::max(s, std::fabs(fp * nx + gp * ny));
    }
    return 1.05 * s;
}

double ScalarFlux::max_speed(double lo, double hi) const {
    if (lo > hi) std::swap(lo, hi);
    double s = 0.0;
    for (int i = 0; i <= 200; ++i) {
        const double u = lo + (hi - lo) * i / 200.0;
        double fp, gp;
        derivative(u, fp, gp);
        s = std::max(s, std::hypot(fp, gp));
    }
    return 1.05 * s;
}

FluxKind flux_kind_from_string(const std::string& name) {
    if (name == "buckley_leverett") return FluxKind::BuckleyLeverett;
    if (name == "burgers") return FluxKind::Burgers;
    if (name == "linear") return FluxKind::Linear;
    throw std::invalid_argument("flux '" + name + "' not recognised; choose from buckley_leverett, burgers, linear");
}

}  // namespace otmesh
