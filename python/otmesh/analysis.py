"""The geometry of a mesh from the Jacobian J of its map (sections 2 and 5 of the paper).

Every function takes a :class:`~otmesh.MeshResult` or, for the node quantities, a Jacobian array
of shape (..., 2, 2) (for instance the exact J of :mod:`otmesh.exact`), and works on whole arrays.

- size, shape and orientation: :func:`singular_values` (sigma1 >= sigma2 and the left singular
  vectors u1, u2: the axes of the circumscribed ellipse; for the symmetric J of optimal transport
  they are J's eigenpairs);
- :func:`metric_tensor` M = theta J^-T J^-1 (`eqal1` scaled as in `cbjac2`), :func:`skewness` Q_s
  (`qske`), :func:`alignment` Q_a of J against any metric (`eqal3`),
  :func:`equidistribution_error` rho J / theta - 1 (`eqal2`);
- per cell: :func:`cell_areas` (signed), :func:`min_angles`, :func:`aspect_ratios`;
- :func:`summary`: min / max / mean of each and the worst cells.

Where det J <= 0 (a tangled node) the quantities that divide by det J are NaN and a
:class:`TangledMeshWarning` says how many and where; nothing divides by zero.
"""

from __future__ import annotations

import warnings
from typing import NamedTuple

import numpy as np

__all__ = [
    "TangledMeshWarning",
    "Axes",
    "jacobian",
    "singular_values",
    "metric_tensor",
    "skewness",
    "alignment",
    "equidistribution_error",
    "cell_areas",
    "min_angles",
    "aspect_ratios",
    "summary",
]


class TangledMeshWarning(RuntimeWarning):
    """The mesh has nodes with det J <= 0 or cells with non-positive area."""


class Axes(NamedTuple):
    """Singular values sigma1 >= sigma2 (...,) and left singular vectors u1, u2 (..., 2)."""

    sigma1: np.ndarray
    sigma2: np.ndarray
    u1: np.ndarray
    u2: np.ndarray


def _is_result(obj) -> bool:
    return hasattr(obj, "_j") and hasattr(obj, "x") and hasattr(obj, "density")


def jacobian(m) -> np.ndarray:
    """The Jacobian J = I + Hess_h phi of the map at every node, shape (nx, ny, 2, 2).

    J[i, j] = [[x_xi, x_eta], [y_xi, y_eta]] at node (i, j), from the same second-order finite
    differences the solver uses. For an optimal-transport map J is symmetric (it is the Hessian
    of the convex potential P).
    """
    if not _is_result(m):
        raise TypeError(f"expected an otmesh MeshResult, got {type(m).__name__}")
    j11, j12, j22 = m._j
    J = np.empty(j11.shape + (2, 2))
    J[..., 0, 0] = j11
    J[..., 0, 1] = j12
    J[..., 1, 0] = j12
    J[..., 1, 1] = j22
    return J


def _J(obj) -> np.ndarray:
    if _is_result(obj):
        return jacobian(obj)
    J = np.asarray(obj, dtype=np.float64)
    if J.ndim < 2 or J.shape[-2:] != (2, 2):
        raise ValueError(f"expected a MeshResult or a Jacobian array of shape (..., 2, 2), got shape {J.shape}")
    return J


def _det(J):
    return J[..., 0, 0] * J[..., 1, 1] - J[..., 0, 1] * J[..., 1, 0]


def _warn_tangled(bad: np.ndarray, what: str) -> None:
    if bad.any():
        idx = tuple(int(v) for v in np.unravel_index(int(np.argmax(bad)), bad.shape))
        warnings.warn(
            f"tangled mesh: {int(bad.sum())} {what} with det J <= 0 (first at index {idx}); "
            "quantities dividing by det J are NaN there",
            TangledMeshWarning,
            stacklevel=3,
        )


