"""Densities (monitor functions) rho > 0 on 2-D or 3-D domains.

The built-in families of the paper are evaluated in C++ with no Python in the loop:

- :func:`ring` (and :func:`blowup`): ``rho_sech``, 1 + alpha1 sech^2(alpha2 (R^2 - a^2)), R the
  distance to a centre in 2-D or 3-D;
- :func:`linear_shock`: the periodic linear shocks of section 3.2 (``ldf``) along any lattice
  direction (p, q) or (p, q, r);
- :func:`front`: a single planar front 1 + alpha sech^2(beta (n.x - c));
- :func:`product`: rho1 * rho2 * ... (two orthogonal shocks, section 3.2.2; a separable density
  made of fronts along the axes);
- :func:`sinusoid`: the sinusoidal feature ``sin`` of section 5.1 (2-D);
- :func:`sampled`: values on a 2-D or 3-D grid, interpolated by cubic convolution of log(rho);
- :func:`constant`.

Any Python callable ``rho(x, y)`` or ``rho(x, y, z)`` works too (:func:`from_callable`); it is
evaluated on whole arrays, once per residual evaluation of the solver, never point by point.
"""

from __future__ import annotations

import inspect
import numbers
from typing import Callable

import numpy as np

from . import _checks, _core

__all__ = [
    "Density",
    "CallableDensity",
    "blowup",
    "constant",
    "front",
    "from_callable",
    "linear_shock",
    "product",
    "ring",
    "sampled",
    "sinusoid",
    "as_density",
]


class Density:
    """A density rho > 0 on points of 2-D or 3-D space.

    Call it on coordinate arrays of any (equal, or broadcastable) shape: ``rho(x, y)`` or
    ``rho(x, y, z)`` returns a float64 array of the broadcast shape; :meth:`gradient` returns
    the partial derivatives, one array per coordinate.

    Attributes
    ----------
    dim : int or None
        The number of coordinates it takes, or None for a density defined in any dimension
        (:func:`constant`, a :func:`ring` centred at the origin by default).

    Parameters
    ----------
    core : object
        The compiled density (one per dimension) behind it.
    description : str
        What ``repr`` shows.

    Examples
    --------
    >>> import numpy as np, otmesh
    >>> rho = otmesh.densities.ring(10, 100, 0.25)
    >>> isinstance(rho, otmesh.densities.Density)
    True
    >>> float(rho(0.25, 0.0))  # on the ring: 1 + 10
    11.0
    """

    def __init__(self, core, description: str):
        self._compiled = core
        self._description = description

    @property
    def _core(self):
        return self._compiled

    @property
    def dim(self) -> int | None:
        """The dimension the density is defined in (None: any).

        Examples
        --------
        >>> import numpy as np, otmesh
        >>> print(otmesh.densities.ring(10, 100, 0.25).dim)  # any dimension
        None
        """
        d = int(self._core.dim)
        return d if d else None

    def core_for(self, dim: int):
        """The compiled density for points of ``dim`` coordinates (TypeError if it takes another number).

        Parameters
        ----------
        dim : int
            2 or 3.

        Returns
        -------
        object
            The compiled density the solver evaluates.

        Raises
        ------
        TypeError
            The density takes a different number of coordinates.

        Examples
        --------
        >>> import numpy as np, otmesh
        >>> core = otmesh.densities.constant(2.0).core_for(3)  # the compiled density for 3-D solves
        >>> core is not None
        True
        """
        if self.dim is not None and self.dim != dim:
            raise TypeError(f"{self!r} takes {self.dim} coordinates but the domain has {dim} axes")
        return self._core

    def _points(self, coords) -> tuple[np.ndarray, tuple[int, ...]]:
        if len(coords) not in (2, 3):
            raise TypeError(f"a density takes 2 or 3 coordinate arrays, got {len(coords)}")
        if self.dim is not None and len(coords) != self.dim:
            raise TypeError(f"{self!r} takes {self.dim} coordinates, got {len(coords)}")
        arrays = np.broadcast_arrays(*(np.asarray(c, dtype=np.float64) for c in coords))
        pts = np.ascontiguousarray(np.stack([a.ravel() for a in arrays], axis=-1))
        return pts, arrays[0].shape

    def __call__(self, *coords) -> np.ndarray:
        pts, shape = self._points(coords)
        return self._core.evaluate(pts, False).reshape(shape)

    def gradient(self, *coords) -> tuple[np.ndarray, ...]:
        """The partial derivatives (d rho/dx, d rho/dy[, d rho/dz]) at the points.

        Parameters
        ----------
        *coords : numpy.ndarray
            x, y[, z] of the same shape.

        Returns
        -------
        tuple of numpy.ndarray
            The partial derivatives, each of that shape.

        Examples
        --------
        >>> import numpy as np, otmesh
        >>> gx, gy = otmesh.densities.front(5, 10).gradient(np.array([0.0]), np.array([0.0]))  # normal (1, 0)
        >>> abs(float(gy[0]))
        0.0
        """
        pts, shape = self._points(coords)
        _, g = self._core.evaluate(pts, True)
        return tuple(np.ascontiguousarray(g[:, a]).reshape(shape) for a in range(pts.shape[1]))

    def __mul__(self, other: Density) -> Density:
        return product(self, other)

    def __repr__(self) -> str:
        return f"<otmesh density {self._description}>"


