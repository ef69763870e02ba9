"""The user API of the Monge-Ampere mesh solver: :func:`solve`, in 2-D and 3-D."""

from __future__ import annotations

import inspect
import os
import time
import warnings
from typing import Callable

import numpy as np

from . import _checks, _core
from .densities import as_density
from .errors import ConvergenceError, PeriodicityWarning
from .mesh import Mesh, MeshResult, SolveReport

__all__ = [
    "MeshResult",
    "MongeAmpereSolver",
    "solve",
    "uniform_mesh",
    "make_grid",
    "memory_available",
    "release_memory",
]


def make_grid(n, domain, bc):
    """The compiled grid for node counts ``n``, a box ``domain`` (2 or 3 intervals) and ``bc``.

    Returns
    -------
    (grid, box, bcs)
        The core's Grid2 or Grid3, the checked box and the boundary condition names per axis.

    Parameters
    ----------
    n : int or tuple of int
        Nodes per axis.
    domain : tuple of (float, float)
        The box, 2 or 3 intervals.
    bc : str or tuple of str
        "neumann" or "periodic", per axis.

    Raises
    ------
    ValueError
        A bad box, node count or boundary condition (named).

    Examples
    --------
    >>> from otmesh.solver import make_grid
    >>> grid, box, bc = make_grid(17, ((0, 1), (0, 2)), 'neumann')
    >>> box, bc
    (((0.0, 1.0), (0.0, 2.0)), ('neumann', 'neumann'))
    """
    box = _checks.domain_box(domain)
    dim = len(box)
    counts = _checks.node_counts(n, dim)
    bcs = _checks.boundaries(bc, dim)
    for v in counts:
        if v > 2**30:
            raise ValueError(f"n = {v} nodes on one axis is beyond what otmesh indexes (at most 2**30)")
    B = _core.Boundary
    axes = [_core.Axis(c, lo, hi, getattr(B, b)) for c, (lo, hi), b in zip(counts, box, bcs)]
    return _core.make_grid(axes), box, bcs


_make_grid = make_grid


def uniform_mesh(n, domain=((0.0, 1.0), (0.0, 1.0)), bc="neumann", density=None) -> Mesh:
    """The uniform grid of a box as a :class:`~otmesh.Mesh` (the identity map, phi = 0).

    Parameters
    ----------
    n : int or sequence of int
        Nodes per axis.
    domain : box
        One (lo, hi) per axis (2 or 3).
    bc : str or sequence of str
        "neumann" or "periodic" per axis.
    density : Density, optional
        Recorded as the mesh's density (default rho = 1, which the identity map equidistributes).

    Returns
    -------
    Mesh
        The identity map's mesh (phi = 0).

    Examples
    --------
    >>> import otmesh
    >>> m = otmesh.uniform_mesh((3, 5), ((0, 1), (0, 2)))
    >>> m.shape, float(m.y[0, 4]), m.invalid_cells
    ((3, 5), 2.0, 0)
    """
    from . import densities

    grid, box, bcs = make_grid(n, domain, bc)
    axes = tuple(np.linspace(lo, hi, c) for (lo, hi), c in zip(box, grid.nodes))
    nodes = tuple(np.ascontiguousarray(c) for c in np.meshgrid(*axes, indexing="ij"))
    rho = densities.constant(1.0) if density is None else as_density(density)
    return Mesh(
        nodes=nodes,
        axes=axes,
        phi=np.zeros(tuple(grid.nodes)),
        theta_h=1.0,
        domain=box,
        bc=bcs,
        density=rho,
        _grid=grid,
    )


def memory_available() -> int | None:
    """Bytes of memory this process can expect to use (MemAvailable on Linux, else physical
    memory), or None when the system does not say.

    Returns
    -------
    int or None
        Bytes.

    Examples
    --------
    >>> from otmesh.solver import memory_available
    >>> m = memory_available()
    >>> m is None or m > 0
    True
    """
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return None


def release_memory() -> int:
    """Return to the system the memory otmesh keeps between solves, and say how many bytes.

    Large arrays freed by a solve are kept (up to a quarter of the machine's memory, at most
    8 GiB; the environment variable OTMESH_CACHE_BYTES sets another limit, 0 none) so that the
    next solve of the same size does not fault and zero its working set again. A long-running
    program that has finished its large solves can give that memory back.

    Returns
    -------
    int
        Bytes returned to the system.

    Examples
    --------
    >>> import otmesh
    >>> _ = otmesh.solve(otmesh.densities.ring(10, 200, 0.25), n=65, domain=((-0.5, 0.5),) * 3)
    >>> otmesh.release_memory() >= 0
    True
    """
    return int(_core.release_cached_memory())


