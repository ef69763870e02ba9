"""Densities (monitor functions) rho(x, y) > 0.

The built-in families of the paper are evaluated in C++ with no Python in the loop:

- :func:`ring` (and :func:`blowup`): ``rho_sech``, 1 + alpha1 sech^2(alpha2 (R^2 - a^2));
- :func:`linear_shock`: the periodic linear shocks of section 3.2 (``ldf``);
- :func:`front`: a single planar front 1 + alpha sech^2(beta (n.x - c));
- :func:`product`: rho1 * rho2 (two orthogonal shocks, section 3.2.2);
- :func:`sinusoid`: the sinusoidal feature ``sin`` of section 5.1;
- :func:`sampled`: values on a grid, interpolated by bicubic convolution of log(rho);
- :func:`constant`.

Any Python callable ``rho(x, y) -> array`` works too (:func:`from_callable`); it is evaluated
on whole arrays, once per residual evaluation of the solver, never point by point.
"""

from __future__ import annotations

import numbers
from typing import Callable, Optional

import numpy as np

from . import _checks
from . import _core

__all__ = [
    "Density",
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
    """A density rho(x, y) > 0.

    Call it on arrays of any (equal, or broadcastable) shape: ``rho(x, y)`` returns a float64
    array of the broadcast shape; :meth:`gradient` returns (d rho/dx, d rho/dy).
    """

    def __init__(self, core, description: str):
        self._core = core
        self._description = description

    def __call__(self, x, y) -> np.ndarray:
        xb, yb = np.broadcast_arrays(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
        xf = np.ascontiguousarray(xb.ravel())
        yf = np.ascontiguousarray(yb.ravel())
        return self._core.evaluate(xf, yf, False).reshape(xb.shape)

    def gradient(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """(d rho/dx, d rho/dy) at the points."""
        xb, yb = np.broadcast_arrays(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
        _, gx, gy = self._core.evaluate(
            np.ascontiguousarray(xb.ravel()), np.ascontiguousarray(yb.ravel()), True
        )
        return gx.reshape(xb.shape), gy.reshape(xb.shape)

    def __mul__(self, other: "Density") -> "Density":
        return product(self, other)

    def __repr__(self) -> str:
        return f"<otmesh density {self._description}>"


def _pt(value, name):
    try:
        a, b = value
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a pair (x, y), got {value!r}") from None
    return _checks.finite(a, name), _checks.finite(b, name)


def _above_minus_one(value, name):
    v = _checks.finite(value, name)
    if not v > -1:
        raise ValueError(f"{name} must be > -1 so that rho = 1 + {name} sech^2(...) > 0, got {v}")
    return v


def constant(value: float = 1.0) -> Density:
    """rho = value everywhere (the optimal map is the identity)."""
    v = _checks.positive(value, "value")
    return Density(_core.ConstantDensity(v), f"constant({v})")


def ring(alpha1: float, alpha2: float, a: float = 0.0, centre=(0.0, 0.0)) -> Density:
    """The ring / blow-up density ``rho_sech`` of the paper (section 4.2).

    rho = 1 + alpha1 sech^2(alpha2 (R^2 - a^2)),  R = |x - centre|.

    Parameters
    ----------
    alpha1 : float
        Height of the feature (> -1); rho is 1 + alpha1 on it.
    alpha2 : float
        Sharpness (>= 0); the width is about 1 / (alpha2 a) for a > 0, 1 / sqrt(alpha2) for a = 0.
    a : float
        Radius of the ring (>= 0); a = 0 is the blow-up (point) feature.
    centre : (float, float)
        Centre of the feature.

    Examples
    --------
    >>> rho = ring(alpha1=10, alpha2=200, a=0.25)
    >>> float(rho(0.25, 0.0))
    11.0
    """
    a1 = _above_minus_one(alpha1, "alpha1")
    a2 = _checks.positive(alpha2, "alpha2", allow_zero=True)
    aa = _checks.positive(a, "a", allow_zero=True)
    cx, cy = _pt(centre, "centre")
    return Density(
        _core.RingDensity(a1, a2, aa, cx, cy),
        f"ring(alpha1={a1:g}, alpha2={a2:g}, a={aa:g}, centre=({cx:g}, {cy:g}))",
    )


def blowup(alpha1: float, alpha2: float, centre=(0.0, 0.0)) -> Density:
    """The blow-up density: :func:`ring` with a = 0 (section 4.2.1)."""
    return ring(alpha1, alpha2, 0.0, centre)


def _lattice_direction(direction):
    try:
        p, q = direction
    except (TypeError, ValueError):
        raise ValueError(f"direction must be a pair (p, q), got {direction!r}") from None
    for v in (p, q):
        if isinstance(v, bool) or not (
            isinstance(v, numbers.Integral) or (isinstance(v, float) and float(v).is_integer())
        ):
            raise ValueError(
                f"direction {tuple(direction)!r} is not a lattice direction: a periodic shock on the "
                "periodic square needs integer (p, q), e.g. (1, 1), (1, 0), (1, -1), (2, 1)"
            )
    p, q = int(p), int(q)
    if p == 0 and q == 0:
        raise ValueError("direction must not be (0, 0)")
    return p, q


def linear_shock(
    alpha: float,
    beta: Optional[float] = None,
    direction=(1, 1),
    offset: float = 0.0,
    period=(1.0, 1.0),
) -> Density:
    """The periodic linear shock ``ldf`` of section 3.2.

    rho = 1 + alpha sum_k sech^2(beta (s - offset - k)),  s = p x / Lx + q y / Ly,

    summed over all periodic images k (truncated below 1e-17). With the default unit periods and
    direction (1, 1) this is the paper's example 1 (alpha = beta = 50): s = sqrt(2) x'.

    Parameters
    ----------
    alpha : float
        Height (> -1).
    beta : float, optional
        Sharpness (> 0); defaults to alpha, as in the paper.
    direction : (int, int)
        Lattice direction (p, q) of the shock's normal; integers so that rho is periodic.
    offset : float
        Shift of the shock in s.
    period : (float, float)
        Periods (Lx, Ly) of the domain.
    """
    al = _above_minus_one(alpha, "alpha")
    be = _checks.positive(al if beta is None else beta, "beta")
    p, q = _lattice_direction(direction)
    lx, ly = (_checks.positive(v, "period") for v in _checks.pair(period, "period"))
    off = _checks.finite(offset, "offset")
    return Density(
        _core.FrontDensity(al, be, p / lx, q / ly, off, True),
        f"linear_shock(alpha={al:g}, beta={be:g}, direction=({p}, {q}))",
    )


def front(alpha: float, beta: float, normal=(1.0, 0.0), offset: float = 0.0) -> Density:
    """A single planar front rho = 1 + alpha sech^2(beta (n.x - offset)), n = normal / |normal|.

    Not periodic; on the unit square with normal (1, 0) and offset 1/2 its mesh is the exact
    1-D map x + (alpha/beta)(tanh(beta(x - 1/2)) + tanh(beta/2)) = theta xi.
    """
    al = _above_minus_one(alpha, "alpha")
    be = _checks.positive(beta, "beta")
    nx, ny = _pt(normal, "normal")
    norm = float(np.hypot(nx, ny))
    if norm == 0:
        raise ValueError("normal must not be (0, 0)")
    off = _checks.finite(offset, "offset")
    return Density(
        _core.FrontDensity(al, be, nx / norm, ny / norm, off, False),
        f"front(alpha={al:g}, beta={be:g}, normal=({nx:g}, {ny:g}), offset={off:g})",
    )


def sinusoid(
    alpha1: float,
    alpha2: float,
    amplitude: float = 0.2,
    period: float = 1.0,
    shift: float = -0.5,
    y0: float = 0.0,
) -> Density:
    """The sinusoidal feature ``sin`` of section 5.1.

    rho = 1 + alpha1 sech^2(alpha2 Psi),  Psi = y - y0 - amplitude sin(2 pi (x - shift) / period).

    The defaults give the paper's Psi = y - 0.2 sin(2 pi (x + 0.5)).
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


def product(first, second) -> Density:
    """rho = first * second (e.g. two orthogonal linear shocks, section 3.2.2)."""
    d1, d2 = as_density(first), as_density(second)
    if isinstance(d1, CallableDensity) or isinstance(d2, CallableDensity):
        def f(x, y):
            return d1(x, y) * d2(x, y)

        def g(x, y):
            r1, r2 = d1(x, y), d2(x, y)
            g1, g2 = d1.gradient(x, y), d2.gradient(x, y)
            return g1[0] * r2 + r1 * g2[0], g1[1] * r2 + r1 * g2[1]

        return CallableDensity(f, g, description=f"product({d1!r}, {d2!r})")
    return Density(_core.ProductDensity(d1._core, d2._core), f"product({d1._description}, {d2._description})")


def sampled(values, domain, periodic=False) -> Density:
    """A density given by samples on a uniform grid.

    Parameters
    ----------
    values : array_like, shape (nx, ny)
        rho at the grid nodes of ``domain`` including both ends (``indexing="ij"``): value
        ``[i, j]`` is at (x0 + i (x1 - x0)/(nx - 1), y0 + j (y1 - y0)/(ny - 1)). Finite and > 0.
    domain : ((x0, x1), (y0, y1))
        The box the samples cover.
    periodic : bool or (bool, bool)
        Periodic axes wrap around (their last sample must equal the first).

    Notes
    -----
    Between samples rho is exp of the bicubic convolution (Keys, a = -1/2) of log(values): C1,
    third-order accurate, equal to the samples at the nodes and positive everywhere. Points
    outside a non-periodic box take the value at the nearest boundary point.
    """
    arr = np.asarray(values)
    if arr.dtype.kind not in "fiu":
        raise TypeError(f"values must be real numbers, got dtype {arr.dtype}")
    arr = np.ascontiguousarray(arr, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[0] < 3 or arr.shape[1] < 3:
        raise ValueError(f"values must be a 2-D array of at least 3 x 3 samples, got shape {arr.shape}")
    (x0, x1), (y0, y1) = _checks.domain_box(domain)
    xs = np.linspace(x0, x1, arr.shape[0])[:, None] + 0 * arr
    ys = np.linspace(y0, y1, arr.shape[1])[None, :] + 0 * arr
    _checks.report_bad_density(arr, xs, ys, "sampled values")
    px, py = (bool(p) for p in _checks.pair(periodic, "periodic"))
    if px and not np.allclose(arr[0], arr[-1], rtol=1e-12, atol=0):
        raise ValueError("periodic in x: the last row of values must repeat the first")
    if py and not np.allclose(arr[:, 0], arr[:, -1], rtol=1e-12, atol=0):
        raise ValueError("periodic in y: the last column of values must repeat the first")
    return Density(
        _core.SampledDensity(arr, x0, x1, y0, y1, px, py), f"sampled(shape={arr.shape})"
    )


class CallableDensity(Density):
    """A density from a Python callable ``f(x, y) -> rho`` evaluated on whole 1-D arrays.

    The gradient comes from ``gradient(x, y) -> (rho_x, rho_y)`` if given, else from central
    differences (step 6e-6 (1 + |x|)), in the same single call of ``f`` on a stacked array.
    """

    def __init__(self, f: Callable, gradient: Optional[Callable] = None, description: str = ""):
        if not callable(f):
            raise TypeError(f"density must be callable or an otmesh density, got {type(f).__name__}")
        if gradient is not None and not callable(gradient):
            raise TypeError("gradient must be callable")
        self._f = f
        self._g = gradient
        name = getattr(f, "__name__", type(f).__name__)
        super().__init__(_core.CallableDensity(self._batch), description or f"callable({name})")

    def _values(self, x, y):
        rho = _checks.density_values(self._f(x, y), x.shape, "density callable")
        _checks.report_bad_density(rho, x, y, "density")
        return rho

    def _batch(self, x: np.ndarray, y: np.ndarray, want_gradient: bool):
        if not want_gradient:
            return self._values(x, y)
        if self._g is not None:
            rho = self._values(x, y)
            gx, gy = self._g(x, y)
            gx = _checks.density_values(gx, x.shape, "gradient callable")
            gy = _checks.density_values(gy, x.shape, "gradient callable")
            if not (np.isfinite(gx).all() and np.isfinite(gy).all()):
                raise ValueError("gradient callable returned non-finite values")
            return rho, gx, gy
        n = x.size
        hx = 6e-6 * (1.0 + np.abs(x))
        hy = 6e-6 * (1.0 + np.abs(y))
        xs = np.concatenate([x, x + hx, x - hx, x, x])
        ys = np.concatenate([y, y, y, y + hy, y - hy])
        r = self._values(xs, ys)
        rho = np.ascontiguousarray(r[:n])
        gx = (r[n : 2 * n] - r[2 * n : 3 * n]) / (2 * hx)
        gy = (r[3 * n : 4 * n] - r[4 * n :]) / (2 * hy)
        return rho, np.ascontiguousarray(gx), np.ascontiguousarray(gy)

    def __call__(self, x, y) -> np.ndarray:
        xb, yb = np.broadcast_arrays(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
        return self._values(np.ascontiguousarray(xb.ravel()), np.ascontiguousarray(yb.ravel())).reshape(xb.shape)

    def gradient(self, x, y):
        xb, yb = np.broadcast_arrays(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
        _, gx, gy = self._batch(np.ascontiguousarray(xb.ravel()), np.ascontiguousarray(yb.ravel()), True)
        return gx.reshape(xb.shape), gy.reshape(xb.shape)


def from_callable(f: Callable, gradient: Optional[Callable] = None) -> Density:
    """Wrap ``f(x, y) -> rho`` (and optionally its gradient) as a density."""
    return CallableDensity(f, gradient)


def as_density(obj) -> Density:
    """An otmesh density for ``obj`` (a density, or a callable f(x, y))."""
    if isinstance(obj, Density):
        return obj
    if callable(obj):
        return CallableDensity(obj)
    raise TypeError(
        f"rho must be an otmesh density or a callable rho(x, y) -> array, got {type(obj).__name__}"
    )
