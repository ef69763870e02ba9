"""The geometry of a mesh from the Jacobian J of its map (sections 2 and 5 of the paper), in 2-D
and 3-D.

Every function takes a :class:`~otmesh.Mesh` (what :func:`otmesh.solve` and PMA return) or, for
the node quantities, a Jacobian array of shape (..., d, d) (for instance the exact J of
:mod:`otmesh.exact`), and works on whole arrays.

- size, shape and orientation: :func:`singular_values` (sigma1 >= sigma2 [>= sigma3] and the left
  singular vectors: the axes of the circumscribed ellipse / ellipsoid; for the symmetric J of
  optimal transport they are J's eigenpairs);
- :func:`metric_tensor` M = theta^(2/d) J^-T J^-1 (`eqal1` scaled as in `cbjac2`; det M = rho^2 in
  every dimension), :func:`skewness` Q_s, :func:`alignment` Q_a of J against any metric (`eqal3`),
  :func:`equidistribution_error` rho det J / theta - 1 (`eqal2`) at the nodes;
  :func:`cell_equidistribution_error` the same per physical cell, by quadrature;
- per cell: :func:`cell_areas` (signed areas / volumes), :func:`corner_jacobians` (validity),
  :func:`min_angles`, :func:`aspect_ratios`;
- :func:`summary`: min / max / mean of each and the worst cells.

Q_s generalises `qske` to d dimensions as the ratio of the arithmetic to the geometric mean of
the squared singular values, Q_s = (tr(J^T J) / d) / det(J^T J)^(1/d) >= 1, with equality only
where the mesh is locally isotropic; in 2-D it is (sigma1/sigma2 + sigma2/sigma1) / 2.

Where det J <= 0 (a tangled node) the quantities that divide by det J are NaN and a
:class:`TangledMeshWarning` says how many and where; nothing divides by zero.
"""

from __future__ import annotations

import warnings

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
    "cell_equidistribution_error",
    "cell_areas",
    "corner_jacobians",
    "min_angles",
    "aspect_ratios",
    "summary",
]


class TangledMeshWarning(RuntimeWarning):
    """The mesh has nodes with det J <= 0 or cells with a non-positive corner Jacobian.

    Examples
    --------
    >>> import otmesh
    >>> issubclass(otmesh.analysis.TangledMeshWarning, RuntimeWarning)
    True
    """


class Axes:
    """Singular values and left singular vectors of J at every node.

    Attributes
    ----------
    sigma : numpy.ndarray, (..., d)
        sigma1 >= sigma2 [>= sigma3] >= 0.
    u : numpy.ndarray, (..., d, d)
        Column k is the unit left singular vector of sigma_(k+1).
    sigma1, sigma2, sigma3, u1, u2, u3 : numpy.ndarray
        The same one at a time (u_k of shape (..., d)); sigma3 and u3 in 3-D only.

    Parameters
    ----------
    sigma : numpy.ndarray
        Singular values, shape (..., d), largest first.
    u : numpy.ndarray
        Left singular vectors as columns, shape (..., d, d).

    Examples
    --------
    >>> import otmesh
    >>> ax = otmesh.analysis.singular_values(otmesh.uniform_mesh(5))
    >>> float(ax.sigma1.max()), float(ax.sigma2.min())  # the identity map
    (1.0, 1.0)
    """

    def __init__(self, sigma: np.ndarray, u: np.ndarray):
        self.sigma = sigma
        self.u = u

    def __getattr__(self, name):
        if len(name) == 6 and name.startswith("sigma") and name[5].isdigit():
            k = int(name[5]) - 1
            if 0 <= k < self.sigma.shape[-1]:
                return self.sigma[..., k]
        if len(name) == 2 and name[0] == "u" and name[1].isdigit():
            k = int(name[1]) - 1
            if 0 <= k < self.sigma.shape[-1]:
                return self.u[..., :, k]
        raise AttributeError(name)

    def __iter__(self):
        d = self.sigma.shape[-1]
        return iter([self.sigma[..., k] for k in range(d)] + [self.u[..., :, k] for k in range(d)])


def _is_result(obj) -> bool:
    return hasattr(obj, "nodes") and hasattr(obj, "density") and hasattr(obj, "jacobian")


