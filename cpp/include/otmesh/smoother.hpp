#pragma once
/// \file smoother.hpp
/// Multicolour Gauss-Seidel for a Stencil<D>: the colour classes of the Layout (parity along each
/// axis) never share a stencil, so the lines of one class run in parallel and the result does not
/// depend on the number of threads.

#include "otmesh/stencil.hpp"

namespace otmesh {

/// One Gauss-Seidel sweep on A x = b over the colour classes in turn, given the inverse of A's
/// diagonal; `reverse` visits the classes in the opposite order (a forward then a reverse sweep
/// make a symmetric smoother).
template <int D, class T>
void gauss_seidel(const Stencil<D, T>& A, const double* inv_diag, const double* b, double* x, bool reverse);

/// The same sweep with coefficients in bfloat16 and the diagonal given apart (`centre`, in
/// float): the multigrid preconditioner's smoother (multigrid.hpp), where `centre` absorbs the
/// rounding of the other coefficients so that every row sums as the exact operator's does. It
/// divides by `centre` (inv_diag is unused and may be null): one array fewer to stream per sweep.
template <int D>
void gauss_seidel(const Stencil<D, bfloat16>& A, const float* centre, const double* inv_diag, const double* b,
                  double* x, bool reverse);

}  // namespace otmesh