def _above_minus_one(value, name):
    v = _checks.finite(value, name)
    if not v > -1:
        raise ValueError(f"{name} must be > -1 so that rho = 1 + {name} sech^2(...) > 0, got {v}")
    return v


def constant(value: float = 1.0) -> Density:
    """rho = value everywhere, in any dimension (the optimal map is the identity).

    Parameters
    ----------
    value : float
        The constant (> 0).

    Returns
    -------
    Density
        For :func:`otmesh.solve`, PMA and the monitors; callable on coordinate arrays.

    Raises
    ------
    ValueError
        value not finite and > 0.

    Examples
    --------
    >>> float(constant(2.0)(0.3, 0.4))
    2.0
    """
    v = _checks.positive(value, "value")
    return Density(_core.ConstantDensity(v), f"constant({v})")


def ring(alpha1: float, alpha2: float, a: float = 0.0, centre=None) -> Density:
    """The ring / blow-up density ``rho_sech`` of the paper (section 4.2), in 2-D or 3-D.

    rho = 1 + alpha1 sech^2(alpha2 (R^2 - a^2)),  R = |x - centre|.

    Parameters
    ----------
    alpha1 : float
        Height of the feature (> -1); rho is 1 + alpha1 on it.
    alpha2 : float
        Sharpness (>= 0); the width is about 1 / (alpha2 a) for a > 0, 1 / sqrt(alpha2) for a = 0.
    a : float
        Radius of the ring (sphere in 3-D) (>= 0); a = 0 is the blow-up (point) feature.
    centre : (float, float) or (float, float, float), optional
        Centre of the feature; its length fixes the dimension. By default the origin, in
        whatever dimension the density is used.

    Returns
    -------
    Density
        For :func:`otmesh.solve`, PMA and the monitors; callable on coordinate arrays.

    Raises
    ------
    ValueError
        alpha1 <= -1, alpha2 or a negative, or a non-finite centre.

    Examples
    --------
    >>> rho = ring(alpha1=10, alpha2=200, a=0.25)
    >>> float(rho(0.25, 0.0)), float(rho(0.0, 0.25, 0.0))
    (11.0, 11.0)
    """
    a1 = _above_minus_one(alpha1, "alpha1")
    a2 = _checks.positive(alpha2, "alpha2", allow_zero=True)
    aa = _checks.positive(a, "a", allow_zero=True)
    c = () if centre is None else _checks.point(centre, "centre")
    where = "" if centre is None else f", centre=({', '.join(f'{v:g}' for v in c)})"
    return Density(_core.RingDensity(a1, a2, aa, list(c)), f"ring(alpha1={a1:g}, alpha2={a2:g}, a={aa:g}{where})")