def jacobian(m) -> np.ndarray:
    """The Jacobian J = I + Hess_h phi of the map at every node, shape (*shape, d, d).

    J[i, j] = [[x_xi, x_eta], [y_xi, y_eta]] at node (i, j) (3-D likewise), from the same
    second-order finite differences the solver uses. For an optimal-transport map J is symmetric
    (it is the Hessian of the convex potential P).

    Parameters
    ----------
    m : Mesh or (x, y[, z])
        A mesh (e.g. from :func:`otmesh.solve`) or its node arrays, ``indexing="ij"``.

    Returns
    -------
    numpy.ndarray
        Shape (*shape, d, d).

    Raises
    ------
    TypeError
        m is not an otmesh mesh (nor node arrays).

    Examples
    --------
    >>> import otmesh
    >>> m = otmesh.solve(otmesh.densities.constant(), n=5)
    >>> jacobian(m).shape
    (5, 5, 2, 2)
    """
    if not _is_result(m):
        raise TypeError(f"expected an otmesh Mesh or MeshResult, got {type(m).__name__}")
    return m.jacobian


def _J(obj) -> np.ndarray:
    if _is_result(obj):
        return jacobian(obj)
    J = np.asarray(obj, dtype=np.float64)
    if J.ndim < 2 or J.shape[-1] != J.shape[-2] or J.shape[-1] not in (2, 3):
        raise ValueError(
            f"expected a Mesh or a Jacobian array of shape (..., 2, 2) or (..., 3, 3), got shape {J.shape}"
        )
    return J


def _det(J):
    if J.shape[-1] == 2:
        return J[..., 0, 0] * J[..., 1, 1] - J[..., 0, 1] * J[..., 1, 0]
    return np.linalg.det(J)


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
    """Singular values and left singular vectors of J at every node.

    Parameters
    ----------
    m : Mesh or array (..., d, d)

    Returns
    -------
    Axes
        sigma1 >= sigma2 [>= sigma3] >= 0 and the unit, orthogonal u1, u2 [, u3]: the
        circumscribed ellipse (ellipsoid) of the image of a small circle (sphere) of radius h has
        semi-axes sigma_i h along u_i. For symmetric positive definite J these are its
        eigenvalues and eigenvectors. 2-D uses the closed form; 3-D ``numpy.linalg.eigh``
        (symmetric J) or ``svd``.

    Examples
    --------
    >>> import numpy as np
    >>> ax = singular_values(np.array([[2.0, 0.0], [0.0, 0.5]]))
    >>> float(ax.sigma1), float(ax.sigma2)
    (2.0, 0.5)
    >>> np.round(singular_values(np.diag([1.0, 3.0, 2.0])).sigma, 12).tolist()
    [3.0, 2.0, 1.0]
    """
    J = _J(m)
    if J.shape[-1] == 3:
        if np.array_equal(J, np.swapaxes(J, -1, -2)):
            lam, vec = np.linalg.eigh(J)
            order = np.argsort(-np.abs(lam), axis=-1)
            sigma = np.take_along_axis(np.abs(lam), order, axis=-1)
            u = np.take_along_axis(vec, order[..., None, :], axis=-1)
            return Axes(sigma, u)
        U, s, _ = np.linalg.svd(J)
        return Axes(s, U)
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
    return Axes(np.stack([s1, s2], axis=-1), np.stack([u1, u2], axis=-1))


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
    return Axes(np.stack([s1, s2], axis=-1), np.stack([u1, u2], axis=-1))


def metric_tensor(m, theta=None) -> np.ndarray:
    """M = theta^(2/d) J^-T J^-1 (`eqal1` scaled as in `cbjac2`): the metric the mesh is M-uniform for.

    Its eigenvectors are J's singular vectors and its eigenvalues theta^(2/d) / sigma_i^2; since
    rho det J = theta, det M = rho^2 in every dimension for an exact optimal-transport map.
    ``theta`` defaults to the mesh's theta (needed when a bare Jacobian is passed). Shape
    (..., d, d); NaN where det J <= 0.

    Parameters
    ----------
    m : Mesh, (x, y[, z]) or numpy.ndarray
        A mesh, its node arrays, or Jacobians of shape (..., d, d).
    theta : float, optional
        The scale (default the mesh's theta).

    Returns
    -------
    numpy.ndarray
        Shape (..., d, d), symmetric positive definite.

    Raises
    ------
    ValueError
        Bare Jacobians without ``theta``.

    Examples
    --------
    >>> import numpy as np
    >>> M = metric_tensor(np.diag([2.0, 0.5])[None], theta=1.0)
    >>> np.round(M[0], 12).tolist()
    [[0.25, 0.0], [0.0, 4.0]]
    """
    J = _J(m)
    if theta is None:
        if not _is_result(m):
            raise ValueError("metric_tensor of a bare Jacobian needs theta=")
        theta = m.theta
    d = J.shape[-1]
    det = _det(J)
    bad = ~(det > 0)
    _warn_tangled(bad, "nodes")
    safe = np.where(bad[..., None, None], np.eye(d), J)
    inv = np.linalg.inv(safe)
    M = float(theta) ** (2.0 / d) * np.swapaxes(inv, -1, -2) @ inv
    M[bad] = np.nan
    return M