def singular_values(m) -> Axes:
    """Singular values and left singular vectors of J at every node (closed-form 2 x 2 SVD).

    Parameters
    ----------
    m : MeshResult or array (..., 2, 2)

    Returns
    -------
    Axes
        sigma1 >= sigma2 >= 0, and u1, u2 (unit, orthogonal): the circumscribed ellipse of the
        image of a small circle of radius h has semi-axes sigma_i h along u_i. For symmetric
        positive definite J these are its eigenvalues and eigenvectors.

    Examples
    --------
    >>> import numpy as np
    >>> ax = singular_values(np.array([[2.0, 0.0], [0.0, 0.5]]))
    >>> float(ax.sigma1), float(ax.sigma2)
    (2.0, 0.5)
    """
    J = _J(m)
    a, b, c, d = J[..., 0, 0], J[..., 0, 1], J[..., 1, 0], J[..., 1, 1]
    if np.array_equal(b, c):
        return _symmetric_axes(a, b, d)
    E, F, G, H = (a + d) / 2, (a - d) / 2, (c + b) / 2, (c - b) / 2
    Q, R = np.hypot(E, H), np.hypot(F, G)
    s1 = Q + R
    s2 = np.abs(Q - R)
    # left singular vectors: rotation by (atan2(G, F) + atan2(H, E)) / 2
    t = 0.5 * (np.arctan2(G, F) + np.arctan2(H, E))
    u1 = np.stack([np.cos(t), np.sin(t)], axis=-1)
    u2 = np.stack([-np.sin(t), np.cos(t)], axis=-1)
    return Axes(s1, s2, u1, u2)


def _symmetric_axes(a, b, c) -> Axes:
    """Eigen-decomposition of [[a, b], [b, c]] without trigonometry; |eigenvalues| sorted."""
    mean = 0.5 * (a + c)
    r = np.hypot(0.5 * (a - c), b)
    l1, l2 = mean + r, mean - r
    # eigenvector of l1: (b, l1 - a) or (l1 - c, b), whichever is longer (no cancellation)
    v1x, v1y = np.where(a >= c, l1 - c, b), np.where(a >= c, b, l1 - a)
    n = np.hypot(v1x, v1y)
    iso = n == 0  # a multiple of I: any axes
    n = np.where(iso, 1.0, n)
    v1x, v1y = np.where(iso, 1.0, v1x / n), np.where(iso, 0.0, v1y / n)
    u1 = np.stack([v1x, v1y], axis=-1)
    u2 = np.stack([-v1y, v1x], axis=-1)
    swap = np.abs(l2) > np.abs(l1)  # order by singular value |lambda|
    s1, s2 = np.where(swap, np.abs(l2), np.abs(l1)), np.where(swap, np.abs(l1), np.abs(l2))
    if swap.any():
        u1, u2 = np.where(swap[..., None], u2, u1), np.where(swap[..., None], u1, u2)
    return Axes(s1, s2, u1, u2)


def metric_tensor(m, theta=None) -> np.ndarray:
    """M = theta J^-T J^-1 (`eqal1` scaled as in `cbjac2`): the metric the mesh is M-uniform for.

    Its eigenvectors are J's singular vectors and its eigenvalues theta / sigma_i^2; det M = rho^2
    for an exact optimal-transport map. ``theta`` defaults to the result's theta (needed when a
    bare Jacobian is passed). Shape (..., 2, 2); NaN where det J <= 0.
    """
    J = _J(m)
    if theta is None:
        if not _is_result(m):
            raise ValueError("metric_tensor of a bare Jacobian needs theta=")
        theta = m.theta
    det = _det(J)
    bad = ~(det > 0)
    _warn_tangled(bad, "nodes")
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = np.empty_like(J)
        inv[..., 0, 0] = J[..., 1, 1] / det
        inv[..., 0, 1] = -J[..., 0, 1] / det
        inv[..., 1, 0] = -J[..., 1, 0] / det
        inv[..., 1, 1] = J[..., 0, 0] / det
    M = float(theta) * np.swapaxes(inv, -1, -2) @ inv
    M[bad] = np.nan
    return M


def _qa(A) -> np.ndarray:
    """tr(A) / (2 sqrt(det A)) for symmetric positive A = J^T M J; NaN where det A <= 0."""
    det = _det(A)
    with np.errstate(divide="ignore", invalid="ignore"):
        q = (A[..., 0, 0] + A[..., 1, 1]) / (2.0 * np.sqrt(det))
    return np.where(det > 0, q, np.nan)


