"""Matplotlib views of meshes and their geometry (the only module that imports matplotlib).

Every function takes ``ax=`` (a new figure's axes when None) and returns the axes it drew on.
Meshes are a :class:`~otmesh.MeshResult` or a pair of node arrays ``(x, y)`` of shape (nx, ny)
(for instance ``otmesh.exact.radial(...).mesh(60)``).
"""

from __future__ import annotations

import numpy as np

from . import analysis
from .analysis import _is_result

__all__ = [
    "plot_mesh",
    "plot_ellipses",
    "plot_field",
    "plot_eigen_comparison",
    "plot_radial_profile",
    "plot_R_inverse",
]


def _axes(ax, figsize=(6, 6)):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=figsize)
    return ax


def _nodes(mesh):
    return analysis._xy(mesh)  # a MeshResult or a pair (x, y) of (nx, ny) arrays, checked


def _window(ax, x, y, zoom):
    if zoom is not None:
        try:
            (x0, x1), (y0, y1) = zoom
        except (TypeError, ValueError):
            raise ValueError(f"zoom must be ((x0, x1), (y0, y1)), got {zoom!r}") from None
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
    else:
        ax.set_xlim(float(x.min()), float(x.max()))
        ax.set_ylim(float(y.min()), float(y.max()))
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")


def plot_mesh(mesh, ax=None, *, color="k", linewidth=0.4, every=1, zoom=None, **kwargs):
    """Draw the mesh lines (both families of grid lines).

    Parameters
    ----------
    mesh : MeshResult or (x, y)
    ax : matplotlib Axes, optional
    color, linewidth : line style (extra keywords go to the LineCollection).
    every : int
        Draw every ``every``-th line of each family.
    zoom : ((x0, x1), (y0, y1)), optional
        Limit the view to this window (e.g. the shock of Fig. shocke1).

    Returns
    -------
    matplotlib.axes.Axes
        With one LineCollection of ceil(nx/every) + ceil(ny/every) lines.
    """
    from matplotlib.collections import LineCollection

    if int(every) < 1:
        raise ValueError(f"every must be >= 1, got {every}")
    ax = _axes(ax)
    x, y = _nodes(mesh)
    lines = [np.column_stack([x[i, :], y[i, :]]) for i in range(0, x.shape[0], every)]
    lines += [np.column_stack([x[:, j], y[:, j]]) for j in range(0, x.shape[1], every)]
    ax.add_collection(LineCollection(lines, colors=color, linewidths=linewidth, **kwargs))
    _window(ax, x, y, zoom)
    return ax


def _subset(shape, every, mask):
    sel = np.zeros(shape, dtype=bool)
    sel[::every, ::every] = True
    if mask is not None:
        mask = np.asarray(mask, dtype=bool)
        if mask.shape != shape:
            raise ValueError(f"mask has shape {mask.shape}, the mesh has {shape} nodes")
        sel &= mask
    return np.nonzero(sel)


def _spacing(m):
    return min((m.xi[-1] - m.xi[0]) / (len(m.xi) - 1), (m.eta[-1] - m.eta[0]) / (len(m.eta) - 1))


def _draw_axes(ax, X, Y, s1, s2, u1, u2, color, linewidth, ellipse):
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Ellipse

    segs = []
    for k in range(len(X)):
        c = np.array([X[k], Y[k]])
        segs.append([c - s1[k] * u1[k], c + s1[k] * u1[k]])
        segs.append([c - s2[k] * u2[k], c + s2[k] * u2[k]])
        if ellipse:
            ang = np.degrees(np.arctan2(u1[k][1], u1[k][0]))
            ax.add_patch(Ellipse(tuple(c), 2 * s1[k], 2 * s2[k], angle=ang, fill=False, edgecolor=color, linewidth=linewidth))
    ax.add_collection(LineCollection(segs, colors=color, linewidths=linewidth))


def plot_ellipses(m, ax=None, *, every=4, scale=0.5, mask=None, color="r", linewidth=0.8, semi_axes=True, zoom=None):
    """The circumscribed ellipses of J (Fig. fig1:map, mesh6): the image of a circle of radius
    ``scale * h`` (h the computational spacing) at every ``every``-th node.

    Each ellipse has semi-axes sigma_i * scale * h along the left singular vectors u_i of J
    (:func:`otmesh.analysis.singular_values`), drawn as segments when ``semi_axes``.

    Returns
    -------
    matplotlib.axes.Axes
        One ``matplotlib.patches.Ellipse`` per node drawn, in ``ax.patches``.
    """
    if not _is_result(m):
        raise TypeError(f"plot_ellipses needs a MeshResult (for J), got {type(m).__name__}")
    ax = _axes(ax)
    idx = _subset(m.x.shape, int(every), mask)
    axs = analysis.singular_values(analysis.jacobian(m))
    r = float(scale) * _spacing(m)
    X, Y = m.x[idx], m.y[idx]
    _draw_axes(ax, X, Y, r * axs.sigma1[idx], r * axs.sigma2[idx], axs.u1[idx], axs.u2[idx], color, linewidth, True)
    if not semi_axes:
        ax.collections[-1].remove()
    _window(ax, m.x, m.y, zoom)
    return ax


_FIELDS = {
    "skewness": ("Q_s", lambda m: analysis.skewness(m)),
    "rho": ("rho", lambda m: m.density(m.x, m.y)),
    "detJ": ("det J", lambda m: np.linalg.det(analysis.jacobian(m))),
    "equidistribution": ("rho det J / theta - 1", lambda m: analysis.equidistribution_error(m)),
}


