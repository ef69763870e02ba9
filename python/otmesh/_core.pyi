"""
Type stubs of otmesh._core, the compiled core (checked in; regenerate after changing the bindings
with `pybind11-stubgen otmesh._core -o OUT` and re-apply the hand-written return types of
make_grid, map_geometry, PMA2/PMA3.nodes, Density.evaluate and the solver's callback).
otmesh compiled core: grids, densities and the Monge-Ampere Newton-multigrid solver in 2-D and 3-D, the geometry of maps, the exact radial map, moving meshes
"""

from __future__ import annotations

import collections.abc
import typing

import numpy
import numpy.typing

__all__: list[str] = [
    "Axis",
    "Boundary",
    "CallableDensity",
    "CallableProfile",
    "ConstantDensity",
    "Cumulative",
    "CumulativeOptions",
    "Density",
    "FVOptions",
    "FrontDensity",
    "Grid2",
    "Grid3",
    "KrylovOptions",
    "LevelReport",
    "MongeAmpereResult2",
    "MongeAmpereResult3",
    "MovingFV",
    "MultigridOptions",
    "NewtonOptions",
    "PMA2",
    "PMA3",
    "PMAOptions",
    "PMAStep",
    "PeriodicSechProfile",
    "ProductDensity",
    "Profile",
    "RadialMap",
    "RingDensity",
    "SampledDensity",
    "ScalarFlux",
    "SechProfile",
    "SinusoidDensity",
    "cached_memory",
    "cell_geometry",
    "integrate_density",
    "integrate_density_cells",
    "make_grid",
    "map_geometry",
    "nested_grids",
    "release_cached_memory",
    "smooth_nodes",
    "seam_jumps",
    "solve_monge_ampere",
    "solver_memory_estimate",
]

class Boundary:
    """
    Members:

      neumann

      periodic
    """

    __members__: typing.ClassVar[dict[str, Boundary]]
    neumann: typing.ClassVar[Boundary]
    periodic: typing.ClassVar[Boundary]
    @typing.overload
    def __eq__(self, other: Boundary) -> bool: ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool: ...
    def __getstate__(self) -> int: ...
    def __hash__(self) -> int: ...
    def __index__(self) -> int: ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None: ...
    def __int__(self) -> int: ...
    @typing.overload
    def __ne__(self, other: Boundary) -> bool: ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool: ...
    def __repr__(self) -> str: ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None: ...
    def __str__(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def value(self) -> int: ...

class Axis:
    def __init__(
        self,
        n: typing.SupportsInt | typing.SupportsIndex,
        lo: typing.SupportsFloat | typing.SupportsIndex,
        hi: typing.SupportsFloat | typing.SupportsIndex,
        bc: Boundary,
    ) -> None: ...
    @property
    def bc(self) -> Boundary: ...
    @property
    def h(self) -> float: ...
    @property
    def hi(self) -> float: ...
    @property
    def lo(self) -> float: ...
    @property
    def m(self) -> int: ...
    @property
    def n(self) -> int: ...

class Grid2:
    def __init__(self, axes: collections.abc.Sequence[Axis]) -> None: ...
    @property
    def axes(self) -> list[Axis]: ...
    @property
    def dim(self) -> int: ...
    @property
    def full_size(self) -> int:
        """
        number of nodes
        """
    @property
    def nodes(self) -> list[int]: ...
    @property
    def size(self) -> int:
        """
        number of unknowns
        """

class Grid3:
    def __init__(self, axes: collections.abc.Sequence[Axis]) -> None: ...
    @property
    def axes(self) -> list[Axis]: ...
    @property
    def dim(self) -> int: ...
    @property
    def full_size(self) -> int:
        """
        number of nodes
        """
    @property
    def nodes(self) -> list[int]: ...
    @property
    def size(self) -> int:
        """
        number of unknowns
        """

class Density:
    def evaluate(
        self, points: numpy.typing.NDArray[numpy.float64], gradient: bool = False
    ) -> (
        numpy.typing.NDArray[numpy.float64]
        | tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]
    ):
        """
        Values (and the gradient, (n, d)) at an (n, d) float64 array of points.
        """
    @property
    def dim(self) -> int:
        """
        dimension of the points (0: any)
        """

class ConstantDensity(Density):
    def __init__(self, value: typing.SupportsFloat | typing.SupportsIndex) -> None: ...

