"""Scalar conservation laws with diffusion on a moving quadrilateral mesh (section 5.2).

    u_t + f(u)_x + g(u)_y = mu Lap u

:class:`ConservationLaw` holds cell averages u on the (nx-1) x (ny-1) cells of a mesh of nodes
(x, y) (nx, ny). ``remap(x, y)`` moves the mesh, carrying u conservatively (swept-area fluxes:
the geometric conservation law holds exactly); ``step(dt)`` advances the PDE on the current mesh
(second-order MUSCL / Rusanov / SSP-RK2 for advection, implicit two-point diffusion, flux-corrected
so u stays within the range of its neighbourhood). The hot loops are C++ (finite_volume.hpp).
"""

from __future__ import annotations

import numpy as np

from . import _checks, _core
from .errors import MovingMeshError

__all__ = ["ConservationLaw", "FLUXES", "cell_averages"]

FLUXES = ("buckley_leverett", "burgers", "linear")


def cell_averages(f, x, y, q: int = 8) -> np.ndarray:
    """Averages of f(x, y) over the quadrilateral cells of the nodes (x, y), by q x q midpoint
    quadrature in each cell's bilinear map (exact for piecewise-constant data up to O(1/q^2)).

    f is called once per quadrature point with arrays of the cells' shape.

    Parameters
    ----------
    f : callable
        f(x, y) on arrays.
    x, y : numpy.ndarray
        The nodes, shape (nx, ny).
    q : int
        Points per axis in each cell.

    Returns
    -------
    numpy.ndarray
        Shape (nx-1, ny-1).

    Examples
    --------
    >>> import numpy as np
    >>> x, y = np.meshgrid(np.linspace(0, 1, 3), np.linspace(0, 2, 3), indexing="ij")
    >>> cell_averages(lambda x, y: x * y, x, y, q=2)  # exact for bilinear f
    array([[0.125, 0.375],
           [0.375, 1.125]])
    """
    x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    x00, x10, x11, x01 = x[:-1, :-1], x[1:, :-1], x[1:, 1:], x[:-1, 1:]
    y00, y10, y11, y01 = y[:-1, :-1], y[1:, :-1], y[1:, 1:], y[:-1, 1:]
    # the bilinear map p(a, b) = p00 + a e + b g + a b k and its Jacobian (e + b k) x (g + a k)
    ex, gx, kx = x10 - x00, x01 - x00, x11 - x10 - x01 + x00
    ey, gy, ky = y10 - y00, y01 - y00, y11 - y10 - y01 + y00
    total = np.zeros(x00.shape)
    weight = np.zeros(x00.shape)
    for a in (np.arange(q) + 0.5) / q:
        for b in (np.arange(q) + 0.5) / q:
            w = (ex + b * kx) * (gy + a * ky) - (gx + a * kx) * (ey + b * ky)
            v = np.asarray(f(x00 + a * ex + b * gx + a * b * kx, y00 + a * ey + b * gy + a * b * ky), dtype=np.float64)
            total += v * w
            weight += w
    return np.ascontiguousarray(total / weight)


