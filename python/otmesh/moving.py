"""Moving meshes by the parabolic Monge-Ampere equation (PMA), for coupling with a user's PDE.

:class:`PMA` relaxes a mesh toward equidistribution of a density that may change every step:

    eps (I - gamma Lap_xi) Q_t = (rho(grad Q) det Hess Q)^(1/2),   Q = |xi|^2/2 + phi,

one step implicit in (I - gamma Lap) (exactly, by fast diagonalisation, or by the core's
multigrid), explicit in the right side, with the same discretisation as :func:`otmesh.solve`, so
for a fixed density it converges to that solver's mesh. Every step checks that the mesh stays
untangled; a step that would tangle it raises :class:`~otmesh.errors.MovingMeshError` and leaves
the state unchanged.

Example: a mesh following a moving ring

>>> import numpy as np, otmesh
>>> pma = otmesh.moving.PMA(n=33, domain=((-0.5, 0.5), (-0.5, 0.5)))
>>> for k in range(20):
...     c = 0.01 * k
...     info = pma.step(lambda x, y: 1 + 10 / np.cosh(200 * ((x - c)**2 + y**2 - 0.0625))**2, dt=0.01)
>>> pma.x.shape
(33, 33)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _checks, _core
from .errors import MovingMeshError
from .solver import _make_grid

__all__ = ["PMA", "PMAStep", "arc_length_monitor", "smooth"]



@dataclass(frozen=True)
class PMAStep:
    """What one PMA step did: min det(I + H phi), min cell area and max (rho det)^(1/2)."""

    step: int
    dt: float
    min_det: float
    min_area: float
    max_rhs: float


def arc_length_monitor(ux, uy, alpha: float = 1.0) -> np.ndarray:
    """The arc-length monitor rho = sqrt(1 + alpha |grad u|^2) of a field with gradient (ux, uy)."""
    ux, uy = np.asarray(ux, dtype=np.float64), np.asarray(uy, dtype=np.float64)
    a = _checks.positive(alpha, "alpha")
    return np.sqrt(1.0 + a * (ux * ux + uy * uy))


def smooth(values, n=None, domain=((0.0, 1.0), (0.0, 1.0)), bc="neumann", passes: int = 4) -> np.ndarray:
    """``passes`` sweeps of the normalised nine-point filter [1 2 1; 2 4 2; 1 2 1]/16 on node
    values (nx, ny), with the grid's boundary conditions; constants are unchanged."""
    v = np.ascontiguousarray(values, dtype=np.float64)
    grid, _, _ = _make_grid(v.shape if n is None else n, domain, bc)
    return _core.smooth_nodes(grid, v, int(passes))


