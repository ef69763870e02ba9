"""Saving and loading results: ``.npz`` (plain arrays, no pickles) and, through meshio (the
optional extra ``pip install "otmesh[io]"``), any mesh format meshio writes (VTU, XDMF, Gmsh, ...):
quadrilaterals or triangles in 2-D, hexahedra or tetrahedra in 3-D, with point data."""

from __future__ import annotations

import os

import numpy as np

__all__ = ["save_npz", "load_npz", "to_meshio", "write_mesh", "save", "check_path", "point_data"]


def save_npz(result, path) -> str:
    """Write a mesh (:class:`~otmesh.MeshResult` or :class:`~otmesh.Mesh`) to ``path`` (``.npz``).

    Arrays: x, y (and z in 3-D), the computational axes xi, eta (zeta), phi (all of the grid's
    shape, float64), history; scalars: theta, theta_h, residual, iterations, converged,
    min_cell_area; strings: bc (one name per axis), status. ``numpy.load`` reads it back with
    ``allow_pickle=False``. Returns the path written.
    """
    path = os.fspath(path)
    names = ("x", "y", "z")[: result.dim]
    axes = ("xi", "eta", "zeta")[: result.dim]
    report = getattr(result, "report", None)
    fields = {k: v for k, v in zip(names, result.nodes)}
    fields.update({k: v for k, v in zip(axes, result.axes)})
    fields.update(
        phi=result.phi,
        theta=np.float64(result.theta),
        theta_h=np.float64(result.theta_h),
        min_cell_area=np.float64(result.min_cell_area),
        bc=np.array(result.bc, dtype="U8"),
        domain=np.array(result.domain, dtype=np.float64),
    )
    if report is not None:
        fields.update(
            residual=np.float64(report.residual),
            iterations=np.int64(report.iterations),
            history=report.history,
            converged=np.bool_(report.converged),
            status=np.array(report.status),
        )
    np.savez(path, **fields)
    return path if path.endswith(".npz") else path + ".npz"


def load_npz(path) -> dict:
    """Read a file written by :func:`save_npz` into a dict of arrays and scalars.

    Raises
    ------
    FileNotFoundError
        No such file.
    ValueError
        The file is not an .npz archive (numpy's zip of arrays), or one of the fields save_npz
        writes does not have its type (a scalar where it expects one, text for ``bc`` / ``status``).
    """
    p = os.fspath(path)
    with open(p, "rb") as fh:
        magic = fh.read(4)
    if magic[:2] != b"PK":  # every .npz is a zip archive
        raise ValueError(f"{p!r} is not an .npz file (a zip archive of arrays as save_npz writes)")
    try:
        with np.load(p, allow_pickle=False) as f:
            out = {k: f[k] for k in f.files}
    except ValueError as e:
        raise ValueError(f"{p!r}: cannot read its arrays without unpickling objects ({e})") from None
    except Exception as e:  # a damaged archive: zipfile.BadZipFile, EOFError, OSError
        raise ValueError(f"{p!r} is not a readable .npz archive ({type(e).__name__}: {e})") from None

    def convert(key, kind):
        try:
            return kind(out[key])
        except (TypeError, ValueError):
            raise ValueError(
                f"{p!r}: field {key!r} should hold a single {kind.__name__}, got an array of shape "
                f"{np.shape(out[key])} and dtype {np.asarray(out[key]).dtype}"
            ) from None

    for k in ("theta", "theta_h", "residual", "min_cell_area"):
        if k in out:
            out[k] = convert(k, float)
    if "iterations" in out:
        out["iterations"] = convert("iterations", int)
    if "converged" in out:
        out["converged"] = convert("converged", bool)
    for k in ("bc", "status"):
        if k in out and np.asarray(out[k]).dtype.kind not in "US":
            raise ValueError(f"{p!r}: field {k!r} should hold text, got dtype {np.asarray(out[k]).dtype}")
    if "bc" in out:
        out["bc"] = tuple(str(b) for b in np.atleast_1d(out["bc"]))
    if "status" in out:
        out["status"] = str(out["status"])
    return out


