"""Matplotlib views of meshes and their geometry (the only module that imports matplotlib).

Every function takes ``ax=`` (a new figure's axes when None) and returns the axes it drew on.
Meshes are a :class:`~otmesh.Mesh` / :class:`~otmesh.MeshResult` or a pair of node arrays
``(x, y)`` of shape (nx, ny) (for instance ``otmesh.exact.radial(...).mesh(60)``); 3-D meshes are
drawn one axis-aligned slice at a time (:func:`plot_slice`).
"""

from __future__ import annotations

import numpy as np

from . import analysis
from .analysis import _is_result

__all__ = [
    "plot_mesh",
    "plot_slice",
    "save_mesh_picture",
    "check_figure_path",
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
    **kwargs
        Passed to the LineCollection.

    Returns
    -------
    matplotlib.axes.Axes
        With one LineCollection of ceil(nx/every) + ceil(ny/every) lines.

    Raises
    ------
    ValueError
        every < 1.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import otmesh
    >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> ax = otmesh.plotting.plot_mesh(m)
    >>> len(ax.lines) + len(ax.collections) > 0
    True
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
            ax.add_patch(
                Ellipse(tuple(c), 2 * s1[k], 2 * s2[k], angle=ang, fill=False, edgecolor=color, linewidth=linewidth)
            )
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

    Parameters
    ----------
    m : Mesh
        The mesh.
    ax : matplotlib.axes.Axes, optional
        Where to draw (default a new figure's).
    every : int
        Every how many nodes.
    scale : float
        Ellipse size relative to the spacing.
    mask : numpy.ndarray of bool, optional
        Only these nodes.
    color : str
        Line colour.
    linewidth : float
        Line width.
    semi_axes : bool
        Draw the semi-axes too.
    zoom : ((x0, x1), (y0, y1)), optional
        Show this window.

    Raises
    ------
    TypeError
        m is not an otmesh mesh.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import otmesh
    >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> ax = otmesh.plotting.plot_ellipses(m, every=4)
    >>> type(ax).__name__
    'Axes'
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
    "rho": ("rho", lambda m: m.density(*m.nodes)),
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
    ax : matplotlib.axes.Axes, optional
        Where to draw (default a new figure's).
    cmap : str
        The colour map.
    colorbar : bool
        Add a colour bar.
    zoom : ((x0, x1), (y0, y1)), optional
        Show this window.
    **kwargs
        Passed to ``pcolormesh``.

    Returns
    -------
    matplotlib.axes.Axes

    Raises
    ------
    TypeError
        m is not an otmesh mesh.
    ValueError
        An unknown field, or values of the wrong shape.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import otmesh
    >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> ax = otmesh.plotting.plot_field(m, "skewness")
    >>> type(ax).__name__
    'Axes'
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

    Parameters
    ----------
    comparison : Comparison
        From :func:`otmesh.prediction.compare`.
    ax : matplotlib.axes.Axes, optional
        Where to draw (default a new figure's).
    every : int
        Every how many nodes.
    scale : float
        Ellipse size relative to the spacing.
    zoom : ((x0, x1), (y0, y1)), optional
        Show this window.
    linewidth : float
        Line width.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``.

    Raises
    ------
    ValueError
        A comparison that does not know its mesh.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import otmesh
    >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> from otmesh import prediction
    >>> c = prediction.compare(m, prediction.predict_curved(m, (0.0, 0.0), 0.25, alpha=(5, 50)))
    >>> type(otmesh.plotting.plot_eigen_comparison(c)).__name__
    'Axes'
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

    Parameters
    ----------
    sol : RadialSolution
        The exact radial solution.
    m : Mesh, optional
        A computed mesh to compare (its nodes' values against r).
    ax : matplotlib.axes.Axes, optional
        Where to draw (default a new figure's).
    quantity : str
        "skewness" or an eigenvalue.
    centre : tuple of float
        The centre of the radial feature in m.
    samples : int
        Points of the exact curve.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``.

    Raises
    ------
    ValueError
        An unknown quantity.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import otmesh
    >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> sol = otmesh.exact.radial(otmesh.exact.rho_sech(5, 50, 0.25))
    >>> type(otmesh.plotting.plot_radial_profile(sol, m)).__name__
    'Axes'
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
    """R_i^-1 of a linear feature (Fig. R1): flat where the mesh concentrates.

    Parameters
    ----------
    lf : LinearFeatures
        An exact linear-feature solution.
    ax : matplotlib.axes.Axes, optional
        Where to draw (default a new figure's).
    which : int
        1 or 2: R1^-1 or R2^-1.
    periods : int
        How many periods to show.
    samples : int
        Points of the curve.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``.

    Raises
    ------
    ValueError
        which not 1 or 2.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import otmesh
    >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> lf = otmesh.exact.linear_features(otmesh.exact.periodic_shock(50), direction=(1, 1))
    >>> type(otmesh.plotting.plot_R_inverse(lf)).__name__
    'Axes'
    """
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


_AXIS = ("x", "y", "z")


def _slice_of(m, axis: int, index):
    """The node arrays of the computational slice ``index`` along ``axis`` of a 3-D mesh: the two
    in-plane physical coordinates (u, v), the normal one, and the slicing tuple."""
    if not _is_result(m) or m.dim != 3:
        raise TypeError(
            f"plot_slice needs a 3-D Mesh, got {type(m).__name__}" + (f" of dimension {m.dim}" if _is_result(m) else "")
        )
    if isinstance(axis, bool) or axis not in (0, 1, 2):
        raise ValueError(f"axis must be 0, 1 or 2, got {axis!r}")
    n = m.shape[axis]
    k = n // 2 if index is None else int(index)
    if not -n <= k < n:
        raise ValueError(f"index {index} is outside the {n} nodes along axis {axis}")
    k %= n
    sl = tuple(k if a == axis else slice(None) for a in range(3))
    inplane = [a for a in range(3) if a != axis]
    return m.nodes[inplane[0]][sl], m.nodes[inplane[1]][sl], inplane, sl, k


def plot_slice(
    m,
    axis: int = 2,
    index=None,
    ax=None,
    *,
    field="skewness",
    color="k",
    linewidth=0.4,
    every=1,
    cmap="viridis",
    colorbar=True,
    zoom=None,
):
    """A slice of a 3-D mesh: the grid lines of computational plane ``index`` along ``axis``
    (drawn in its two in-plane physical coordinates) over a field on that plane.

    Parameters
    ----------
    m : Mesh (3-D)
    axis : 0, 1 or 2
        The computational axis held fixed (2: a z-slice drawn in x, y).
    index : int, optional
        The node index along ``axis`` (default the middle one).
    field : "skewness", "rho", "detJ", array of the mesh's shape, or None
        What to colour the slice by (Q_s by default); None draws the lines only.
    ax : matplotlib.axes.Axes, optional
        Where to draw (default a new figure's).
    every : int
        Draw every ``every``-th line.
    color, linewidth : str, float
        The lines' style.
    cmap : str
        The colour map of ``field``.
    colorbar : bool
        Add a colour bar.
    zoom : ((x0, x1), (y0, y1)), optional
        Show this window (in the slice's coordinates).

    Returns
    -------
    matplotlib.axes.Axes
        With one LineCollection of the slice's grid lines (and a QuadMesh of the field).

    Raises
    ------
    ValueError
        every < 1, an unknown field, or a field of the wrong shape.

    Examples
    --------
    >>> import otmesh
    >>> m = otmesh.solve(otmesh.densities.ring(10, 200, 0.25), n=17, domain=((-0.5, 0.5),) * 3)
    >>> ax = plot_slice(m, axis=2)
    >>> len(ax.collections)
    2
    """
    from matplotlib.collections import LineCollection

    if int(every) < 1:
        raise ValueError(f"every must be >= 1, got {every}")
    u, v, inplane, sl, k = _slice_of(m, axis, index)
    ax = _axes(ax)
    if field is not None:
        if isinstance(field, str):
            if field not in _FIELDS:
                raise ValueError(f"field {field!r} not recognised; choose from {list(_FIELDS)}")
            label, f = _FIELDS[field]
            vals = f(m)
        else:
            label, vals = "", np.asarray(field, dtype=np.float64)
            if vals.shape != m.shape:
                raise ValueError(f"field has shape {vals.shape}, the mesh has {m.shape} nodes")
        pc = ax.pcolormesh(u, v, vals[sl], shading="gouraud", cmap=cmap)
        if colorbar:
            ax.figure.colorbar(pc, ax=ax, label=label)
    lines = [np.column_stack([u[i, :], v[i, :]]) for i in range(0, u.shape[0], every)]
    lines += [np.column_stack([u[:, j], v[:, j]]) for j in range(0, u.shape[1], every)]
    ax.add_collection(LineCollection(lines, colors=color, linewidths=linewidth))
    _window(ax, u, v, zoom)
    ax.set_xlabel(_AXIS[inplane[0]])
    ax.set_ylabel(_AXIS[inplane[1]])
    ax.set_title(f"{_AXIS[axis]}-slice {k} of {m.shape[axis]}")
    return ax


def check_figure_path(path) -> str:
    """Check before any work that matplotlib can write a picture to ``path`` (by its suffix).

    Returns the format; ValueError naming the supported ones otherwise.

    Parameters
    ----------
    path : str or path-like
        Where a picture will be saved.

    Returns
    -------
    str
        The path.

    Raises
    ------
    ValueError
        A format matplotlib cannot write, or a missing folder.

    Examples
    --------
    >>> check_figure_path("mesh.png")
    'png'
    """
    import os

    from matplotlib.figure import Figure

    fmt = os.path.splitext(os.fspath(path))[1].lstrip(".").lower()
    supported = Figure().canvas.get_supported_filetypes()
    if fmt not in supported:
        raise ValueError(f"cannot save a picture as {fmt!r}; use one of {sorted(supported)}")
    folder = os.path.dirname(os.path.abspath(os.fspath(path)))
    if not os.path.isdir(folder):
        raise ValueError(f"cannot save a picture to {path!r}: the folder {folder!r} does not exist")
    return fmt


def save_mesh_picture(m, path, title=None, dpi: int = 150) -> str:
    """Save a picture of a mesh: the grid lines in 2-D, the middle z-slice with Q_s in 3-D.

    Returns the path written (what ``otmesh mesh --plot`` does).

    Parameters
    ----------
    m : Mesh
        The mesh.
    path : str or path-like
        The PNG file.
    title : str, optional
        The picture's title.
    dpi : int
        Resolution.

    Returns
    -------
    str
        The path written.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import otmesh
    >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> import os, tempfile
    >>> path = otmesh.plotting.save_mesh_picture(m, os.path.join(tempfile.mkdtemp(), "ring.png"))
    >>> os.path.exists(path)
    True
    """
    from matplotlib.figure import Figure

    check_figure_path(path)
    fig = Figure(figsize=(6, 6))
    ax = fig.add_subplot()
    if _is_result(m) and m.dim == 3:
        plot_slice(m, axis=2, ax=ax, every=max(1, m.shape[0] // 120))
    else:
        plot_mesh(m, ax=ax, every=max(1, np.shape(_nodes(m)[0])[0] // 120))
    if title:
        ax.set_title(title)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    return str(path)


def figure(ncols: int = 1, size: float = 5.0, nrows: int = 1):
    """A new figure (not registered with pyplot, so nothing needs closing) and its axes array."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(size * ncols + 0.6 * (ncols - 1), size * nrows))
    axes = fig.subplots(nrows, ncols, squeeze=False)
    return fig, axes.ravel()


def save_bl_frame(snapshot: dict, path, dpi: int = 80) -> str:
    """The mesh and the solution u of one Buckley-Leverett snapshot (``otmesh bl --frames``)."""
    fig, (ax0, ax1) = figure(2, 5.0)
    plot_mesh((snapshot["x"], snapshot["y"]), ax=ax0, linewidth=0.3)
    pc = ax1.pcolormesh(snapshot["x"], snapshot["y"], snapshot["u"], shading="flat", vmin=0, vmax=1)
    fig.colorbar(pc, ax=ax1, label="u")
    ax1.set_aspect("equal")
    fig.suptitle(f"Buckley-Leverett, t = {snapshot['t']:.3f}")
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    return str(path)