def blowup(alpha1: float, alpha2: float, centre=None) -> Density:
    """The blow-up density: :func:`ring` with a = 0 (section 4.2.1).

    Parameters
    ----------
    alpha1 : float
        Height (> -1).
    alpha2 : float
        Sharpness (> 0).
    centre : tuple of float, optional
        The centre (default the origin), one value per axis.

    Returns
    -------
    Density
        For :func:`otmesh.solve`, PMA and the monitors; callable on coordinate arrays.

    Examples
    --------
    >>> import numpy as np, otmesh
    >>> rho = otmesh.densities.blowup(50, 100)  # 1 + 50 exp(-100 r^2)
    >>> float(rho(0.0, 0.0))
    51.0
    """
    return ring(alpha1, alpha2, 0.0, centre)


def _lattice_direction(direction) -> tuple[int, ...]:
    items = _checks._items(direction)
    if items is None or len(items) not in (2, 3):
        raise ValueError(f"direction must be (p, q) or (p, q, r), got {direction!r}")
    for v in items:
        if isinstance(v, bool) or not (
            isinstance(v, numbers.Integral) or (isinstance(v, float) and float(v).is_integer())
        ):
            raise ValueError(
                f"direction {tuple(items)!r} is not a lattice direction: a periodic shock on the "
                "periodic box needs integers, e.g. (1, 1), (1, 0), (1, -1), (2, 1), (1, 1, 1)"
            )
    p = tuple(int(v) for v in items)
    if not any(p):
        raise ValueError(f"direction must not be {p}")
    return p


def linear_shock(
    alpha: float,
    beta: float | None = None,
    direction=(1, 1),
    offset: float = 0.0,
    period=None,
) -> Density:
    """The periodic linear shock ``ldf`` of section 3.2, in 2-D or 3-D.

    rho = 1 + alpha sum_k sech^2(beta (s - offset - k)),  s = p x / Lx + q y / Ly [+ r z / Lz],

    summed over all periodic images k (truncated below 1e-17). With the default unit periods and
    direction (1, 1) this is the paper's example 1 (alpha = beta = 50): s = sqrt(2) x'.

    Parameters
    ----------
    alpha : float
        Height (> -1).
    beta : float, optional
        Sharpness (> 0); defaults to alpha, as in the paper.
    direction : (int, int) or (int, int, int)
        Lattice direction of the shock's normal; integers so that rho is periodic. Its length
        fixes the dimension.
    offset : float
        Shift of the shock in s.
    period : float or tuple, optional
        Periods (Lx, Ly[, Lz]) of the domain (default 1 on every axis).

    Returns
    -------
    Density
        For :func:`otmesh.solve`, PMA and the monitors; callable on coordinate arrays.

    Raises
    ------
    ValueError
        A non-finite value, beta or period <= 0, or a bad direction.

    Examples
    --------
    >>> rho = linear_shock(50, direction=(1, 1, 0))
    >>> rho.dim, float(rho(0.0, 0.0, 0.3))
    (3, 51.0)
    """
    al = _above_minus_one(alpha, "alpha")
    be = _checks.positive(al if beta is None else beta, "beta")
    p = _lattice_direction(direction)
    per = tuple(
        _checks.positive(v, "period") for v in _checks.per_axis(1.0 if period is None else period, "period", len(p))
    )
    off = _checks.finite(offset, "offset")
    normal = [pi / li for pi, li in zip(p, per)]
    return Density(
        _core.FrontDensity(al, be, normal, off, True),
        f"linear_shock(alpha={al:g}, beta={be:g}, direction={p})",
    )


