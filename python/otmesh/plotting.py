"""Matplotlib views of meshes (the only module that imports matplotlib)."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_mesh"]


def plot_mesh(result, ax=None, *, color="k", linewidth=0.4, every=1, zoom=None, **kwargs):
    """Draw the mesh lines of a result (both families of grid lines).

    Parameters
    ----------
    result : MeshResult
    ax : matplotlib Axes, optional
        Where to draw (a new figure's axes if None).
    color, linewidth : line style.
    every : int
        Draw every ``every``-th line of each family.
    zoom : ((x0, x1), (y0, y1)), optional
        Limit the view to this window.

    Returns
    -------
    matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection

    if ax is None:
        _, ax = plt.subplots(figsize=(6, 6))
    x, y = result.x, result.y
    lines = [np.column_stack([x[i, :], y[i, :]]) for i in range(0, x.shape[0], every)]
    lines += [np.column_stack([x[:, j], y[:, j]]) for j in range(0, x.shape[1], every)]
    ax.add_collection(LineCollection(lines, colors=color, linewidths=linewidth, **kwargs))
    if zoom is not None:
        (x0, x1), (y0, y1) = zoom
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
    else:
        ax.set_xlim(float(x.min()), float(x.max()))
        ax.set_ylim(float(y.min()), float(y.max()))
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    return ax
