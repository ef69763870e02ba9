"""The user API of the Monge-Ampere mesh solver: :func:`solve` and its result."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable, Optional

import numpy as np

from . import _checks, _core
from .densities import Density, as_density
from .errors import ConvergenceError

__all__ = ["MeshResult", "solve"]


@dataclass(frozen=True, eq=False)
class MeshResult:
    """An optimal-transport mesh: the image of the uniform grid under x = xi + grad phi.

    All 2-D arrays have shape (nx, ny) with ``indexing="ij"``: ``x[i, j]`` is the image of
    ``(xi[i], eta[j])``. On a periodic axis the last node repeats the first, shifted by the
    period.

    Attributes
    ----------
    x, y : numpy.ndarray, (nx, ny)
        Physical mesh nodes.
    xi, eta : numpy.ndarray, (nx,), (ny,)
        The computational grid.
    phi : numpy.ndarray, (nx, ny)
        The potential perturbation, P = |xi|^2 / 2 + phi, weighted mean zero.
    theta : float
        The continuous theta = (integral of rho over the domain) / |domain| (``thetadef``),
        by 3 x 3 Gauss quadrature on the cells of the adapted mesh (computed on first access).
    theta_h : float
        The discrete equidistribution constant: rho det(I + H_h phi) = theta_h at every node.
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
    min_cell_area : float
        Smallest signed area of a physical cell (> 0: the mesh is not tangled).
    krylov_iterations : int
        FGMRES iterations (multigrid cycles) over all grids.
    levels : list of dict
        Per grid of the nested iteration (coarsest first): nodes, Newton and Krylov
        iterations, continuation steps, residual, seconds.
    seconds : float
        Wall time of the solve.
    domain, bc : tuple
        What was solved.
    density : Density
        The density.
    """

    x: np.ndarray
    y: np.ndarray
    xi: np.ndarray
    eta: np.ndarray
    phi: np.ndarray
    theta_h: float
    residual: float
    iterations: int
    history: np.ndarray
    converged: bool
    status: str
    message: str
    min_cell_area: float
    krylov_iterations: int
    levels: list
    seconds: float
    domain: tuple
    bc: tuple
    density: Density = field(repr=False)
    _j: tuple = field(repr=False, default=())
    _grid: object = field(repr=False, default=None)
    _cache: dict = field(repr=False, default_factory=dict)

    @property
    def theta(self) -> float:
        if "theta" not in self._cache:
            (x0, x1), (y0, y1) = self.domain
            total = _core.integrate_density(self._grid, self.x, self.y, self.density._core)
            self._cache["theta"] = float(total / ((x1 - x0) * (y1 - y0)))
        return self._cache["theta"]

    @property
    def shape(self) -> tuple[int, int]:
        """(nx, ny)."""
        return self.x.shape  # type: ignore[return-value]

    def __repr__(self) -> str:
        return (
            f"MeshResult(shape={self.shape}, bc={self.bc}, converged={self.converged}, "
            f"residual={self.residual:.2e}, iterations={self.iterations}, theta={self.theta:.6g}, "
            f"min_cell_area={self.min_cell_area:.3e})"
        )


def _make_grid(n, domain, bc):
    nx, ny = _checks.node_counts(n)
    (x0, x1), (y0, y1) = _checks.domain_box(domain)
    bx, by = _checks.boundaries(bc)
    B = _core.Boundary
    grid = _core.Grid(_core.Axis(nx, x0, x1, getattr(B, bx)), _core.Axis(ny, y0, y1, getattr(B, by)))
    return grid, ((x0, x1), (y0, y1)), (bx, by)


def solve(
    rho,
    n=61,
    domain=((0.0, 1.0), (0.0, 1.0)),
    bc="neumann",
    *,
    rtol: float = 1e-10,
    max_iterations: int = 50,
    check: bool = True,
    callback: Optional[Callable[[int, float], None]] = None,
    progress: Optional[Callable[[int, int, int, float], None]] = None,
    nested: bool = True,
    coarsest: int = 32,
    coarse_rtol: float = 1e-7,
    continuation: bool = True,
    multigrid: Optional[dict] = None,
    krylov: Optional[dict] = None,
) -> MeshResult:
    """Compute the optimal-transport mesh that equidistributes ``rho``.

    Solves rho(xi + grad phi) det(I + Hess phi) = theta_h for phi on an nx by ny grid of the
    rectangle ``domain`` (computational and physical domain are the same), by Newton's method
    with multigrid-preconditioned GMRES, a line search that never tangles the mesh,
    continuation in the density's strength when plain Newton fails, and nested iteration from
    coarser grids.

    Parameters
    ----------
    rho : Density or callable
        An :mod:`otmesh.densities` object, or ``rho(x, y) -> array`` called on whole 1-D float64
        arrays (it must return finite positive float values of the same shape).
    n : int or (int, int)
        Nodes per axis including both boundary nodes (>= 3).
    domain : ((x0, x1), (y0, y1))
        The rectangle.
    bc : {"neumann", "periodic"} or a pair of them
        Per axis: "neumann" maps each side onto itself (nodes slide along it); "periodic" makes
        x - xi periodic.
    rtol : float
        Target for max |F|, F = log rho + log det(I + H phi) - log theta_h.
    max_iterations : int
        Newton steps allowed on each grid.
    check : bool
        Raise :class:`ConvergenceError` if the target is not reached (else return a result with
        ``converged=False``; its mesh is still untangled).
    callback : callable(iteration, residual), optional
        Called before each Newton step on the finest grid and at the end.
    progress : callable(level, nlevels, iteration, residual), optional
        Called for every Newton step on every grid of the nested iteration.
    nested : bool
        Solve on coarser grids first (recommended).
    coarsest : int
        Nested iteration does not coarsen an axis below this many cells.
    coarse_rtol : float
        Target on the coarser grids.
    continuation : bool
        Allow continuation in the density's strength when plain Newton fails.
    multigrid : dict, optional
        ``pre_smooth``, ``post_smooth`` (Gauss-Seidel sweeps, default 2 and 2), ``cycle``
        (1 = V, 2 = W), ``max_coarse`` (unknowns of the coarsest grid, 150).
    krylov : dict, optional
        ``restart`` (30) and ``max_iterations`` (300) of FGMRES.

    Returns
    -------
    MeshResult

    Raises
    ------
    ValueError, TypeError
        Bad arguments, or density values that are not finite and positive.
    ConvergenceError
        The solve did not converge and ``check`` is True.

    Examples
    --------
    >>> import otmesh
    >>> rho = otmesh.densities.ring(alpha1=10, alpha2=200, a=0.25)
    >>> m = otmesh.solve(rho, n=61, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> round(m.theta, 4)
    1.3142
    """
    density = as_density(rho)
    grid, box, bcs = _make_grid(n, domain, bc)
    opt = _core.NewtonOptions()
    opt.rtol = _checks.positive(rtol, "rtol")
    opt.max_iterations = _checks.integer(max_iterations, "max_iterations", 1)
    opt.nested = bool(nested)
    opt.coarsest_cells = _checks.integer(coarsest, "coarsest", 2)
    opt.coarse_rtol = _checks.positive(coarse_rtol, "coarse_rtol")
    if not continuation:
        opt.max_continuation_steps = 0
    for name, value in (multigrid or {}).items():
        _checks.choice(name, "multigrid option", ["pre_smooth", "post_smooth", "cycle", "max_coarse"])
        setattr(opt.multigrid, name, _checks.integer(value, name, 0))
    if opt.multigrid.cycle not in (1, 2):
        raise ValueError("multigrid cycle must be 1 (V) or 2 (W)")
    if opt.multigrid.max_coarse < 4:
        raise ValueError("multigrid max_coarse must be >= 4")
    for name, value in (krylov or {}).items():
        _checks.choice(name, "krylov option", ["restart", "max_iterations"])
        setattr(opt.krylov, name, _checks.integer(value, name, 1))
    if callback is not None and not callable(callback):
        raise TypeError("callback must be callable(iteration, residual)")
    if progress is not None and not callable(progress):
        raise TypeError("progress must be callable(level, nlevels, iteration, residual)")

    def hook(level, nlevels, iteration, residual):
        if progress is not None:
            progress(level, nlevels, iteration, residual)
        if callback is not None and level == nlevels - 1:
            callback(iteration, residual)

    hooked = hook if (callback is not None or progress is not None) else None
    t0 = time.perf_counter()
    raw = _core.solve_monge_ampere(grid, density._core, opt, hooked)
    seconds = time.perf_counter() - t0
    geo = _core.map_geometry(grid, raw["phi"])
    result = MeshResult(
        x=geo["x"],
        y=geo["y"],
        xi=np.linspace(box[0][0], box[0][1], grid.x.n),
        eta=np.linspace(box[1][0], box[1][1], grid.y.n),
        phi=raw["phi"],
        theta_h=float(np.exp(raw["log_theta_h"])),
        residual=float(raw["residual"]),
        iterations=int(raw["iterations"]),
        history=np.asarray(raw["history"], dtype=float),
        converged=bool(raw["converged"]),
        status=str(raw["status"]),
        message=str(raw["message"]),
        min_cell_area=float(raw["min_cell_area"]),
        krylov_iterations=int(raw["krylov_iterations"]),
        levels=list(raw["levels"]),
        seconds=seconds,
        domain=box,
        bc=bcs,
        density=density,
        _j=(geo["j11"], geo["j12"], geo["j22"]),
        _grid=grid,
    )
    if not (result.min_cell_area > 0):
        # The line search never accepts a tangled iterate; this guards the guarantee itself.
        raise ConvergenceError(
            f"the returned mesh is tangled (min cell area {result.min_cell_area:.3e})",
            result.history,
            result,
        )
    if check and not result.converged:
        raise ConvergenceError(result.message, result.history, result)
    return result