def _check_memory(grid, opt) -> None:
    need = int(_core.solver_memory_estimate(grid, opt))
    have = memory_available()
    if have is not None:
        have += int(_core.cached_memory())  # blocks kept from earlier solves are ours to reuse
    if have is not None and need > have:
        nodes = " x ".join(str(v) for v in grid.nodes)
        raise ValueError(
            f"a {nodes} grid needs an estimated {need / 2**30:.1f} GiB for the solve, but only "
            f"{have / 2**30:.1f} GiB of memory is available; use fewer nodes"
        )


def _options(
    rtol,
    max_iterations,
    nested,
    coarsest,
    coarse_rtol,
    continuation,
    multigrid,
    krylov,
    nested_ratio=None,
    density_points=None,
    semi_coarsening=True,
):
    opt = _core.NewtonOptions()
    if not isinstance(semi_coarsening, bool):
        raise TypeError(f"semi_coarsening must be True or False, got {semi_coarsening!r}")
    opt.semi_coarsening = semi_coarsening
    if density_points is not None:
        opt.density_points = _checks.integer(density_points, "density_points", 1)
        if opt.density_points > 16:
            raise ValueError(f"density_points must be at most 16 per axis, got {opt.density_points}")
    if nested_ratio is not None:
        r = _checks.finite(nested_ratio, "nested_ratio")
        if not r > 1:
            raise ValueError(f"nested_ratio must be > 1 (cells of a grid over cells of the next coarser one), got {r}")
        opt.nested_ratio = r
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
    return opt


