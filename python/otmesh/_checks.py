"""Validation of what users pass, with the messages they read (before any C++ runs)."""

from __future__ import annotations

import numbers
from typing import Sequence

import numpy as np

BOUNDARY_NAMES = ("neumann", "periodic")


def choice(value, name: str, options: Sequence[str]) -> str:
    """Return ``value`` if it is one of ``options`` (case-insensitive), else raise ValueError."""
    if not isinstance(value, str) or value.lower() not in options:
        raise ValueError(f"{name} {value!r} not recognised; choose from {list(options)}")
    return value.lower()


def pair(value, name: str, kind=None):
    """A scalar or a pair -> a pair."""
    if isinstance(value, (str, numbers.Number)) or np.ndim(value) == 0:
        return (value, value)
    items = tuple(value)
    if len(items) != 2:
        raise ValueError(f"{name} must be one value or a pair, got {len(items)} values")
    return items


def node_counts(n) -> tuple[int, int]:
    """n as an int or a pair of ints >= 3."""
    out = []
    for v in pair(n, "n"):
        if isinstance(v, bool) or not isinstance(v, numbers.Integral):
            raise TypeError(f"n must be an int or a pair of ints, got {v!r}")
        if int(v) < 3:
            raise ValueError(f"n must be at least 3 nodes per axis, got {int(v)}")
        out.append(int(v))
    return out[0], out[1]


def boundaries(bc) -> tuple[str, str]:
    return tuple(choice(b, "bc", BOUNDARY_NAMES) for b in pair(bc, "bc"))  # type: ignore[return-value]


def domain_box(domain) -> tuple[tuple[float, float], tuple[float, float]]:
    """((x0, x1), (y0, y1)) with finite ends and positive widths."""
    try:
        (x0, x1), (y0, y1) = domain
        box = ((float(x0), float(x1)), (float(y0), float(y1)))
    except (TypeError, ValueError):
        raise ValueError(f"domain must be ((x0, x1), (y0, y1)), got {domain!r}") from None
    for axis, (lo, hi) in zip("xy", box):
        if not (np.isfinite(lo) and np.isfinite(hi)):
            raise ValueError(f"domain {axis}-interval must be finite, got ({lo}, {hi})")
        if not hi > lo:
            raise ValueError(f"domain {axis}-interval has zero or negative width: ({lo}, {hi})")
    return box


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


def density_values(values, shape, what: str = "density") -> np.ndarray:
    """Check that a callable's result is a real array of ``shape`` with finite positive values."""
    arr = np.asarray(values)
    if arr.dtype.kind not in "fiu":
        raise TypeError(f"{what} returned dtype {arr.dtype}; it must return real (float) values")
    if arr.shape != tuple(shape):
        raise ValueError(f"{what} returned shape {arr.shape}, expected {tuple(shape)}")
    arr = np.ascontiguousarray(arr, dtype=np.float64)
    return arr


def report_bad_density(rho: np.ndarray, x: np.ndarray, y: np.ndarray, what: str = "density"):
    """Raise ValueError saying how many values are not finite and positive, and where."""
    bad = ~(np.isfinite(rho) & (rho > 0))
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        kinds = []
        for label, mask in (
            ("NaN", np.isnan(rho)),
            ("infinite", np.isinf(rho)),
            ("zero", rho == 0),
            ("negative", rho < 0),
        ):
            c = int(np.count_nonzero(mask))
            if c:
                kinds.append(f"{c} {label}")
        raise ValueError(
            f"{what} must be finite and > 0 wherever the solver evaluates it: "
            f"{int(bad.sum())} of {rho.size} values are not ({', '.join(kinds)}); "
            f"first at (x, y) = ({x.flat[k]:.6g}, {y.flat[k]:.6g}) with value {rho.flat[k]!r}"
        )
