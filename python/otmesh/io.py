"""Saving and loading results: ``.npz`` (plain arrays, no pickles) and, through meshio (the
optional extra ``pip install "otmesh[io]"``), any mesh format meshio writes (VTU, XDMF, Gmsh, ...)
as quadrilaterals or triangles with point data."""

from __future__ import annotations

import os

import numpy as np

__all__ = ["save_npz", "load_npz", "to_meshio", "write_mesh", "save", "check_path", "point_data"]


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


def _meshio():
    try:
        import meshio
    except ImportError:
        raise ImportError(
            "writing mesh files needs meshio, an optional extra: pip install \"otmesh[io]\" "
            "(or pip install meshio)"
        ) from None
    return meshio


def _cells(nx: int, ny: int, cell_type: str) -> np.ndarray:
    """Connectivity of the (nx-1) x (ny-1) grid cells, nodes numbered k = i * ny + j ("ij")."""
    k = np.arange(nx * ny).reshape(nx, ny)
    a, b, c, d = k[:-1, :-1], k[1:, :-1], k[1:, 1:], k[:-1, 1:]  # counter-clockwise
    if cell_type == "quad":
        return np.stack([a, b, c, d], axis=-1).reshape(-1, 4)
    tri1 = np.stack([a, b, c], axis=-1).reshape(-1, 3)
    tri2 = np.stack([a, c, d], axis=-1).reshape(-1, 3)
    return np.concatenate([tri1, tri2])


def point_data(result) -> dict:
    """The node fields written with a mesh: Q_s, rho, det J and the equidistribution error."""
    from . import analysis

    J = analysis.jacobian(result)
    return {
        "Q_s": analysis.skewness(J).ravel(),
        "rho": result.density(result.x, result.y).ravel(),
        "det_J": (J[..., 0, 0] * J[..., 1, 1] - J[..., 0, 1] * J[..., 1, 0]).ravel(),
        "equidistribution_error": analysis.equidistribution_error(result).ravel(),
    }


def to_meshio(result, cell_type: str = "quad", with_data: bool = True):
    """A ``meshio.Mesh`` of the result: points (nx*ny, 3), z = 0, in "ij" order, quad or triangle cells
    (each quad split along the diagonal from node (i, j) to (i+1, j+1)), and point data."""
    from . import _checks

    meshio = _meshio()
    ct = _checks.choice(cell_type, "cell_type", ("quad", "triangle"))
    nx, ny = result.x.shape
    points = np.column_stack([result.x.ravel(), result.y.ravel(), np.zeros(result.x.size)])  # z = 0
    return meshio.Mesh(points, [(ct, _cells(nx, ny, ct))], point_data=point_data(result) if with_data else {})


def write_mesh(result, path, cell_type: str = "quad", file_format=None, with_data: bool = True) -> str:
    """Write a result through meshio; the format comes from the suffix (.vtu, .xdmf, .msh, ...).

    Parameters
    ----------
    result : MeshResult
    path : str or path-like
    cell_type : "quad" or "triangle"
    file_format : str, optional
        A meshio format name, overriding the suffix.
    with_data : bool
        Write Q_s, rho, det J and the equidistribution error as point data.

    Returns
    -------
    str
        The path written.
    """
    meshio = _meshio()
    path = os.fspath(path)
    if file_format is None:
        check_path(path)
    mesh = to_meshio(result, cell_type, with_data)
    if file_format is None and path.lower().endswith(".msh"):
        file_format = "gmsh22"  # Gmsh 2.2: what most readers take
    if file_format and file_format.startswith("gmsh"):
        zeros = [np.zeros(len(b.data), dtype=np.int32) for b in mesh.cells]
        mesh.cell_data.update({"gmsh:physical": zeros, "gmsh:geometrical": zeros})
    if path.lower().endswith((".xdmf", ".xmf")) or file_format == "xdmf":
        try:
            import h5py  # noqa: F401  (meshio's XDMF writer needs it)
        except ImportError:
            raise ImportError('XDMF files need h5py: pip install "otmesh[io]" (or pip install h5py)') from None
    meshio.write(path, mesh, file_format=file_format)
    return path


def check_path(path) -> str:
    """Check before any work that ``path`` has a suffix otmesh can write: .npz, or one meshio
    knows (then meshio must be installed). Returns the suffix; ValueError / ImportError if not."""
    p = os.fspath(path).lower()
    if p.endswith(".npz"):
        return ".npz"
    meshio = _meshio()
    known = sorted(getattr(meshio, "extension_to_filetypes", {}))
    ext = next((e for e in sorted(known, key=len, reverse=True) if p.endswith(e)), os.path.splitext(p)[1])
    if known and ext not in known:
        raise ValueError(f"unknown mesh file suffix {ext!r}; use .npz or one meshio writes: {', '.join(known)}")
    return ext


def save(result, path, cell_type: str = "quad") -> str:
    """``.npz`` via :func:`save_npz`, anything else via :func:`write_mesh` (used by ``otmesh mesh --out``)."""
    p = os.fspath(path)
    if p.lower().endswith(".npz"):
        return save_npz(result, p)
    return write_mesh(result, p, cell_type)
