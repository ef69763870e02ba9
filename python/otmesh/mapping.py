"""The map of a mesh at any point: x(xi) between the nodes, and its inverse.

A mesh is the image of a uniform grid; its cells are the images of the grid's cells under the
multilinear (bilinear in 2-D, trilinear in 3-D) interpolant of the nodes. :func:`forward`
evaluates that interpolant at arbitrary points of the computational box: it is continuous,
exact at the nodes (to rounding), and it is the map the mesh's own cells represent, so a point
of a computational cell lands in the physical cell the mesh draws. :func:`inverse` solves
x(xi) = p for xi by a damped Newton iteration on the same interpolant (one-to-one on a valid
mesh: an optimal-transport map is monotone). Both work in any dimension.
"""

from __future__ import annotations

import numpy as np

from . import _checks

__all__ = ["forward", "inverse", "field_at"]


def _points(points, dim: int, name: str) -> np.ndarray:
    p = np.asarray(points)
    if p.dtype.kind not in "fiu":
        raise TypeError(f"{name} must be real numbers, got dtype {p.dtype}")
    p = np.asarray(p, dtype=np.float64)
    if p.ndim == 1 and p.shape[0] == dim:
        p = p[None, :]
    if p.ndim != 2 or p.shape[1] != dim:
        raise ValueError(f"{name} must have shape (k, {dim}) for a {dim}-D mesh, got {np.shape(points)}")
    if not np.isfinite(p).all():
        bad = int(np.count_nonzero(~np.isfinite(p).all(axis=1)))
        raise ValueError(f"{name}: {bad} of {p.shape[0]} points are not finite")
    return p


def _check_outside(mesh, p: np.ndarray, outside: str, name: str) -> None:
    """Refuse (``outside="raise"``) points beyond 1e-12 of the box's width on a non-periodic
    axis; ``"clip"`` lets :func:`_into_box` move them onto its boundary."""
    if outside not in ("raise", "clip"):
        raise ValueError(f'outside must be "raise" or "clip", got {outside!r}')
    if outside == "clip":
        return
    for a, ((lo, hi), bc) in enumerate(zip(mesh.domain, mesh.bc)):
        if bc == "periodic":
            continue
        tol = 1e-12 * max(hi - lo, abs(lo), abs(hi))
        out = (p[:, a] < lo - tol) | (p[:, a] > hi + tol)
        if out.any():
            first = int(np.flatnonzero(out)[0])
            raise ValueError(
                f"{name}: {int(out.sum())} of {p.shape[0]} points lie outside the box in "
                f"{_checks.AXIS_NAMES[a]} ({lo:g}, {hi:g}), the first {tuple(float(v) for v in p[first])}; "
                'pass outside="clip" to move them onto its boundary'
            )


def _into_box(mesh, p: np.ndarray):
    """The points in the box: periodic axes wrapped by whole periods (returned as ``shift``,
    what the map's image moves by), the other axes clipped."""
    q = p.copy()
    shift = np.zeros_like(q)
    for a, ((lo, hi), bc) in enumerate(zip(mesh.domain, mesh.bc)):
        if bc == "periodic":
            k = np.floor((q[:, a] - lo) / (hi - lo))
            q[:, a] -= k * (hi - lo)
            shift[:, a] = k * (hi - lo)
        else:
            np.clip(q[:, a], lo, hi, out=q[:, a])
    return q, shift


def _cell_coordinates(mesh, p: np.ndarray):
    """Cell index (k, dim) and local coordinates in [0, 1] (k, dim) of points inside the box."""
    idx = np.empty(p.shape, dtype=np.int64)
    loc = np.empty_like(p)
    for a, ((lo, hi), n) in enumerate(zip(mesh.domain, mesh.shape)):
        h = (hi - lo) / (n - 1)
        t = (p[:, a] - lo) / h
        i = np.clip(np.floor(t).astype(np.int64), 0, n - 2)
        idx[:, a] = i
        loc[:, a] = t - i
    return idx, loc


