"""Saving and loading results: ``.npz`` (plain arrays, no pickles) and, through meshio (the
optional extra ``pip install "otmesh[io]"``), any mesh format meshio writes (VTU, XDMF, Gmsh, ...):
quadrilaterals or triangles in 2-D, hexahedra or tetrahedra in 3-D, with point data and the
boundary facets tagged by side; and :func:`adapt`, which moves any meshio mesh of the box through
an otmesh mesh's map."""

from __future__ import annotations

import os

import numpy as np

__all__ = [
    "save_npz",
    "load_npz",
    "to_meshio",
    "write_mesh",
    "save",
    "check_path",
    "point_data",
    "boundary_facets",
    "adapt",
    "SIDES",
]


def save_npz(result, path) -> str:
    """Write a mesh (:class:`~otmesh.MeshResult` or :class:`~otmesh.Mesh`) to ``path`` (``.npz``).

    Arrays: x, y (and z in 3-D), the computational axes xi, eta (zeta), phi (all of the grid's
    shape, float64), history; scalars: theta, theta_h, residual, iterations, converged,
    min_cell_area; strings: bc (one name per axis), status. ``numpy.load`` reads it back with
    ``allow_pickle=False``. Returns the path written.

    Parameters
    ----------
    result : Mesh
        A mesh (from :func:`otmesh.solve`, PMA's ``as_result``, ...).
    path : str or path-like
        The file (``.npz`` is added if missing).

    Returns
    -------
    str
        The path written.

    Examples
    --------
    >>> import os, tempfile, otmesh
    >>> from otmesh import io
    >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=9, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> folder = tempfile.mkdtemp()
    >>> path = io.save_npz(m, os.path.join(folder, "ring.npz"))
    >>> io.load_npz(path)["x"].shape
    (9, 9)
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

    Parameters
    ----------
    path : str or path-like
        A file written by :func:`save_npz`.

    Returns
    -------
    dict
        Its arrays and numbers (x, y[, z], phi, theta, ...).

    Examples
    --------
    >>> import os, tempfile, otmesh
    >>> from otmesh import io
    >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=9, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> folder = tempfile.mkdtemp()
    >>> d = io.load_npz(io.save_npz(m, os.path.join(folder, "ring")))
    >>> bool((d["y"] == m.y).all())
    True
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


SIDES = ("left", "right", "bottom", "top", "front", "back")
"""Names of the sides of the box: lo and hi of x, of y, of z (tags 1 ... 2 dim in that order)."""

FACET_TYPES = {"quad": "line", "triangle": "line", "hexahedron": "quad", "tetra": "triangle"}


def boundary_facets(shape, cell_type: str, bc=None) -> list:
    """The boundary facets of the grid's cells, side by side: a list of (name, tag, connectivity).

    Facets are lines in 2-D, quadrilaterals (hexahedra) or triangles (tetrahedra) in 3-D, with
    nodes numbered as in :func:`to_meshio` and oriented with the outward normal (lines run
    counter-clockwise around the box; faces by the right-hand rule). A boundary triangle is half
    of a boundary quadrilateral split along the diagonal from its smallest to its largest node,
    which is the face of the Kuhn tetrahedra next to it. Periodic axes have no boundary.

    Parameters
    ----------
    shape : tuple of int
        Nodes per axis.
    cell_type : str
        The cells the facets bound (quad, triangle, hexahedron, tetra).
    bc : tuple of str, optional
        Per axis; periodic axes have no boundary facets.

    Returns
    -------
    list
        (side name, facet type, node indices) for every side.

    Examples
    --------
    >>> [(name, tag, f.shape) for name, tag, f in boundary_facets((3, 4), "quad")]
    [('left', 1, (3, 2)), ('right', 2, (3, 2)), ('bottom', 3, (2, 2)), ('top', 4, (2, 2))]
    """
    shape = tuple(int(v) for v in shape)
    d = len(shape)
    k = np.arange(int(np.prod(shape))).reshape(shape)
    periodic = [False] * d if bc is None else [b == "periodic" for b in bc]
    out = []
    for a in range(d):
        if periodic[a]:
            continue
        for side in (0, 1):
            face = np.take(k, 0 if side == 0 else shape[a] - 1, axis=a)
            tag = 2 * a + side + 1
            if d == 2:
                v = face  # the nodes along the other axis, in increasing order
                seg = np.stack([v[:-1], v[1:]], axis=-1)
                # counter-clockwise: bottom and right run with the increasing index, top and left against it
                if (a == 0 and side == 0) or (a == 1 and side == 1):
                    seg = seg[::-1, ::-1]
                out.append((SIDES[tag - 1], tag, np.ascontiguousarray(seg)))
                continue
            v00, v10, v11, v01 = face[:-1, :-1], face[1:, :-1], face[1:, 1:], face[:-1, 1:]
            quads = np.stack([v00, v10, v11, v01], axis=-1).reshape(-1, 4)
            # (e_b x e_c) . e_a is +1 for a = 0 and 2 and -1 for a = 1 (b < c the other axes):
            # the face order above has normal +e_a times that sign; outward is -e_a on side 0
            outward = (1 if a != 1 else -1) * (1 if side == 1 else -1)
            if outward < 0:
                quads = quads[:, ::-1]
            if FACET_TYPES[cell_type] == "quad":
                out.append((SIDES[tag - 1], tag, np.ascontiguousarray(quads)))
                continue
            # halves along the diagonal v00 - v11 (smallest to largest node), keeping the orientation
            if outward > 0:
                tris = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
            else:  # reversed: (v01, v11, v10, v00): the diagonal is entries 1 and 3
                tris = np.concatenate([quads[:, [0, 1, 3]], quads[:, [1, 2, 3]]])
            out.append((SIDES[tag - 1], tag, np.ascontiguousarray(tris)))
    return out


def point_data(result) -> dict:
    """The node fields written with a mesh: Q_s, rho, det J and the equidistribution error.

    Parameters
    ----------
    result : Mesh
        A mesh (from :func:`otmesh.solve`, PMA's ``as_result``, ...).

    Returns
    -------
    dict
        Name -> flat array of node values.

    Examples
    --------
    >>> import os, tempfile, otmesh
    >>> from otmesh import io
    >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=9, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> folder = tempfile.mkdtemp()
    >>> sorted(io.point_data(m))[:3]
    ['Q_s', 'det_J', ...]
    """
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


def to_meshio(result, cell_type=None, with_data: bool = True, check: bool = True, boundaries: bool = True):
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
    boundaries : bool
        Add the boundary facets (:func:`boundary_facets`) as a second cell block (lines in 2-D,
        quadrilaterals or triangles in 3-D), named by side in ``cell_sets`` ("left", "right",
        "bottom", "top"[, "front", "back"], which scikit-fem reads as ``mesh.boundaries``), and
        tagged 1 ... 2 dim in the cell data "otmesh:boundary" (0 on the cells), with the tags'
        names in ``field_data``.

    Returns
    -------
    meshio.Mesh
        The mesh, with point data and (``boundaries=True``) the tagged boundary facets.

    Raises
    ------
    ValueError
        An unknown cell type, or invalid cells with ``check=True``.

    Examples
    --------
    >>> import os, tempfile, otmesh
    >>> from otmesh import io
    >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=9, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> folder = tempfile.mkdtemp()
    >>> mesh = io.to_meshio(m)
    >>> [c.type for c in mesh.cells], len(mesh.points)
    (['quad', 'line'], 81)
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
    pdata = point_data(result) if with_data else {}
    if not boundaries:
        return meshio.Mesh(points, [(ct, cells)], point_data=pdata)
    sides = boundary_facets(result.shape, ct, result.bc)
    blocks = [(ct, cells)]
    cell_sets: dict = {}
    tags = [np.zeros(len(cells), dtype=np.int32)]
    if sides:
        facets = np.concatenate([f for _, _, f in sides])
        blocks.append((FACET_TYPES[ct], facets))
        tags.append(np.concatenate([np.full(len(f), tag, dtype=np.int32) for _, tag, f in sides]))
        start = 0
        for name, _, f in sides:
            cell_sets[name] = [np.zeros(0, dtype=np.int64), np.arange(start, start + len(f), dtype=np.int64)]
            start += len(f)
    field_data = {name: np.array([tag, dim - 1]) for name, tag, _ in sides}
    return meshio.Mesh(
        points,
        blocks,
        point_data=pdata,
        cell_data={"otmesh:boundary": tags},
        cell_sets=cell_sets,
        field_data=field_data,
    )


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

    Raises
    ------
    ValueError
        A path otmesh cannot write (see :func:`check_path`), or invalid cells with ``check=True``.
    ImportError
        meshio (or h5py for XDMF) is not installed.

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
        # physical groups: each side its tag (1 ... 2 dim), the cells the group "domain"
        domain_tag = 2 * result.dim + 1
        tags = mesh.cell_data.pop("otmesh:boundary", [np.zeros(len(b.data), dtype=np.int32) for b in mesh.cells])
        physical = [np.where(t == 0, domain_tag, t).astype(np.int32) for t in tags]
        mesh.cell_data.update({"gmsh:physical": physical, "gmsh:geometrical": physical})
        mesh.field_data["domain"] = np.array([domain_tag, result.dim])
        mesh.cell_sets = {}  # Gmsh 2.2 has physical groups instead
    # the side names travel as the otmesh:boundary cell data (and Gmsh's physical groups);
    # meshio's other writers cannot store cell sets and would convert them with a warning
    mesh.cell_sets = {}
    xdmf = path.lower().endswith((".xdmf", ".xmf")) or file_format == "xdmf"
    if xdmf and result.dim == 2:
        mesh.points = np.ascontiguousarray(mesh.points[:, :2])  # XDMF takes XY geometry: a 2-D mesh to DOLFINx
    if xdmf:
        try:
            import h5py  # noqa: F401  (meshio's XDMF writer needs it)
        except ImportError:
            raise ImportError('XDMF files need h5py: pip install "otmesh[io]" (or pip install h5py)') from None
    meshio.write(path, mesh, file_format=file_format)
    return path


def check_path(path) -> str:
    """Check before any work that ``path`` has a suffix otmesh can write: .npz, or one meshio
    knows (then meshio must be installed), in a folder that exists and can be written to.
    Returns the suffix; ValueError / ImportError if not.

    Parameters
    ----------
    path : str or path-like
        Where a mesh will be written.

    Returns
    -------
    str
        The suffix, lower case.

    Raises
    ------
    ValueError
        A missing or unwritable folder, a folder as the path, or an unknown suffix.
    ImportError
        meshio is needed for the suffix and not installed.

    Examples
    --------
    >>> from otmesh import io
    >>> io.check_path("mesh.npz")
    '.npz'
    >>> try:
    ...     io.check_path("mesh.xyz123")
    ... except ValueError as e:
    ...     print("refused")
    refused
    """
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
    """``.npz`` via :func:`save_npz`, anything else via :func:`write_mesh` (used by ``otmesh mesh --out``).

    Parameters
    ----------
    result : Mesh
        A mesh (from :func:`otmesh.solve`, PMA's ``as_result``, ...).
    path : str or path-like
        The file; its suffix picks the format.
    cell_type : str, optional
        As in :func:`write_mesh`.

    Returns
    -------
    str
        The path written.

    Examples
    --------
    >>> import os, tempfile, otmesh
    >>> from otmesh import io
    >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=9, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> folder = tempfile.mkdtemp()
    >>> path = io.save(m, os.path.join(folder, "ring.vtu"))
    >>> path.endswith(".vtu")
    True
    """
    p = os.fspath(path)
    if p.lower().endswith(".npz"):
        return save_npz(result, p)
    return write_mesh(result, p, cell_type)


def _corner_jacobians(points: np.ndarray, cells: np.ndarray, cell_type: str) -> np.ndarray:
    """The smallest corner Jacobian of each quadrilateral (counter-clockwise) or hexahedron (VTK
    order), or the signed measure of each triangle or tetrahedron: > 0 for a valid cell."""
    P = points[cells]
    if cell_type in ("triangle", "tetra"):
        return _simplex_measures(points, cells)
    if cell_type == "quad":
        out = np.full(len(cells), np.inf)
        for i in range(4):
            e1 = P[:, (i + 1) % 4] - P[:, i]
            e2 = P[:, (i + 3) % 4] - P[:, i]
            out = np.minimum(out, e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
        return out
    out = np.full(len(cells), np.inf)
    for i in range(8):
        j, top = i % 4, i >= 4
        if not top:
            nb = ((j + 1) % 4, (j + 3) % 4, i + 4)
        else:
            nb = (4 + (j + 3) % 4, 4 + (j + 1) % 4, j)
        E = np.stack([P[:, nb[0]] - P[:, i], P[:, nb[1]] - P[:, i], P[:, nb[2]] - P[:, i]], axis=1)
        out = np.minimum(out, np.linalg.det(E))
    return out


_VOLUME_TYPES = {2: ("triangle", "quad"), 3: ("tetra", "hexahedron")}


def adapt(mesh, m, *, check: bool = True, outside: str = "raise"):
    """Move any meshio mesh of the box through the map of an otmesh mesh.

    Every point p of ``mesh`` goes to x(p), the map of ``m`` between its nodes
    (:func:`otmesh.mapping.forward`: exact at m's nodes, continuous). So a Gmsh triangulation,
    a refined quadrilateral mesh or any other mesh of the box becomes a mesh adapted to the
    density ``m`` equidistributes, with the same connectivity, cell data, cell sets and field
    data (boundary tags survive). Each moved cell of the volume (triangles, quadrilaterals,
    tetrahedra, hexahedra) is checked: a positive measure for simplices and positive corner
    Jacobians otherwise, given that the input cells were (the map of a valid mesh preserves
    orientation, but a cell much larger than m's cells can fold).

    Parameters
    ----------
    mesh : meshio.Mesh
        A mesh whose points lie in ``m.domain`` (2-D meshes may carry a third coordinate, which
        must be zero).
    m : Mesh
        The otmesh mesh whose map moves the points (2-D or 3-D, same dimension).
    check : bool
        Raise ValueError if a moved cell is not valid; with ``check=False`` the mesh is returned
        with a TangledMeshWarning and the cell data "otmesh:valid" (1 valid, 0 not).
    outside : {"raise", "clip"}
        Points outside the box (beyond 1e-12 of its width): refused, or moved onto its boundary.

    Returns
    -------
    meshio.Mesh

    Raises
    ------
    ValueError
        A mesh that does not fit the box, a nonzero third coordinate in 2-D, input cells that
        are already invalid, or (``check=True``) moved cells that are invalid, counted by type.

    Examples
    --------
    >>> import numpy as np, meshio, otmesh
    >>> m = otmesh.solve(otmesh.densities.ring(10, 50, 0.25), n=33, domain=((-0.5, 0.5),) * 2)
    >>> tri = otmesh.io.to_meshio(otmesh.uniform_mesh(9, m.domain), "triangle")
    >>> moved = adapt(tri, m)
    >>> moved.cells[0].type, bool(np.allclose(moved.points[0, :2], [m.x[0, 0], m.y[0, 0]]))
    ('triangle', True)
    """
    from . import mapping
    from .analysis import TangledMeshWarning

    meshio = _meshio()
    if not isinstance(mesh, meshio.Mesh):
        raise TypeError(f"mesh must be a meshio.Mesh, got {type(mesh).__name__}")
    d = m.dim
    pts = np.asarray(mesh.points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] < d:
        raise ValueError(f"the mesh's points must have at least {d} coordinates, got shape {pts.shape}")
    if pts.shape[1] > d and np.any(pts[:, d:] != 0):
        raise ValueError(f"a {d}-D map cannot move points with a nonzero coordinate beyond the first {d}")
    moved = mapping.forward(m, pts[:, :d], outside=outside)
    new_points = pts.copy()
    new_points[:, :d] = moved
    valid_data = []
    problems = []
    for block in mesh.cells:
        ct, cells = block.type, np.asarray(block.data)
        if ct not in _VOLUME_TYPES[d]:
            valid_data.append(np.ones(len(cells), dtype=np.int32))
            continue
        before = _corner_jacobians(pts[:, :d], cells, ct)
        sign = np.sign(before)
        if np.any(sign == 0) or (ct in ("quad", "hexahedron") and np.any(sign < 0)):
            raise ValueError(f"the input mesh has {int(np.count_nonzero(~(before > 0)))} invalid {ct} cells")
        after = _corner_jacobians(moved, cells, ct) * (sign if ct in ("triangle", "tetra") else 1.0)
        ok = after > 0
        valid_data.append(ok.astype(np.int32))
        if not ok.all():
            problems.append(f"{int(np.count_nonzero(~ok))} of {len(cells)} {ct} cells")
    out = meshio.Mesh(
        new_points,
        [(b.type, np.asarray(b.data)) for b in mesh.cells],
        point_data=dict(mesh.point_data),
        cell_data={k: list(v) for k, v in mesh.cell_data.items()},
        cell_sets={k: list(v) for k, v in mesh.cell_sets.items()},
        field_data=dict(mesh.field_data),
    )
    if problems:
        msg = "moved through the map, " + " and ".join(problems) + " are not valid (folded or inverted)"
        if check:
            raise ValueError(msg + "; refine the mesh towards the feature or pass check=False to keep it")
        import warnings

        warnings.warn(msg, TangledMeshWarning, stacklevel=2)
        out.cell_data["otmesh:valid"] = valid_data
    return out