def solve(
    rho,
    n=61,
    domain=((0.0, 1.0), (0.0, 1.0)),
    bc="neumann",
    *,
    rtol: float = 1e-10,
    max_iterations: int = 200,
    check: bool = True,
    callback: Callable[[int, float], None] | None = None,
    progress: Callable[[int, int, int, float], None] | None = None,
    nested: bool = True,
    coarsest: int = 16,
    nested_ratio: float | None = None,
    semi_coarsening: bool = True,
    coarse_rtol: float = 1e-4,
    continuation: bool = True,
    multigrid: dict | None = None,
    krylov: dict | None = None,
    density_points: int | None = None,
) -> MeshResult:
    """Compute the optimal-transport mesh that equidistributes ``rho``, in 2-D or 3-D.

    Solves rho(xi + grad phi) det(I + Hess phi) = theta_h for phi on a grid of the box
    ``domain`` (computational and physical domain are the same), by Newton's method with
    multigrid-preconditioned GMRES, a line search that never tangles the mesh, continuation in
    the density's strength when plain Newton fails, and nested iteration from coarser grids.
    The dimension is the number of intervals in ``domain``.

    Parameters
    ----------
    rho : Density or callable
        An :mod:`otmesh.densities` object, or ``rho(x, y)`` / ``rho(x, y, z)`` called on whole
        1-D float64 arrays (it must return finite positive float values of the same shape).
    n : int or tuple of int
        Nodes per axis including both boundary nodes (>= 3): one count for every axis, or one
        per axis.
    domain : ((x0, x1), (y0, y1)) or ((x0, x1), (y0, y1), (z0, z1))
        The box.
    bc : {"neumann", "periodic"} or one per axis
        Per axis: "neumann" maps each side onto itself (nodes slide along it); "periodic" makes
        x - xi periodic.
    rtol : float
        Target for max |F|, F = log rho + log det(I + H phi) - log theta_h.
    max_iterations : int
        Newton steps allowed on the finest grid, continuation included (plain Newton gets at
        most twice a continuation step's 12 before continuation takes over). A coarser grid with
        k times fewer nodes may take min(k, 4) times as many (about the same work: a coarse
        grid's continuation is what the finer grids start from); a grid inserted between two of
        nested iteration's takes 3/4 of its allowance.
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
        Nested iteration does not coarsen an axis below this many cells (16). Where Newton on a
        grid cannot start from the coarser grid's solution (a feature the coarser grid does not
        resolve), a grid between the two is solved first (``report.levels`` lists it); so it is
        after the grid below the finest one if that grid's continuation falls short of full
        strength (the grid between follows its path, the finest grid starts from its solution).
    nested_ratio : float, optional
        Cells of a grid over cells of the next coarser one in nested iteration. By default
        2^(2/d), so that each coarser grid has a quarter of the nodes: 2 in 2-D (every other
        node), 1.59 in 3-D (measured at 129^3: the finest grid then needs 4 Newton steps instead
        of 6, for about 12% less time).
    semi_coarsening : bool
        Coarsen, for nested iteration, only the axes whose spacing is within sqrt(2) of the
        smallest, as multigrid does (True, the default): a grid of long cells keeps the finest
        grid's nodes along their long axis until the cells are square or the short axes reach
        ``coarsest``. Where a feature is narrower than the cells along their long axis, grids
        with different nodes along it have discrete solutions too far apart for Newton to start
        from each other; with them shared, continuation in the strength runs on a coarser grid
        and the finer ones start from its solution (the reliability campaign's slowest cases:
        122-171 finest-grid Newton steps -> 7-13). Where the grid below the finest then falls
        short, or the finest grid cannot start from that chain's grids, the solve starts again
        through the grids that coarsen every axis, and where a grid would first be inserted
        below the finest, it tries them first (``report.levels`` lists the first ones as
        skipped, ``iterations`` counts both). False: those grids alone.
    coarse_rtol : float
        Target on the coarser grids (1e-4: far below the difference between consecutive grids'
        solutions, which the next grid's first Newton steps remove anyway). A coarser grid that
        starts from the previous one's solution stops earlier, at a tenth of the residual the
        next grid is predicted to start from (its own starting residual times (h_next / h)^2,
        the O(h^2) difference of truncation errors), when that is larger.
    continuation : bool
        Allow continuation in the density's strength when plain Newton fails.
    multigrid : dict, optional
        ``pre_smooth``, ``post_smooth`` (Gauss-Seidel sweeps, default 2 and 2), ``cycle``
        (1 = V, 2 = W), ``max_coarse`` (unknowns of the coarsest grid, 150).
    krylov : dict, optional
        ``restart`` (30) and ``max_iterations`` (300) of FGMRES.
    density_points : int, optional
        How the equation samples rho at a node. 1: rho(x) at the node (the paper's
        discretisation). m >= 2: the mean of rho over the node's physical dual cell (the image of
        the computational cell [-h/2, h/2]^d under the node's affine map, at its m^d sub-cell
        midpoints; where that exceeds 2^22 samples over the grid, m along the longest cell axis
        and along a shorter one the fewest of m, m - 2, ..., at least min(m, 3), whose sub-cells
        are no longer), so that a feature narrower than the cells still reaches the nodes whose cells
        it crosses; it differs from the node value by O(h^2) where rho is resolved, and the
        scheme stays second order. None (default, auto): the mean on a grid started from the
        identity whose mesh does not resolve rho (mean and node value more than 5% apart
        somewhere); on a grid started from a coarser grid's mesh, node values for as long as
        Newton converges fast with them (and where the coarser grid predicts them resolved),
        else the mean; the other sampling if Newton with the first fails (node values that
        fail after a coarser grid that needed the mean give way to it at once, before a grid
        is inserted). The mean takes 3, 5, ... up to 15 points per axis (along the longest
        cell axis), the first whose mean is within 5% of the next one's on the grid's start
        mesh, and on a grid after a coarser one that averaged at least as many as keep its
        sub-cells no longer than that grid's (at most 2^22 samples over the grid);
        ``report.levels[i].density_points`` says which each grid used. Fix it for a
        convergence study, so that every n solves the same scheme.

    Returns
    -------
    MeshResult
        The mesh (nodes ``x, y[, z]`` of shape ``n``, ``indexing="ij"``) and the solve's report.

    Raises
    ------
    ValueError, TypeError
        Bad arguments (named in the message), density values that are not finite and positive,
        or a grid too large for the available memory (refused before any allocation, with the
        estimated size).
    ConvergenceError
        The solve did not converge and ``check`` is True.

    Examples
    --------
    >>> import otmesh
    >>> rho = otmesh.densities.ring(alpha1=10, alpha2=200, a=0.25)
    >>> m = otmesh.solve(rho, n=61, domain=((-0.5, 0.5), (-0.5, 0.5)))
    >>> round(m.theta, 4)
    1.3142
    >>> m3 = otmesh.solve(rho, n=17, domain=((-0.5, 0.5),) * 3)
    >>> m3.z.shape, m3.converged
    ((17, 17, 17), True)
    """
    grid, box, bcs = make_grid(n, domain, bc)
    opt = _options(
        rtol,
        max_iterations,
        nested,
        coarsest,
        coarse_rtol,
        continuation,
        multigrid,
        krylov,
        nested_ratio,
        density_points,
        semi_coarsening,
    )
    _check_memory(grid, opt)
    return _run(grid, box, bcs, as_density(rho), opt, None, check, callback, progress)


