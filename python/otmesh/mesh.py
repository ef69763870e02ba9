"""The mesh object: the image of a uniform grid under x = xi + grad phi, in 2-D or 3-D.

:class:`Mesh` is one frozen type for any dimension, whatever made it (:func:`otmesh.solve`, a
PMA step, an exact solution): nodes as ``x, y[, z]`` and as ``points``, the computational axes,
phi, and derived quantities (Jacobian, theta, cell measures and validity) computed on first use.
:class:`MeshResult` is a mesh together with the :class:`SolveReport` of the Newton solve that
produced it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _core

__all__ = ["Mesh", "MeshResult", "SolveReport"]


@dataclass(frozen=True, eq=False)
class Mesh:
    """An optimal-transport mesh: the image of the uniform grid under x = xi + grad phi.

    All node arrays have the grid's shape (nx, ny) or (nx, ny, nz) with ``indexing="ij"``:
    ``x[i, j]`` is the image of ``(xi[i], eta[j])``. On a periodic axis the last node repeats the
    first, shifted by the period.

    Attributes
    ----------
    nodes : tuple of numpy.ndarray
        The physical node coordinates (x, y) or (x, y, z), each of shape ``shape``.
    axes : tuple of numpy.ndarray
        The computational grid's coordinates along each axis (xi, eta[, zeta]).
    phi : numpy.ndarray
        The potential perturbation, P = |xi|^2 / 2 + phi, weighted mean zero, shape ``shape``.
    theta_h : float
        The discrete equidistribution constant: rho det(I + H_h phi) = theta_h at every node.
    domain, bc : tuple
        The box (one (lo, hi) per axis) and the boundary condition of each axis.
    density : Density
        The density the mesh equidistributes.

    Examples
    --------
    >>> import otmesh
    >>> m = otmesh.uniform_mesh((3, 4))
    >>> m
    Mesh(shape=(3, 4), ...)
    """

    nodes: tuple
    axes: tuple
    phi: np.ndarray
    theta_h: float
    domain: tuple
    bc: tuple
    density: Any = field(repr=False)
    _jac: np.ndarray | None = field(default=None, repr=False)
    _grid: Any = field(default=None, repr=False)
    _cache: dict = field(default_factory=dict, repr=False)

    # --- shape and nodes
    @property
    def dim(self) -> int:
        """Number of axes (2 or 3).

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.uniform_mesh((3, 4))
        >>> m.dim
        2
        """
        return len(self.nodes)

    @property
    def shape(self) -> tuple:
        """Nodes per axis, (nx, ny) or (nx, ny, nz).

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.uniform_mesh((3, 4))
        >>> m.shape
        (3, 4)
        """
        return tuple(self.nodes[0].shape)

    @property
    def x(self) -> np.ndarray:
        """Physical x of every node.

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.uniform_mesh((3, 4))
        >>> m.x[:, 0]
        array([0. , 0.5, 1. ])
        """
        return self.nodes[0]

    @property
    def y(self) -> np.ndarray:
        """Physical y of every node.

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.uniform_mesh((3, 4))
        >>> m.y[0]
        array([0.        , 0.33333333, 0.66666667, 1.        ])
        """
        return self.nodes[1]

    @property
    def z(self) -> np.ndarray:
        """Physical z of every node (3-D meshes only).

        Raises
        ------
        AttributeError
            A 2-D mesh.

        Examples
        --------
        >>> import otmesh
        >>> otmesh.uniform_mesh((3, 3, 3), domain=((0, 1),) * 3).z[0, 0]
        array([0. , 0.5, 1. ])
        """
        if self.dim < 3:
            raise AttributeError("a 2-D mesh has no z")
        return self.nodes[2]

    @property
    def points(self) -> np.ndarray:
        """The nodes as an (N, dim) array in "ij" order (node (i, j[, k]) is row
        ``np.ravel_multi_index((i, j[, k]), shape)``), as meshio takes them.

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.uniform_mesh((3, 4))
        >>> m.points.shape
        (12, 2)
        """
        if "points" not in self._cache:
            self._cache["points"] = np.ascontiguousarray(np.stack([c.ravel() for c in self.nodes], axis=-1))
        return self._cache["points"]

    @property
    def xi(self) -> np.ndarray:
        """The computational coordinates of the first axis.

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.uniform_mesh((3, 4))
        >>> m.xi  # the computational coordinates of the first axis
        array([0. , 0.5, 1. ])
        """
        return self.axes[0]

    @property
    def eta(self) -> np.ndarray:
        """The computational coordinates of the second axis.

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.uniform_mesh((3, 4))
        >>> m.eta  # the computational coordinates of the second axis
        array([0.        , 0.33333333, 0.66666667, 1.        ])
        """
        return self.axes[1]

    @property
    def zeta(self) -> np.ndarray:
        """The computational coordinates of the third axis (3-D only).

        Raises
        ------
        AttributeError
            A 2-D mesh.

        Examples
        --------
        >>> import otmesh
        >>> otmesh.uniform_mesh((3, 3, 4), domain=((0, 1),) * 3).zeta.shape
        (4,)
        """
        if self.dim < 3:
            raise AttributeError("a 2-D mesh has no zeta")
        return self.axes[2]

    # --- derived quantities, computed on first use
    @property
    def jacobian(self) -> np.ndarray:
        """J = I + H_h phi at every node, shape ``shape + (dim, dim)`` (symmetric: the Hessian
        of the convex potential P), from the solver's finite differences.

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.uniform_mesh((3, 4))
        >>> m.jacobian.shape, float(m.jacobian[1, 1, 0, 0])
        ((3, 4, 2, 2), 1.0)
        """
        if self._jac is not None:
            return self._jac
        if "jacobian" not in self._cache:
            _, J = _core.map_geometry(self._grid, np.ascontiguousarray(self.phi))
            self._cache["jacobian"] = J
        return self._cache["jacobian"]

    @property
    def theta(self) -> float:
        """theta = (integral of rho over the domain) / |domain| (``thetadef``), by 3-point Gauss
        quadrature per axis on each cell of the adapted mesh.

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> round(m.theta, 6) > 1  # the mean of rho over the box
        True
        """
        if "theta" not in self._cache:
            total = _core.integrate_density(self._grid, list(self.nodes), self.density.core_for(self.dim))
            self._cache["theta"] = float(total / np.prod([hi - lo for lo, hi in self.domain]))
        return self._cache["theta"]

    def _cells(self):
        if "cells" not in self._cache:
            self._cache["cells"] = _core.cell_geometry(self._grid, [np.ascontiguousarray(c) for c in self.nodes])
        return self._cache["cells"]

    @property
    def cell_measures(self) -> np.ndarray:
        """Signed area (2-D) or volume (3-D) of every cell, shape (nx - 1, ny - 1[, nz - 1]):
        the exact integral of det of the cell's bilinear / trilinear map.

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.uniform_mesh((3, 4))
        >>> round(float(m.cell_measures.sum()), 12)  # the cells tile the box
        1.0
        """
        return self._cells()[0]

    @property
    def corner_jacobians(self) -> np.ndarray:
        """The smallest corner Jacobian of every cell, shape (nx - 1, ny - 1[, nz - 1]): at each
        of the 2^dim corners, det of the edge vectors from that corner into the cell. A cell is
        valid (a convex, positively oriented quadrilateral; an untangled hexahedron) when all of
        them are positive.

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.uniform_mesh((3, 4))
        >>> bool((m.corner_jacobians > 0).all())
        True
        """
        return self._cells()[1]

    @property
    def min_cell_area(self) -> float:
        """Smallest signed cell measure (area in 2-D, volume in 3-D).

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> m.min_cell_area > 0
        True
        """
        return float(self.cell_measures.min())

    @property
    def invalid_cells(self) -> int:
        """Number of cells with a corner Jacobian <= 0 (0 for every mesh the solver returns).

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> m.invalid_cells
        0
        """
        return int(np.count_nonzero(~(self.corner_jacobians > 0)))

    # --- the map between the nodes
    def map(self, points, *, outside: str = "raise") -> np.ndarray:
        """The images x(xi) of computational points (k, dim) under the mesh's map: the
        multilinear interpolant of the nodes, exact at the nodes and continuous
        (:func:`otmesh.mapping.forward`; ``outside`` is "raise" or "clip").

        Parameters
        ----------
        points : array_like
            Computational points, shape (k, d).
        outside : "raise" or "clip"
            Points outside the box: refused, or moved onto it.

        Returns
        -------
        numpy.ndarray
            Their images, shape (k, d).

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.uniform_mesh(5, ((0, 1), (0, 1)))
        >>> m.map([[0.3, 0.6]]).tolist()
        [[0.3, 0.6]]
        """
        from . import mapping

        return mapping.forward(self, points, outside=outside)

    def inverse_map(self, points, *, outside: str = "raise") -> np.ndarray:
        """The computational points xi (k, dim) whose images are the given physical points
        (:func:`otmesh.mapping.inverse`).

        Parameters
        ----------
        points : array_like
            Physical points, shape (k, d).
        outside : "raise" or "clip"
            Points outside the box: refused, or moved onto it.

        Returns
        -------
        numpy.ndarray
            The computational points mapped onto them, shape (k, d).

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.uniform_mesh(5, ((0, 2), (0, 1)))
        >>> m.inverse_map([[1.5, 0.25]]).tolist()
        [[1.5, 0.25]]
        """
        from . import mapping

        return mapping.inverse(self, points, outside=outside)

    def __repr__(self) -> str:
        return f"Mesh(shape={self.shape}, bc={self.bc}, theta_h={self.theta_h:.6g})"


@dataclass(frozen=True)
class SolveReport:
    """How a Newton solve went: what :func:`otmesh.solve` reports beside its mesh.

    Attributes
    ----------
    residual : float
        max |F| at the returned phi, F = log rho + log det(I + H_h phi) - log theta_h.
    iterations : int
        Newton steps on the finest grid.
    history : numpy.ndarray
        max |F| before each Newton step on the finest grid, and at the end.
    converged : bool
        residual <= rtol.
    status, message : str
        Why the solver stopped.
    krylov_iterations : int
        FGMRES iterations (multigrid cycles) over all grids.
    levels : list of LevelReport
        Per grid of the nested iteration (coarsest first): nodes, Newton and Krylov iterations,
        continuation steps, residual, seconds.
    seconds : float
        Wall time of the solve.
    rounding_level : float
        Estimate of the smallest max |F| double precision resolves on the finest grid.
    min_det : float
        Smallest det(I + H_h phi) over the nodes.
    warm_started : bool
        The mesh came from Newton started at a given phi (:class:`otmesh.MongeAmpereSolver`);
        False for a cold solve, also when a warm start was tried and the cold solve replaced it
        (the message says so).
    predicted : bool
        The warm start began on the finest grid alone from phi extrapolated in time from the
        previous solves' meshes (:class:`otmesh.MongeAmpereSolver`).
    density_points : int
        How the finest grid sampled rho: 1 at the nodes (the paper's discretisation), m >= 2 as
        its mean over each node's dual cell at m points per axis (beyond 2^22 samples over
        the grid, fewer along the shorter cell axes; see :func:`otmesh.solve`).
    rho_h : numpy.ndarray or None
        rho as the finest grid sampled it at the returned mesh (node values or dual-cell means),
        shape of the grid: the discrete equation is rho_h det(I + H_h phi) = theta_h.

    Examples
    --------
    >>> import otmesh
    >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> m.report.status, m.report.converged
    ('converged', True)
    >>> m.report.density_points, m.report.rho_h.shape  # 17 nodes do not resolve this ring: means
    (3, (17, 17))
    """

    residual: float
    iterations: int
    history: np.ndarray
    converged: bool
    status: str
    message: str
    krylov_iterations: int
    levels: list
    seconds: float
    rounding_level: float
    min_det: float
    warm_started: bool = False
    predicted: bool = False
    density_points: int = 1
    rho_h: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class MeshResult(Mesh):
    """The mesh :func:`otmesh.solve` returns: a :class:`Mesh` and its :class:`SolveReport`.

    The report's fields are also attributes of the result (``m.residual``, ``m.iterations``,
    ``m.history``, ``m.converged``, ``m.status``, ``m.message``, ``m.krylov_iterations``,
    ``m.levels``, ``m.seconds``).

    Examples
    --------
    >>> import otmesh
    >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> m
    MeshResult(shape=(17, 17), bc=('neumann', 'neumann'), converged=True, ...)
    """

    report: SolveReport = None  # type: ignore[assignment]  # always given by solve()

    @property
    def residual(self) -> float:
        """max |F| of the returned mesh (the report's).

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> m.residual < 1e-10
        True
        """
        return self.report.residual

    @property
    def iterations(self) -> int:
        """Newton steps on the finest grid.

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> m.iterations == len(m.history) - 1
        True
        """
        return self.report.iterations

    @property
    def history(self) -> np.ndarray:
        """max |F| after each Newton step on the finest grid.

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> bool(m.history[-1] == m.residual)
        True
        """
        return self.report.history

    @property
    def converged(self) -> bool:
        """Whether max |F| reached rtol.

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> m.converged
        True
        """
        return self.report.converged

    @property
    def status(self) -> str:
        """How the solve ended: converged, max_iterations, stagnated, line_search_failed,
        continuation_failed or not_admissible.

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> m.status
        'converged'
        """
        return self.report.status

    @property
    def message(self) -> str:
        """The solve's one-line account (what happened, and what to do if it failed).

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> m.message
        'converged: max|F| = ... <= rtol = 1e-10 after ... Newton steps on the finest grid'
        """
        return self.report.message

    @property
    def krylov_iterations(self) -> int:
        """FGMRES iterations over all grids.

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> m.krylov_iterations > 0
        True
        """
        return self.report.krylov_iterations

    @property
    def levels(self) -> list:
        """What happened on each grid of the nested iteration (coarse to fine).

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> len(m.levels) >= 1
        True
        """
        return self.report.levels

    @property
    def seconds(self) -> float:
        """Wall time of the solve.

        Examples
        --------
        >>> import otmesh
        >>> m = otmesh.solve(otmesh.densities.ring(5, 50, 0.25), n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> m.seconds > 0
        True
        """
        return self.report.seconds

    def __repr__(self) -> str:
        return (
            f"MeshResult(shape={self.shape}, bc={self.bc}, converged={self.converged}, "
            f"residual={self.residual:.2e}, iterations={self.iterations}, theta={self.theta:.6g}, "
            f"min_cell_area={self.min_cell_area:.3e})"
        )
