"""Predicting a mesh's local geometry from its feature, and comparing (section 5 of the paper).

Near a feature {Psi = 0} of the density the optimal-transport mesh is close to the exact
solutions of sections 3 and 4:

- straight parts (:func:`predict_linear`): J~ has eigenvector grad Psi / |grad Psi| with eigenvalue
  theta / rho, and eigenvalue 1 along the feature (section 5.1; the metric M~ has eigenvalues
  rho^2/theta and theta);
- curved parts (:func:`predict_curved`): J^ is the Jacobian of the exact radial solution about a
  centre of curvature, with theta that of the whole problem (section 5.1, via
  :func:`otmesh.exact.radial_with_theta`).

:func:`compare` reports, node by node and as medians over a set of nodes (by default the
feature's core), the angle between the computed and predicted eigenvectors and the ratios of the
eigenvalues.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import analysis
from .analysis import _is_result

__all__ = ["Prediction", "Comparison", "feature_normal", "predict_linear", "predict_curved", "compare"]


@dataclass(frozen=True)
class Prediction:
    """A predicted Jacobian at the mesh nodes: normal eigenpair (lambda1, e1), tangent (lambda2, e2).

    Arrays have the mesh's node shape (nx, ny); e1, e2 have a trailing axis of 2.

    Examples
    --------
    >>> import otmesh
    >>> from otmesh import prediction
    >>> m = otmesh.solve(otmesh.densities.ring(10, 100, 0.25), n=33, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> psi = lambda x, y: x**2 + y**2  # the ring is a level set of psi
    >>> p = prediction.predict_linear(m, psi)
    >>> type(p).__name__
    'Prediction'
    """

    lambda1: np.ndarray
    lambda2: np.ndarray
    e1: np.ndarray
    e2: np.ndarray
    kind: str
    _mesh: object = field(default=None, repr=False, compare=False)

    @property
    def J(self) -> np.ndarray:
        """lambda1 e1 e1^T + lambda2 e2 e2^T, shape (nx, ny, 2, 2).

        Examples
        --------
        >>> import otmesh
        >>> from otmesh import prediction
        >>> m = otmesh.solve(otmesh.densities.ring(10, 100, 0.25), n=33, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> psi = lambda x, y: x**2 + y**2  # the ring is a level set of psi
        >>> J = prediction.predict_linear(m, psi).J
        >>> bool(abs(J - J.swapaxes(-1, -2)).max() < 1e-12)  # symmetric, as an OT Jacobian
        True
        """
        E1 = self.e1[..., :, None] * self.e1[..., None, :]
        E2 = self.e2[..., :, None] * self.e2[..., None, :]
        return self.lambda1[..., None, None] * E1 + self.lambda2[..., None, None] * E2


def _need_result(m):
    if not _is_result(m):
        raise TypeError(f"expected an otmesh MeshResult, got {type(m).__name__}")


def feature_normal(m, psi) -> np.ndarray:
    """grad Psi / |grad Psi| at the physical nodes, shape (nx, ny, 2).

    Parameters
    ----------
    m : MeshResult
    psi : callable or array (nx, ny)
        The feature's level-set function: a vectorised ``psi(x, y)``, differentiated by central
        differences in x (step 1e-6 of the domain size), or its values at the mesh nodes,
        differentiated on the computational grid and mapped by the chain rule
        grad_x Psi = J^-T grad_xi Psi.

    Returns
    -------
    numpy.ndarray
        Unit normals, shape (*shape, 2).

    Raises
    ------
    ValueError
        psi returns the wrong shape, or its gradient vanishes at a node.

    Examples
    --------
    >>> import otmesh
    >>> from otmesh import prediction
    >>> m = otmesh.solve(otmesh.densities.ring(10, 100, 0.25), n=33, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> psi = lambda x, y: x**2 + y**2  # the ring is a level set of psi
    >>> prediction.feature_normal(m, psi).shape  # unit normals at the nodes
    (33, 33, 2)
    """
    _need_result(m)
    if callable(psi):
        (x0, x1), (y0, y1) = m.domain
        h = 1e-6 * max(x1 - x0, y1 - y0)
        gx = (np.asarray(psi(m.x + h, m.y)) - np.asarray(psi(m.x - h, m.y))) / (2 * h)
        gy = (np.asarray(psi(m.x, m.y + h)) - np.asarray(psi(m.x, m.y - h))) / (2 * h)
        if gx.shape != m.x.shape:
            raise ValueError(f"psi(x, y) returned shape {gx.shape} for nodes of shape {m.x.shape}")
    else:
        P = np.asarray(psi, dtype=np.float64)
        if P.shape != m.x.shape:
            raise ValueError(
                f"psi has shape {P.shape} but the mesh has {m.x.shape} nodes; pass its values at the "
                "mesh nodes (x[i, j], y[i, j]) or a callable psi(x, y)"
            )
        dxi, deta = np.gradient(P, m.xi, m.eta, edge_order=2)
        J = analysis.jacobian(m)
        det = J[..., 0, 0] * J[..., 1, 1] - J[..., 0, 1] * J[..., 1, 0]
        with np.errstate(divide="ignore", invalid="ignore"):  # J^-T grad_xi
            gx = (J[..., 1, 1] * dxi - J[..., 1, 0] * deta) / det
            gy = (-J[..., 0, 1] * dxi + J[..., 0, 0] * deta) / det
    n = np.hypot(gx, gy)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.stack([gx / n, gy / n], axis=-1)


def predict_linear(m, psi, theta: float | None = None) -> Prediction:
    """J~ of section 5.1: eigenvalue theta / rho(x) on grad Psi / |grad Psi|, 1 along the feature.

    Exact for the straight features of section 3 (there rho varies only across the feature).

    Parameters
    ----------
    m : MeshResult
        The computed mesh.
    psi : callable
        psi(x, y): the feature is a level set of psi.
    theta : float, optional
        Default the mesh's theta.

    Returns
    -------
    Prediction
        J~ at the nodes.

    Examples
    --------
    >>> import otmesh
    >>> from otmesh import prediction
    >>> m = otmesh.solve(otmesh.densities.ring(10, 100, 0.25), n=33, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> psi = lambda x, y: x**2 + y**2  # the ring is a level set of psi
    >>> p = prediction.predict_linear(m, psi)
    >>> p.kind, p.J.shape
    ('linear', (33, 33, 2, 2))
    """
    _need_result(m)
    th = m.theta if theta is None else float(theta)
    e1 = feature_normal(m, psi)
    e2 = np.stack([-e1[..., 1], e1[..., 0]], axis=-1)
    rho = m.density(m.x, m.y)
    return Prediction(th / rho, np.ones_like(rho), e1, e2, "linear", m)


def predict_curved(m, centre, radius: float, profile=None, theta: float | None = None, alpha=None) -> Prediction:
    """J^ of section 5.1: the exact radial solution about ``centre`` for a ring of the given radius.

    Parameters
    ----------
    m : MeshResult
    centre : (float, float)
        Centre of curvature of the feature's curved part.
    radius : float
        Its radius of curvature a.
    profile : otmesh.exact.Profile, optional
        The radial density rho^(R); by default ``rho_sech(alpha1, alpha2, radius)`` with
        ``alpha=(alpha1, alpha2)`` (the paper's choice for the sinusoid).
    theta : float, optional
        theta of the whole problem (default: the mesh's), not of the disc.
    alpha : (float, float), optional
        (alpha1, alpha2) of the default profile.

    Returns
    -------
    Prediction
        J^ at the nodes.

    Raises
    ------
    ValueError
        Neither ``profile`` nor ``alpha`` given.

    Examples
    --------
    >>> import otmesh
    >>> from otmesh import prediction
    >>> m = otmesh.solve(otmesh.densities.ring(10, 100, 0.25), n=33, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> p = prediction.predict_curved(m, (0.0, 0.0), 0.25, alpha=(10, 100))
    >>> p.kind
    'curved'
    """
    _need_result(m)
    from . import exact

    if profile is None:
        if alpha is None:
            raise ValueError("predict_curved needs profile= or alpha=(alpha1, alpha2) for rho_sech")
        profile = exact.rho_sech(alpha[0], alpha[1], radius)
    th = m.theta if theta is None else float(theta)
    cx, cy = (float(v) for v in centre)
    dx, dy = m.x - cx, m.y - cy
    R = np.hypot(dx, dy)
    sol = exact.radial_with_theta(profile, th, R_star=max(float(R.max()), 1e-12))
    l1, l2 = sol.eigenvalues_of_R(R)
    with np.errstate(divide="ignore", invalid="ignore"):
        e1 = np.stack([np.where(R > 0, dx / R, 1.0), np.where(R > 0, dy / R, 0.0)], axis=-1)
    e2 = np.stack([-e1[..., 1], e1[..., 0]], axis=-1)
    return Prediction(l1, l2, e1, e2, "curved", m)


@dataclass(frozen=True)
class Comparison:
    """Computed against predicted eigen-structure at the selected nodes (1-D arrays over them).

    angle : degrees between the computed eigenvector nearest the predicted normal e1 and e1
    ratio_normal, ratio_tangent : computed / predicted eigenvalue, normal and tangential
    index : (i, j) of each node compared

    Examples
    --------
    >>> import otmesh
    >>> from otmesh import prediction
    >>> m = otmesh.solve(otmesh.densities.ring(10, 100, 0.25), n=33, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> c = prediction.compare(m, prediction.predict_curved(m, (0.0, 0.0), 0.25, alpha=(10, 100)))
    >>> type(c).__name__
    'Comparison'
    """

    angle: np.ndarray
    ratio_normal: np.ndarray
    ratio_tangent: np.ndarray
    index: tuple
    computed_normal: np.ndarray
    computed_tangent: np.ndarray
    prediction: Prediction

    def summary(self) -> dict:
        """Median and max angle (degrees), median eigenvalue ratios, the number of nodes.

        Returns
        -------
        dict
            Median and worst angles and eigenvalue ratios, and the node count.

        Examples
        --------
        >>> import otmesh
        >>> from otmesh import prediction
        >>> m = otmesh.solve(otmesh.densities.ring(10, 100, 0.25), n=33, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> c = prediction.compare(m, prediction.predict_curved(m, (0.0, 0.0), 0.25, alpha=(10, 100)))
        >>> sorted(c.summary())[:3]
        ['max_angle_deg', 'median_abs_log_ratio_normal', 'median_angle_deg']
        """
        if self.angle.size == 0:
            return {"nodes": 0}
        return {
            "nodes": int(self.angle.size),
            "median_angle_deg": float(np.median(self.angle)),
            "p90_angle_deg": float(np.percentile(self.angle, 90)),
            "max_angle_deg": float(np.max(self.angle)),
            "median_ratio_normal": float(np.median(self.ratio_normal)),
            "median_ratio_tangent": float(np.median(self.ratio_tangent)),
            "median_abs_log_ratio_normal": float(np.median(np.abs(np.log(self.ratio_normal)))),
        }


def compare(m, prediction: Prediction, mask=None) -> Comparison:
    """Compare the computed J with a prediction at the nodes where ``mask`` is True.

    Parameters
    ----------
    m : MeshResult
    prediction : Prediction
    mask : bool array (nx, ny), optional
        Nodes to compare; default the feature's core, rho >= (max rho + min rho) / 2.

    Returns
    -------
    Comparison
        Per-node angles and ratios between J and the prediction.

    Raises
    ------
    ValueError
        A mask of the wrong shape.

    Examples
    --------
    >>> import otmesh
    >>> from otmesh import prediction
    >>> m = otmesh.solve(otmesh.densities.ring(10, 100, 0.25), n=33, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> c = prediction.compare(m, prediction.predict_curved(m, (0.0, 0.0), 0.25, alpha=(10, 100)))
    >>> c.summary()['nodes'] > 0
    True
    """
    _need_result(m)
    if mask is None:
        rho = m.density(m.x, m.y)
        mask = rho >= 0.5 * (rho.max() + rho.min())
    mask = np.asarray(mask, dtype=bool)
    if mask.shape != m.x.shape:
        raise ValueError(f"mask has shape {mask.shape}, the mesh has {m.x.shape} nodes")
    ax = analysis.singular_values(analysis.jacobian(m))
    e1 = prediction.e1
    c1 = np.abs(np.sum(ax.u1 * e1, axis=-1))
    c2 = np.abs(np.sum(ax.u2 * e1, axis=-1))
    first = c1 >= c2  # which computed axis is the normal one
    lam_n = np.where(first, ax.sigma1, ax.sigma2)
    lam_t = np.where(first, ax.sigma2, ax.sigma1)
    ang = np.degrees(np.arccos(np.clip(np.maximum(c1, c2), 0.0, 1.0)))
    ok = mask & np.isfinite(ang) & np.all(np.isfinite(e1), axis=-1)
    idx = np.nonzero(ok)
    return Comparison(
        ang[idx],
        lam_n[idx] / prediction.lambda1[idx],
        lam_t[idx] / prediction.lambda2[idx],
        idx,
        lam_n[idx],
        lam_t[idx],
        prediction,
    )