class RingDensity(Density):
    def __init__(
        self,
        alpha1: typing.SupportsFloat | typing.SupportsIndex,
        alpha2: typing.SupportsFloat | typing.SupportsIndex,
        a: typing.SupportsFloat | typing.SupportsIndex,
        centre: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex],
    ) -> None: ...

class FrontDensity(Density):
    def __init__(
        self,
        alpha: typing.SupportsFloat | typing.SupportsIndex,
        beta: typing.SupportsFloat | typing.SupportsIndex,
        normal: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex],
        offset: typing.SupportsFloat | typing.SupportsIndex,
        periodic: bool,
    ) -> None: ...

class ProductDensity(Density):
    def __init__(self, factors: collections.abc.Sequence[Density]) -> None: ...

class SinusoidDensity(Density):
    def __init__(
        self,
        alpha1: typing.SupportsFloat | typing.SupportsIndex,
        alpha2: typing.SupportsFloat | typing.SupportsIndex,
        amplitude: typing.SupportsFloat | typing.SupportsIndex,
        period: typing.SupportsFloat | typing.SupportsIndex,
        shift: typing.SupportsFloat | typing.SupportsIndex,
        y0: typing.SupportsFloat | typing.SupportsIndex,
    ) -> None: ...

class SampledDensity(Density):
    def __init__(
        self,
        values: numpy.typing.NDArray[numpy.float64],
        lo: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex],
        hi: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex],
        periodic: collections.abc.Sequence[bool],
    ) -> None: ...

class CallableDensity(Density):
    def __init__(self, function: collections.abc.Callable, dim: typing.SupportsInt | typing.SupportsIndex) -> None: ...

