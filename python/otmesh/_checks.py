"""Validation of what users pass, with the messages they read (before any C++ runs)."""

from __future__ import annotations

import numbers
from collections.abc import Sequence

import numpy as np

BOUNDARY_NAMES = ("neumann", "periodic")
AXIS_NAMES = ("x", "y", "z")


def choice(value, name: str, options: Sequence[str]) -> str:
    """Return ``value`` if it is one of ``options`` (case-insensitive), else raise ValueError."""
    if not isinstance(value, str) or value.lower() not in options:
        raise ValueError(f"{name} {value!r} not recognised; choose from {list(options)}")
    return value.lower()


def _items(value) -> tuple | None:
    """The items of a sequence argument, or None for a scalar."""
    if isinstance(value, (str, numbers.Number)) or np.ndim(value) == 0:
        return None
    return tuple(value)


def pair(value, name: str, kind=None):
    """A scalar or a pair -> a pair."""
    return per_axis(value, name, 2)


def per_axis(value, name: str, dim: int) -> tuple:
    """A scalar (the same for every axis) or exactly one value per axis -> a tuple of ``dim``."""
    items = _items(value)
    if items is None:
        return (value,) * dim
    if len(items) != dim:
        raise ValueError(
            f"{name} must be one value or one per axis ({dim} for a {dim}-D domain), got {len(items)} values"
        )
    return items


def domain_box(domain) -> tuple[tuple[float, float], ...]:
    """((x0, x1), (y0, y1)[, (z0, z1)]) with finite ends and positive widths; 2 or 3 axes."""
    try:
        box = tuple((float(lo), float(hi)) for lo, hi in domain)
    except (TypeError, ValueError):
        raise ValueError(
            f"domain must be ((x0, x1), (y0, y1)) or ((x0, x1), (y0, y1), (z0, z1)), got {domain!r}"
        ) from None
    if len(box) not in (2, 3):
        raise ValueError(f"domain must have 2 or 3 intervals (one per axis), got {len(box)}")
    for axis, (lo, hi) in zip(AXIS_NAMES, box):
        if not (np.isfinite(lo) and np.isfinite(hi)):
            raise ValueError(f"domain {axis}-interval must be finite, got ({lo}, {hi})")
        if not hi > lo:
            raise ValueError(f"domain {axis}-interval has zero or negative width: ({lo}, {hi})")
        width = hi - lo
        # The map's potential phi is of order width^2 and the cell measures of order width^d:
        # both must be ordinary doubles (the solver itself works on a box rescaled to width ~1).
        if not MIN_WIDTH <= width <= MAX_WIDTH:
            raise ValueError(
                f"domain {axis}-interval ({lo:g}, {hi:g}) has width {width:.3g}: otmesh takes widths in "
                f"[{MIN_WIDTH:g}, {MAX_WIDTH:g}] (phi ~ width^2 and cell volumes ~ width^3 must stay within "
                "double precision's range); rescale your coordinates"
            )
        # nodes must be distinct, with room to spare, in floating point
        if width < 1e-8 * max(abs(lo), abs(hi)):
            raise ValueError(
                f"domain {axis}-interval ({lo!r}, {hi!r}) is too narrow for its distance from the origin: "
                "its nodes would differ only in the last digits of a double; shift the coordinates"
            )
    return box


MIN_WIDTH, MAX_WIDTH = 1e-100, 1e100


def node_counts(n, dim: int = 2) -> tuple[int, ...]:
    """n as an int or one int >= 3 per axis."""
    items = _items(n)
    if items is not None and len(items) != dim:
        raise ValueError(f"n has {len(items)} values but the domain has {dim} axes; give one node count or {dim}")
    out = []
    for v in per_axis(n, "n", dim):
        if isinstance(v, bool) or not isinstance(v, numbers.Integral):
            raise TypeError(f"n must be an int or one int per axis, got {v!r}")
        if int(v) < 3:
            raise ValueError(f"n must be at least 3 nodes per axis, got {int(v)}")
        out.append(int(v))
    return tuple(out)


def boundaries(bc, dim: int = 2) -> tuple[str, ...]:
    """bc as one name or one per axis, each "neumann" or "periodic"."""
    return tuple(choice(b, "bc", BOUNDARY_NAMES) for b in per_axis(bc, "bc", dim))


def positive(value, name: str, allow_zero: bool = False) -> float:
    v = finite(value, name)
    if v < 0 or (v == 0 and not allow_zero):
        raise ValueError(f"{name} must be {'>= 0' if allow_zero else '> 0'}, got {v}")
    return v


def finite(value, name: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a real number, got {value!r}") from None
    if not np.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v}")
    return v


def integer(value, name: str, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an int, got {value!r}")
    if int(value) < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {int(value)}")
    return int(value)


def point(value, name: str, dim: int | None = None) -> tuple[float, ...]:
    """A point of 2 or 3 finite coordinates (exactly ``dim`` if given)."""
    items = _items(value)
    if items is None or len(items) not in (2, 3) or (dim is not None and len(items) != dim):
        want = f"{dim} coordinates" if dim else "2 or 3 coordinates"
        raise ValueError(f"{name} must be a point of {want}, got {value!r}")
    return tuple(finite(v, name) for v in items)


def density_values(values, shape, what: str = "density") -> np.ndarray:
    """Check that a callable's result is a real array of ``shape`` with finite positive values."""
    arr = np.asarray(values)
    if arr.dtype.kind not in "fiu":
        raise TypeError(f"{what} returned dtype {arr.dtype}; it must return real (float) values")
    if arr.shape != tuple(shape):
        raise ValueError(f"{what} returned shape {arr.shape}, expected {tuple(shape)}")
    return np.ascontiguousarray(arr, dtype=np.float64)


def report_bad_density(rho: np.ndarray, coords, what: str = "density"):
    """Raise ValueError saying how many values are not finite and positive, and where.

    ``coords`` are the coordinate arrays (x, y[, z]) of the points, each of rho's shape.
    """
    bad = ~(np.isfinite(rho) & (rho > 0))
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        kinds = []
        for label, mask in (
            ("NaN", np.isnan(rho)),
            ("infinite", np.isinf(rho)),  # of either sign (not also counted as negative)
            ("zero", rho == 0),
            ("negative", np.isfinite(rho) & (rho < 0)),
        ):
            c = int(np.count_nonzero(mask))
            if c:
                kinds.append(f"{c} {label}")
        names = ", ".join(AXIS_NAMES[: len(coords)])
        where = ", ".join(f"{np.asarray(c).flat[k]:.6g}" for c in coords)
        raise ValueError(
            f"{what} must be finite and > 0 wherever the solver evaluates it: "
            f"{int(bad.sum())} of {rho.size} values are not ({', '.join(kinds)}); "
            f"first at ({names}) = ({where}) with value {float(rho.flat[k])!r}"
        )
