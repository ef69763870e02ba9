#pragma once
/// \file density.hpp
/// Scalar densities (monitor functions) rho(x, y) > 0, evaluated in whole-array batches.
///
/// The built-in families are those of the paper: the ring / blow-up density `rho_sech`, the
/// periodic linear shocks of section 3.2 (`ldf`), their products, the sinusoidal feature `sin` of
/// section 5.1, and a density sampled on a grid. None of them calls back into Python.

#include <cstddef>
#include <memory>
#include <vector>

namespace otmesh {

/// A density rho(x, y) evaluated at many points at once.
class Density {
public:
    virtual ~Density() = default;
    /// Evaluate rho at n points (x[k], y[k]); when rho_x and rho_y are not null also the gradient.
    virtual void evaluate(std::size_t n, const double* x, const double* y, double* rho,
                          double* rho_x, double* rho_y) const = 0;
};

using DensityPtr = std::shared_ptr<const Density>;

/// rho = value (a constant; the optimal map is the identity).
class ConstantDensity final : public Density {
public:
    explicit ConstantDensity(double value);
    void evaluate(std::size_t n, const double* x, const double* y, double* rho, double* rho_x,
                  double* rho_y) const override;

private:
    double value_;
};

/// The ring / blow-up density of `rho_sech`: rho = 1 + alpha1 sech^2(alpha2 (R^2 - a^2)),
/// R = |x - centre|. a = 0 gives the blow-up (point) feature.
class RingDensity final : public Density {
public:
    RingDensity(double alpha1, double alpha2, double a, double cx, double cy);
    void evaluate(std::size_t n, const double* x, const double* y, double* rho, double* rho_x,
                  double* rho_y) const override;

private:
    double alpha1_, alpha2_, a2_, cx_, cy_;
};

/// A planar front: rho = 1 + alpha sech^2(beta (s - offset)) with s = p x + q y, summed over the
/// periodic images s - offset - k (k integer) when `periodic` is true. With (p, q) integers and
/// unit periods this is the periodic linear shock `ldf` of section 3.2: direction (1, 1) gives
/// sqrt(2) x' = x + y. The sum is truncated where its terms fall below 1e-17 relative.
class FrontDensity final : public Density {
public:
    FrontDensity(double alpha, double beta, double p, double q, double offset, bool periodic);
    void evaluate(std::size_t n, const double* x, const double* y, double* rho, double* rho_x,
                  double* rho_y) const override;

private:
    double alpha_, beta_, p_, q_, offset_;
    bool periodic_;
    int half_width_;  ///< periodic images each side that can reach above 1e-17.
};

/// rho = rho1 * rho2 (e.g. two orthogonal shocks, section 3.2.2).
class ProductDensity final : public Density {
public:
    ProductDensity(DensityPtr first, DensityPtr second);
    void evaluate(std::size_t n, const double* x, const double* y, double* rho, double* rho_x,
                  double* rho_y) const override;

private:
    DensityPtr first_, second_;
};

/// The sinusoidal feature `sin` of section 5.1: rho = 1 + alpha1 sech^2(alpha2 Psi),
/// Psi = y - y0 - amplitude sin(2 pi (x - shift) / period). The paper has y0 = 0, amplitude 0.2,
/// shift = -0.5 and period 1.
class SinusoidDensity final : public Density {
public:
    SinusoidDensity(double alpha1, double alpha2, double amplitude, double period, double shift,
                    double y0);
    void evaluate(std::size_t n, const double* x, const double* y, double* rho, double* rho_x,
                  double* rho_y) const override;

private:
    double alpha1_, alpha2_, amplitude_, k_, shift_, y0_;
};

/// A density sampled on a uniform nx by ny grid covering [x0, x1] x [y0, y1] (values row-major,
/// "ij"), interpolated by bicubic convolution (Keys, a = -1/2: C1, third order) applied to
/// log(rho), so the interpolant is smooth, reproduces the samples and stays positive. Periodic
/// axes wrap (the last sample must repeat the first); other axes extrapolate the cubic
/// (Keys' end condition) and clamp points outside the box to it.
class SampledDensity final : public Density {
public:
    SampledDensity(std::vector<double> values, int nx, int ny, double x0, double x1, double y0,
                   double y1, bool periodic_x, bool periodic_y);
    void evaluate(std::size_t n, const double* x, const double* y, double* rho, double* rho_x,
                  double* rho_y) const override;

private:
    std::vector<double> logv_;  ///< log of the samples, padded by one ghost node each side.
    int nx_, ny_;
    double x0_, y0_, hx_, hy_, lx_, ly_;
    bool px_, py_;
    double at(int i, int j) const;
};

}  // namespace otmesh