class PMA:
    """A mesh relaxed in time by PMA; step it with your own density values.

    Parameters
    ----------
    n : int or (int, int)
        Nodes per axis (a mesh of n-1 cells per axis).
    domain : ((x0, x1), (y0, y1))
    bc : str or (str, str)
        "neumann" or "periodic", per axis.
    eps : float
        Relaxation time scale (default 1). The mesh's fine-scale response time is about
        eps * gamma * lambda_min / (rho det)^(1/2): smaller eps follows rho faster but needs
        smaller steps.
    gamma : float
        Smoothing of the mesh velocity, a length squared (default 0.1 on the unit square).
    smoothing : int
        Passes of the nine-point filter applied to each density sample (default 0).
    solver : "transform" or "multigrid"
        How (I - gamma Lap) is inverted (exact fast diagonalisation by default).
    start : MeshResult, optional
        Start from this mesh (e.g. from :func:`otmesh.solve`) instead of the uniform grid.
    """

    def __init__(self, n=61, domain=((0.0, 1.0), (0.0, 1.0)), bc="neumann", *, eps: float = 1.0,
                 gamma: float = 0.1, smoothing: int = 0, solver: str = "transform", start=None):
        self._grid, self.domain, self.bc = _make_grid(n, domain, bc)
        opt = _core.PMAOptions()
        opt.eps = _checks.positive(eps, "eps")
        opt.gamma = _checks.positive(gamma, "gamma", allow_zero=True)
        opt.solver = _checks.choice(solver, "solver", ("transform", "multigrid"))
        self._core = _core.PMA(self._grid, opt)
        if isinstance(smoothing, bool) or not isinstance(smoothing, (int, np.integer)) or smoothing < 0:
            raise ValueError(f"smoothing must be an integer >= 0, got {smoothing!r}")
        self.smoothing = int(smoothing)
        self.steps = 0
        self.t = 0.0
        if start is not None:
            if tuple(start.shape) != self.shape or tuple(start.bc) != tuple(self.bc):
                raise ValueError(f"start mesh has shape {start.shape}, bc {start.bc}; this PMA has {self.shape}, {self.bc}")
            mx, my = self._grid.x.m, self._grid.y.m
            self._core.phi = np.ascontiguousarray(start.phi[:mx, :my].ravel())
        self._nodes = None

    @property
    def shape(self) -> tuple:
        return (self._grid.x.n, self._grid.y.n)

    def _xy(self):
        if self._nodes is None:
            self._nodes = self._core.nodes()
        return self._nodes

    @property
    def x(self) -> np.ndarray:
        """Physical nodes x (nx, ny), ``indexing="ij"``."""
        return self._xy()[0]

    @property
    def y(self) -> np.ndarray:
        return self._xy()[1]

    def _rho(self, rho) -> np.ndarray:
        if callable(rho):
            vals = rho(self.x, self.y)
        else:
            vals = rho
        v = np.asarray(vals, dtype=np.float64)
        if v.shape != self.shape:
            raise MovingMeshError(f"PMA step {self.steps + 1}: rho has shape {v.shape}, the mesh has {self.shape} nodes",
                                  self.steps + 1, None, self)
        bad = ~(np.isfinite(v) & (v > 0))
        if bad.any():
            i, j = np.unravel_index(int(np.argmax(bad)), v.shape)
            raise MovingMeshError(
                f"PMA step {self.steps + 1}: rho must be finite and > 0, but {int(bad.sum())} values are not; "
                f"rho = {float(v[i, j])!r} at node ({i}, {j}), x = ({self.x[i, j]:.6g}, {self.y[i, j]:.6g}); state kept",
                self.steps + 1, float(v[i, j]), self)
        v = np.ascontiguousarray(v)
        if self.smoothing:
            v = _core.smooth_nodes(self._grid, v, self.smoothing)
        return v

    def step(self, rho, dt: float) -> PMAStep:
        """Advance the mesh by dt with rho at the current nodes.

        Parameters
        ----------
        rho : array (nx, ny) or callable rho(x, y) or otmesh Density
            The density at the current physical nodes (all > 0).
        dt : float

        Raises
        ------
        MovingMeshError
            If rho is not finite and positive, or the step would tangle the mesh (then try a
            smaller dt); the mesh is unchanged.
        """
        h = _checks.positive(dt, "dt")
        v = self._rho(rho)
        info = self._core.step(v, h)
        if not info["accepted"]:
            raise MovingMeshError(f"PMA step {self.steps + 1}: {info['message']}", self.steps + 1, h, self)
        self.steps += 1
        self.t += h
        self._nodes = None
        return PMAStep(self.steps, h, info["min_det"], info["min_area"], info["max_rhs"])

    def as_result(self, rho=None):
        """The current mesh as a :class:`~otmesh.MeshResult`, so that :mod:`otmesh.analysis`,
        :mod:`otmesh.prediction` and :mod:`otmesh.plotting` work on it.

        ``rho`` (values at the nodes, or a callable) is the density the mesh was adapted to; the
        result's ``density`` returns those values at the mesh nodes (and only there), and its
        theta is the trapezoid rule of rho det J over the computational grid.
        """
        from .analysis import cell_areas
        from .densities import Density
        from .solver import MeshResult

        v = np.ones(self.shape) if rho is None else self._rho(rho)
        full = self._phi_full()
        geo = _core.map_geometry(self._grid, full)
        j11, j12, j22 = geo["j11"], geo["j12"], geo["j22"]
        det = j11 * j22 - j12 * j12
        (x0, x1), (y0, y1) = self.domain
        wx = np.full(self.shape[0], 1.0)
        wy = np.full(self.shape[1], 1.0)
        wx[[0, -1]] = wy[[0, -1]] = 0.5
        theta = float(np.sum(wx[:, None] * wy[None, :] * v * det) / np.sum(wx[:, None] * wy[None, :]))
        X, Y = geo["x"], geo["y"]

        class _Nodal(Density):
            def __init__(self):
                self.description = "the PMA monitor at the mesh nodes"

            def __call__(self, x, y):
                if np.shape(x) == X.shape and np.allclose(x, X) and np.allclose(y, Y):
                    return v
                raise ValueError("this density is known only at the mesh nodes")

        areas = cell_areas((X, Y))
        return MeshResult(x=X, y=Y, xi=np.linspace(x0, x1, self.shape[0]), eta=np.linspace(y0, y1, self.shape[1]),
                          phi=full, theta_h=theta, residual=float("nan"), iterations=self.steps,
                          history=np.zeros(0), converged=True, status="pma", message=f"PMA mesh after {self.steps} steps",
                          min_cell_area=float(areas.min()), krylov_iterations=0, levels=[], seconds=0.0,
                          domain=self.domain, bc=self.bc, density=_Nodal(), _j=(j11, j12, j22), _grid=self._grid,
                          _cache={"theta": theta})

    def _phi_full(self) -> np.ndarray:
        mx, my = self._grid.x.m, self._grid.y.m
        u = np.asarray(self._core.phi).reshape(mx, my)
        return np.ascontiguousarray(np.pad(u, ((0, self.shape[0] - mx), (0, self.shape[1] - my)), mode="wrap"))

    def relax(self, rho, dt: float, rtol: float = 1e-10, max_steps: int = 10000) -> int:
        """Step with a fixed density until the mesh stops moving (max node change <= rtol times
        the domain size). Returns the number of steps; MovingMeshError if max_steps is reached."""
        (x0, x1), (y0, y1) = self.domain
        size = max(x1 - x0, y1 - y0)
        for k in range(1, int(max_steps) + 1):
            xo, yo = self.x.copy(), self.y.copy()
            self.step(rho, dt)
            if max(np.abs(self.x - xo).max(), np.abs(self.y - yo).max()) <= rtol * size:
                return k
        raise MovingMeshError(f"PMA.relax: not converged in {max_steps} steps", self.steps, None, self)
