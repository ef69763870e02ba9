#pragma once
/// \file cumulative.hpp
/// The cumulative integral C(R) = int_0^R rho(s) s^(d-1) ds of a profile and its inverse, to
/// machine precision. This is the integrated form of the equidistribution ODE
/// rho(R) R^(d-1) dR/dr = theta r^(d-1) (`radMA2nd`; d = 1 is the 1-D R1 of section 3), so
/// solving the ODE is C(R(r)) = theta r^d / d.
///
/// C is held as piecewise Chebyshev series on adaptively bisected panels: a panel is accepted
/// when the tail of its interpolant's coefficients is below `tolerance` relative to the largest,
/// so narrow features (sech^2 widths down to ~1e-6 of the interval) get small panels and the
/// rest stays coarse. On the first panel [0, b0] the series is of h(R) = C(R) / R^d
/// (= int_0^1 rho(R t) t^(d-1) dt), so C and its inverse keep full relative accuracy as R -> 0.
/// The inverse is a safeguarded Newton iteration on one panel: monotone and bracketed.

#include <cstddef>
#include <vector>

#include "otmesh/profile.hpp"

namespace otmesh {

struct CumulativeOptions {
    int degree = 32;           ///< Chebyshev degree per panel.
    int initial_panels = 32;   ///< uniform panels before adaptive bisection.
    double tolerance = 1e-14;  ///< accepted coefficient tail, relative to the panel's largest
                               ///< (floored at the rounding noise, ~4 (degree+1) eps).
    int max_panels = 1 << 20;  ///< give up (std::runtime_error) beyond this many panels.
};

class Cumulative {
public:
    /// Build C on [0, R_end] for `profile` in dimension `dim` (>= 1). Throws std::domain_error if
    /// rho is not finite and positive at a sampled point (naming the point and the value).
    Cumulative(ProfilePtr profile, int dim, double R_end, CumulativeOptions options = {});

    /// Extend the representation to [0, R_new] (no-op if R_new <= end()).
    void extend(double R_new);

    double end() const { return edges_.back(); }
    double total() const { return cum_.back(); }  ///< C(end()).
    int dim() const { return dim_; }
    std::size_t panels() const { return edges_.size() - 1; }
    const std::vector<double>& edges() const { return edges_; }

    /// C(R) at n points in [0, end()].
    void value(std::size_t n, const double* R, double* C) const;
    /// R with C(R) = c at n values c in [0, total()] (monotone in c).
    void inverse(std::size_t n, const double* c, double* R) const;

private:
    ProfilePtr profile_;
    int dim_;
    CumulativeOptions opt_;
    std::vector<double> edges_;  ///< panel k is [edges_[k], edges_[k+1]]
    std::vector<double> cum_;    ///< C(edges_[k])
    /// per panel: coefficients of the antiderivative (panel 0: of h), of its derivative's
    /// integrand g = rho s^(d-1) (panel 0: of h').
    std::vector<std::vector<double>> F_, dF_;

    void add_panels(double lo, double hi);
    double value_on(std::size_t k, double R) const;
    double inverse_on(std::size_t k, double c) const;
    std::size_t panel_of_value(double c) const;
    std::size_t panel_of_point(double R) const;
};

}  // namespace otmesh