class ConservationLaw:
    """Cell averages of u on a moving mesh of the rectangle's fixed boundary.

    Parameters
    ----------
    cells : int or (int, int)
        Cells per axis.
    flux : "buckley_leverett", "burgers" or "linear"
        buckley_leverett: F = u^2/(u^2 + (1-u)^2), f = a F, g = a F (1 - b (1-u)^2) (defaults
        a = 1/3, b = 5: section 5.2); linear: f = a u, g = b u; burgers: f = g = u^2/2.
    mu : float
        Diffusion coefficient (>= 0).
    a, b : float, optional
        Flux parameters (see above).
    cfl : float
        Fraction (0, 1] of the monotone step bound used by :meth:`max_dt` (default 0.9).
    second_order : bool
        False: the first-order (monotone) scheme alone.
    domain : ((x0, x1), (y0, y1))
        The rectangle (default the unit square); its boundary is fixed.

    Raises
    ------
    ValueError
        Fewer than 2 cells per axis, an unknown flux, a non-finite or negative parameter, a bad box.

    Examples
    --------
    >>> import numpy as np
    >>> from otmesh.conservation import ConservationLaw
    >>> law = ConservationLaw(8, "linear", 0.0, a=1.0, b=0.5)
    >>> law.u = np.full((8, 8), 0.5)
    >>> info = law.step(law.max_dt())
    >>> float(law.u.max())  # a constant stays constant
    0.5
    """

    def __init__(
        self,
        cells,
        flux="buckley_leverett",
        mu: float = 0.0,
        *,
        a=None,
        b=None,
        cfl: float = 0.9,
        second_order: bool = True,
        domain=((0.0, 1.0), (0.0, 1.0)),
    ):
        ncx, ncy = (int(v) for v in _checks.pair(cells, "cells"))
        if ncx < 2 or ncy < 2:
            raise ValueError(f"need at least 2 cells per axis, got {(ncx, ncy)}")
        kind = _checks.choice(flux, "flux", FLUXES)
        defaults = {"buckley_leverett": (1 / 3, 5.0), "linear": (1.0, 0.0), "burgers": (0.0, 0.0)}[kind]
        fa = defaults[0] if a is None else _checks.finite(a, "a")
        fb = defaults[1] if b is None else _checks.finite(b, "b")
        opt = _core.FVOptions()
        opt.mu = _checks.positive(mu, "mu", allow_zero=True)
        opt.flux = _core.ScalarFlux(kind, fa, fb)
        c = _checks.positive(cfl, "cfl")
        if c > 1:
            raise ValueError(f"cfl must be in (0, 1], got {c}")
        opt.cfl = c
        opt.second_order = bool(second_order)
        self._core = _core.MovingFV(ncx, ncy, opt)
        self.cells = (ncx, ncy)
        self.steps = 0
        self.t = 0.0
        (x0, x1), (y0, y1) = _checks.domain_box(domain)
        X, Y = np.meshgrid(np.linspace(x0, x1, ncx + 1), np.linspace(y0, y1, ncy + 1), indexing="ij")
        self._core.set_mesh(np.ascontiguousarray(X), np.ascontiguousarray(Y))

    # -- mesh and state ---------------------------------------------------------------------
    def _nodes(self, x, y, what):
        x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
        want = (self.cells[0] + 1, self.cells[1] + 1)
        if x.shape != want or y.shape != want:
            raise ValueError(f"{what}: nodes must have shape {want}, got {x.shape} and {y.shape}")
        return np.ascontiguousarray(x), np.ascontiguousarray(y)

    def set_mesh(self, x, y) -> None:
        """Put the (unchanged) state on new nodes without remapping (e.g. before the first step).

        Parameters
        ----------
        x, y : numpy.ndarray
            The nodes, shape (n+1, n+1) (no remap: u keeps its values).

        Examples
        --------
        >>> import numpy as np
        >>> from otmesh.conservation import ConservationLaw
        >>> law = ConservationLaw(8, "linear", 0.0, a=1.0, b=0.5)
        >>> x, y = np.meshgrid(np.linspace(0, 1, 9) ** 1.5, np.linspace(0, 1, 9), indexing="ij")
        >>> law.set_mesh(x, y)
        >>> round(float(law.areas.sum()), 12)
        1.0
        """
        self._core.set_mesh(*self._nodes(x, y, "set_mesh"))

    @property
    def x(self) -> np.ndarray:
        """Node x-coordinates of the current mesh, shape (n+1, n+1).

        Examples
        --------
        >>> import numpy as np
        >>> from otmesh.conservation import ConservationLaw
        >>> law = ConservationLaw(8, "linear", 0.0, a=1.0, b=0.5)
        >>> law.x.shape
        (9, 9)
        """
        return self._core.x

    @property
    def y(self) -> np.ndarray:
        """Node y-coordinates of the current mesh, shape (n+1, n+1).

        Examples
        --------
        >>> import numpy as np
        >>> from otmesh.conservation import ConservationLaw
        >>> law = ConservationLaw(8, "linear", 0.0, a=1.0, b=0.5)
        >>> law.y[0, :3]
        array([0.   , 0.125, 0.25 ])
        """
        return self._core.y

    @property
    def u(self) -> np.ndarray:
        """Cell averages (ncx, ncy).

        Examples
        --------
        >>> import numpy as np
        >>> from otmesh.conservation import ConservationLaw
        >>> law = ConservationLaw(8, "linear", 0.0, a=1.0, b=0.5)
        >>> law.u = np.arange(64.0).reshape(8, 8)
        >>> float(law.u[1, 0])
        8.0
        """
        return self._core.u

    @u.setter
    def u(self, values) -> None:
        v = np.asarray(values, dtype=np.float64)
        if v.shape != self.cells:
            raise ValueError(f"u must have shape {self.cells} (cells), got {v.shape}")
        if not np.all(np.isfinite(v)):
            raise ValueError(f"u must be finite; {int((~np.isfinite(v)).sum())} values are not")
        self._core.u = np.ascontiguousarray(v)

    @property
    def areas(self) -> np.ndarray:
        """Cell areas carried by the geometric conservation law (equal to the geometric ones to rounding).

        Examples
        --------
        >>> import numpy as np
        >>> from otmesh.conservation import ConservationLaw
        >>> law = ConservationLaw(8, "linear", 0.0, a=1.0, b=0.5)
        >>> float(law.areas[0, 0])
        0.015625
        """
        return self._core.areas

    def mass(self) -> float:
        """sum u |K|.

        Returns
        -------
        float
            sum of u |K| over the cells.

        Examples
        --------
        >>> import numpy as np
        >>> from otmesh.conservation import ConservationLaw
        >>> law = ConservationLaw(8, "linear", 0.0, a=1.0, b=0.5)
        >>> law.u = np.ones((8, 8))
        >>> law.mass()
        1.0
        """
        return self._core.mass()

    @property
    def boundary_outflow(self) -> float:
        """Mass that has left through the boundary so far.

        Examples
        --------
        >>> import numpy as np
        >>> from otmesh.conservation import ConservationLaw
        >>> law = ConservationLaw(8, "linear", 0.0, a=1.0, b=0.5)
        >>> law.u = np.ones((8, 8))
        >>> info = law.step(law.max_dt())
        >>> law.boundary_outflow > 0  # the flow (1, 0.5) leaves through the right and top sides
        True
        """
        return self._core.boundary_outflow()

    def max_dt(self) -> float:
        """The largest step the scheme takes on the current mesh and state (cfl times the bound).

        Returns
        -------
        float
            The largest step :meth:`step` accepts.

        Examples
        --------
        >>> import numpy as np
        >>> from otmesh.conservation import ConservationLaw
        >>> law = ConservationLaw(8, "linear", 0.0, a=1.0, b=0.5)
        >>> law.u = np.ones((8, 8))
        >>> round(law.max_dt(), 6)  # 0.9 |K| / (sum over the faces of |speed . n| |e|) = 0.9 h / 3
        0.0375
        """
        return self._core.max_dt()

    def node_gradient(self):
        """grad u at the nodes (average of the adjacent cells' least-squares gradients).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            ux, uy at the nodes.

        Examples
        --------
        >>> import numpy as np
        >>> from otmesh.conservation import ConservationLaw
        >>> law = ConservationLaw(8, "linear", 0.0, a=1.0, b=0.5)
        >>> law.u = np.zeros((8, 8))
        >>> ux, uy = law.node_gradient()
        >>> ux.shape, float(abs(ux).max())
        ((9, 9), 0.0)
        """
        return self._core.node_gradient()

    def monitor(self, alpha: float = 1.0) -> np.ndarray:
        """The arc-length monitor sqrt(1 + alpha |grad u|^2) of the current u at the nodes: a
        ready-made density for :meth:`otmesh.moving.PMA.step`.

        Parameters
        ----------
        alpha : float
            The monitor's alpha.

        Returns
        -------
        numpy.ndarray
            Node values, shape (n+1, n+1).

        Examples
        --------
        >>> import numpy as np
        >>> from otmesh.conservation import ConservationLaw
        >>> law = ConservationLaw(8, "linear", 0.0, a=1.0, b=0.5)
        >>> law.u = np.zeros((8, 8))
        >>> float(law.monitor().max())  # sqrt(1 + |grad u|^2) of a constant
        1.0
        """
        from .moving import arc_length_monitor

        ux, uy = self.node_gradient()
        return arc_length_monitor(ux, uy, alpha)

    # -- time stepping ------------------------------------------------------------------------
    def step(self, dt: float) -> dict:
        """Advance by dt on the current mesh; MovingMeshError if dt exceeds max_dt() (state kept).

        Parameters
        ----------
        dt : float
            The step, at most :meth:`max_dt`.

        Returns
        -------
        dict
            dt, max_dt, boundary_mass, min_u, max_u.

        Raises
        ------
        ValueError
            dt not finite and > 0.
        MovingMeshError
            dt above :meth:`max_dt` (the state is unchanged).

        Examples
        --------
        >>> import numpy as np
        >>> from otmesh.conservation import ConservationLaw
        >>> law = ConservationLaw(8, "linear", 0.0, a=1.0, b=0.5)
        >>> law.u = np.ones((8, 8))
        >>> info = law.step(law.max_dt())
        >>> sorted(info)[:2]
        [...]
        """
        h = _checks.positive(dt, "dt")
        try:
            info = self._core.step(h)
        except ValueError as e:
            raise MovingMeshError(f"PDE step {self.steps + 1}: {e}", self.steps + 1, h, self) from None
        self.steps += 1
        self.t += h
        return info

    def remap(self, x, y) -> int:
        """Move the mesh to the nodes (x, y), carrying u conservatively; returns the substeps used.
        MovingMeshError if the new mesh has a non-positive cell (state kept).

        Parameters
        ----------
        x, y : numpy.ndarray
            The new nodes, shape (n+1, n+1), on the same domain.

        Returns
        -------
        int
            The substeps used.

        Raises
        ------
        MovingMeshError
            The new mesh has a non-positive cell (the state is unchanged).

        Examples
        --------
        >>> import numpy as np
        >>> from otmesh.conservation import ConservationLaw
        >>> law = ConservationLaw(8, "linear", 0.0, a=1.0, b=0.5)
        >>> law.u = np.full((8, 8), 0.7)
        >>> x, y = np.meshgrid(np.linspace(0, 1, 9) ** 1.2, np.linspace(0, 1, 9), indexing="ij")
        >>> substeps = law.remap(x, y)
        >>> float(abs(law.u - 0.7).max()) < 1e-14  # the geometric conservation law
        True
        """
        X, Y = self._nodes(x, y, "remap")
        try:
            return self._core.remap(X, Y)
        except ValueError as e:
            raise MovingMeshError(f"remap before PDE step {self.steps + 1}: {e}", self.steps + 1, None, self) from None
