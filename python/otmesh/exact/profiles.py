"""Densities of one variable, rho(s) > 0, for the exact solutions of :mod:`otmesh.exact`.

A profile is the radial density rho(R) of section 4 or a factor rho1(x'), rho2(y') of the
separable linear features of section 3. The built-in ones run in C++; any vectorised Python
function of one array works too (:func:`from_callable`).
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from .. import _checks
from .._core import CallableProfile, PeriodicSechProfile, SechProfile

__all__ = ["Profile", "rho_sech", "periodic_shock", "from_callable", "as_profile"]


class Profile:
    """A density of one variable, callable on arrays: ``rho(s)``.

    Wraps the compiled profile used by the exact solvers. ``period`` is set for periodic
    profiles (needed by :func:`otmesh.exact.linear_features`), ``params`` for the built-ins.

    Parameters
    ----------
    core : object
        The compiled profile.
    description : str
        What ``repr`` shows.
    period : float, optional
        The period, for periodic profiles.
    params : dict, optional
        The parameters it was made with.

    Examples
    --------
    >>> from otmesh.exact import rho_sech
    >>> p = rho_sech(10, 100)
    >>> float(p(0.0))
    11.0
    """

    def __init__(self, core, description: str, period: float | None = None, params=None):
        self._core = core
        self.description = description
        self.period = period
        self.params = dict(params or {})

    def __call__(self, s) -> np.ndarray:
        a = np.asarray(s, dtype=np.float64)
        out = self._core.evaluate(np.ascontiguousarray(a.ravel()))
        return out.reshape(a.shape)

    def __repr__(self) -> str:
        return f"<otmesh profile {self.description}>"


def _above_minus_one(value, name):
    v = _checks.finite(value, name)
    if not v > -1:
        raise ValueError(f"{name} must be > -1 so that rho = 1 + {name} sech^2(...) > 0, got {v}")
    return v


def rho_sech(alpha1: float, alpha2: float, a: float = 0.0) -> Profile:
    """The radial density ``rho_sech`` of section 4.3: rho(R) = 1 + alpha1 sech^2(alpha2 (R^2 - a^2)).

    Parameters
    ----------
    alpha1 : float
        Height of the feature (> -1).
    alpha2 : float
        Sharpness (>= 0).
    a : float
        Radius of the ring (>= 0); a = 0 is the blow-up feature of section 4.3.1.

    Returns
    -------
    Profile
        The profile.

    Raises
    ------
    ValueError
        alpha1 <= -1, alpha2 or a negative.

    Examples
    --------
    >>> float(rho_sech(10, 200, 0.25)(0.25))
    11.0
    """
    a1 = _above_minus_one(alpha1, "alpha1")
    a2 = _checks.positive(alpha2, "alpha2", allow_zero=True)
    aa = _checks.positive(a, "a", allow_zero=True)
    return Profile(
        SechProfile(a1, a2, aa),
        f"rho_sech(alpha1={a1:g}, alpha2={a2:g}, a={aa:g})",
        params={"alpha1": a1, "alpha2": a2, "a": aa},
    )


def periodic_shock(
    amplitude: float, alpha: float | None = None, period: float = 1 / math.sqrt(2), offset: float = 0.0
) -> Profile:
    """The periodic shock factor of ``ldf`` (section 3.2).

    rho(s) = 1 + amplitude * sum_k sech^2(alpha (s / period - offset - k)), summed over all
    integers k (terms below 1e-17 dropped), so rho has the given period in s.

    Parameters
    ----------
    amplitude : float
        Height of the shock (> -1); rho = 1 + amplitude on it.
    alpha : float, optional
        Sharpness (> 0); defaults to ``amplitude`` as in the paper's example 1.
    period : float
        Period in s. For a feature along the lattice direction (p, q) of the unit periodic square,
        x' = x . e1 has period 1 / sqrt(p^2 + q^2) (1/sqrt(2) for (1, 1), the default).
    offset : float
        Position of the shock, in periods.

    Returns
    -------
    Profile
        The profile.

    Raises
    ------
    ValueError
        A non-finite value, alpha or period <= 0.

    Examples
    --------
    The paper's example 1 (rho1 = 1 + 50 sum sech^2(50 (sqrt(2) x' - n))):

    >>> rho1 = periodic_shock(50)
    >>> round(float(rho1(0.0)), 12)
    51.0
    """
    amp = _above_minus_one(amplitude, "amplitude")
    al = _checks.positive(amp if alpha is None else alpha, "alpha")
    per = _checks.positive(period, "period")
    off = _checks.finite(offset, "offset")
    return Profile(
        PeriodicSechProfile(amp, al, per, off),
        f"periodic_shock(amplitude={amp:g}, alpha={al:g}, period={per:g}, offset={off:g})",
        period=per,
        params={"amplitude": amp, "alpha": al, "period": per, "offset": off},
    )


def from_callable(f: Callable, period: float | None = None, description: str = "") -> Profile:
    """A profile from a vectorised Python function ``f(s) -> rho`` (arrays in, arrays out).

    The values are checked on every call: an array of the same length, finite and > 0, else a
    ValueError naming how many values are bad and the first of them. Exceptions raised by ``f``
    come back out unchanged.

    Parameters
    ----------
    f : callable
        rho(s) on arrays, finite and > 0.
    period : float, optional
        Its period (checked), for linear features.
    description : str
        What ``repr`` shows.

    Returns
    -------
    Profile
        The profile.

    Raises
    ------
    TypeError
        f not callable.
    ValueError
        f returns the wrong shape, non-positive values, or is not periodic with ``period``.

    Examples
    --------
    >>> import numpy as np
    >>> from otmesh.exact import from_callable
    >>> p = from_callable(lambda s: 2 + np.cos(2 * np.pi * s), period=1.0)
    >>> float(p(0.0))
    3.0
    """
    if not callable(f):
        raise TypeError(f"a profile must be callable, got {type(f).__name__}")

    def checked(s: np.ndarray) -> np.ndarray:
        out = np.asarray(f(s), dtype=np.float64)
        if out.shape != s.shape:
            out = np.broadcast_to(out, s.shape) if out.ndim == 0 else out
            if out.shape != s.shape:
                raise ValueError(f"profile returned shape {out.shape} for input of shape {s.shape}")
        bad = ~(np.isfinite(out) & (out > 0))
        if bad.any():
            i = int(np.argmax(bad))
            raise ValueError(
                f"rho must be finite and > 0: {int(bad.sum())} of {out.size} values are not, "
                f"first rho({s[i]:.17g}) = {out[i]!r}"
            )
        return np.ascontiguousarray(out, dtype=np.float64)

    per = None if period is None else _checks.positive(period, "period")
    return Profile(CallableProfile(checked), description or getattr(f, "__name__", "callable"), period=per)


def as_profile(obj, period: float | None = None) -> Profile:
    """A :class:`Profile` from a profile, a positive number (a constant) or a callable.

    Parameters
    ----------
    obj : Profile or callable
        A profile, or rho(s) on arrays.
    period : float, optional
        The period of a callable.

    Returns
    -------
    Profile
        The profile.

    Raises
    ------
    TypeError
        obj is neither a profile, a positive number nor callable.

    Examples
    --------
    >>> from otmesh.exact import as_profile
    >>> as_profile(lambda s: 1 + 0 * s)
    <otmesh profile <lambda>>
    """
    if isinstance(obj, Profile):
        return obj
    if isinstance(obj, (int, float)) and not isinstance(obj, bool):
        v = _checks.positive(obj, "rho")
        return from_callable(lambda s: np.full(s.shape, v), period=period, description=f"constant({v:g})")
    if callable(obj):
        return from_callable(obj, period=period)
    raise TypeError(f"expected a profile, a positive number or a callable rho(s), got {type(obj).__name__}")