def _mean_ratio(A) -> np.ndarray:
    """(tr(A) / d) / det(A)^(1/d) for symmetric positive A; NaN where det A <= 0."""
    d = A.shape[-1]
    det = _det(A)
    with np.errstate(divide="ignore", invalid="ignore"):
        q = np.trace(A, axis1=-2, axis2=-1) / d / np.abs(det) ** (1.0 / d)
    return np.where(det > 0, q, np.nan)


def skewness(m) -> np.ndarray:
    """Q_s = (tr(J^T J) / d) / det(J^T J)^(1/d) >= 1 at every node (`qske` in 2-D).

    The ratio of the arithmetic to the geometric mean of the squared singular values: 1 where
    the mesh is locally isotropic; in 2-D (sigma1/sigma2 + sigma2/sigma1)/2. NaN (with a warning)
    where det J <= 0.

    Parameters
    ----------
    m : Mesh, (x, y[, z]) or numpy.ndarray
        A mesh, its node arrays, or Jacobians of shape (..., d, d).

    Returns
    -------
    numpy.ndarray
        Q_s at every node (>= 1; 1 where the cell is a scaled rotation).

    Examples
    --------
    >>> import numpy as np
    >>> float(skewness(np.diag([2.0, 0.5])))
    2.125
    >>> float(skewness(np.eye(3)))
    1.0
    """
    J = _J(m)
    d = J.shape[-1]
    det = _det(J)
    _warn_tangled(~(det > 0), "nodes")
    num = np.sum(J * J, axis=(-2, -1))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(det > 0, num / d / np.abs(det) ** (2.0 / d), np.nan)


def alignment(m, M) -> np.ndarray:
    """Q_a = (tr(J^T M J) / d) / det(J^T M J)^(1/d) (`eqal3`): 1 where the mesh is aligned to M.

    Parameters
    ----------
    m : Mesh or array (..., d, d)
    M : array (d, d) or (..., d, d), or callable M(x, y[, z]) -> (..., d, d) (Mesh only)
        A symmetric positive definite metric, e.g. the mesh's own :func:`metric_tensor`
        (which gives Q_a = 1) or one of `eqal5`, `eqal6`.

    Returns
    -------
    numpy.ndarray
        Q_a at every node (>= 1).

    Raises
    ------
    ValueError
        M of the wrong shape, or a callable M without a mesh.

    Examples
    --------
    >>> import numpy as np
    >>> J = np.diag([2.0, 0.5])
    >>> round(float(alignment(J, np.diag([0.25, 4.0]))), 12)
    1.0
    """
    J = _J(m)
    d = J.shape[-1]
    if callable(M):
        if not _is_result(m):
            raise ValueError("a callable M(x, y) needs a Mesh (to know the physical nodes)")
        M = M(*m.nodes)
    M = np.asarray(M, dtype=np.float64)
    if M.shape[-2:] != (d, d):
        raise ValueError(f"M must have shape (..., {d}, {d}), got {M.shape}")
    try:
        A = np.swapaxes(J, -1, -2) @ M @ J
    except ValueError:
        raise ValueError(f"M of shape {M.shape} does not match the Jacobians of shape {J.shape}") from None
    return _mean_ratio(A)


def equidistribution_error(m) -> np.ndarray:
    """rho(x) det J / theta - 1 at every node (`eqal2`), with theta the continuous `thetadef`.

    Zero for an exact optimal-transport map; O(h^2) for a converged solve.

    Parameters
    ----------
    m : Mesh or (x, y[, z])
        A mesh (e.g. from :func:`otmesh.solve`) or its node arrays, ``indexing="ij"``.

    Returns
    -------
    numpy.ndarray
        One value per node (0 for an exact equidistributing map).

    Raises
    ------
    TypeError
        m is not an otmesh mesh (the density is needed).

    Examples
    --------
    >>> import otmesh
    >>> m = otmesh.solve(otmesh.densities.constant(2.0), n=9)
    >>> float(abs(equidistribution_error(m)).max()) < 1e-12
    True
    """
    if not _is_result(m):
        raise TypeError(f"expected an otmesh Mesh or MeshResult, got {type(m).__name__}")
    det = _det(jacobian(m))
    return m.density(*m.nodes) * det / m.theta - 1.0


