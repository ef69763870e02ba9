"""Monitor functions for r-adaptation: densities computed from a solution u.

Each monitor takes u in one of three forms and returns what otmesh needs next:

- a callable ``u(x, y[, z])`` on whole arrays: with ``domain=``, the monitor computed (by central
  differences of u) on a fine grid of the box and returned as a sampled density; without, a
  density evaluated pointwise;
- node values on a mesh (``u`` of the mesh's shape, ``mesh=m``): the gradient and Hessian are
  recovered on that mesh (:func:`recover`, second order where u and the map are smooth); the
  result is a density (the monitor resampled on a uniform grid of the box through the mesh's
  inverse map) or, with ``at_nodes=True``, the values at the mesh's nodes that :class:`otmesh.PMA`
  takes;
- samples on a uniform grid of a box (``u`` and ``domain=``, no mesh): the same recovery on the
  uniform grid, and a :func:`otmesh.densities.sampled` density.

The monitors:

``arc_length``
    rho = sqrt(1 + alpha |grad u|^2): the arc length of the graph of u (alpha = 1); it puts nodes
    where u is steep (Huang & Russell, *Adaptive Moving Mesh Methods*, 2011, section 2.4).
``interpolation_error``
    rho = (1 + |H u|_F / alpha)^gamma: the density that minimises the error of linear (P1 or Q1)
    interpolation of u, measured in L^p or in the H^1 seminorm, for a given number of cells
    (after Huang & Russell, chapter 2, and Huang, *J. Comput. Phys.* 204, 2005). Derivation:
    on a cell K of size h = |K|^(1/d) the interpolation error is |u - Pi u|_{W^{m,p}(K)}^p ~
    h^{(2 - m) p} |H u|^p |K|, so the total error is the integral of |K|^{(2 - m) p / d} |H|^p;
    minimised over cell sizes with the number of cells (the integral of 1/|K|) fixed, the
    Lagrange condition gives |K|^{(2 - m) p / d + 1} |H|^p = const, that is
    rho ~ 1/|K| ~ |H|^gamma with gamma = d p / (d + (2 - m) p). So gamma = 2/3 (L2, d = 2), 6/7
    (L2, d = 3), 1 (H1, d = 2), 6/5 (H1, d = 3), d/2 (L-infinity). The 1 regularises where H
    vanishes; alpha sets how strongly the mesh adapts.

The intensity alpha is by default chosen (:func:`intensity`) so that a stated ``fraction`` of
the nodes (default one half) is placed by the adaptive term, the rest as a uniform mesh would:
1 - |box| / integral(rho) = fraction (Huang's choice, alpha = mean of |H|^gamma to the power
1/gamma, has the same aim and about the same effect). A ``floor`` (0 < floor <= 1) keeps
rho >= floor * max(rho), bounding the ratio of the largest to the smallest cell by 1/floor;
``smoothing`` applies the low-pass filter PMA uses to node values.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from . import _checks, _core, densities, mapping

__all__ = ["arc_length", "interpolation_error", "recover", "intensity", "exponent"]

_NORMS = {"L2": (0, 2.0), "H1": (1, 2.0), "Linf": (0, np.inf)}


def exponent(norm: str = "L2", dim: int = 2, p: float | None = None) -> float:
    """gamma of the interpolation-error monitor rho = (1 + |H u| / alpha)^gamma.

    Parameters
    ----------
    norm : {"L2", "H1", "Linf", "Lp"}
        The norm the interpolation error of linear elements is measured in; "Lp" needs ``p``.
    dim : int
        2 or 3.
    p : float, optional
        The exponent of "Lp" (1 <= p < inf).

    Returns
    -------
    float
        d p / (d + (2 - m) p), m = 1 for H1, else 0 (d / 2 for L-infinity).

    Raises
    ------
    ValueError
        An unknown norm, a bad p, or dim not 2 or 3.

    Examples
    --------
    >>> exponent("L2", 2), exponent("H1", 3), exponent("Linf", 2)
    (0.6666666666666666, 1.2, 1.0)
    """
    if dim not in (2, 3):
        raise ValueError(f"dim must be 2 or 3, got {dim!r}")
    if norm == "Lp":
        if p is None or not (1.0 <= float(p) < np.inf):
            raise ValueError(f'norm "Lp" needs an exponent 1 <= p < inf, got p={p!r}')
        m, pp = 0, float(p)
    elif norm in _NORMS:
        if p is not None:
            raise ValueError(f'p is only for norm "Lp", not {norm!r}')
        m, pp = _NORMS[norm]
    else:
        raise ValueError(f'norm must be one of "L2", "H1", "Linf", "Lp", got {norm!r}')
    if np.isinf(pp):
        return dim / 2.0
    return dim * pp / (dim + (2 - m) * pp)


def intensity(strength: np.ndarray, gamma: float, fraction: float = 0.5, weights: np.ndarray | None = None) -> float:
    """alpha such that rho = (1 + strength / alpha)^gamma places ``fraction`` of the nodes.

    The share of the nodes that the adaptive term places is 1 - |box| / integral(rho) (a uniform
    density places none); it falls from 1 to 0 as alpha grows, and alpha is found by bisection
    in log alpha to 1e-10 relative.

    Parameters
    ----------
    strength : numpy.ndarray
        The feature's strength at sample points (|H u|, |grad u|): finite, >= 0.
    gamma : float
        The monitor's exponent (> 0).
    fraction : float
        In (0, 1).
    weights : numpy.ndarray, optional
        Quadrature weights of the samples (default equal).

    Returns
    -------
    float
        alpha; ``inf`` when the strength is zero everywhere (the uniform mesh).

    Raises
    ------
    ValueError
        Strengths not finite and >= 0, fraction outside (0, 1), or gamma <= 0.

    Examples
    --------
    >>> import numpy as np
    >>> s = np.r_[np.zeros(90), np.full(10, 9.0)]
    >>> a = intensity(s, 1.0, 0.5)
    >>> rho = 1 + s / a
    >>> round(float(1 - 1 / rho.mean()), 6)
    0.5
    """
    s = np.asarray(strength, dtype=np.float64).ravel()
    if not np.isfinite(s).all() or (s < 0).any():
        raise ValueError("strength must be finite and >= 0")
    if not (0.0 < fraction < 1.0):
        raise ValueError(f"fraction must be in (0, 1), got {fraction!r}")
    if not (gamma > 0):
        raise ValueError(f"gamma must be > 0, got {gamma!r}")
    w = np.ones_like(s) if weights is None else np.asarray(weights, dtype=np.float64).ravel()
    w = w / w.sum()
    top = float(s.max())
    if top == 0.0:
        return np.inf

    def share(log_alpha):
        rho = (1.0 + s / np.exp(log_alpha)) ** gamma
        return 1.0 - 1.0 / float(np.dot(w, rho))

    # share -> 0 as alpha -> inf and -> 1 as alpha -> 0: bracket, then bisect
    lo, hi = np.log(top) - 60.0, np.log(top) + 60.0
    if share(lo) < fraction:
        return float(np.exp(lo))  # even the strongest adaptation places fewer: take it
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if share(mid) > fraction:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-10:
            break
    return float(np.exp(0.5 * (lo + hi)))


# --- derivatives -----------------------------------------------------------------------------


def _diff(f: np.ndarray, axis: int, h: float, periodic: bool) -> np.ndarray:
    """d f / d axis by second-order differences: central inside, one-sided (second order) at a
    non-periodic end, wrapped on a periodic axis (whose last node repeats the first)."""
    if periodic:
        core = np.take(f, np.arange(f.shape[axis] - 1), axis=axis)
        d = (np.roll(core, -1, axis=axis) - np.roll(core, 1, axis=axis)) / (2 * h)
        return np.concatenate([d, np.take(d, [0], axis=axis)], axis=axis)
    return np.gradient(f, h, axis=axis, edge_order=2)


def _diff2(f: np.ndarray, axis: int, h: float, periodic: bool) -> np.ndarray:
    """d^2 f / d axis^2 by second-order differences: the compact three-point formula inside,
    (2 f0 - 5 f1 + 4 f2 - f3) / h^2 at a non-periodic end (second order there too), wrapped on a
    periodic axis."""
    n = f.shape[axis]
    if periodic:
        core = np.take(f, np.arange(n - 1), axis=axis)
        d = (np.roll(core, -1, axis=axis) - 2 * core + np.roll(core, 1, axis=axis)) / (h * h)
        return np.concatenate([d, np.take(d, [0], axis=axis)], axis=axis)
    out = np.empty_like(f)

    def take(i):
        return np.take(f, i, axis=axis)

    inner = (
        np.take(f, np.arange(2, n), axis=axis)
        - 2 * np.take(f, np.arange(1, n - 1), axis=axis)
        + np.take(f, np.arange(0, n - 2), axis=axis)
    ) / (h * h)
    idx: list = [slice(None)] * f.ndim
    idx[axis] = slice(1, n - 1)
    out[tuple(idx)] = inner
    if n >= 4:
        lo = (2 * take(0) - 5 * take(1) + 4 * take(2) - take(3)) / (h * h)
        hi = (2 * take(n - 1) - 5 * take(n - 2) + 4 * take(n - 3) - take(n - 4)) / (h * h)
    else:  # three nodes: the one second difference there is
        lo = hi = (take(2) - 2 * take(1) + take(0)) / (h * h)
    idx[axis] = 0
    out[tuple(idx)] = lo
    idx[axis] = n - 1
    out[tuple(idx)] = hi
    return out


def recover(u, mesh) -> tuple[np.ndarray, np.ndarray]:
    """Gradient and Hessian of node values u on a mesh, in physical coordinates.

    Differences in the computational coordinates (second order: central inside, one-sided at the
    boundary) are turned into physical derivatives by the chain rule through the mesh's map:
    grad u = J^-T u_xi and H u = J^-T (u_xixi - sum_k (d_k u) x_k,xixi) J^-1, J = dx/dxi from
    the same differences of the nodes. Second-order accurate where u and the map are smooth.

    Parameters
    ----------
    u : array_like
        Values at the mesh's nodes, shape ``mesh.shape``.
    mesh : Mesh
        The mesh the values live on (any otmesh mesh, or the uniform grid of a box).

    Returns
    -------
    grad : numpy.ndarray, shape ``mesh.shape + (dim,)``
    hess : numpy.ndarray, shape ``mesh.shape + (dim, dim)``

    Examples
    --------
    >>> import numpy as np, otmesh
    >>> m = otmesh.solve(otmesh.densities.ring(5, 20, 0.3), n=33, domain=((-0.5, 0.5),) * 2)
    >>> g, H = recover(m.x**2 + 3 * m.x * m.y, m)
    >>> bool(np.allclose(H[11, 22], [[2, 3], [3, 0]], atol=0.1))  # the exact Hessian, to O(h^2)
    True
    """
    d = mesh.dim
    v = _node_values(u, mesh.shape, "u")
    h = [(hi - lo) / (n - 1) for (lo, hi), n in zip(mesh.domain, mesh.shape)]
    per = [bc == "periodic" for bc in mesh.bc]
    X = list(mesh.nodes)
    du = [_diff(v, a, h[a], per[a]) for a in range(d)]
    # x on a periodic axis jumps by the period across the wrap: difference x - xi there
    Xp = [
        X[i] - (np.asarray(mesh.axes[i]).reshape([-1 if b == i else 1 for b in range(d)]) if per[i] else 0.0)
        for i in range(d)
    ]
    dX = [[_diff(Xp[i], a, h[a], per[a]) for a in range(d)] for i in range(d)]  # dx_i / dxi_a
    J = np.empty(mesh.shape + (d, d))
    for i in range(d):
        for a in range(d):
            J[..., i, a] = dX[i][a] + (1.0 if (per[i] and i == a) else 0.0)
    Jinv = np.linalg.inv(J)
    ua = np.stack(du, axis=-1)
    grad = np.einsum("...ai,...a->...i", Jinv, ua)
    uab = np.empty(mesh.shape + (d, d))
    xab = np.empty((d,) + mesh.shape + (d, d))
    for a in range(d):
        for b in range(d):
            uab[..., a, b] = _diff2(v, a, h[a], per[a]) if a == b else _diff(du[a], b, h[b], per[b])
    for i in range(d):
        for a in range(d):
            for b in range(d):
                xab[i][..., a, b] = _diff2(Xp[i], a, h[a], per[a]) if a == b else _diff(dX[i][a], b, h[b], per[b])
    inner = uab - np.einsum("...i,i...ab->...ab", grad, xab)
    inner = 0.5 * (inner + np.swapaxes(inner, -1, -2))
    hess = np.einsum("...ai,...ab,...bj->...ij", Jinv, inner, Jinv)
    return grad, hess


def _node_values(u, shape, name) -> np.ndarray:
    arr = np.asarray(u)
    if arr.dtype.kind not in "fiu":
        raise TypeError(f"{name} must be real numbers, got dtype {arr.dtype}")
    arr = np.asarray(arr, dtype=np.float64)
    if arr.shape != tuple(shape):
        raise ValueError(f"{name} must have the mesh's shape {tuple(shape)}, got {arr.shape}")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} has {int(np.count_nonzero(~np.isfinite(arr)))} non-finite values")
    return arr


def _fd_derivatives(u: Callable, coords: tuple, step: np.ndarray, hessian: bool):
    """Gradient (k, d) and, if asked, Hessian (k, d, d) of a callable by central differences."""
    d = len(coords)
    k = coords[0].size
    shifts: list[tuple] = [()]
    for a in range(d):
        shifts += [((a, 1),), ((a, -1),)]
    if hessian:
        for a in range(d):
            for b in range(a + 1, d):
                shifts += [((a, sa), (b, sb)) for sa in (1, -1) for sb in (1, -1)]
    blocks = []
    for sh in shifts:
        c = [np.array(x, dtype=np.float64, copy=True) for x in coords]
        for a, s in sh:
            c[a] = c[a] + s * step[a]
        blocks.append(c)
    stacked = tuple(np.concatenate([b[a] for b in blocks]) for a in range(d))
    vals = np.asarray(u(*stacked), dtype=np.float64)
    if vals.shape != (k * len(shifts),):
        raise ValueError(
            f"u must return one value per point (an array of shape {(k * len(shifts),)}), got {vals.shape}"
        )
    if not np.isfinite(vals).all():
        raise ValueError("u returned non-finite values")
    V = {sh: vals[i * k : (i + 1) * k] for i, sh in enumerate(shifts)}
    f0 = V[()]
    grad = np.stack([(V[((a, 1),)] - V[((a, -1),)]) / (2 * step[a]) for a in range(d)], axis=-1)
    if not hessian:
        return grad, None
    H = np.empty((k, d, d))
    for a in range(d):
        H[:, a, a] = (V[((a, 1),)] - 2 * f0 + V[((a, -1),)]) / step[a] ** 2
        for b in range(a + 1, d):
            H[:, a, b] = H[:, b, a] = (
                V[((a, 1), (b, 1))] - V[((a, 1), (b, -1))] - V[((a, -1), (b, 1))] + V[((a, -1), (b, -1))]
            ) / (4 * step[a] * step[b])
    return grad, H


def _gaussian(values: np.ndarray, resolution) -> np.ndarray:
    """Values on a uniform grid of a box smoothed by a Gaussian of width one cell of a mesh of the
    same box with ``resolution`` nodes per axis: per axis, the even (reflected) extension convolved through the
    FFT, so the trapezoid integral is kept and the sides are mirrors."""
    v = np.asarray(values, dtype=np.float64)
    try:
        counts = _checks.node_counts(resolution, v.ndim)
    except (TypeError, ValueError) as e:
        raise type(e)(str(e).replace("n must", "resolution must", 1).replace("n has", "resolution has", 1)) from None
    out = v
    for ax, n_target in enumerate(counts):
        m = v.shape[ax]
        sigma = (m - 1) / (n_target - 1)  # one target cell, in samples
        ext = np.concatenate([out, np.flip(out, axis=ax)[(slice(None),) * ax + (slice(1, -1),)]], axis=ax)
        k = np.fft.rfftfreq(ext.shape[ax])
        shape = [1] * v.ndim
        shape[ax] = k.size
        f = np.fft.rfft(ext, axis=ax) * np.exp(-2.0 * (np.pi * k * sigma) ** 2).reshape(shape)
        out = np.take(np.fft.irfft(f, n=ext.shape[ax], axis=ax), np.arange(m), axis=ax)
    return np.maximum(out, v.min())  # a Gaussian keeps the range; rounding may not


# --- the monitors ----------------------------------------------------------------------------


def _strength_fn(kind: str):
    if kind == "gradient":
        return lambda g, H: np.sum(g * g, axis=-1)  # |grad u|^2
    return lambda g, H: np.sqrt(np.sum(H * H, axis=(-2, -1)))  # |H u|_F


def _build(
    u,
    *,
    kind: str,
    gamma: float,
    alpha: float | None,
    fraction: float,
    floor: float,
    smoothing: int,
    mesh,
    domain,
    at_nodes: bool,
    step: float,
    name: str,
    samples: int | None = None,
    resolution=None,
):
    """The common path of the monitors: rho = (1 + strength / alpha)^gamma from u in any form."""
    if alpha is not None and not (np.isfinite(alpha) and alpha > 0):
        raise ValueError(f"alpha must be a finite number > 0, got {alpha!r}")
    if not (0.0 <= floor <= 1.0):
        raise ValueError(f"floor must be in [0, 1], got {floor!r}")
    if isinstance(smoothing, bool) or not isinstance(smoothing, (int, np.integer)) or smoothing < 0:
        raise ValueError(f"smoothing must be an integer >= 0, got {smoothing!r}")
    strength_of = _strength_fn(kind)
    want_h = kind == "hessian"
    box_ = None if domain is None else _checks.domain_box(domain)
    if samples is not None and (isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 4):
        raise ValueError(f"samples must be an integer >= 4, got {samples!r}")
    if resolution is not None and (mesh is not None or box_ is None):
        raise ValueError(
            f"{name}: resolution= smooths a monitor sampled on a uniform grid of the box: give domain= "
            "with a callable u or with samples (not mesh=)"
        )

    def finish(rho):
        if floor > 0:
            rho = np.maximum(rho, floor * rho.max())
        return rho

    if callable(u):
        if mesh is not None:
            raise ValueError("u is a callable: give mesh= only with node values")
        if smoothing:
            raise ValueError("smoothing applies to node values or samples, not to a callable u")
        if box_ is None:
            dim = densities._arity(u)
            if dim not in (2, 3):
                raise TypeError("u must take 2 or 3 coordinates (or give domain= to say which)")
            if alpha is None or floor > 0:
                raise ValueError(f"{name}: choosing alpha by fraction (or a floor) needs domain= for a callable u")
            hstep = np.full(dim, step)
            a = alpha

            def rho_of(*coords):
                shape = np.shape(coords[0])
                flat = tuple(np.ravel(c) for c in coords)
                g, H = _fd_derivatives(u, flat, hstep, want_h)
                return ((1.0 + strength_of(g, H) / a) ** gamma).reshape(shape)

            return densities.from_callable(rho_of, dim=dim)
        # on a box: the monitor sampled on a fine grid, whose interpolant is smooth with exact
        # derivatives (pointwise differences of differences would leave noise of relative size
        # eps / step^2 in rho, which Newton cannot converge through)
        dim = len(box_)
        ns = samples if samples is not None else (1025 if dim == 2 else 129)
        axes = [np.linspace(lo, hi, ns) for lo, hi in box_]
        hstep = step * np.array([hi - lo for lo, hi in box_])
        grid = np.meshgrid(*axes, indexing="ij")
        flat = [c.ravel() for c in grid]
        flat_strength = np.empty(flat[0].size)
        chunk = 1 << 17
        for k0 in range(0, flat_strength.size, chunk):
            g, H = _fd_derivatives(u, tuple(c[k0 : k0 + chunk] for c in flat), hstep, want_h)
            flat_strength[k0 : k0 + chunk] = strength_of(g, H)
        strength = flat_strength.reshape(grid[0].shape)
        if alpha is None:
            w = np.ones(strength.shape)
            for ax in range(dim):  # trapezoid weights
                sl: list = [slice(None)] * dim
                sl[ax] = [0, -1]
                w[tuple(sl)] *= 0.5
            alpha = intensity(strength, gamma, fraction, w)
        rho = finish((1.0 + strength / alpha) ** gamma)
        if resolution is not None:
            rho = _gaussian(rho, resolution)
        return densities.sampled(rho, box_)

    # node values on a mesh, or samples on a uniform grid
    if mesh is None:
        if domain is None:
            raise ValueError(f"{name}: node values need mesh= (the mesh they live on) or domain= (a uniform grid)")
        arr = np.asarray(u)
        box = _checks.domain_box(domain)
        if arr.ndim != len(box):
            raise ValueError(f"u has {arr.ndim} axes but the domain has {len(box)} intervals")
        from .solver import uniform_mesh

        mesh = uniform_mesh(arr.shape, box)
    v = _node_values(u, mesh.shape, "u")
    g, H = recover(v, mesh)
    s = strength_of(g, H)
    if smoothing:
        from .solver import make_grid

        grid = mesh._grid if mesh._grid is not None else make_grid(mesh.shape, mesh.domain, mesh.bc)[0]
        s = _core.smooth_nodes(grid, np.ascontiguousarray(s), int(smoothing))
    if alpha is None:
        # quadrature weights: the physical measure of the nodes' dual cells (trapezoid on the mesh)
        w = _node_weights(mesh)
        alpha = intensity(s, gamma, fraction, w)
    rho = finish((1.0 + s / alpha) ** gamma)
    if resolution is not None:  # samples on a uniform grid of the box (mesh= was refused above)
        rho = _gaussian(rho, resolution)
    if at_nodes:
        return rho
    if _is_uniform(mesh):
        return densities.sampled(rho, mesh.domain, periodic=tuple(b == "periodic" for b in mesh.bc))
    # resample on a uniform grid of the box: its points' computational coordinates by the inverse
    # map, where the monitor (a function on the logical grid) is interpolated multilinearly
    box = mesh.domain
    uni = np.meshgrid(*(np.linspace(lo, hi, n) for (lo, hi), n in zip(box, mesh.shape)), indexing="ij")
    pts = np.stack([c.ravel() for c in uni], axis=-1)
    xi = mapping.inverse(mesh, pts, outside="clip")
    values = mapping.field_at(mesh, rho, xi).reshape(mesh.shape)
    return densities.sampled(values, box, periodic=tuple(b == "periodic" for b in mesh.bc))


def _is_uniform(mesh) -> bool:
    from .solver import uniform_mesh

    ref = uniform_mesh(mesh.shape, mesh.domain, mesh.bc)
    return all(np.array_equal(a, b) for a, b in zip(mesh.nodes, ref.nodes))


def _node_weights(mesh) -> np.ndarray:
    """Each node's share of the physical volume: a 2^-d share of each adjacent cell's measure."""
    cells = np.abs(mesh.cell_measures)
    w = np.zeros(mesh.shape)
    d = mesh.dim
    for corner in range(1 << d):
        sl = tuple(slice(1, None) if (corner >> a) & 1 else slice(None, -1) for a in range(d))
        w[sl] += cells / (1 << d)
    return w


def arc_length(
    u,
    alpha: float | None = 1.0,
    *,
    mesh=None,
    domain=None,
    fraction: float = 0.5,
    floor: float = 0.0,
    smoothing: int = 0,
    at_nodes: bool = False,
    step: float = 1e-5,
    samples: int | None = None,
    resolution=None,
):
    """The arc-length monitor rho = sqrt(1 + alpha |grad u|^2).

    Parameters
    ----------
    u : callable or array_like
        ``u(x, y[, z])`` on arrays, or node values on ``mesh``, or samples on a uniform grid of
        ``domain``.
    alpha : float or None
        The intensity (1: the arc length of the graph of u); None chooses it by ``fraction``.
    mesh : Mesh, optional
        The mesh node values of u live on.
    domain : box, optional
        The box of samples (without ``mesh``), or of a callable u (needed for alpha=None or a
        floor).
    fraction : float
        With alpha=None: the share of the nodes the adaptive term places (see :func:`intensity`).
    floor : float
        rho >= floor * max(rho) (0: none).
    smoothing : int
        Passes of PMA's low-pass filter over |grad u|^2 at the nodes.
    at_nodes : bool
        Return the monitor's values at the mesh's nodes (for :class:`otmesh.PMA`) instead of a
        density.
    step : float
        Central-difference step of a callable u, relative to the domain's width (or absolute
        without a domain).
    samples : int, optional
        With a callable u and a domain: the monitor is computed at this many nodes per axis of
        the box (default 1025 in 2-D, 129 in 3-D) and returned as a :func:`~otmesh.densities.sampled`
        density (smooth, with exact derivatives, so Newton converges to 1e-10); without a domain
        it is evaluated pointwise at the solver's points (its differences leave rounding noise
        of relative size about eps / step^2: fine for plots and PMA, not for rtol 1e-10).
    resolution : int or tuple of int, optional
        The nodes per axis of the mesh the monitor is for. With a callable u and a domain (or
        samples on a uniform grid), the monitor is then smoothed by a Gaussian one cell of that
        mesh wide (per axis, reflected at the box's sides; its trapezoid integral is kept), so that a feature
        narrower than the cells does not leave the Monge-Ampere equation without a reachable
        discrete solution. Measured for u = tanh(K (r^2 - 0.09)) on [-1, 1]^2, K = 100 and 200,
        N = 17, 33, 65, the arc-length (alpha 1) and L2 interpolation-error monitors sampled at
        1025^2: without it the 12 solves converge in 7-17 finest-grid Newton steps, 0.02-0.6 s
        (every one failed before the solver's budget and sampling changes of issue 10), with it
        in 5-7 steps, 0.01-0.05 s.

    Returns
    -------
    Density or numpy.ndarray

    Examples
    --------
    >>> import numpy as np, otmesh
    >>> rho = arc_length(lambda x, y: np.tanh(20 * (x - 0.5)))
    >>> round(float(rho(0.5, 0.3)), 4)   # sqrt(1 + 20^2)
    20.025
    """
    return _build(
        u,
        kind="gradient",
        gamma=0.5,
        alpha=None if alpha is None else 1.0 / float(alpha),
        fraction=fraction,
        floor=floor,
        smoothing=smoothing,
        mesh=mesh,
        domain=domain,
        at_nodes=at_nodes,
        step=step,
        name="arc_length",
        samples=samples,
        resolution=resolution,
    )


def interpolation_error(
    u,
    norm: str = "L2",
    *,
    p: float | None = None,
    alpha: float | None = None,
    fraction: float = 0.5,
    floor: float = 0.0,
    smoothing: int = 0,
    mesh=None,
    domain=None,
    at_nodes: bool = False,
    step: float = 1e-4,
    samples: int | None = None,
    resolution=None,
):
    """The interpolation-error monitor rho = (1 + |H u|_F / alpha)^gamma for linear elements.

    gamma = d p / (d + (2 - m) p) (:func:`exponent`) minimises the interpolation error of P1 / Q1
    elements in the chosen norm for a given number of cells (the derivation is in the module's
    notes). The default is L2 (gamma = 2/3 in 2-D): on the Poisson problem of
    ``examples/fem_adapt.py`` (a circular tanh layer, K = 100, N = 65, Q1 and P1) its meshes gave
    L2 errors 5.6-6.1x smaller than uniform and H1-seminorm errors as small as the H1 monitor's
    (gamma = 1), whose meshes gave 4.5-4.9x in L2; "H1" is the choice when the energy norm
    (Cea's lemma's) alone matters.

    Parameters
    ----------
    u : callable or array_like
        As in :func:`arc_length`.
    norm : {"L2", "H1", "Linf", "Lp"}
        The error norm (with ``p`` for "Lp").
    p : float, optional
        The exponent of "Lp" (>= 1).
    alpha : float or None
        The intensity; None (default) chooses it so that ``fraction`` of the nodes go where the
        curvature is (:func:`intensity`).
    fraction, floor, smoothing, mesh, domain, at_nodes, resolution : see :func:`arc_length`.
    step : float
        Central-difference step of a callable u (relative to the domain's width).
    samples : int, optional
        See :func:`arc_length`.

    Returns
    -------
    Density or numpy.ndarray

    Raises
    ------
    ValueError
        A bad norm or p, u of the wrong dimension or shape, or a bad domain.

    Examples
    --------
    >>> import numpy as np, otmesh
    >>> box = ((0, 1), (0, 1))
    >>> rho = interpolation_error(lambda x, y: np.tanh(30 * (x - 0.5)), domain=box)
    >>> m = otmesh.solve(rho, n=33, domain=box)
    >>> m.converged, bool(np.ptp(m.x[:, 0][14:19]) < np.ptp(m.xi[14:19]))
    (True, True)
    """
    if callable(u):
        box = None if domain is None else _checks.domain_box(domain)
        dim = len(box) if box is not None else densities._arity(u)
    elif mesh is not None:
        dim = mesh.dim
    else:
        dim = np.ndim(u)
    if dim not in (2, 3):
        raise ValueError(f"u must be a function of 2 or 3 coordinates, got {dim} axes")
    gamma = exponent(norm, int(dim), p)
    return _build(
        u,
        kind="hessian",
        gamma=gamma,
        alpha=alpha,
        fraction=fraction,
        floor=floor,
        smoothing=smoothing,
        mesh=mesh,
        domain=domain,
        at_nodes=at_nodes,
        step=step,
        name="interpolation_error",
        samples=samples,
        resolution=resolution,
    )