def _meshio():
    try:
        import meshio
    except ImportError:
        raise ImportError(
            'writing mesh files needs meshio, an optional extra: pip install "otmesh[io]" (or pip install meshio)'
        ) from None
    return meshio


CELL_TYPES = {2: ("quad", "triangle"), 3: ("hexahedron", "tetra")}


def _cells(*shape_and_type) -> np.ndarray:
    """Connectivity of the grid's cells for ``_cells(nx, ny[, nz], cell_type)``, nodes numbered in
    "ij" order (node (i, j[, k]) is ``np.ravel_multi_index``). Every cell is positively oriented on
    the identity map: quads and triangles counter-clockwise; hexahedra in VTK order (the face
    (i, j) counter-clockwise, then the one above it); tetrahedra six per hexahedron, along its
    main diagonal (the Kuhn triangulation: the splitting matches across faces), each with
    det(v1 - v0, v2 - v0, v3 - v0) > 0."""
    *shape, cell_type = shape_and_type
    k = np.arange(int(np.prod(shape))).reshape(shape)
    if len(shape) == 2:
        a, b, c, d = k[:-1, :-1], k[1:, :-1], k[1:, 1:], k[:-1, 1:]  # counter-clockwise
        if cell_type == "quad":
            return np.stack([a, b, c, d], axis=-1).reshape(-1, 4)
        tri1 = np.stack([a, b, c], axis=-1).reshape(-1, 3)
        tri2 = np.stack([a, c, d], axis=-1).reshape(-1, 3)
        return np.concatenate([tri1, tri2])

    def corner(bi, bj, bk):
        return k[bi : k.shape[0] - 1 + bi, bj : k.shape[1] - 1 + bj, bk : k.shape[2] - 1 + bk]

    if cell_type == "hexahedron":
        order = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
        return np.stack([corner(*c) for c in order], axis=-1).reshape(-1, 8)
    tets = []
    for perm, sign in (
        ((0, 1, 2), 1),
        ((1, 2, 0), 1),
        ((2, 0, 1), 1),
        ((0, 2, 1), -1),
        ((2, 1, 0), -1),
        ((1, 0, 2), -1),
    ):
        path: list[tuple[int, ...]] = [(0, 0, 0)]
        for axis in perm:
            step = list(path[-1])
            step[axis] = 1
            path.append(tuple(step))
        if sign < 0:  # an odd permutation reverses the orientation: swap two vertices
            path[1], path[2] = path[2], path[1]
        tets.append(np.stack([corner(*c) for c in path], axis=-1).reshape(-1, 4))
    return np.concatenate(tets)


def point_data(result) -> dict:
    """The node fields written with a mesh: Q_s, rho, det J and the equidistribution error."""
    from . import analysis

    J = analysis.jacobian(result)
    return {
        "Q_s": analysis.skewness(J).ravel(),
        "rho": result.density(*result.nodes).ravel(),
        "det_J": np.linalg.det(J).ravel()
        if result.dim == 3
        else (J[..., 0, 0] * J[..., 1, 1] - J[..., 0, 1] * J[..., 1, 0]).ravel(),
        "equidistribution_error": analysis.equidistribution_error(result).ravel(),
    }