def cell_equidistribution_error(m) -> np.ndarray:
    """(integral of rho over each physical cell) / (theta |computational cell|) - 1, per cell.

    Equidistribution (`eqal2`) integrated over a cell: the physical cell is the image of the
    multilinear (bilinear / trilinear) map of its corners, and the integral is 3-point Gauss
    quadrature per axis of rho(X(u)) det(dX/du), the rule :attr:`Mesh.theta` uses, so the errors
    weighted by the computational cell measures sum to zero. At the nodes of a converged solve
    :func:`equidistribution_error` is constant (theta_h / theta - 1, the discrete equation
    holds there exactly); per cell it carries where the mesh is under-resolved. O(h^2) for a
    smooth density. Shape (nx - 1, ny - 1[, nz - 1]).

    Parameters
    ----------
    m : Mesh or (x, y[, z])
        A mesh (e.g. from :func:`otmesh.solve`) or its node arrays, ``indexing="ij"``.

    Returns
    -------
    numpy.ndarray
        One value per cell.

    Raises
    ------
    TypeError
        m is not an otmesh mesh (the density is needed).

    Examples
    --------
    >>> import otmesh
    >>> m = otmesh.solve(otmesh.densities.constant(2.0), n=9)
    >>> float(abs(cell_equidistribution_error(m)).max()) < 1e-12
    True
    """
    from . import _core

    if not _is_result(m):
        raise TypeError(f"expected an otmesh Mesh or MeshResult, got {type(m).__name__}")
    integrals = _core.integrate_density_cells(
        m._grid, [np.ascontiguousarray(c) for c in m.nodes], m.density.core_for(m.dim)
    )
    h = [(hi - lo) / (c - 1) for (lo, hi), c in zip(m.domain, m.shape)]
    return integrals / (m.theta * float(np.prod(h))) - 1.0


def _nodes(m) -> tuple:
    if _is_result(m):
        return tuple(m.nodes)
    try:
        arrays = tuple(np.asarray(c, dtype=np.float64) for c in m)
    except TypeError:
        raise TypeError(
            "expected a Mesh, a MeshResult or a pair of node arrays (x, y) (a triple (x, y, z) in 3-D)"
        ) from None
    d = len(arrays)
    if (
        d not in (2, 3)
        or any(a.shape != arrays[0].shape for a in arrays)
        or arrays[0].ndim != d
        or min(arrays[0].shape) < 2
    ):
        raise ValueError(
            "node arrays must be (x, y) of shape (nx, ny) or (x, y, z) of shape (nx, ny, nz), "
            f"at least 2 nodes per axis; got shapes {[a.shape for a in arrays]}"
        )
    return arrays


def _xy(m):
    """The 2-D node arrays (x, y) of a mesh or a pair of arrays (checked)."""
    nodes = _nodes(m)
    if len(nodes) != 2:
        raise ValueError("expected a 2-D mesh")
    return nodes


def _cell_geometry(m):
    from . import _core

    if _is_result(m):
        return m.cell_measures, m.corner_jacobians
    nodes = _nodes(m)
    if min(nodes[0].shape) < 3:
        raise ValueError("cell geometry of bare node arrays needs at least 3 nodes per axis")
    grid = _core.make_grid([_core.Axis(s, 0.0, 1.0, _core.Boundary.neumann) for s in nodes[0].shape])
    return _core.cell_geometry(grid, [np.ascontiguousarray(c) for c in nodes])


def cell_areas(m) -> np.ndarray:
    """Signed areas (2-D) or volumes (3-D) of the cells, shape (nx-1, ny-1[, nz-1]); > 0 when untangled.

    The exact integral of det of each cell's bilinear (trilinear) map; for a quadrilateral, half
    the cross product of the diagonals.

    Parameters
    ----------
    m : Mesh or (x, y[, z])
        A mesh (e.g. from :func:`otmesh.solve`) or its node arrays, ``indexing="ij"``.

    Returns
    -------
    numpy.ndarray
        Shape (nx-1, ny-1[, nz-1]).

    Examples
    --------
    >>> import numpy as np
    >>> x, y = np.meshgrid(np.linspace(0, 2, 3), np.linspace(0, 1, 3), indexing="ij")
    >>> cell_areas((x, y)).tolist()
    [[0.5, 0.5], [0.5, 0.5]]
    """
    nodes = _nodes(m)
    if len(nodes) == 2 and not _is_result(m):
        x, y = nodes
        return 0.5 * (
            (x[1:, 1:] - x[:-1, :-1]) * (y[:-1, 1:] - y[1:, :-1])
            - (x[:-1, 1:] - x[1:, :-1]) * (y[1:, 1:] - y[:-1, :-1])
        )
    return _cell_geometry(m)[0]


