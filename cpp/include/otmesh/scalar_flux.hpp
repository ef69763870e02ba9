#pragma once
/// \file scalar_flux.hpp
/// Flux functions (f(u), g(u)) of a scalar conservation law u_t + f(u)_x + g(u)_y = mu Lap u.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace otmesh {

enum class FluxKind {
    BuckleyLeverett,  ///< F(u) = u^2/(u^2 + (1-u)^2); f = s F, g = s F (1 - c (1-u)^2) (section 5.2).
    Burgers,          ///< f = g = u^2 / 2.
    Linear,           ///< f = a u, g = b u.
};

struct ScalarFlux {
    FluxKind kind = FluxKind::BuckleyLeverett;
    double a = 1.0;  ///< BuckleyLeverett: the scale s (1/3 in the paper); Linear: x velocity.
    double b = 5.0;  ///< BuckleyLeverett: the gravity coefficient c (5); Linear: y velocity.
    double t_lo = 0.0, t_hi = 0.0, t_h = 0.0;
    std::vector<double> t_f, t_g;  ///< per-bin max |f'|, |g'|

    /// f(u), g(u).
    void eval(double u, double& f, double& g) const;
    /// f'(u), g'(u).
    void derivative(double u, double& fp, double& gp) const;
    /// An upper bound of |(f'(u), g'(u)) . n| over u in [lo, hi], |n| = 1: |n_x| max|f'| +
    /// |n_y| max|g'| over the table bins that [lo, hi] touches (see tabulate()).
    double max_speed(double lo, double hi, double nx, double ny) const {
        if (lo > hi) std::swap(lo, hi);
        if (!t_f.empty() && kind != FluxKind::Linear && lo >= t_lo && hi <= t_hi) {
            const int n = int(t_f.size());
            const int i0 = std::min(n - 1, int((lo - t_lo) / t_h)), i1 = std::min(n - 1, int((hi - t_lo) / t_h));
            double mf = t_f[i0], mg = t_g[i0];
            for (int i = i0 + 1; i <= i1; ++i) mf = std::max(mf, t_f[i]), mg = std::max(mg, t_g[i]);
            return std::fabs(nx) * mf + std::fabs(ny) * mg;
        }
        return max_speed_sampled(lo, hi, nx, ny);
    }
    double max_speed_sampled(double lo, double hi, double nx, double ny) const;
    /// Tabulate max |f'|, max |g'| on `bins` bins of [lo, hi] (each bin's max sampled at 9 points,
    /// plus 5%); values outside fall back to sampling. Called by the solver for the data's range.
    void tabulate(double lo, double hi, int bins = 64);
};

FluxKind flux_kind_from_string(const std::string& name);

}  // namespace otmesh
