#pragma once
/// \file chebyshev.hpp
/// Chebyshev series on [-1, 1]: coefficients from values at the Chebyshev-Lobatto points,
/// the antiderivative, the derivative and Clenshaw evaluation; and Gauss-Legendre rules.
/// The building blocks of the exact cumulative integrals in cumulative.hpp.

#include <vector>

namespace otmesh::chebyshev {

/// The p + 1 Chebyshev-Lobatto points cos(pi j / p), j = 0..p (from +1 down to -1).
std::vector<double> lobatto_points(int p);

/// Coefficients a_0..a_p of the interpolant sum a_k T_k of values f_j at lobatto_points(p).
std::vector<double> coefficients(const std::vector<double>& values);

/// Coefficients of the antiderivative F with F(-1) = 0 (one degree higher).
std::vector<double> antiderivative(const std::vector<double>& a);

/// Coefficients of the derivative (one degree lower).
std::vector<double> derivative(const std::vector<double>& a);

/// sum a_k T_k(x) by Clenshaw's recurrence.
inline double evaluate(const double* a, int size, double x) {
    double b1 = 0.0, b2 = 0.0;
    const double x2 = 2.0 * x;
    for (int k = size - 1; k >= 1; --k) {
        const double b0 = a[k] + x2 * b1 - b2;
        b2 = b1;
        b1 = b0;
    }
    return a[0] + x * b1 - b2;
}

/// Gauss-Legendre nodes and weights on [0, 1] with m points (exact to degree 2m - 1).
void gauss_legendre01(int m, std::vector<double>& nodes, std::vector<double>& weights);

}  // namespace otmesh::chebyshev