def _hooks(callback, progress):
    if callback is not None and not callable(callback):
        raise TypeError("callback must be callable(iteration, residual)")
    if progress is not None and not callable(progress):
        raise TypeError("progress must be callable(level, nlevels, iteration, residual)")
    if callback is None and progress is None:
        return None

    def hook(level, nlevels, iteration, residual):
        if progress is not None:
            progress(level, nlevels, iteration, residual)
        if callback is not None and level == nlevels - 1:
            callback(iteration, residual)

    return hook


def _run(
    grid,
    box,
    bcs,
    density,
    opt,
    phi0,
    check,
    callback,
    progress,
    coarse=None,
    keep=None,
    predictor=None,
    limit=0.0,
    points=None,
) -> MeshResult:
    """One solve on a built grid with checked options (cold, or warm from phi0 and the coarse
    grids' phi, first from ``predictor`` on the finest grid alone if its max |F| is at most
    ``limit``; without coarse grids, ``points`` is how the finest grid samples rho); ``keep`` (a
    list) receives the coarse grids' phi for the next warm start."""
    dim = len(box)
    compiled = density.core_for(dim)
    for axis, jump, top in _core.seam_jumps(grid, compiled):
        warnings.warn(
            f"rho is not periodic on axis {axis} (periodic): it differs by up to {jump:.3g} (of {top:.3g}) "
            "between the box's two sides there, so it is discontinuous across the seam",
            PeriodicityWarning,
            stacklevel=3,
        )
    hooked = _hooks(callback, progress)
    t0 = time.perf_counter()
    if phi0 is None:
        raw = _core.solve_monge_ampere(grid, compiled, opt, hooked)
    else:
        phis, residuals, points = coarse if coarse else (None, None, points)
        raw = _core.solve_monge_ampere(grid, compiled, opt, hooked, phi0, phis, residuals, points, predictor, limit)
    seconds = time.perf_counter() - t0
    if keep is not None:
        per_grid = [*raw.coarse_points, int(raw.levels[-1].density_points)] if raw.levels else []
        keep[:] = [raw.coarse_phi, list(raw.coarse_residual), per_grid]
    phi = raw.phi
    nodes, _ = _core.map_geometry(grid, phi, False)
    report = SolveReport(
        residual=float(raw.residual),
        iterations=int(raw.iterations),
        history=np.asarray(raw.history, dtype=float),
        converged=bool(raw.converged),
        status=str(raw.status),
        message=str(raw.message),
        krylov_iterations=int(raw.krylov_iterations),
        levels=list(raw.levels),
        seconds=seconds,
        rounding_level=float(raw.rounding_level),
        min_det=float(raw.min_det),
        warm_started=bool(raw.warm_started),
        predicted=bool(raw.predicted),
        density_points=int(raw.levels[-1].density_points) if raw.levels else 1,
        rho_h=raw.rho_h,
    )
    result = MeshResult(
        nodes=tuple(nodes),
        axes=tuple(np.linspace(lo, hi, c) for (lo, hi), c in zip(box, grid.nodes)),
        phi=phi,
        theta_h=float(np.exp(raw.log_theta_h)),
        domain=box,
        bc=bcs,
        density=density,
        _grid=grid,
        report=report,
    )
    if not (raw.min_corner_jacobian > 0):
        # The line search never accepts an invalid iterate; this guards the guarantee itself.
        raise ConvergenceError(
            f"the returned mesh has invalid cells (min corner Jacobian {raw.min_corner_jacobian:.3e})",
            report.history,
            result,
        )
    if check and not result.converged:
        raise ConvergenceError(result.message, result.history, result)
    return result


