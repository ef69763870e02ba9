#pragma once
/// \file symmetric.hpp
/// Small symmetric D x D matrices stored packed: the D (D + 1) / 2 entries (a, b), a <= b, in row
/// order (2-D: 00, 01, 11; 3-D: 00, 01, 02, 11, 12, 22). The Jacobian J = I + H_h phi of an
/// optimal-transport map is symmetric, so every node stores it this way.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace otmesh {

/// Entries of a packed symmetric D x D matrix.
constexpr int sym_size(int D) { return D * (D + 1) / 2; }

/// Position of entry (a, b) of a packed symmetric D x D matrix.
constexpr int sym_index(int D, int a, int b) {
    if (a > b) {
        const int t = a;
        a = b;
        b = t;
    }
    return a * D - a * (a - 1) / 2 + (b - a);
}

/// det of a packed symmetric matrix.
template <int D>
inline double sym_det(const double* p) {
    if constexpr (D == 2) {
        return p[0] * p[2] - p[1] * p[1];
    } else {
        // 00 01 02 11 12 22
        return p[0] * (p[3] * p[5] - p[4] * p[4]) - p[1] * (p[1] * p[5] - p[4] * p[2]) +
               p[2] * (p[1] * p[4] - p[3] * p[2]);
    }
}

/// Whether a packed symmetric matrix is positive definite (Sylvester: all leading minors > 0).
template <int D>
inline bool sym_positive_definite(const double* p) {
    if (!(p[0] > 0.0)) return false;
    if constexpr (D == 3) {
        if (!(p[0] * p[3] - p[1] * p[1] > 0.0)) return false;
    }
    return sym_det<D>(p) > 0.0;
}

/// The full matrix of a packed symmetric one.
template <int D>
inline Eigen::Matrix<double, D, D> sym_unpack(const double* p) {
    Eigen::Matrix<double, D, D> M;
    for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) M(a, b) = p[sym_index(D, a, b)];
    return M;
}

/// The inverse of a packed symmetric matrix (packed) by its adjugate, given det.
template <int D>
inline void sym_inverse(const double* p, double det, double* out) {
    const double id = 1.0 / det;
    if constexpr (D == 2) {
        out[0] = p[2] * id;
        out[1] = -p[1] * id;
        out[2] = p[0] * id;
    } else {
        out[0] = (p[3] * p[5] - p[4] * p[4]) * id;
        out[1] = (p[2] * p[4] - p[1] * p[5]) * id;
        out[2] = (p[1] * p[4] - p[2] * p[3]) * id;
        out[3] = (p[0] * p[5] - p[2] * p[2]) * id;
        out[4] = (p[1] * p[2] - p[0] * p[4]) * id;
        out[5] = (p[0] * p[3] - p[1] * p[1]) * id;
    }
}

/// sum_ab A_ab B_ab of two packed symmetric matrices (the trace of A B).
template <int D>
inline double sym_dot(const double* A, const double* B) {
    double s = 0.0;
    for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) s += A[sym_index(D, a, b)] * B[sym_index(D, a, b)];
    return s;
}

/// The adjugate (det times the inverse) of a packed symmetric matrix, packed.
template <int D>
inline void sym_adjugate(const double* p, double* out) {
    if constexpr (D == 2) {
        out[0] = p[2];
        out[1] = -p[1];
        out[2] = p[0];
    } else {
        out[0] = p[3] * p[5] - p[4] * p[4];
        out[1] = p[2] * p[4] - p[1] * p[5];
        out[2] = p[1] * p[4] - p[2] * p[3];
        out[3] = p[0] * p[5] - p[2] * p[2];
        out[4] = p[1] * p[2] - p[0] * p[4];
        out[5] = p[0] * p[3] - p[1] * p[1];
    }
}

/// The smallest eigenvalue mu of J^-1 dH (J positive definite with determinant detJ, dH
/// symmetric): the smallest root of its characteristic polynomial, a quadratic in 2-D and a
/// cubic in 3-D, whose roots are real because J^-1 dH is similar to the symmetric
/// J^-1/2 dH J^-1/2. J + a dH is positive definite exactly while 1 + a mu > 0.
template <int D>
inline double sym_min_pencil_eigenvalue(const double* J, double detJ, const double* dH) {
    double adj[sym_size(D)];
    sym_adjugate<D>(J, adj);
    const double e1 = sym_dot<D>(adj, dH) / detJ;  // tr(J^-1 dH)
    const double eD = sym_det<D>(dH) / detJ;       // det(J^-1 dH)
    if constexpr (D == 2) {
        // mu^2 - e1 mu + e2 = 0
        const double h = 0.5 * e1;
        return h - std::sqrt(std::max(0.0, h * h - eD));
    } else {
        // mu^3 - e1 mu^2 + e2 mu - e3 = 0, e2 = tr(adj(J^-1 dH)) = tr(adj(dH) J) / det J
        double adh[6];
        sym_adjugate<3>(dH, adh);
        const double e2 = sym_dot<3>(adh, J) / detJ;
        // mu = y + e1 / 3: y^3 + p y + q = 0 with p <= 0 for real roots
        const double m = e1 / 3.0;
        const double p = e2 - e1 * m;
        const double q = -2.0 * m * m * m + m * e2 - eD;
        if (!(p < 0.0)) return m;  // a triple root (up to rounding)
        const double r = std::sqrt(-p / 3.0);
        const double c = std::clamp(-q / (2.0 * r * r * r), -1.0, 1.0);
        return m + 2.0 * r * std::cos(std::acos(c) / 3.0 + 2.0943951023931953);  // + 2 pi / 3: the smallest
    }
}

}  // namespace otmesh