def front(alpha: float, beta: float, normal=(1.0, 0.0), offset: float = 0.0) -> Density:
    """A single planar front rho = 1 + alpha sech^2(beta (n.x - offset)), n = normal / |normal|.

    Not periodic. ``normal`` has 2 or 3 components (the dimension). On the unit square with
    normal (1, 0) and offset 1/2 its mesh is the exact 1-D map
    x + (alpha/beta)(tanh(beta(x - 1/2)) + tanh(beta/2)) = theta xi; a :func:`product` of fronts
    along the axes is a separable density whose map is one such 1-D map per axis.

    Parameters
    ----------
    alpha : float
        Height (> -1).
    beta : float
        Sharpness: the width is about 1 / beta.
    normal : tuple of float
        The front's normal (normalised).
    offset : float
        The front is normal . x = offset.

    Returns
    -------
    Density
        For :func:`otmesh.solve`, PMA and the monitors; callable on coordinate arrays.

    Raises
    ------
    ValueError
        A non-finite value, beta <= 0, or a zero normal.

    Examples
    --------
    >>> float(front(10, 40, normal=(0, 0, 1), offset=0.5)(0.1, 0.2, 0.5))
    11.0
    """
    al = _above_minus_one(alpha, "alpha")
    be = _checks.positive(beta, "beta")
    n = np.asarray(_checks.point(normal, "normal"))
    norm = float(np.linalg.norm(n))
    if norm == 0:
        raise ValueError("normal must not be zero")
    off = _checks.finite(offset, "offset")
    return Density(
        _core.FrontDensity(al, be, list(n / norm), off, False),
        f"front(alpha={al:g}, beta={be:g}, normal={tuple(float(v) for v in n)}, offset={off:g})",
    )


def sinusoid(
    alpha1: float,
    alpha2: float,
    amplitude: float = 0.2,
    period: float = 1.0,
    shift: float = -0.5,
    y0: float = 0.0,
) -> Density:
    """The sinusoidal feature ``sin`` of section 5.1 (2-D).

    rho = 1 + alpha1 sech^2(alpha2 Psi),  Psi = y - y0 - amplitude sin(2 pi (x - shift) / period).

    The defaults give the paper's Psi = y - 0.2 sin(2 pi (x + 0.5)).

    Parameters
    ----------
    alpha1 : float
        Height (> -1).
    alpha2 : float
        Sharpness.
    amplitude : float
        Amplitude of the sine curve the feature follows.
    period : float
        Its period in x.
    shift : float
        Its phase shift in x.
    y0 : float
        Its mean height.

    Returns
    -------
    Density
        For :func:`otmesh.solve`, PMA and the monitors; callable on coordinate arrays.

    Raises
    ------
    ValueError
        A non-finite value, alpha2 < 0 or period <= 0.

    Examples
    --------
    >>> import numpy as np, otmesh
    >>> rho = otmesh.densities.sinusoid(0.5, 0.5)
    >>> m = otmesh.solve(rho, n=17, bc=('periodic', 'neumann'))  # periodic in x only
    >>> m.converged
    True
    """
    a1 = _above_minus_one(alpha1, "alpha1")
    a2 = _checks.positive(alpha2, "alpha2", allow_zero=True)
    amp = _checks.finite(amplitude, "amplitude")
    per = _checks.positive(period, "period")
    sh = _checks.finite(shift, "shift")
    yy = _checks.finite(y0, "y0")
    return Density(
        _core.SinusoidDensity(a1, a2, amp, per, sh, yy),
        f"sinusoid(alpha1={a1:g}, alpha2={a2:g}, amplitude={amp:g})",
    )


def product(*factors) -> Density:
    """rho = rho_1 rho_2 ... (e.g. two orthogonal linear shocks, section 3.2.2).

    Each factor is a density or a callable; factors with a dimension must agree on it. A product
    of :func:`front` densities with normals along the axes is separable: its map is the 1-D
    equidistribution of each factor along its own axis.

    Parameters
    ----------
    *factors : Density or callable
        The factors (of the same dimension).

    Returns
    -------
    Density
        For :func:`otmesh.solve`, PMA and the monitors; callable on coordinate arrays.

    Raises
    ------
    TypeError
        No factors.
    ValueError
        Factors of different dimensions.

    Examples
    --------
    >>> rho = product(front(5, 20, (1, 0, 0), 0.5), front(3, 30, (0, 1, 0), 0.4))
    >>> round(float(rho(0.5, 0.4, 0.0)), 12)
    24.0
    """
    if not factors:
        raise TypeError("product needs at least one density")
    ds = [as_density(f) for f in factors]
    dims = {d.dim for d in ds if d.dim is not None}
    if len(dims) > 1:
        raise ValueError(f"product: the factors take different numbers of coordinates {sorted(dims)}")
    desc = ", ".join(d._description for d in ds)
    if any(isinstance(d, CallableDensity) for d in ds):
        dim = dims.pop() if dims else None

        def f(*c):
            out = ds[0](*c)
            for d in ds[1:]:
                out = out * d(*c)
            return out

        def g(*c):
            vals = [d(*c) for d in ds]
            grads = [d.gradient(*c) for d in ds]
            out = []
            for a in range(len(c)):
                total = np.zeros_like(vals[0])
                for i in range(len(ds)):
                    term = grads[i][a]
                    for j in range(len(ds)):
                        if j != i:
                            term = term * vals[j]
                    total = total + term
                out.append(total)
            return tuple(out)

        return CallableDensity(f, g, dim=dim, description=f"product({desc})")
    return Density(_core.ProductDensity([d._core for d in ds]), f"product({desc})")