def _evaluate(fields, shape, domain, idx: np.ndarray, loc: np.ndarray, jacobian: bool):
    """The multilinear interpolant of node fields (arrays of ``shape``) at the points, shape
    (k, len(fields)), and (when asked) its derivatives d field / d xi, shape (k, len(fields), dim)."""
    d = len(shape)
    flat = [np.ravel(f) for f in fields]
    h = np.array([(hi - lo) / (n - 1) for (lo, hi), n in zip(domain, shape)])
    x = np.zeros((loc.shape[0], len(flat)))
    J = np.zeros((loc.shape[0], len(flat), d)) if jacobian else None
    for corner in range(1 << d):
        bits = [(corner >> a) & 1 for a in range(d)]
        k = np.ravel_multi_index(tuple(idx[:, a] + bits[a] for a in range(d)), shape)
        factors = [loc[:, a] if bits[a] else 1.0 - loc[:, a] for a in range(d)]
        w = np.prod(np.stack(factors), axis=0)
        corner_x = np.stack([f[k] for f in flat], axis=-1)
        x += w[:, None] * corner_x
        if J is not None:
            for b in range(d):
                dw = np.full_like(w, (1.0 if bits[b] else -1.0) / h[b])
                for a in range(d):
                    if a != b:
                        dw = dw * factors[a]
                J[:, :, b] += dw[:, None] * corner_x
    return x, J


def _map_at(mesh, xi: np.ndarray, jacobian: bool):
    """x(xi) (and dx/dxi) for xi inside the box on non-periodic axes, anywhere on periodic ones."""
    q, shift = _into_box(mesh, xi)
    idx, loc = _cell_coordinates(mesh, q)
    x, J = _evaluate(mesh.nodes, mesh.shape, mesh.domain, idx, loc, jacobian)
    return x + shift, J


def forward(mesh, points, *, outside: str = "raise") -> np.ndarray:
    """The images x(xi) of computational points under the mesh's map.

    Parameters
    ----------
    mesh : Mesh
        Any otmesh mesh (2-D or 3-D).
    points : array_like, shape (k, dim)
        Points of the computational box ``mesh.domain`` (a single point may be given as shape
        (dim,)). On a periodic axis any coordinate is accepted (the map repeats, shifted by the
        period).
    outside : {"raise", "clip"}
        What a point outside the box (beyond 1e-12 of its width) gets: a ValueError naming how
        many and the first, or the image of the nearest point of the box.

    Returns
    -------
    numpy.ndarray, shape (k, dim)
        The multilinear interpolant of the nodes at the points: the nodes themselves at the grid
        points, continuous, and inside each cell the map whose image the mesh draws.

    Examples
    --------
    >>> import numpy as np, otmesh
    >>> m = otmesh.solve(otmesh.densities.ring(10, 50, 0.25), n=17, domain=((-0.5, 0.5),) * 2)
    >>> bool(np.allclose(otmesh.mapping.forward(m, [[m.xi[3], m.eta[5]]]), [[m.x[3, 5], m.y[3, 5]]]))
    True
    """
    p = _points(points, mesh.dim, "points")
    _check_outside(mesh, p, outside, "points")
    return _map_at(mesh, p, False)[0]