def corner_jacobians(m) -> np.ndarray:
    """The smallest corner Jacobian of every cell, shape (nx-1, ny-1[, nz-1]).

    At each of a cell's 2^d corners, det of the d edge vectors from that corner into the cell. A
    cell is valid when all are positive: a convex, positively oriented quadrilateral, or a
    hexahedron whose corners all keep their orientation (the usual finite-element test). A
    quadrilateral with positive area can still fail it (a corner triangle inverted).

    Parameters
    ----------
    m : Mesh or (x, y[, z])
        A mesh (e.g. from :func:`otmesh.solve`) or its node arrays, ``indexing="ij"``.

    Returns
    -------
    numpy.ndarray
        Shape (nx-1, ny-1[, nz-1]).

    Examples
    --------
    >>> import numpy as np
    >>> x, y = np.meshgrid(np.linspace(0, 1, 3), np.linspace(0, 1, 3), indexing="ij")
    >>> float(corner_jacobians((x, y)).min())
    0.25
    """
    return _cell_geometry(m)[1]


def _edges2(x, y):
    """The four edge vectors of every cell, counter-clockwise in the computational grid:
    P00 -> P10 -> P11 -> P01 -> P00, each as (dx, dy) arrays of shape (nx-1, ny-1)."""
    x00, x10, x11, x01 = x[:-1, :-1], x[1:, :-1], x[1:, 1:], x[:-1, 1:]
    y00, y10, y11, y01 = y[:-1, :-1], y[1:, :-1], y[1:, 1:], y[:-1, 1:]
    return [(x10 - x00, y10 - y00), (x11 - x10, y11 - y10), (x01 - x11, y01 - y11), (x00 - x01, y00 - y01)]


def _corner(nodes, bits):
    """The node arrays of one corner of every cell (bit a: offset 1 along axis a)."""
    sl = tuple(slice(1, None) if b else slice(None, -1) for b in bits)
    return np.stack([c[sl] for c in nodes], axis=-1)


def min_angles(m) -> np.ndarray:
    """The smallest angle of every cell in degrees, shape (nx-1, ny-1[, nz-1]) (90 on a uniform grid).

    2-D: the smallest interior angle of the quadrilateral, 180 - the turn between consecutive
    edges, signed by orientation, so a corner turning the wrong way (a tangled or non-convex cell)
    counts as a reflex angle (> 180) and the cell's other angles shrink. 3-D: the smallest angle
    between two of the three edges that meet at a corner, over the 8 corners.

    Parameters
    ----------
    m : Mesh or (x, y[, z])
        A mesh (e.g. from :func:`otmesh.solve`) or its node arrays, ``indexing="ij"``.

    Returns
    -------
    numpy.ndarray
        Degrees, shape (nx-1, ny-1[, nz-1]).

    Examples
    --------
    >>> import numpy as np
    >>> x, y, z = np.meshgrid(*(np.linspace(0, 1, 3),) * 3, indexing="ij")
    >>> float(min_angles((x, y, z)).min())
    90.0
    """
    nodes = _nodes(m)
    if len(nodes) == 2:
        e = _edges2(*nodes)
        out = np.full(tuple(s - 1 for s in nodes[0].shape), np.inf)
        for k in range(4):
            (ax, ay), (bx, by) = e[k - 1], e[k]
            turn = np.degrees(np.arctan2(ax * by - ay * bx, ax * bx + ay * by))
            out = np.minimum(out, 180.0 - turn)
        return out
    out = np.full(tuple(s - 1 for s in nodes[0].shape), np.inf)
    for c in range(8):
        bits = [(c >> a) & 1 for a in range(3)]
        P = _corner(nodes, bits)
        edges = []
        for a in range(3):
            other = list(bits)
            other[a] ^= 1
            edges.append(_corner(nodes, other) - P)
        for a, b in ((0, 1), (0, 2), (1, 2)):
            u, v = edges[a], edges[b]
            cos = np.sum(u * v, axis=-1) / (np.linalg.norm(u, axis=-1) * np.linalg.norm(v, axis=-1))
            out = np.minimum(out, np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))
    return out