def sampled(values, domain, periodic=False) -> Density:
    """A density given by samples on a uniform 2-D or 3-D grid.

    Parameters
    ----------
    values : array_like, shape (nx, ny) or (nx, ny, nz)
        rho at the grid nodes of ``domain`` including both ends (``indexing="ij"``): value
        ``[i, j]`` is at (x0 + i (x1 - x0)/(nx - 1), y0 + j (y1 - y0)/(ny - 1)). Finite and > 0.
    domain : ((x0, x1), (y0, y1)[, (z0, z1)])
        The box the samples cover; one interval per axis of ``values``.
    periodic : bool or tuple of bool
        Periodic axes wrap around (their last sample must equal the first).

    Notes
    -----
    Between samples rho is exp of the tensor-product cubic convolution (Keys, a = -1/2) of
    log(values): C1, third-order accurate, equal to the samples at the nodes and positive
    everywhere. Points outside a non-periodic box take the value at the nearest boundary point.

    Returns
    -------
    Density
        For :func:`otmesh.solve`, PMA and the monitors; callable on coordinate arrays.

    Raises
    ------
    TypeError
        Values that are not real numbers.
    ValueError
        Values not finite and > 0, or not matching the domain.

    Examples
    --------
    >>> import numpy as np
    >>> x, y, z = np.meshgrid(*(np.linspace(0, 1, 9),) * 3, indexing="ij")
    >>> rho = sampled(1 + x * y * z, ((0, 1), (0, 1), (0, 1)))
    >>> round(float(rho(0.5, 0.5, 0.5)), 6)
    1.125
    """
    arr = np.asarray(values)
    if arr.dtype.kind not in "fiu":
        raise TypeError(f"values must be real numbers, got dtype {arr.dtype}")
    arr = np.ascontiguousarray(arr, dtype=np.float64)
    if arr.ndim not in (2, 3) or min(arr.shape) < 3:
        raise ValueError(
            "values must be a 2-D or 3-D array of at least 3 samples per axis (3 x 3 or 3 x 3 x 3), "
            f"got shape {arr.shape}"
        )
    box = _checks.domain_box(domain)
    if len(box) != arr.ndim:
        raise ValueError(f"values have {arr.ndim} axes but the domain has {len(box)} intervals")
    coords = np.meshgrid(*(np.linspace(lo, hi, s) for (lo, hi), s in zip(box, arr.shape)), indexing="ij")
    _checks.report_bad_density(arr, coords, "sampled values")
    per = tuple(bool(p) for p in _checks.per_axis(periodic, "periodic", arr.ndim))
    for a, p in enumerate(per):
        if p:
            first, last = np.take(arr, 0, axis=a), np.take(arr, -1, axis=a)
            if not np.allclose(first, last, rtol=1e-12, atol=0):
                raise ValueError(f"periodic in {_checks.AXIS_NAMES[a]}: the last samples must repeat the first")
    return Density(
        _core.SampledDensity(arr, [b[0] for b in box], [b[1] for b in box], list(per)),
        f"sampled(shape={arr.shape})",
    )