class MongeAmpereSolver:
    """A mesh solver for one grid, called many times: in a time loop or a fixed-point loop.

    The grid, the options (checked once, naming any bad one) and the memory estimate are set up
    at construction; each :meth:`solve` starts from the previous solve (a warm start): nested
    iteration runs on the change, each grid starting from its own previous phi plus the change
    the coarser grid just made, interpolated (or from its previous phi alone where that starts
    closer: a coarse grid that does not resolve the density makes a change that is not the
    finer grid's), and solved as far as its previous solve went. An
    unchanged density costs no Newton step; a density that moved costs a few per grid, the
    finest grid starting from the interpolation error of the change (measured: max |F| 1.5e-3,
    2 steps, for a ring (10, 100) moved by 1/5000 of the box at n = 257; 3.9e-2, 3 steps, moved
    by 1/200, where a cold solve's finest grid takes 3 to 4). From the third call on, Newton
    first runs on the finest grid alone from a predictor, phi extrapolated in time through the
    last three solves (quadratic, exact where phi is quadratic in time; linear through two), if
    that starts at most twice as far as the last call did
    (``report.predicted``; measured: 3e-4, 1 step, at 1/5000; 3.7e-2, 3 steps, at 1/200, without
    the coarse grids' work). When Newton from the previous solve
    does not converge within one continuation step's allowance (12 steps per grid) the cold
    solve runs instead and the report says so. The arrays of one solve are kept by otmesh's
    memory cache and reused by the next (:func:`otmesh.release_memory` returns them); the
    multigrid hierarchy is rebuilt for every new operator, as Newton needs.

    Parameters
    ----------
    n, domain, bc
        As in :func:`otmesh.solve`.
    warm : bool
        Start each solve from the previous one's mesh (default True).
    **options
        Any keyword option of :func:`otmesh.solve` (rtol, max_iterations, nested, coarsest,
        nested_ratio, semi_coarsening, coarse_rtol, continuation, multigrid, krylov, density_points).

    Raises
    ------
    ValueError
        An unknown option (named), or a bad value (as in :func:`otmesh.solve`).
    TypeError
        ``warm`` not a bool.

    Examples
    --------
    >>> import otmesh
    >>> solver = otmesh.MongeAmpereSolver(n=65, domain=((-0.5, 0.5),) * 2)
    >>> first = solver.solve(otmesh.densities.ring(10, 100, 0.25))
    >>> moved = solver.solve(otmesh.densities.ring(10, 100, 0.25, centre=(0.005, 0.0)))
    >>> moved.report.warm_started, moved.converged, moved.iterations <= 4
    (True, True, True)
    """

    _OPTIONS = (
        "rtol",
        "max_iterations",
        "nested",
        "coarsest",
        "nested_ratio",
        "semi_coarsening",
        "coarse_rtol",
        "continuation",
        "multigrid",
        "krylov",
        "density_points",
    )

    def __init__(self, n=61, domain=((0.0, 1.0), (0.0, 1.0)), bc="neumann", *, warm: bool = True, **options):
        for name in options:
            _checks.choice(name, "solver option", list(self._OPTIONS))
        # solve's own defaults, so the two forms cannot drift apart
        o = {k: p.default for k, p in inspect.signature(solve).parameters.items() if k in self._OPTIONS}
        o.update(options)
        self._grid, self.domain, self.bc = make_grid(n, domain, bc)
        self._opt = _options(
            o["rtol"],
            o["max_iterations"],
            o["nested"],
            o["coarsest"],
            o["coarse_rtol"],
            o["continuation"],
            o["multigrid"],
            o["krylov"],
            o["nested_ratio"],
            o["density_points"],
            o["semi_coarsening"],
        )
        _check_memory(self._grid, self._opt)
        if not isinstance(warm, bool):
            raise TypeError(f"warm must be True or False, got {warm!r}")
        self.warm = warm
        self.last: MeshResult | None = None
        self._coarse: list = []  # the last solve's phi on the coarser grids (if it ran nested iteration)
        self._previous: list = []  # phi of the last solves (up to 3, oldest first): the predictor

    @property
    def shape(self) -> tuple:
        """Nodes per axis.

        Examples
        --------
        >>> import otmesh
        >>> solver = otmesh.MongeAmpereSolver(n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> solver.shape
        (17, 17)
        """
        return tuple(self._grid.nodes)

    @property
    def dim(self) -> int:
        """2 or 3.

        Examples
        --------
        >>> import otmesh
        >>> solver = otmesh.MongeAmpereSolver(n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> solver.dim
        2
        """
        return len(self.domain)

    def solve(
        self,
        rho,
        phi0=None,
        *,
        check: bool = True,
        callback: Callable[[int, float], None] | None = None,
        progress: Callable[[int, int, int, float], None] | None = None,
    ) -> MeshResult:
        """The mesh of ``rho`` on this solver's grid.

        Parameters
        ----------
        rho : Density or callable
            As in :func:`otmesh.solve`.
        phi0 : numpy.ndarray, optional
            Start Newton from this phi (shape ``self.shape``, float64; a mesh's ``phi``). By
            default the previous solve's phi when ``warm`` (nothing on the first call).
        check, callback, progress
            As in :func:`otmesh.solve`.

        Returns
        -------
        MeshResult
            ``report.warm_started`` says whether it came from the warm start.

        Raises
        ------
        ValueError
            phi0 of the wrong shape or with non-finite values; as :func:`otmesh.solve` otherwise.

        Examples
        --------
        >>> import otmesh
        >>> solver = otmesh.MongeAmpereSolver(n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> m1 = solver.solve(otmesh.densities.ring(5, 50, 0.25))
        >>> m2 = solver.solve(otmesh.densities.ring(5, 50, 0.25, centre=(0.01, 0.0)))
        >>> m2.report.warm_started, m2.converged
        (True, True)
        """
        density = as_density(rho)
        start = None
        if phi0 is not None:
            arr = np.asarray(phi0)
            if arr.dtype.kind not in "fiu":
                raise TypeError(f"phi0 must be real numbers, got dtype {arr.dtype}")
            start = np.ascontiguousarray(arr, dtype=np.float64)
            if start.shape != self.shape:
                raise ValueError(f"phi0 must have the grid's shape {self.shape}, got {start.shape}")
            if not np.isfinite(start).all():
                raise ValueError(f"phi0 has {int(np.count_nonzero(~np.isfinite(start)))} non-finite values")
        coarse = predictor = points = None
        limit = 0.0
        if phi0 is None and self.warm and self.last is not None:
            # nested iteration on the change from the last solve if it ran nested iteration (a
            # solve from the predictor, on the finest grid alone, has no coarse grids: keeping an
            # older solve's would make their change several calls' worth, and on a moving front
            # their warm solve failed and the cold solve replaced it); else Newton on this grid
            # alone from the last phi; the predictor before either, if there is one
            coarse = self._coarse or None
            start = self.last.phi
            # (on this grid alone, rho is sampled as the last solve sampled it here: a solve from
            # the same mesh then solves the same discrete equations as the last one)
            points = None if coarse else [int(self.last.report.density_points)]
            predictor = self._predict()
            # the predictor is used if it starts at most twice as far as the last solve did
            start_residual = float(self.last.report.history[0])
            limit = max(2.0 * start_residual, self._opt.rtol) if np.isfinite(start_residual) else np.inf
        keep: list = []
        try:
            result = _run(
                self._grid,
                self.domain,
                self.bc,
                density,
                self._opt,
                start,
                check,
                callback,
                progress,
                coarse,
                keep,
                predictor,
                limit,
                points,
            )
        except ConvergenceError as e:
            self._previous = []  # not a solution: the sequence starts again
            if e.result is not None and e.result.invalid_cells == 0:
                self.last = e.result  # a valid mesh is still the best start for the next call
                self._coarse = keep if keep and len(keep[0]) > 0 else []
            raise
        self.last = result
        self._coarse = keep if keep and len(keep[0]) > 0 else []
        self._previous = [*self._previous[-2:], result.phi]
        return result

    def _predict(self) -> np.ndarray | None:
        """phi extrapolated in time from the last solves: the polynomial through the last three
        (or two) phi at equal steps, evaluated one step on (None with fewer than two)."""
        p = self._previous
        if len(p) >= 3:
            return np.ascontiguousarray(3.0 * p[-1] - 3.0 * p[-2] + p[-3])
        if len(p) == 2:
            return np.ascontiguousarray(2.0 * p[-1] - p[-2])
        return None

    def reset(self) -> None:
        """Forget the previous mesh: the next solve is cold.

        Examples
        --------
        >>> import otmesh
        >>> solver = otmesh.MongeAmpereSolver(n=17, domain=((-0.5, 0.5), (-0.5, 0.5)))
        >>> m = solver.solve(otmesh.densities.ring(5, 50, 0.25))
        >>> solver.reset()
        >>> solver.last is None
        True
        """
        self.last = None
        self._coarse, self._previous = [], []

    def __repr__(self) -> str:
        nodes = " x ".join(str(v) for v in self.shape)
        return f"MongeAmpereSolver({nodes}, domain={self.domain}, bc={self.bc}, warm={self.warm})"