def skewness(m) -> np.ndarray:
    """Q_s = tr(J^T J) / (2 det(J^T J)^(1/2)) = (sigma1/sigma2 + sigma2/sigma1)/2 >= 1 (`qske`).

    Q_s = 1 where the mesh is locally isotropic. NaN (with a warning) where det J <= 0.
    """
    J = _J(m)
    det = _det(J)
    _warn_tangled(~(det > 0), "nodes")
    num = np.sum(J * J, axis=(-2, -1))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(det > 0, num / (2.0 * np.abs(det)), np.nan)


def alignment(m, M) -> np.ndarray:
    """Q_a = tr(J^T M J) / (2 det(J^T M J)^(1/2)) (`eqal3`): 1 where the mesh is aligned to M.

    Parameters
    ----------
    m : MeshResult or array (..., 2, 2)
    M : array (2, 2) or (..., 2, 2), or callable M(x, y) -> (..., 2, 2) (MeshResult only)
        A symmetric positive definite metric, e.g. the mesh's own :func:`metric_tensor`
        (which gives Q_a = 1) or one of `eqal5`, `eqal6`.
    """
    J = _J(m)
    if callable(M):
        if not _is_result(m):
            raise ValueError("a callable M(x, y) needs a MeshResult (to know the physical nodes)")
        M = M(m.x, m.y)
    M = np.asarray(M, dtype=np.float64)
    if M.shape[-2:] != (2, 2):
        raise ValueError(f"M must have shape (..., 2, 2), got {M.shape}")
    try:
        A = np.swapaxes(J, -1, -2) @ M @ J
    except ValueError:
        raise ValueError(f"M of shape {M.shape} does not match the Jacobians of shape {J.shape}") from None
    return _qa(A)


def equidistribution_error(m) -> np.ndarray:
    """rho(x) det J / theta - 1 at every node (`eqal2`), with theta the continuous `thetadef`.

    Zero for an exact optimal-transport map; O(h^2) for a converged solve.
    """
    if not _is_result(m):
        raise TypeError(f"expected an otmesh MeshResult, got {type(m).__name__}")
    det = _det(jacobian(m))
    return m.density(m.x, m.y) * det / m.theta - 1.0


def _xy(m):
    if _is_result(m):
        return m.x, m.y
    try:
        x, y = m
        x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError("expected a MeshResult or a pair of node arrays (x, y)") from None
    if x.shape != y.shape or x.ndim != 2 or min(x.shape) < 2:
        raise ValueError(f"node arrays x, y must both have shape (nx, ny), nx, ny >= 2; got {x.shape}, {y.shape}")
    return x, y


def _edges(x, y):
    """The four edge vectors of every cell, counter-clockwise in the computational grid:
    P00 -> P10 -> P11 -> P01 -> P00, each as (dx, dy) arrays of shape (nx-1, ny-1)."""
    x00, x10, x11, x01 = x[:-1, :-1], x[1:, :-1], x[1:, 1:], x[:-1, 1:]
    y00, y10, y11, y01 = y[:-1, :-1], y[1:, :-1], y[1:, 1:], y[:-1, 1:]
    return [(x10 - x00, y10 - y00), (x11 - x10, y11 - y10), (x01 - x11, y01 - y11), (x00 - x01, y00 - y01)]


def cell_areas(m) -> np.ndarray:
    """Signed areas of the quadrilateral cells, shape (nx-1, ny-1); > 0 when untangled.

    Half the cross product of the diagonals (equal to the shoelace formula for a quadrilateral).
    """
    x, y = _xy(m)
    return 0.5 * ((x[1:, 1:] - x[:-1, :-1]) * (y[:-1, 1:] - y[1:, :-1]) - (x[:-1, 1:] - x[1:, :-1]) * (y[1:, 1:] - y[:-1, :-1]))


def min_angles(m) -> np.ndarray:
    """The smallest interior angle of every cell in degrees, shape (nx-1, ny-1) (90 on a uniform grid).

    Interior angle = 180 - the turn between consecutive edges, signed by orientation, so a corner
    turning the wrong way (a tangled or non-convex cell) counts as a reflex angle (> 180) and the
    cell's other angles shrink.
    """
    e = _edges(*_xy(m))
    out = None
    for k in range(4):
        (ax, ay), (bx, by) = e[k - 1], e[k]
        turn = np.degrees(np.arctan2(ax * by - ay * bx, ax * bx + ay * by))
        ang = 180.0 - turn
        out = ang if out is None else np.minimum(out, ang)
    return out