def _arity(f) -> int | None:
    """The number of coordinates f takes (2 or 3), or None when its signature does not say."""
    try:
        sig = inspect.signature(f)
    except (TypeError, ValueError):
        return None
    required, optional = 0, 0
    for p in sig.parameters.values():
        if p.kind is p.VAR_POSITIONAL:
            return None
        if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD):
            if p.default is p.empty:
                required += 1
            else:
                optional += 1
    if required in (2, 3):
        return required
    if required < 2 <= required + optional:
        return None
    return required


class CallableDensity(Density):
    """A density from a Python callable ``f(x, y)`` or ``f(x, y, z)`` evaluated on whole 1-D arrays.

    The gradient comes from ``gradient(x, y[, z]) -> (rho_x, rho_y[, rho_z])`` if given, else from
    central differences (step 6e-6 (L + |x|), L the extent of the points asked for at once, so
    a whole grid's extent, or 1 for a single point), in the same single call of ``f`` on a stacked
    array. The dimension is ``dim`` if given, else the number of arguments ``f`` takes.

    Parameters
    ----------
    f : callable
        rho(x, y[, z]) on coordinate arrays (vectorised).
    gradient : callable, optional
        Its gradient as a tuple of arrays; default central differences.
    dim : int, optional
        The dimension (default: from the number of arguments of f).
    description : str
        What ``repr`` shows.

    Raises
    ------
    TypeError
        f or gradient not callable.

    Examples
    --------
    >>> import numpy as np, otmesh
    >>> rho = otmesh.densities.from_callable(lambda x, y: 1 + x**2)
    >>> type(rho).__name__, float(rho(2.0, 0.0))
    ('CallableDensity', 5.0)
    """

    def __init__(self, f: Callable, gradient: Callable | None = None, dim: int | None = None, description: str = ""):
        if not callable(f):
            raise TypeError(f"density must be callable or an otmesh density, got {type(f).__name__}")
        if gradient is not None and not callable(gradient):
            raise TypeError("gradient must be callable")
        arity = _arity(f) if dim is None else int(dim)
        if arity is not None and arity not in (2, 3):
            raise TypeError(
                f"a density callable takes 2 coordinates f(x, y) or 3 f(x, y, z); "
                f"{getattr(f, '__name__', 'it')} takes {arity}"
            )
        self._f = f
        self._g = gradient
        self._arity = arity
        name = getattr(f, "__name__", type(f).__name__)
        self._cores: dict = {}
        super().__init__(None, description or f"callable({name})")
        self._compiled = None

    @property
    def dim(self) -> int | None:
        """The dimension the callable takes (None: inferred from the solve).

        Examples
        --------
        >>> import numpy as np, otmesh
        >>> otmesh.densities.from_callable(lambda x, y: 1 + x**2).dim
        2
        """
        return self._arity

    def core_for(self, dim: int):
        """The compiled density for points of ``dim`` coordinates (TypeError if f takes another number).

        Parameters
        ----------
        dim : int
            2 or 3.

        Returns
        -------
        object
            The compiled density, which calls f in batches.

        Raises
        ------
        TypeError
            f takes a different number of coordinates.

        Examples
        --------
        >>> import numpy as np, otmesh
        >>> rho = otmesh.densities.from_callable(lambda x, y: 1 + x**2)
        >>> rho.core_for(2) is not None
        True
        """
        if self._arity is not None and self._arity != dim:
            names = ", ".join(_checks.AXIS_NAMES[: self._arity])
            raise TypeError(
                f"the density callable takes {self._arity} coordinates ({names}) but the domain has {dim} axes"
            )
        if dim not in self._cores:
            self._cores[dim] = _core.CallableDensity(self._batch, dim)
        return self._cores[dim]

    @property
    def _core(self):
        return self.core_for(self._arity or 2)

    def _values(self, coords):
        rho = _checks.density_values(self._f(*coords), coords[0].shape, "density callable")
        _checks.report_bad_density(rho, coords, "density")
        return rho

    def _batch(self, points: np.ndarray, want_gradient: bool):
        coords = tuple(np.ascontiguousarray(points[:, a]) for a in range(points.shape[1]))
        if not want_gradient:
            return self._values(coords)
        d = len(coords)
        if self._g is not None:
            rho = self._values(coords)
            g = self._g(*coords)
            if not isinstance(g, (tuple, list)) or len(g) != d:
                raise ValueError(f"gradient callable must return {d} arrays, one per coordinate")
            grads = [_checks.density_values(v, coords[0].shape, "gradient callable") for v in g]
            if not all(np.isfinite(v).all() for v in grads):
                raise ValueError("gradient callable returned non-finite values")
            return rho, np.ascontiguousarray(np.stack(grads, axis=-1))
        n = coords[0].size
        # the step scales with the extent of the batch (the solver evaluates a whole grid at
        # once), so that the differences do not depend on the units of the coordinates
        extent = max(float(np.ptp(c)) for c in coords) if n > 1 else 0.0
        unit = extent if extent > 0.0 else 1.0
        hs = [6e-6 * (unit + np.abs(c)) for c in coords]
        # one call on 2d + 1 blocks: the points, then each shifted by +h and by -h along one axis
        stacked = []
        for c, (coord, h) in enumerate(zip(coords, hs)):
            blocks = [coord]
            blocks += [coord + h if axis == c else coord for axis in range(d)]
            blocks += [coord - h if axis == c else coord for axis in range(d)]
            stacked.append(np.concatenate(blocks))
        r = self._values(tuple(stacked))
        rho = np.ascontiguousarray(r[:n])
        grad = np.empty((n, d))
        for a in range(d):
            plus, minus = r[(1 + a) * n : (2 + a) * n], r[(1 + d + a) * n : (2 + d + a) * n]
            grad[:, a] = (plus - minus) / (2 * hs[a])
        return rho, grad

    def __call__(self, *coords) -> np.ndarray:
        arrays = np.broadcast_arrays(*(np.asarray(c, dtype=np.float64) for c in coords))
        flat = tuple(np.ascontiguousarray(a.ravel()) for a in arrays)
        return self._values(flat).reshape(arrays[0].shape)

    def gradient(self, *coords):
        arrays = np.broadcast_arrays(*(np.asarray(c, dtype=np.float64) for c in coords))
        pts = np.ascontiguousarray(np.stack([a.ravel() for a in arrays], axis=-1))
        _, g = self._batch(pts, True)
        return tuple(np.ascontiguousarray(g[:, a]).reshape(arrays[0].shape) for a in range(pts.shape[1]))


