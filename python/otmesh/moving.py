"""Moving meshes by the parabolic Monge-Ampere equation (PMA), for coupling with a user's PDE,
in 2-D and 3-D.

:class:`PMA` relaxes a mesh toward equidistribution of a density that may change every step:

    eps (I - gamma Lap_xi) Q_t = (rho(grad Q) det Hess Q)^(1/d),   Q = |xi|^2/2 + phi,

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
from .mesh import Mesh
from .solver import make_grid

# below this min det(I + H phi) a refused step is not a matter of a smaller dt
_NEARLY_DEGENERATE = 1e-6

__all__ = ["PMA", "PMAStep", "arc_length_monitor", "smooth"]


@dataclass(frozen=True)
class PMAStep:
    """What one PMA step did: min det(I + H phi), the smallest corner Jacobian of the cells
    (> 0: every cell valid) and max (rho det)^(1/d).

    Examples
    --------
    >>> import numpy as np, otmesh
    >>> pma = otmesh.moving.PMA(n=9)
    >>> rho = lambda x, y: 1 + 5 / np.cosh(50 * (x**2 + y**2 - 0.1)) ** 2
    >>> info = pma.step(rho, dt=0.01)
    >>> info.step, info.min_corner > 0
    (1, True)
    """

    step: int
    dt: float
    min_det: float
    min_corner: float
    max_rhs: float


def arc_length_monitor(ux, uy, alpha: float = 1.0, *, uz=None) -> np.ndarray:
    """The arc-length monitor rho = sqrt(1 + alpha |grad u|^2) of a field with gradient
    (ux, uy) (and uz in 3-D).

    Parameters
    ----------
    ux, uy : array_like
        The gradient's components.
    alpha : float
        The weight of the gradient (> 0).
    uz : array_like, optional
        The third component in 3-D.

    Returns
    -------
    numpy.ndarray
        rho, of the components' shape.

    Raises
    ------
    ValueError
        alpha not > 0.

    Examples
    --------
    >>> round(float(arc_length_monitor(3.0, 4.0)) ** 2, 12)
    26.0
    """
    g = [np.asarray(c, dtype=np.float64) for c in ((ux, uy) if uz is None else (ux, uy, uz))]
    a = _checks.positive(alpha, "alpha")
    return np.sqrt(1.0 + a * sum(c * c for c in g))


def smooth(values, n=None, domain=((0.0, 1.0), (0.0, 1.0)), bc="neumann", passes: int = 4) -> np.ndarray:
    """``passes`` sweeps of the normalised filter (1/4, 1/2, 1/4) along each axis (in 2-D the
    nine-point [1 2 1; 2 4 2; 1 2 1]/16) on node values, with the grid's boundary conditions;
    constants are unchanged and positive values stay positive.

    Parameters
    ----------
    values : numpy.ndarray
        Node values.
    n : int or tuple, optional
        Nodes per axis (default ``values.shape``).
    domain : tuple
        The box.
    bc : str or tuple of str
        Per axis.
    passes : int
        Filter sweeps.

    Returns
    -------
    numpy.ndarray
        The smoothed values.

    Examples
    --------
    >>> import numpy as np
    >>> v = np.ones((5, 5)); v[2, 2] = 17.0
    >>> float(smooth(v, passes=1)[2, 2])
    5.0
    """
    v = np.ascontiguousarray(values, dtype=np.float64)
    if n is None and v.ndim == 3 and len(domain) == 2:
        domain = ((0.0, 1.0),) * 3
    grid, _, _ = make_grid(v.shape if n is None else n, domain, bc)
    return _core.smooth_nodes(grid, v, int(passes))


class PMA:
    """A mesh relaxed in time by PMA; step it with your own density values. 2-D or 3-D.

    PMA samples rho at the nodes: with a fixed density its steady state is
    ``otmesh.solve(rho, ..., density_points=1)``'s mesh.

    Parameters
    ----------
    n : int or tuple of int
        Nodes per axis (a mesh of n-1 cells per axis).
    domain : ((x0, x1), (y0, y1)) or ((x0, x1), (y0, y1), (z0, z1))
    bc : str or tuple of str
        "neumann" or "periodic", per axis.
    eps : float
        Relaxation time scale (default 1). The mesh's fine-scale response time is about
        eps * gamma * lambda_min / (rho det)^(1/d): smaller eps follows rho faster but needs
        smaller steps.
    gamma : float
        Smoothing of the mesh velocity, a length squared (default 0.1 on the unit square).
    smoothing : int
        Passes of the smoothing filter applied to each density sample (default 0).
    solver : "transform" or "multigrid"
        How (I - gamma Lap) is inverted (exact fast diagonalisation by default).
    start : Mesh, optional
        Start from this mesh (e.g. from :func:`otmesh.solve`) instead of the uniform grid.

    Raises
    ------
    ValueError
        eps <= 0, gamma < 0, an unknown solver, a bad smoothing count, or a start mesh of another shape.

    Examples
    --------
    >>> import numpy as np, otmesh
    >>> pma = otmesh.moving.PMA(n=9)
    >>> rho = lambda x, y: 1 + 5 / np.cosh(50 * (x**2 + y**2 - 0.1)) ** 2
    >>> for _ in range(5):
    ...     info = pma.step(rho, dt=0.01)
    >>> pma.steps, pma.x.shape
    (5, (9, 9))
    """

    def __init__(
        self,
        n=61,
        domain=((0.0, 1.0), (0.0, 1.0)),
        bc="neumann",
        *,
        eps: float = 1.0,
        gamma: float = 0.1,
        smoothing: int = 0,
        solver: str = "transform",
        start=None,
    ):
        self._grid, self.domain, self.bc = make_grid(n, domain, bc)
        opt = _core.PMAOptions()
        opt.eps = _checks.positive(eps, "eps")
        opt.gamma = _checks.positive(gamma, "gamma", allow_zero=True)
        opt.solver = _checks.choice(solver, "solver", ("transform", "multigrid"))
        self._core = (_core.PMA2 if len(self.domain) == 2 else _core.PMA3)(self._grid, opt)
        if isinstance(smoothing, bool) or not isinstance(smoothing, (int, np.integer)) or smoothing < 0:
            raise ValueError(f"smoothing must be an integer >= 0, got {smoothing!r}")
        self.smoothing = int(smoothing)
        self.steps = 0
        self.t = 0.0
        if start is not None:
            if tuple(start.shape) != self.shape or tuple(start.bc) != tuple(self.bc):
                raise ValueError(
                    f"start mesh has shape {start.shape}, bc {start.bc}; this PMA has {self.shape}, {self.bc}"
                )
            self.set_phi(start.phi)
        self._nodes: tuple | None = None

    @property
    def dim(self) -> int:
        """The dimension (2 or 3).

        Examples
        --------
        >>> import numpy as np, otmesh
        >>> pma = otmesh.moving.PMA(n=9)
        >>> pma.dim
        2
        """
        return len(self.domain)

    @property
    def shape(self) -> tuple:
        """Nodes per axis.

        Examples
        --------
        >>> import numpy as np, otmesh
        >>> pma = otmesh.moving.PMA(n=9)
        >>> pma.shape
        (9, 9)
        """
        return tuple(self._grid.nodes)

    def _unknowns(self) -> tuple:
        return tuple(a.m for a in self._grid.axes)

    def set_phi(self, phi) -> None:
        """Set the mesh from phi on all nodes (shape ``shape``; periodic copies are dropped).

        Parameters
        ----------
        phi : numpy.ndarray
            phi on every node, shape ``shape``.

        Raises
        ------
        ValueError
            phi of the wrong shape.

        Examples
        --------
        >>> import numpy as np, otmesh
        >>> pma = otmesh.moving.PMA(n=9)
        >>> pma.set_phi(np.zeros((9, 9)))  # the uniform mesh
        >>> float(pma.x[4, 0])
        0.5
        """
        full = np.asarray(phi, dtype=np.float64)
        if full.shape != self.shape:
            raise ValueError(f"phi has shape {full.shape}, the mesh has {self.shape} nodes")
        sl = tuple(slice(0, m) for m in self._unknowns())
        self._core.phi = np.ascontiguousarray(full[sl].ravel())
        self._nodes = None

    @property
    def nodes(self) -> tuple:
        """The physical nodes (x, y[, z]), each of shape ``shape``, ``indexing="ij"``.

        Examples
        --------
        >>> import numpy as np, otmesh
        >>> pma = otmesh.moving.PMA(n=9)
        >>> x, y = pma.nodes
        >>> x.shape == y.shape == (9, 9)
        True
        """
        if self._nodes is None:
            self._nodes = tuple(self._core.nodes())
        return self._nodes

    @property
    def x(self) -> np.ndarray:
        """Physical nodes x, ``indexing="ij"``.

        Examples
        --------
        >>> import numpy as np, otmesh
        >>> pma = otmesh.moving.PMA(n=9)
        >>> pma.x[:, 0]
        array([0.   , 0.125, 0.25 , 0.375, 0.5  , 0.625, 0.75 , 0.875, 1.   ])
        """
        return self.nodes[0]

    @property
    def y(self) -> np.ndarray:
        """Node y-coordinates of the current mesh.

        Examples
        --------
        >>> import numpy as np, otmesh
        >>> pma = otmesh.moving.PMA(n=9)
        >>> float(pma.y[0, -1])
        1.0
        """
        return self.nodes[1]

    @property
    def z(self) -> np.ndarray:
        """Node z-coordinates of the current mesh (3-D).

        Raises
        ------
        AttributeError
            A 2-D mesh.

        Examples
        --------
        >>> import otmesh
        >>> otmesh.moving.PMA(n=5, domain=((0, 1),) * 3).z.shape
        (5, 5, 5)
        """
        if self.dim < 3:
            raise AttributeError("a 2-D PMA mesh has no z")
        return self.nodes[2]

    def _rho(self, rho) -> np.ndarray:
        vals = rho(*self.nodes) if callable(rho) else rho
        v = np.asarray(vals, dtype=np.float64)
        if v.shape != self.shape:
            raise MovingMeshError(
                f"PMA step {self.steps + 1}: rho has shape {v.shape}, the mesh has {self.shape} nodes",
                self.steps + 1,
                None,
                self,
            )
        bad = ~(np.isfinite(v) & (v > 0))
        if bad.any():
            idx = np.unravel_index(int(np.argmax(bad)), v.shape)
            where = ", ".join(f"{c[idx]:.6g}" for c in self.nodes)
            raise MovingMeshError(
                f"PMA step {self.steps + 1}: rho must be finite and > 0, but {int(bad.sum())} values are not; "
                f"rho = {float(v[idx])!r} at node {tuple(int(i) for i in idx)}, x = ({where}); state kept",
                self.steps + 1,
                float(v[idx]),
                self,
            )
        v = np.ascontiguousarray(v)
        if self.smoothing:
            v = _core.smooth_nodes(self._grid, v, self.smoothing)
        return v

    def step(self, rho, dt: float) -> PMAStep:
        """Advance the mesh by dt with rho at the current nodes.

        Parameters
        ----------
        rho : array (shape) or callable rho(x, y[, z]) or otmesh Density
            The density at the current physical nodes (all > 0).
        dt : float

        Raises
        ------
        MovingMeshError
            If rho is not finite and positive, or the step would tangle the mesh (then try a
            smaller dt); the mesh is unchanged.

        Returns
        -------
        PMAStep
            What the step did.

        Examples
        --------
        >>> import numpy as np, otmesh
        >>> pma = otmesh.moving.PMA(n=9)
        >>> rho = lambda x, y: 1 + 5 / np.cosh(50 * (x**2 + y**2 - 0.1)) ** 2
        >>> info = pma.step(rho, dt=0.01)
        >>> info.min_det > 0
        True
        """
        h = _checks.positive(dt, "dt")
        v = self._rho(rho)
        info = self._core.step(v, h)
        if not info.accepted:
            msg = f"PMA step {self.steps + 1}: {info.message}"
            worst = float(self._core.min_det())
            if worst < _NEARLY_DEGENERATE:
                # smaller steps cannot help a mesh this close to folding
                msg += (
                    f"; the mesh is nearly degenerate (min det(I + H phi) = {worst:.2e}): the monitor moves "
                    "faster than the mesh can follow. pma.reset(rho) restarts from the equidistributed "
                    "mesh of the current density"
                )
            raise MovingMeshError(msg, self.steps + 1, h, self)
        self.steps += 1
        self.t += h
        self._nodes = None
        return PMAStep(self.steps, h, info.min_det, info.min_corner, info.max_rhs)

    def reset(self, rho, **solve_options) -> None:
        """Move the mesh to the equidistributing mesh of ``rho`` (a Density or a callable
        rho(x, y[, z]); not node values), solved by Newton's method with :func:`otmesh.solve`
        (``solve_options`` are passed on): the way out when the monitor has moved faster than
        the mesh could follow. Time and step count are kept.

        Parameters
        ----------
        rho : Density, callable or array
            The density.
        **solve_options
            Keywords of :func:`otmesh.solve`.

        Examples
        --------
        >>> import numpy as np, otmesh
        >>> pma = otmesh.moving.PMA(n=9)
        >>> rho = lambda x, y: 1 + 5 / np.cosh(50 * (x**2 + y**2 - 0.1)) ** 2
        >>> pma.reset(rho)  # the Newton mesh of rho
        >>> m = otmesh.solve(rho, n=9)
        >>> float(abs(pma.x - m.x).max()) < 1e-8
        True
        """
        from .solver import solve

        m = solve(rho, n=self.shape, domain=self.domain, bc=self.bc, **solve_options)
        self.set_phi(m.phi)

    def as_result(self, rho=None) -> Mesh:
        """The current mesh as a :class:`~otmesh.Mesh`, so that :mod:`otmesh.analysis`,
        :mod:`otmesh.prediction` and :mod:`otmesh.plotting` work on it.

        ``rho`` (values at the nodes, or a callable) is the density the mesh was adapted to; the
        mesh's ``density`` returns those values at the mesh nodes (and only there), and its
        theta (and theta_h) is the trapezoid rule of rho det J over the computational grid.

        Parameters
        ----------
        rho : optional
            The density the mesh is for (kept as ``m.density``), as in :meth:`step`.

        Returns
        -------
        Mesh
            The current mesh as a Mesh (analysis, plotting, export).

        Raises
        ------
        ValueError
            A density known only at the nodes cannot be evaluated elsewhere.

        Examples
        --------
        >>> import numpy as np, otmesh
        >>> pma = otmesh.moving.PMA(n=9)
        >>> rho = lambda x, y: 1 + 5 / np.cosh(50 * (x**2 + y**2 - 0.1)) ** 2
        >>> info = pma.step(rho, dt=0.01)
        >>> m = pma.as_result(rho)
        >>> m.shape, m.min_cell_area > 0
        ((9, 9), True)
        """
        from .densities import Density

        v = np.ones(self.shape) if rho is None else self._rho(rho)
        full = self._phi_full()
        nodes, J = _core.map_geometry(self._grid, full)
        assert J is not None
        det = np.linalg.det(J)
        w = np.ones(self.shape)
        for a in range(self.dim):
            wa = np.ones(self.shape[a])
            wa[[0, -1]] = 0.5
            w = w * wa.reshape([-1 if b == a else 1 for b in range(self.dim)])
        theta = float(np.sum(w * v * det) / np.sum(w))
        nodes = tuple(nodes)

        class _Nodal(Density):
            def __init__(self):
                super().__init__(None, "the PMA monitor at the mesh nodes")

            @property
            def dim(self):
                return len(nodes)

            def __call__(self, *c):
                if len(c) == len(nodes) and all(np.shape(a) == b.shape and np.allclose(a, b) for a, b in zip(c, nodes)):
                    return v
                raise ValueError("this density is known only at the mesh nodes")

        return Mesh(
            nodes=nodes,
            axes=tuple(np.linspace(lo, hi, k) for (lo, hi), k in zip(self.domain, self.shape)),
            phi=full,
            theta_h=theta,
            domain=self.domain,
            bc=self.bc,
            density=_Nodal(),
            _jac=J,
            _grid=self._grid,
            _cache={"theta": theta},
        )

    def _phi_full(self) -> np.ndarray:
        u = np.asarray(self._core.phi).reshape(self._unknowns())
        pad = tuple((0, n - m) for n, m in zip(self.shape, self._unknowns()))
        return np.ascontiguousarray(np.pad(u, pad, mode="wrap"))

    def relax(self, rho, dt: float, rtol: float = 1e-10, max_steps: int = 10000) -> int:
        """Step with a fixed density until the mesh stops moving (max node change <= rtol times
        the domain size). Returns the number of steps; MovingMeshError if max_steps is reached.

        Parameters
        ----------
        rho : Density, callable or array
            A fixed density.
        dt : float
            The step.
        rtol : float
            Stop when no node moves more than this in a step.
        max_steps : int
            The budget.

        Returns
        -------
        int
            The steps taken.

        Raises
        ------
        MovingMeshError
            Not converged within ``max_steps``, or a step that would tangle the mesh.

        Examples
        --------
        >>> import numpy as np, otmesh
        >>> pma = otmesh.moving.PMA(n=9)
        >>> rho = lambda x, y: 1 + 5 / np.cosh(50 * (x**2 + y**2 - 0.1)) ** 2
        >>> steps = pma.relax(rho, dt=0.05, rtol=1e-8)
        >>> m = otmesh.solve(rho, n=9, density_points=1)  # PMA samples rho at the nodes
        >>> float(abs(pma.x - m.x).max()) < 1e-6  # the same discretisation: the Newton mesh
        True
        """
        size = max(hi - lo for lo, hi in self.domain)
        for k in range(1, int(max_steps) + 1):
            old = [c.copy() for c in self.nodes]
            self.step(rho, dt)
            if max(np.abs(c - o).max() for c, o in zip(self.nodes, old)) <= rtol * size:
                return k
        raise MovingMeshError(f"PMA.relax: not converged in {max_steps} steps", self.steps, None, self)