def aspect_ratios(m) -> np.ndarray:
    """sigma_max / sigma_min of each cell's Jacobian at its centre (the multilinear map's), shape (nx-1, ny-1[, nz-1]).

    1 for a square (cube) cell; the element's anisotropy. NaN for degenerate cells.

    Parameters
    ----------
    m : Mesh or (x, y[, z])
        A mesh (e.g. from :func:`otmesh.solve`) or its node arrays, ``indexing="ij"``.

    Returns
    -------
    numpy.ndarray
        Shape (nx-1, ny-1[, nz-1]), >= 1.

    Examples
    --------
    >>> import numpy as np
    >>> x, y = np.meshgrid(np.linspace(0, 4, 3), np.linspace(0, 1, 3), indexing="ij")
    >>> aspect_ratios((x, y)).tolist()
    [[4.0, 4.0], [4.0, 4.0]]
    """
    nodes = _nodes(m)
    d = len(nodes)
    if _is_result(m):
        h = [(a[-1] - a[0]) / (len(a) - 1) for a in m.axes]
    else:
        h = [1.0] * d  # a ratio: the grid spacing cancels only if the grid is square
    Jc = np.zeros(tuple(s - 1 for s in nodes[0].shape) + (d, d))
    for c in range(2**d):
        bits = [(c >> a) & 1 for a in range(d)]
        P = _corner(nodes, bits)
        for a in range(d):
            sign = 1.0 if bits[a] else -1.0
            Jc[..., :, a] += sign * P / (2 ** (d - 1) * h[a])
    ax = singular_values(Jc)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(ax.sigma[..., -1] > 0, ax.sigma[..., 0] / ax.sigma[..., -1], np.nan)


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
        ``skewness``, ``sigma1``, ``sigma2`` (``sigma3`` in 3-D), ``equidistribution_error``
        (nodes; worst = largest |.|), ``cell_area``, ``corner_jacobian``, ``min_angle``,
        ``aspect_ratio`` (cells), each a dict with min, max, mean, worst (index) and nan
        (count); ``tangled_cells`` (cells with a corner Jacobian <= 0: not valid),
        ``tangled_nodes`` (det J <= 0) and ``theta``.

    Parameters
    ----------
    m : Mesh or (x, y[, z])
        A mesh (e.g. from :func:`otmesh.solve`) or its node arrays, ``indexing="ij"``.

    Raises
    ------
    TypeError
        m is not an otmesh mesh.

    Examples
    --------
    >>> import otmesh
    >>> s = summary(otmesh.solve(otmesh.densities.ring(10, 200, 0.25), n=33, domain=((-0.5, 0.5),) * 2))
    >>> s["tangled_cells"], s["skewness"]["min"] > 1 - 1e-12  # Q_s >= 1 (AM-GM), up to rounding
    (0, True)
    """
    if not _is_result(m):
        raise TypeError(f"expected an otmesh Mesh or MeshResult, got {type(m).__name__}")
    J = jacobian(m)
    det = _det(J)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TangledMeshWarning)
        ax = singular_values(J)
        q = skewness(J)
    areas, corners = _cell_geometry(m)
    eq = equidistribution_error(m)
    out = {"theta": m.theta, "skewness": _stats(q, "max")}
    for k in range(J.shape[-1]):
        out[f"sigma{k + 1}"] = _stats(ax.sigma[..., k], "max" if k == 0 else "min")
    out.update(
        {
            "equidistribution_error": _stats(np.abs(eq), "max"),
            "cell_area": _stats(areas, "min"),
            "corner_jacobian": _stats(corners, "min"),
            "min_angle": _stats(min_angles(m), "min"),
            "aspect_ratio": _stats(aspect_ratios(m), "max"),
            "tangled_cells": int((~(corners > 0)).sum()),
            "tangled_nodes": int((~(det > 0)).sum()),
        }
    )
    if out["tangled_cells"] or out["tangled_nodes"]:
        warnings.warn(
            f"tangled mesh: {out['tangled_cells']} cells with a corner Jacobian <= 0, {out['tangled_nodes']} "
            f"nodes with det J <= 0 (worst cell {out['corner_jacobian']['worst']})",
            TangledMeshWarning,
            stacklevel=2,
        )
    return out