class MultigridOptions:
    def __init__(self) -> None: ...
    @property
    def cycle(self) -> int: ...
    @cycle.setter
    def cycle(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None: ...
    @property
    def max_coarse(self) -> int: ...
    @max_coarse.setter
    def max_coarse(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None: ...
    @property
    def post_smooth(self) -> int: ...
    @post_smooth.setter
    def post_smooth(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None: ...
    @property
    def pre_smooth(self) -> int: ...
    @pre_smooth.setter
    def pre_smooth(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None: ...

class KrylovOptions:
    def __init__(self) -> None: ...
    @property
    def max_iterations(self) -> int: ...
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None: ...
    @property
    def restart(self) -> int: ...
    @restart.setter
    def restart(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None: ...

class NewtonOptions:
    krylov: KrylovOptions
    multigrid: MultigridOptions
    nested: bool
    def __init__(self) -> None: ...
    @property
    def armijo(self) -> float: ...
    @armijo.setter
    def armijo(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None: ...
    @property
    def density_points(self) -> int: ...
    @density_points.setter
    def density_points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None: ...
    @property
    def coarse_rtol(self) -> float: ...
    @coarse_rtol.setter
    def coarse_rtol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None: ...
    @property
    def coarsest_cells(self) -> int: ...
    @coarsest_cells.setter
    def coarsest_cells(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None: ...
    @property
    def semi_coarsening(self) -> bool: ...
    @semi_coarsening.setter
    def semi_coarsening(self, arg0: bool) -> None: ...
    @property
    def continuation_newton(self) -> int: ...
    @continuation_newton.setter
    def continuation_newton(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None: ...
    @property
    def forcing_max(self) -> float: ...
    @forcing_max.setter
    def forcing_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None: ...
    @property
    def max_continuation_steps(self) -> int: ...
    @max_continuation_steps.setter
    def max_continuation_steps(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None: ...
    @property
    def max_iterations(self) -> int: ...
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None: ...
    @property
    def min_step(self) -> float: ...
    @min_step.setter
    def min_step(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None: ...
    @property
    def nested_ratio(self) -> float: ...
    @nested_ratio.setter
    def nested_ratio(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None: ...
    @property
    def reuse_preconditioner(self) -> float: ...
    @reuse_preconditioner.setter
    def reuse_preconditioner(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None: ...
    @property
    def rtol(self) -> float: ...
    @rtol.setter
    def rtol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None: ...

class LevelReport:
    """
    What happened on one grid of the nested iteration.
    """
    def __repr__(self) -> str: ...
    @property
    def continuation_steps(self) -> int: ...
    @property
    def converged(self) -> bool: ...
    @property
    def density_points(self) -> int: ...
    @property
    def krylov_iterations(self) -> int: ...
    @property
    def newton_iterations(self) -> int: ...
    @property
    def nodes(self) -> list[int]: ...
    @property
    def residual(self) -> float: ...
    @property
    def seconds(self) -> float: ...
    @property
    def skipped(self) -> bool: ...
    @property
    def tangled_solution(self) -> int:
        """
        inverted (cell, corner) pairs of the full-strength solution continuation reached and did not keep (0: none reached)
        """

class MongeAmpereResult2:
    """
    What solve_monge_ampere returns: phi, theta_h and the solver's report.
    """
    @property
    def converged(self) -> bool: ...
    @property
    def grid(self) -> Grid2: ...
    @property
    def history(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        max |F| before each Newton step on the finest grid, and at the end
        """
    @property
    def iterations(self) -> int:
        """
        Newton steps on the finest grid
        """
    @property
    def krylov_iterations(self) -> int: ...
    @property
    def levels(self) -> list[LevelReport]: ...
    @property
    def log_theta_h(self) -> float: ...
    @property
    def rho_h(self) -> numpy.typing.NDArray[numpy.float64] | None:
        """
        rho as the finest grid sampled it at the returned mesh (node values or dual-cell means), on all nodes
        """
    @property
    def message(self) -> str: ...
    @property
    def min_corner_jacobian(self) -> float: ...
    @property
    def min_det(self) -> float: ...
    @property
    def phi(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        phi on all nodes (periodic copies repeat), shape (n_0, ..., n_{D-1}), weighted mean zero
        """
    @property
    def residual(self) -> float:
        """
        max |F| at the returned phi
        """
    @property
    def rounding_level(self) -> float: ...
    @property
    def status(self) -> str: ...
    @property
    def warm_started(self) -> bool:
        """
        the mesh came from Newton started at phi0 or the predictor
        """
    @property
    def predicted(self) -> bool:
        """
        the mesh came from Newton started at the predictor
        """
    @property
    def coarse_phi(self) -> list[numpy.typing.NDArray[numpy.float64]]:
        """
        phi on the unknowns of each coarser grid of nested iteration (coarsest first), for coarse_phi0
        """
    @property
    def coarse_residual(self) -> list[float]:
        """
        the max |F| each coarser grid ended at, for coarse_residual0
        """
    @property
    def coarse_points(self) -> list[int]:
        """
        how each coarser grid sampled rho, for points0 (with the finest grid's last)
        """

class MongeAmpereResult3:
    """
    What solve_monge_ampere returns: phi, theta_h and the solver's report.
    """
    @property
    def converged(self) -> bool: ...
    @property
    def grid(self) -> Grid3: ...
    @property
    def history(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        max |F| before each Newton step on the finest grid, and at the end
        """
    @property
    def iterations(self) -> int:
        """
        Newton steps on the finest grid
        """
    @property
    def krylov_iterations(self) -> int: ...
    @property
    def levels(self) -> list[LevelReport]: ...
    @property
    def log_theta_h(self) -> float: ...
    @property
    def rho_h(self) -> numpy.typing.NDArray[numpy.float64] | None:
        """
        rho as the finest grid sampled it at the returned mesh (node values or dual-cell means), on all nodes
        """
    @property
    def message(self) -> str: ...
    @property
    def min_corner_jacobian(self) -> float: ...
    @property
    def min_det(self) -> float: ...
    @property
    def phi(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        phi on all nodes (periodic copies repeat), shape (n_0, ..., n_{D-1}), weighted mean zero
        """
    @property
    def residual(self) -> float:
        """
        max |F| at the returned phi
        """
    @property
    def rounding_level(self) -> float: ...
    @property
    def status(self) -> str: ...
    @property
    def warm_started(self) -> bool:
        """
        the mesh came from Newton started at phi0 or the predictor
        """
    @property
    def predicted(self) -> bool:
        """
        the mesh came from Newton started at the predictor
        """
    @property
    def coarse_phi(self) -> list[numpy.typing.NDArray[numpy.float64]]:
        """
        phi on the unknowns of each coarser grid of nested iteration (coarsest first), for coarse_phi0
        """
    @property
    def coarse_residual(self) -> list[float]:
        """
        the max |F| each coarser grid ended at, for coarse_residual0
        """
    @property
    def coarse_points(self) -> list[int]:
        """
        how each coarser grid sampled rho, for points0 (with the finest grid's last)
        """

class Profile:
    def evaluate(self, s: numpy.typing.NDArray[numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        """
        rho at a 1-D float64 array of points.
        """

class SechProfile(Profile):
    def __init__(
        self,
        alpha1: typing.SupportsFloat | typing.SupportsIndex,
        alpha2: typing.SupportsFloat | typing.SupportsIndex,
        a: typing.SupportsFloat | typing.SupportsIndex,
    ) -> None: ...

class PeriodicSechProfile(Profile):
    def __init__(
        self,
        amplitude: typing.SupportsFloat | typing.SupportsIndex,
        alpha: typing.SupportsFloat | typing.SupportsIndex,
        period: typing.SupportsFloat | typing.SupportsIndex,
        offset: typing.SupportsFloat | typing.SupportsIndex,
    ) -> None: ...

class CallableProfile(Profile):
    def __init__(self, function: collections.abc.Callable) -> None: ...

class CumulativeOptions:
    def __init__(self) -> None: ...
    @property
    def degree(self) -> int: ...
    @degree.setter
    def degree(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None: ...
    @property
    def initial_panels(self) -> int: ...
    @initial_panels.setter
    def initial_panels(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None: ...
    @property
    def max_panels(self) -> int: ...
    @max_panels.setter
    def max_panels(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None: ...
    @property
    def tolerance(self) -> float: ...
    @tolerance.setter
    def tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None: ...

class Cumulative:
    def __init__(
        self,
        profile: Profile,
        dim: typing.SupportsInt | typing.SupportsIndex,
        end: typing.SupportsFloat | typing.SupportsIndex,
        options: CumulativeOptions = ...,
    ) -> None: ...
    def extend(self, end: typing.SupportsFloat | typing.SupportsIndex) -> None: ...
    def inverse(self, c: numpy.typing.NDArray[numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        """
        R with C(R) = c.
        """
    def value(self, R: numpy.typing.NDArray[numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        """
        C(R) = int_0^R rho(s) s^(d-1) ds.
        """
    @property
    def edges(self) -> numpy.typing.NDArray[numpy.float64]: ...
    @property
    def end(self) -> float: ...
    @property
    def panels(self) -> int: ...
    @property
    def total(self) -> float: ...

class RadialMap:
    def __init__(
        self,
        profile: Profile,
        dim: typing.SupportsInt | typing.SupportsIndex,
        r_star: typing.SupportsFloat | typing.SupportsIndex,
        R_star: typing.SupportsFloat | typing.SupportsIndex,
        options: CumulativeOptions = ...,
    ) -> None: ...
    def map(self, r: numpy.typing.NDArray[numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        """
        R(r) for a 1-D float64 array of radii r >= 0.
        """
    @property
    def cumulative(self) -> Cumulative: ...
    @property
    def dim(self) -> int: ...
    @property
    def theta(self) -> float: ...

class PMAOptions:
    krylov: KrylovOptions
    multigrid: MultigridOptions
    solver: str
    def __init__(self) -> None: ...
    @property
    def eps(self) -> float: ...
    @eps.setter
    def eps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None: ...
    @property
    def gamma(self) -> float: ...
    @gamma.setter
    def gamma(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None: ...
    @property
    def rtol(self) -> float: ...
    @rtol.setter
    def rtol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None: ...

class PMAStep:
    """
    What one PMA step did.
    """
    @property
    def accepted(self) -> bool: ...
    @property
    def krylov_iterations(self) -> int: ...
    @property
    def max_rhs(self) -> float: ...
    @property
    def message(self) -> str: ...
    @property
    def min_corner(self) -> float: ...
    @property
    def min_det(self) -> float: ...

class PMA2:
    def __init__(self, grid: Grid2, options: PMAOptions = ...) -> None: ...
    def min_det(self) -> float: ...
    def nodes(self) -> tuple[numpy.typing.NDArray[numpy.float64], ...]:
        """
        The physical nodes: a tuple of D full-grid arrays.
        """
    def step(
        self, rho: numpy.typing.NDArray[numpy.float64], dt: typing.SupportsFloat | typing.SupportsIndex
    ) -> PMAStep: ...
    @property
    def grid(self) -> Grid2: ...
    @property
    def phi(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        phi on the unknowns, flat (periodic axes drop their last node)
        """
    @phi.setter
    def phi(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None: ...

class PMA3:
    def __init__(self, grid: Grid3, options: PMAOptions = ...) -> None: ...
    def min_det(self) -> float: ...
    def nodes(self) -> tuple[numpy.typing.NDArray[numpy.float64], ...]:
        """
        The physical nodes: a tuple of D full-grid arrays.
        """
    def step(
        self, rho: numpy.typing.NDArray[numpy.float64], dt: typing.SupportsFloat | typing.SupportsIndex
    ) -> PMAStep: ...
    @property
    def grid(self) -> Grid3: ...
    @property
    def phi(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        phi on the unknowns, flat (periodic axes drop their last node)
        """
    @phi.setter
    def phi(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None: ...

class ScalarFlux:
    def __init__(
        self, kind: str, a: typing.SupportsFloat | typing.SupportsIndex, b: typing.SupportsFloat | typing.SupportsIndex
    ) -> None: ...
    def eval(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> tuple[float, float]: ...

class FVOptions:
    flux: ScalarFlux
    second_order: bool
    def __init__(self) -> None: ...
    @property
    def cfl(self) -> float: ...
    @cfl.setter
    def cfl(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None: ...
    @property
    def mu(self) -> float: ...
    @mu.setter
    def mu(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None: ...
    @property
    def remap_fraction(self) -> float: ...
    @remap_fraction.setter
    def remap_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None: ...

class MovingFV:
    def __init__(
        self,
        ncx: typing.SupportsInt | typing.SupportsIndex,
        ncy: typing.SupportsInt | typing.SupportsIndex,
        options: FVOptions,
    ) -> None: ...
    def boundary_outflow(self) -> float: ...
    def mass(self) -> float: ...
    def max_dt(self) -> float: ...
    def node_gradient(self) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]: ...
    def remap(self, x: numpy.typing.NDArray[numpy.float64], y: numpy.typing.NDArray[numpy.float64]) -> int: ...
    def set_mesh(self, x: numpy.typing.NDArray[numpy.float64], y: numpy.typing.NDArray[numpy.float64]) -> None: ...
    def step(self, dt: typing.SupportsFloat | typing.SupportsIndex) -> dict: ...
    @property
    def areas(self) -> numpy.typing.NDArray[numpy.float64]: ...
    @property
    def u(self) -> numpy.typing.NDArray[numpy.float64]: ...
    @u.setter
    def u(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None: ...
    @property
    def x(self) -> numpy.typing.NDArray[numpy.float64]: ...
    @property
    def y(self) -> numpy.typing.NDArray[numpy.float64]: ...

@typing.overload
def cell_geometry(
    grid: Grid2, nodes: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64]]
) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    Signed measures (area, volume) and minimum corner Jacobians of the cells, shape (n_a - 1, ...).
    """

@typing.overload
def cell_geometry(
    grid: Grid3, nodes: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64]]
) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    Signed measures (area, volume) and minimum corner Jacobians of the cells, shape (n_a - 1, ...).
    """

@typing.overload
def integrate_density(
    grid: Grid2,
    nodes: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64]],
    density: Density,
) -> float:
    """
    Integral of rho over the physical domain (Gauss quadrature on each mesh cell).
    """

@typing.overload
def integrate_density(
    grid: Grid3,
    nodes: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64]],
    density: Density,
) -> float:
    """
    Integral of rho over the physical domain (Gauss quadrature on each mesh cell).
    """

@typing.overload
def integrate_density_cells(
    grid: Grid2,
    nodes: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64]],
    density: Density,
) -> numpy.typing.NDArray[numpy.float64]:
    """
    Integral of rho over each physical cell (the quadrature of integrate_density), shape (n_a - 1, ...).
    """

@typing.overload
def integrate_density_cells(
    grid: Grid3,
    nodes: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64]],
    density: Density,
) -> numpy.typing.NDArray[numpy.float64]:
    """
    Integral of rho over each physical cell (the quadrature of integrate_density), shape (n_a - 1, ...).
    """

def cached_memory() -> int:
    """
    Bytes held by the cache of large blocks kept for reuse between solves.
    """

def release_cached_memory() -> int:
    """
    Free the cache of large blocks kept for reuse between solves; returns the bytes freed.
    """

def make_grid(axes: collections.abc.Sequence[Axis]) -> Grid2 | Grid3:
    """
    A Grid2 or Grid3 from a list of axes.
    """

@typing.overload
def map_geometry(
    grid: Grid2, phi: numpy.typing.NDArray[numpy.float64], jacobian: bool = True
) -> tuple[tuple[numpy.typing.NDArray[numpy.float64], ...], numpy.typing.NDArray[numpy.float64] | None]:
    """
    Nodes (a tuple of D arrays of the grid's shape) and the Jacobian J = I + H phi, shape (n_0, ..., n_{D-1}, D, D), of x = xi + grad phi (None unless jacobian).
    """

@typing.overload
def map_geometry(
    grid: Grid3, phi: numpy.typing.NDArray[numpy.float64], jacobian: bool = True
) -> tuple[tuple[numpy.typing.NDArray[numpy.float64], ...], numpy.typing.NDArray[numpy.float64] | None]:
    """
    Nodes (a tuple of D arrays of the grid's shape) and the Jacobian J = I + H phi, shape (n_0, ..., n_{D-1}, D, D), of x = xi + grad phi (None unless jacobian).
    """

@typing.overload
def nested_grids(grid: Grid2, options: NewtonOptions) -> list[Grid2]:
    """
    The grids of nested iteration, coarsest first.
    """

@typing.overload
def nested_grids(grid: Grid3, options: NewtonOptions) -> list[Grid3]:
    """
    The grids of nested iteration, coarsest first.
    """

@typing.overload
def smooth_nodes(
    grid: Grid2, values: numpy.typing.NDArray[numpy.float64], passes: typing.SupportsInt | typing.SupportsIndex
) -> numpy.typing.NDArray[numpy.float64]: ...
@typing.overload
def smooth_nodes(
    grid: Grid3, values: numpy.typing.NDArray[numpy.float64], passes: typing.SupportsInt | typing.SupportsIndex
) -> numpy.typing.NDArray[numpy.float64]: ...
@typing.overload
def seam_jumps(grid: Grid2, density: Density) -> list[tuple[int, float, float]]:
    """
    (axis, jump, top) for each periodic axis where rho, at the grid's nodes of the box's two sides, differs across the seam by more than 1e-3 of its largest value there (top).
    """

@typing.overload
def seam_jumps(grid: Grid3, density: Density) -> list[tuple[int, float, float]]:
    """
    (axis, jump, top) for each periodic axis where rho, at the grid's nodes of the box's two sides, differs across the seam by more than 1e-3 of its largest value there (top).
    """

@typing.overload
def solve_monge_ampere(
    grid: Grid2,
    density: Density,
    options: NewtonOptions,
    callback: collections.abc.Callable[[int, int, int, float], None] | None = None,
    phi0: numpy.typing.NDArray[numpy.float64] | None = None,
    coarse_phi0: collections.abc.Sequence[numpy.typing.NDArray[numpy.float64]] | None = None,
    coarse_residual0: collections.abc.Sequence[float] | None = None,
    points0: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] | None = None,
    predictor: numpy.typing.NDArray[numpy.float64] | None = None,
    predictor_limit: typing.SupportsFloat | typing.SupportsIndex = 0.0,
) -> MongeAmpereResult2:
    """
    Solve the Monge-Ampere mesh equation on the grid; with phi0 (on all nodes, the grid's shape), warm-started from it (with coarse_phi0 and coarse_residual0, a previous result's coarse_phi and coarse_residual: nested iteration on the change; with points0, the previous levels' density_points, each grid samples rho as before; with predictor (the grid's shape) and predictor_limit, first Newton on the finest grid alone from the predictor if its mesh is untangled and its max |F| is at most predictor_limit; falling back to the cold solve if Newton from the starts does not converge).
    """

@typing.overload
def solve_monge_ampere(
    grid: Grid3,
    density: Density,
    options: NewtonOptions,
    callback: collections.abc.Callable[[int, int, int, float], None] | None = None,
    phi0: numpy.typing.NDArray[numpy.float64] | None = None,
    coarse_phi0: collections.abc.Sequence[numpy.typing.NDArray[numpy.float64]] | None = None,
    coarse_residual0: collections.abc.Sequence[float] | None = None,
    points0: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] | None = None,
    predictor: numpy.typing.NDArray[numpy.float64] | None = None,
    predictor_limit: typing.SupportsFloat | typing.SupportsIndex = 0.0,
) -> MongeAmpereResult3:
    """
    Solve the Monge-Ampere mesh equation on the grid; with phi0 (on all nodes, the grid's shape), warm-started from it (with coarse_phi0 and coarse_residual0, a previous result's coarse_phi and coarse_residual: nested iteration on the change; with points0, the previous levels' density_points, each grid samples rho as before; with predictor (the grid's shape) and predictor_limit, first Newton on the finest grid alone from the predictor if its mesh is untangled and its max |F| is at most predictor_limit; falling back to the cold solve if Newton from the starts does not converge).
    """

@typing.overload
def solver_memory_estimate(grid: Grid2, options: NewtonOptions) -> int:
    """
    Estimated peak memory of a solve, in bytes.
    """

@typing.overload
def solver_memory_estimate(grid: Grid3, options: NewtonOptions) -> int:
    """
    Estimated peak memory of a solve, in bytes.
    """
