#pragma once
/// \file radial.hpp
/// The exact radially symmetric optimal-transport map of section 4 in d dimensions: the ball of
/// radius r_star maps onto the ball of radius R_star with
///     rho(R) (R/r)^(d-1) dR/dr = theta                     (`radMA`, d = 2)
///     int_0^R rho(s) s^(d-1) ds = theta r^d / d            (`radMA2`, `radMA2nd`)
///     theta = d int_0^R_star rho(s) s^(d-1) ds / r_star^d  (`theta`)
/// R(r) is found from the cumulative integral (cumulative.hpp), so it is monotone and exact to
/// rounding; r > r_star continues the same relation (rho beyond R_star is then needed), which is
/// what the images of squares ("leaf-like" meshes, section 4.3) use.

#include <cstddef>
#include <memory>

#include "otmesh/cumulative.hpp"
#include "otmesh/profile.hpp"

namespace otmesh {

class RadialMap {
public:
    RadialMap(ProfilePtr profile, int dim, double r_star, double R_star, CumulativeOptions options = {});

    double theta() const { return theta_; }
    int dim() const { return cumulative_.dim(); }
    double r_star() const { return r_star_; }
    double R_star() const { return R_star_; }
    const Cumulative& cumulative() const { return cumulative_; }

    /// R(r) at n radii r >= 0 (extends the representation past R_star when r > r_star).
    void map(std::size_t n, const double* r, double* R);

private:
    Cumulative cumulative_;
    double r_star_, R_star_, theta_;
};

}  // namespace otmesh
