#pragma once
/// \file profile.hpp
/// Densities of one variable rho(s) > 0: the radial profile rho(R) of section 4 and the 1-D
/// factors rho1(x'), rho2(y') of the separable linear features of section 3. Evaluated in
/// whole-array batches, like the 2-D densities of density.hpp.

#include <cstddef>
#include <memory>

namespace otmesh {

/// rho(s) at many points at once.
class Profile {
public:
    virtual ~Profile() = default;
    /// rho[k] = rho(s[k]) for k < n.
    virtual void evaluate(std::size_t n, const double* s, double* rho) const = 0;
};

using ProfilePtr = std::shared_ptr<const Profile>;

/// The radial profile `rho_sech`: rho(R) = 1 + alpha1 sech^2(alpha2 (R^2 - a^2)).
class SechProfile final : public Profile {
public:
    SechProfile(double alpha1, double alpha2, double a);
    void evaluate(std::size_t n, const double* s, double* rho) const override;

private:
    double alpha1_, alpha2_, a2_;
};

/// The periodic shock factor of `ldf`: rho(s) = 1 + amplitude sum_k sech^2(alpha (s/period -
/// offset - k)), summed over the integers k whose terms can exceed 1e-17 relative. Periodic in s
/// with the given period; the paper's example 1 is amplitude = alpha = 50, period = 1/sqrt(2).
class PeriodicSechProfile final : public Profile {
public:
    PeriodicSechProfile(double amplitude, double alpha, double period, double offset);
    void evaluate(std::size_t n, const double* s, double* rho) const override;

private:
    double amplitude_, alpha_, period_, offset_;
    int half_width_;
};

}  // namespace otmesh
