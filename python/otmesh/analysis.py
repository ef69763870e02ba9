"""Geometry of a computed mesh from the Jacobian of its map (section 2.1 of the paper)."""

from __future__ import annotations

import numpy as np

__all__ = ["jacobian", "skewness"]


def _components(m):
    try:
        j11, j12, j22 = m._j
    except (AttributeError, ValueError):
        raise TypeError(f"expected an otmesh MeshResult, got {type(m).__name__}") from None
    return j11, j12, j22


def jacobian(m) -> np.ndarray:
    """The Jacobian J = I + Hess_h phi of the map at every node, shape (nx, ny, 2, 2).

    J[i, j] = [[x_xi, x_eta], [y_xi, y_eta]] at node (i, j), from the same second-order finite
    differences the solver uses. For an optimal-transport map J is symmetric (it is the Hessian
    of the convex potential P).
    """
    j11, j12, j22 = _components(m)
    J = np.empty(j11.shape + (2, 2))
    J[..., 0, 0] = j11
    J[..., 0, 1] = j12
    J[..., 1, 0] = j12
    J[..., 1, 1] = j22
    return J


def skewness(m) -> np.ndarray:
    """The skewness Q_s of ``qske`` at every node, shape (nx, ny).

    Q_s = tr(J^T J) / (2 det(J^T J)^(1/2)) = (sigma1^2 + sigma2^2) / (2 sigma1 sigma2) >= 1,
    with sigma_i the singular values of J; Q_s = 1 where the mesh is locally isotropic.
    """
    j11, j12, j22 = _components(m)
    det = j11 * j22 - j12 * j12
    return (j11 * j11 + 2.0 * j12 * j12 + j22 * j22) / (2.0 * np.abs(det))