def inverse(mesh, points, *, outside: str = "raise", tol: float = 1e-12, max_iterations: int = 100) -> np.ndarray:
    """The computational points xi with x(xi) = points: the inverse of :func:`forward`.

    Parameters
    ----------
    mesh : Mesh
        A valid mesh (every cell untangled), so that its multilinear map is one-to-one.
    points : array_like, shape (k, dim)
        Physical points of the box.
    outside : {"raise", "clip"}
        As in :func:`forward`.
    tol : float
        Stop when |x(xi) - p| <= tol times the box's width, for every point.
    max_iterations : int
        Newton steps allowed.

    Returns
    -------
    numpy.ndarray, shape (k, dim)

    Raises
    ------
    ValueError
        Points outside the box (``outside="raise"``), or points for which Newton did not converge
        (a tangled mesh), counted.

    Examples
    --------
    >>> import numpy as np, otmesh
    >>> m = otmesh.solve(otmesh.densities.ring(10, 50, 0.25), n=17, domain=((-0.5, 0.5),) * 2)
    >>> p = np.array([[0.1, -0.2], [0.3, 0.3]])
    >>> bool(np.allclose(otmesh.mapping.forward(m, otmesh.mapping.inverse(m, p)), p, atol=1e-12))
    True
    """
    p = _points(points, mesh.dim, "points")
    _check_outside(mesh, p, outside, "points")
    p, shift = _into_box(mesh, p)
    periodic = np.array([bc == "periodic" for bc in mesh.bc])
    lo = np.array([b[0] for b in mesh.domain])
    hi = np.array([b[1] for b in mesh.domain])
    lo = np.where(periodic, -np.inf, lo)
    hi = np.where(periodic, np.inf, hi)
    scale = float(max(b[1] - b[0] for b in mesh.domain))
    xi = p.copy()  # the map sends the box onto itself: the identity is the first guess
    x, J = _map_at(mesh, xi, True)
    assert J is not None
    r = x - p
    todo = np.arange(p.shape[0])
    for _ in range(max_iterations):
        todo = todo[np.abs(r[todo]).max(axis=1) > tol * scale]
        if todo.size == 0:
            break
        step = np.linalg.solve(J[todo], r[todo][..., None])[..., 0]
        base = np.linalg.norm(r[todo], axis=1)
        alpha = np.ones(todo.size)
        accepted = np.zeros(todo.size, dtype=bool)
        trial = xi[todo].copy()
        # backtracking on |x(xi) - p|: the piecewise map's Jacobian jumps across cells
        for _halving in range(40):
            cand = np.clip(xi[todo] - alpha[:, None] * step, lo, hi)
            cx, _ = _map_at(mesh, cand, False)
            better = ~accepted & (np.linalg.norm(cx - p[todo], axis=1) < base)
            trial[better] = cand[better]
            accepted |= better
            if accepted.all():
                break
            alpha = np.where(accepted, alpha, 0.5 * alpha)
        if not accepted.any():
            break
        xi[todo] = trial
        cx, cJ = _map_at(mesh, xi[todo], True)
        assert cJ is not None
        r[todo] = cx - p[todo]
        J[todo] = cJ
    err = np.abs(r).max(axis=1)
    bad = err > tol * scale
    if bad.any():
        first = int(np.flatnonzero(bad)[0])
        raise ValueError(
            f"inverse map: Newton did not converge at {int(bad.sum())} of {p.shape[0]} points (the first "
            f"{tuple(float(v) for v in p[first])}, |x(xi) - p| = {err[first]:.2e}); is the mesh valid?"
        )
    return xi + shift


def field_at(mesh, values, xi) -> np.ndarray:
    """A node field of the mesh (an array of ``mesh.shape``) at computational points xi (k, dim),
    interpolated multilinearly over the logical grid: the field as a function on the mesh, pulled
    back (with :func:`inverse`, the field at physical points). Periodic axes wrap; points outside
    the box on the other axes take the value at the nearest boundary point.

    Parameters
    ----------
    mesh : Mesh
        The mesh whose nodes carry the values.
    values : numpy.ndarray
        Node values, shape ``mesh.shape``.
    xi : numpy.ndarray
        Computational points, shape (k, d).

    Returns
    -------
    numpy.ndarray
        The multilinear interpolant at the points, shape (k,).

    Raises
    ------
    ValueError
        values of the wrong shape, or points outside the box.

    Examples
    --------
    >>> import numpy as np, otmesh
    >>> m = otmesh.uniform_mesh(5, ((0, 1), (0, 1)))
    >>> float(field_at(m, m.x + 2 * m.y, [[0.3, 0.1]])[0])
    0.5
    """
    v = np.asarray(values, dtype=np.float64)
    if v.shape != tuple(mesh.shape):
        raise ValueError(f"values must have the mesh's shape {tuple(mesh.shape)}, got {v.shape}")
    q, _ = _into_box(mesh, _points(xi, mesh.dim, "xi"))  # a field repeats without a shift
    idx, loc = _cell_coordinates(mesh, q)
    out, _ = _evaluate((v,), mesh.shape, mesh.domain, idx, loc, False)
    return out[:, 0]