def _simplex_measures(points: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """Signed areas (triangles) or six times the volumes (tetrahedra) of simplices."""
    P = points[cells]
    E = P[:, 1:, :] - P[:, :1, :]
    if cells.shape[1] == 3:
        return E[:, 0, 0] * E[:, 1, 1] - E[:, 0, 1] * E[:, 1, 0]
    return np.linalg.det(E)


def to_meshio(result, cell_type=None, with_data: bool = True, check: bool = True):
    """A ``meshio.Mesh`` of a mesh: points (N, 3) in "ij" order (z = 0 in 2-D), cells, point data.

    Parameters
    ----------
    result : Mesh or MeshResult
    cell_type : str, optional
        "quad" (default) or "triangle" in 2-D (each quad split along the diagonal from node (i, j)
        to (i+1, j+1)); "hexahedron" (default) or "tetra" in 3-D (six per hexahedron).
    with_data : bool
        Attach Q_s, rho, det J and the equidistribution error as point data.
    check : bool
        Refuse (ValueError) a mesh with invalid cells: a quadrilateral or hexahedron with a
        corner Jacobian <= 0, or a triangle or tetrahedron of non-positive measure. With
        ``check=False`` such a mesh is converted with a TangledMeshWarning.
    """
    from . import _checks
    from .analysis import TangledMeshWarning

    meshio = _meshio()
    dim = result.dim
    ct = _checks.choice(cell_type or CELL_TYPES[dim][0], "cell_type", CELL_TYPES[dim])
    points = np.column_stack([c.ravel() for c in result.nodes] + ([np.zeros(result.x.size)] if dim == 2 else []))
    cells = _cells(*result.shape, ct)
    if ct in ("quad", "hexahedron"):
        bad = int(np.count_nonzero(~(result.corner_jacobians > 0)))
    else:
        bad = int(np.count_nonzero(~(_simplex_measures(points[:, :dim], cells) > 0)))
    if bad:
        msg = f"{bad} of {len(cells)} {ct} cells are not valid (inverted or with a corner Jacobian <= 0)"
        if check:
            raise ValueError(msg + "; pass check=False to write them anyway")
        import warnings

        warnings.warn(msg, TangledMeshWarning, stacklevel=2)
    return meshio.Mesh(points, [(ct, cells)], point_data=point_data(result) if with_data else {})


def write_mesh(result, path, cell_type=None, file_format=None, with_data: bool = True, check: bool = True) -> str:
    """Write a mesh through meshio; the format comes from the suffix (.vtu, .xdmf, .msh, ...).

    Parameters
    ----------
    result : Mesh or MeshResult
    path : str or path-like
    cell_type : str, optional
        "quad" (default) or "triangle" in 2-D, "hexahedron" (default) or "tetra" in 3-D.
    file_format : str, optional
        A meshio format name, overriding the suffix.
    with_data : bool
        Write Q_s, rho, det J and the equidistribution error as point data.
    check : bool
        Refuse invalid cells (see :func:`to_meshio`).

    Returns
    -------
    str
        The path written.

    Examples
    --------
    >>> import os, tempfile, otmesh
    >>> m = otmesh.solve(otmesh.densities.ring(10, 200, 0.25), n=9, domain=((-0.5, 0.5),) * 3)
    >>> path = write_mesh(m, os.path.join(tempfile.mkdtemp(), "ring3d.vtu"))
    >>> import meshio; back = meshio.read(path); back.cells[0].type, len(back.points)
    ('hexahedron', 729)
    """
    meshio = _meshio()
    path = os.fspath(path)
    if file_format is None:
        check_path(path)
    mesh = to_meshio(result, cell_type, with_data, check)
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
    knows (then meshio must be installed), in a folder that exists and can be written to.
    Returns the suffix; ValueError / ImportError if not."""
    raw = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(raw))
    if not os.path.isdir(folder):
        raise ValueError(f"cannot write {raw!r}: the folder {folder!r} does not exist")
    if not os.access(folder, os.W_OK):
        raise ValueError(f"cannot write {raw!r}: the folder {folder!r} is not writable")
    if os.path.isdir(raw):
        raise ValueError(f"cannot write {raw!r}: it is a folder")
    p = raw.lower()
    if p.endswith(".npz"):
        return ".npz"
    meshio = _meshio()
    known = sorted(getattr(meshio, "extension_to_filetypes", {}))
    ext = next((e for e in sorted(known, key=len, reverse=True) if p.endswith(e)), os.path.splitext(p)[1])
    if known and ext not in known:
        raise ValueError(f"unknown mesh file suffix {ext!r}; use .npz or one meshio writes: {', '.join(known)}")
    return ext


def save(result, path, cell_type=None) -> str:
    """``.npz`` via :func:`save_npz`, anything else via :func:`write_mesh` (used by ``otmesh mesh --out``)."""
    p = os.fspath(path)
    if p.lower().endswith(".npz"):
        return save_npz(result, p)
    return write_mesh(result, p, cell_type)
