"""Saving and loading results as ``.npz`` (plain arrays, no pickles)."""

from __future__ import annotations

import os

import numpy as np

__all__ = ["save_npz", "load_npz"]


def save_npz(result, path) -> str:
    """Write a :class:`~otmesh.MeshResult` to ``path`` (``.npz``), returning the path.

    Arrays: x, y, xi, eta, phi (nx, ny, float64), history; scalars: theta, theta_h, residual,
    iterations, converged, min_cell_area; strings: bc (two names), status. ``numpy.load`` reads
    it back with ``allow_pickle=False``.
    """
    path = os.fspath(path)
    np.savez(
        path,
        x=result.x,
        y=result.y,
        xi=result.xi,
        eta=result.eta,
        phi=result.phi,
        theta=np.float64(result.theta),
        theta_h=np.float64(result.theta_h),
        residual=np.float64(result.residual),
        iterations=np.int64(result.iterations),
        history=result.history,
        converged=np.bool_(result.converged),
        min_cell_area=np.float64(result.min_cell_area),
        bc=np.array(result.bc, dtype="U8"),
        domain=np.array(result.domain, dtype=np.float64),
        status=np.array(result.status),
    )
    return path if path.endswith(".npz") else path + ".npz"


def load_npz(path) -> dict:
    """Read a file written by :func:`save_npz` into a dict of arrays and scalars."""
    with np.load(os.fspath(path), allow_pickle=False) as f:
        out = {k: f[k] for k in f.files}
    for k in ("theta", "theta_h", "residual", "min_cell_area"):
        if k in out:
            out[k] = float(out[k])
    for k in ("iterations",):
        if k in out:
            out[k] = int(out[k])
    if "converged" in out:
        out["converged"] = bool(out["converged"])
    if "bc" in out:
        out["bc"] = tuple(str(b) for b in out["bc"])
    if "status" in out:
        out["status"] = str(out["status"])
    return out