def plot_field(m, values="skewness", ax=None, *, cmap="viridis", colorbar=True, zoom=None, **kwargs):
    """A scalar field over the physical mesh (Figs. ringmesh3PMA, blowupPMA, qs_sin).

    Parameters
    ----------
    m : MeshResult
    values : str or array (nx, ny)
        "skewness" (Q_s), "rho", "detJ", "equidistribution" (rho det J / theta - 1), or node values.

    Returns
    -------
    matplotlib.axes.Axes
    """
    if not _is_result(m):
        raise TypeError(f"plot_field needs a MeshResult, got {type(m).__name__}")
    ax = _axes(ax)
    if isinstance(values, str):
        if values not in _FIELDS:
            raise ValueError(f"field {values!r} not recognised; choose from {list(_FIELDS)}")
        label, f = _FIELDS[values]
        v = f(m)
    else:
        label, v = "", np.asarray(values, dtype=np.float64)
        if v.shape != m.x.shape:
            raise ValueError(f"values have shape {v.shape}, the mesh has {m.x.shape} nodes")
    pc = ax.pcolormesh(m.x, m.y, v, shading="gouraud", cmap=cmap, **kwargs)
    if colorbar:
        ax.figure.colorbar(pc, ax=ax, label=label)
    _window(ax, m.x, m.y, zoom)
    return ax


def plot_eigen_comparison(comparison, ax=None, *, every=1, scale=0.5, zoom=None, linewidth=0.9):
    """Computed (red) against predicted (black) semi-axes of J along a feature (Fig.
    metrics_example6b), at the nodes of an :func:`otmesh.prediction.compare` result.

    Semi-axes are lambda_i * scale * h along the eigenvectors: the computed ones from J, the
    predicted ones from the prediction (J~ or J^).
    """
    ax = _axes(ax)
    c = comparison
    m = c.prediction._mesh if hasattr(c.prediction, "_mesh") else None
    if m is None:
        raise ValueError("the comparison does not know its mesh; build it with otmesh.prediction.compare")
    idx = tuple(i[:: int(every)] for i in c.index)
    axs = analysis.singular_values(analysis.jacobian(m))
    r = float(scale) * _spacing(m)
    X, Y = m.x[idx], m.y[idx]
    _draw_axes(ax, X, Y, r * axs.sigma1[idx], r * axs.sigma2[idx], axs.u1[idx], axs.u2[idx], "r", linewidth, False)
    p = c.prediction
    _draw_axes(ax, X, Y, r * p.lambda1[idx], r * p.lambda2[idx], p.e1[idx], p.e2[idx], "k", linewidth, False)
    _window(ax, m.x, m.y, zoom)
    return ax


def plot_radial_profile(sol, m=None, ax=None, *, quantity="skewness", centre=(0.0, 0.0), samples=2000):
    """A radial quantity of the exact solution against physical radius R, with a numerical mesh's
    node values as points (Fig. ringmesh3PMA's comparison; section 4.4).

    quantity : "skewness" (Q_s), "lambda1", "lambda2" or "R" (R against r)
    """
    ax = _axes(ax, (6, 4))
    if quantity not in ("skewness", "lambda1", "lambda2", "R"):
        raise ValueError(f"quantity {quantity!r} not recognised; choose from ['skewness', 'lambda1', 'lambda2', 'R']")
    if quantity == "R":
        r = np.linspace(0, sol.r_star, samples)
        ax.plot(r, sol.R(r), "k-", label="exact R(r)")
        ax.set_xlabel("r")
    else:
        R = np.linspace(0, sol.R_star, samples)
        l1, l2 = sol.eigenvalues_of_R(R)
        v = {"skewness": 0.5 * (l1 / l2 + l2 / l1), "lambda1": l1, "lambda2": l2}[quantity]
        ax.plot(R, v, "k-", label="exact (radial)")
        ax.set_xlabel("R")
    if m is not None:
        cx, cy = centre
        Rn = np.hypot(m.x - cx, m.y - cy)
        if quantity == "R":
            xi, eta = np.meshgrid(m.xi - cx, m.eta - cy, indexing="ij")
            ax.plot(np.hypot(xi, eta).ravel(), Rn.ravel(), "r.", ms=1.5, label="numerical")
        else:
            axs = analysis.singular_values(m)
            v = {"skewness": analysis.skewness(m), "lambda1": axs.sigma1, "lambda2": axs.sigma2}[quantity]
            ax.plot(Rn.ravel(), v.ravel(), "r.", ms=1.5, label="numerical")
    ax.set_ylabel(quantity)
    ax.legend()
    return ax


def plot_R_inverse(lf, ax=None, *, which=1, periods=2, samples=2001):
    """R_i^-1 of a linear feature (Fig. R1): flat where the mesh concentrates."""
    ax = _axes(ax, (5.5, 4.5))
    if which not in (1, 2):
        raise ValueError(f"which must be 1 or 2, got {which!r}")
    th = lf.theta1 if which == 1 else lf.theta2
    v = np.linspace(0.0, th * lf.period * periods, samples)
    ax.plot(v, lf.R1_inv(v) if which == 1 else lf.R2_inv(v), "k-")
    ax.set_xlabel(f"R{which}(x')")
    ax.set_ylabel(f"R{which}^-1")
    ax.set_title(f"theta{which} = {th:.6g}")
    return ax