def aspect_ratios(m) -> np.ndarray:
    """sigma1 / sigma2 of each cell's Jacobian at its centre (the bilinear map's), shape (nx-1, ny-1).

    1 for a square or rhombus-free isotropic cell; the element's anisotropy. NaN for degenerate cells.
    """
    x, y = _xy(m)
    if _is_result(m):
        hx = (m.xi[-1] - m.xi[0]) / (len(m.xi) - 1)
        hy = (m.eta[-1] - m.eta[0]) / (len(m.eta) - 1)
    else:
        hx = hy = 1.0  # a ratio: the grid spacing cancels only if the grid is square
    Jc = np.empty(x[:-1, :-1].shape + (2, 2))
    for k, f in enumerate((x, y)):
        Jc[..., k, 0] = 0.5 * ((f[1:, :-1] - f[:-1, :-1]) + (f[1:, 1:] - f[:-1, 1:])) / hx
        Jc[..., k, 1] = 0.5 * ((f[:-1, 1:] - f[:-1, :-1]) + (f[1:, 1:] - f[1:, :-1])) / hy
    ax = singular_values(Jc)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(ax.sigma2 > 0, ax.sigma1 / ax.sigma2, np.nan)


def _stats(v: np.ndarray, worst: str) -> dict:
    finite = np.isfinite(v)
    if not finite.any():
        return {"min": np.nan, "max": np.nan, "mean": np.nan, "worst": None, "nan": int(v.size)}
    w = np.where(finite, v, -np.inf if worst == "max" else np.inf)
    i = int(np.argmax(w) if worst == "max" else np.argmin(w))
    return {
        "min": float(np.min(v[finite])),
        "max": float(np.max(v[finite])),
        "mean": float(np.mean(v[finite])),
        "worst": tuple(int(k) for k in np.unravel_index(i, v.shape)),
        "nan": int((~finite).sum()),
    }


def summary(m) -> dict:
    """One call: min / max / mean and the worst node or cell of every quantity above.

    Returns
    -------
    dict
        ``skewness``, ``sigma1``, ``sigma2``, ``equidistribution_error`` (nodes; worst = largest |.|),
        ``cell_area``, ``min_angle``, ``aspect_ratio`` (cells), each a dict with min, max, mean,
        worst (index) and nan (count); ``tangled_cells`` (count of cells with area <= 0),
        ``tangled_nodes`` (det J <= 0) and ``theta``.
    """
    if not _is_result(m):
        raise TypeError(f"expected an otmesh MeshResult, got {type(m).__name__}")
    J = jacobian(m)
    det = _det(J)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TangledMeshWarning)
        ax = singular_values(J)
        with np.errstate(divide="ignore", invalid="ignore"):
            q = np.where(det > 0, 0.5 * (ax.sigma1 / ax.sigma2 + ax.sigma2 / ax.sigma1), np.nan)
    areas = cell_areas(m)
    eq = equidistribution_error(m)
    out = {
        "theta": m.theta,
        "skewness": _stats(q, "max"),
        "sigma1": _stats(ax.sigma1, "max"),
        "sigma2": _stats(ax.sigma2, "min"),
        "equidistribution_error": _stats(np.abs(eq), "max"),
        "cell_area": _stats(areas, "min"),
        "min_angle": _stats(min_angles(m), "min"),
        "aspect_ratio": _stats(aspect_ratios(m), "max"),
        "tangled_cells": int((areas <= 0).sum()),
        "tangled_nodes": int((~(det > 0)).sum()),
    }
    if out["tangled_cells"] or out["tangled_nodes"]:
        warnings.warn(
            f"tangled mesh: {out['tangled_cells']} cells with area <= 0, {out['tangled_nodes']} nodes "
            f"with det J <= 0 (worst cell {out['cell_area']['worst']})",
            TangledMeshWarning,
            stacklevel=2,
        )
    return out
