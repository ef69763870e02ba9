#pragma once
/// \file density.hpp
/// Scalar densities (monitor functions) rho(x) > 0 on points of R^d, evaluated in whole batches:
/// points are an (n, d) row-major array, gradients likewise.
///
/// The built-in families are those of the paper, in any dimension where they make sense: the
/// ring / blow-up density `rho_sech` (R the d-dimensional distance to a centre), planar fronts and
/// the periodic linear shocks of section 3.2 (`ldf`) along any direction, products of densities,
/// the sinusoidal feature `sin` of section 5.1 (2-D), and data sampled on a grid (2-D or 3-D).
/// None of them calls back into Python.

#include <cstddef>
#include <memory>
#include <vector>

namespace otmesh {

/// A density rho(x) evaluated at many points at once.
class Density {
public:
    virtual ~Density() = default;
    /// The dimension of the points this density takes, or 0 for any dimension.
    virtual int dim() const = 0;
    /// rho at the n points x (n by d, row-major); when grad is not null also the gradient (n by d).
    virtual void evaluate(std::size_t n, int d, const double* x, double* rho, double* grad) const = 0;
};

using DensityPtr = std::shared_ptr<const Density>;

/// Throws std::invalid_argument unless `rho` takes points of dimension d.
void require_dimension(const Density& rho, int d);

/// rho = value (a constant; the optimal map is the identity).
class ConstantDensity final : public Density {
public:
    explicit ConstantDensity(double value);
    int dim() const override { return 0; }
    void evaluate(std::size_t n, int d, const double* x, double* rho, double* grad) const override;

private:
    double value_;
};

/// The ring / blow-up density of `rho_sech`: rho = 1 + alpha1 sech^2(alpha2 (R^2 - a^2)),
/// R = |x - centre| in d = centre.size() dimensions (an empty centre: the origin, in any
/// dimension). a = 0 gives the blow-up (point) feature.
class RingDensity final : public Density {
public:
    RingDensity(double alpha1, double alpha2, double a, std::vector<double> centre);
    int dim() const override { return int(centre_.size()); }
    void evaluate(std::size_t n, int d, const double* x, double* rho, double* grad) const override;

private:
    double alpha1_, alpha2_, a2_;
    std::vector<double> centre_;
};

/// A planar front: rho = 1 + alpha sech^2(beta (s - offset)) with s = normal . x, summed over the
/// periodic images s - offset - k (k integer) when `periodic` is true. With an integer normal
/// scaled by the periods this is the periodic linear shock `ldf` of section 3.2: direction (1, 1)
/// on the unit square gives s = sqrt(2) x'. The sum is truncated where its terms fall below 1e-17.
class FrontDensity final : public Density {
public:
    FrontDensity(double alpha, double beta, std::vector<double> normal, double offset, bool periodic);
    int dim() const override { return int(normal_.size()); }
    void evaluate(std::size_t n, int d, const double* x, double* rho, double* grad) const override;

private:
    double alpha_, beta_, offset_;
    std::vector<double> normal_;
    bool periodic_;
    int half_width_;  ///< periodic images each side that can reach above 1e-17.
};

/// rho evaluated at scale * x: the density of a box shrunk by `scale` (the solver works on boxes
/// of width about 1 whatever the user's, so that h^2 neither underflows nor overflows; a power of
/// two as scale keeps every coordinate exact). The gradient is scale times rho's.
class ScaledDensity final : public Density {
public:
    /// Owning `inner`.
    ScaledDensity(DensityPtr inner, double scale);
    /// Referring to `inner`, which must outlive this object.
    ScaledDensity(const Density& inner, double scale);
    int dim() const override { return inner_->dim(); }
    void evaluate(std::size_t n, int d, const double* x, double* rho, double* grad) const override;
    double scale() const { return scale_; }

private:
    DensityPtr owner_;
    const Density* inner_;
    double scale_;
};

/// The power of two nearest the largest of `widths` (1 for widths near 1).
double box_scale(const double* widths, int d);

/// rho = rho_1 rho_2 ... rho_k (e.g. two orthogonal shocks, section 3.2.2, or a separable density
/// made of one-dimensional profiles along the axes).
class ProductDensity final : public Density {
public:
    explicit ProductDensity(std::vector<DensityPtr> factors);
    int dim() const override { return dim_; }
    void evaluate(std::size_t n, int d, const double* x, double* rho, double* grad) const override;

private:
    std::vector<DensityPtr> factors_;
    int dim_ = 0;
};

/// The sinusoidal feature `sin` of section 5.1 (2-D): rho = 1 + alpha1 sech^2(alpha2 Psi),
/// Psi = y - y0 - amplitude sin(2 pi (x - shift) / period). The paper has y0 = 0, amplitude 0.2,
/// shift = -0.5 and period 1.
class SinusoidDensity final : public Density {
public:
    SinusoidDensity(double alpha1, double alpha2, double amplitude, double period, double shift, double y0);
    int dim() const override { return 2; }
    void evaluate(std::size_t n, int d, const double* x, double* rho, double* grad) const override;

private:
    double alpha1_, alpha2_, amplitude_, k_, shift_, y0_;
};

/// A density sampled on a uniform grid of d = shape.size() (2 or 3) axes covering the box
/// [lo, hi] (values row-major, "ij"), interpolated by tensor-product cubic convolution (Keys,
/// a = -1/2: C1, third order) of log(rho), so the interpolant is smooth, reproduces the samples
/// and stays positive. Periodic axes wrap (the last sample must repeat the first); other axes
/// extrapolate the cubic (Keys' end condition) and clamp points outside the box to it.
class SampledDensity final : public Density {
public:
    SampledDensity(std::vector<double> values, std::vector<int> shape, std::vector<double> lo, std::vector<double> hi,
                   std::vector<bool> periodic);
    int dim() const override { return int(shape_.size()); }
    void evaluate(std::size_t n, int d, const double* x, double* rho, double* grad) const override;

private:
    std::vector<double> logv_;  ///< log of the samples, padded by one ghost node each side.
    std::vector<int> shape_;
    std::vector<std::size_t> pstride_;  ///< strides of the padded array.
    std::vector<double> lo_, h_, len_;
    std::vector<bool> periodic_;
    template <int D>
    void evaluate_d(std::size_t n, const double* x, double* rho, double* grad) const;
};

}  // namespace otmesh