def from_callable(f: Callable, gradient: Callable | None = None, dim: int | None = None) -> Density:
    """Wrap ``f(x, y)`` or ``f(x, y, z)`` (and optionally its gradient) as a density.

    Parameters
    ----------
    f : callable
        rho(x, y[, z]) on coordinate arrays, vectorised, finite and > 0.
    gradient : callable, optional
        Its gradient (a tuple of arrays); default central differences.
    dim : int, optional
        The dimension (default from the number of arguments of f).

    Returns
    -------
    Density
        For :func:`otmesh.solve`, PMA and the monitors; callable on coordinate arrays.

    Examples
    --------
    >>> import numpy as np
    >>> rho = from_callable(lambda x, y, z: 1 + np.exp(-(x**2 + y**2 + z**2)))
    >>> rho.dim, float(rho(0.0, 0.0, 0.0))
    (3, 2.0)
    """
    return CallableDensity(f, gradient, dim)


def as_density(obj) -> Density:
    """An otmesh density for ``obj`` (a density, or a callable f(x, y) / f(x, y, z)).

    Parameters
    ----------
    obj : Density or callable
        A density, or rho(x, y[, z]) on arrays.

    Returns
    -------
    Density
        For :func:`otmesh.solve`, PMA and the monitors; callable on coordinate arrays.

    Raises
    ------
    TypeError
        obj is neither a density nor callable.

    Examples
    --------
    >>> import numpy as np, otmesh
    >>> rho = otmesh.densities.as_density(lambda x, y: 2 + 0 * x)  # a callable becomes a Density
    >>> float(rho(0.3, 0.4))
    2.0
    """
    if isinstance(obj, Density):
        return obj
    if callable(obj):
        return CallableDensity(obj)
    raise TypeError(
        f"rho must be an otmesh density or a callable rho(x, y) / rho(x, y, z) -> array, got {type(obj).__name__}"
    )
