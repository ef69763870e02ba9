"""The exact optimal-transport map for separable linear features (section 3 of the paper).

For rho(x) = rho1(x . e1) rho2(x . e2) on the doubly periodic unit square, with e1 = (p, q)/|(p, q)|
a lattice direction and e2 = (-q, p)/|(p, q)|, Monge-Ampere separates (`MAls`, `VSS`) and

    x' = x . e1 = R1^{-1}(theta1 xi . e1),   y' = x . e2 = R2^{-1}(theta2 xi . e2)   (`xstuff`, `ystuff`)

with R_i(s) = int_0^s rho_i and theta_i the mean of rho_i over its period (`theta1`). The Jacobian
is J = (theta1/rho1) e1 e1^T + (theta2/rho2) e2 e2^T (`jacex34`, `spotty1`), the metric
M = (theta2 rho1^2/theta1) e1 e1^T + (theta1 rho2^2/theta2) e2 e2^T (`jacex35c`, `spotty2`) and
Q_s = (theta1 rho2/(theta2 rho1) + theta2 rho1/(theta1 rho2))/2 (`cskew`).

R_i and R_i^{-1} come from the C++ cumulative integral (adaptive Chebyshev panels, a monotone
Newton inverse): exact to rounding, not a spline through samples.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from .. import _core
from .. import densities as _densities
from .profiles import Profile, as_profile

__all__ = ["LinearFeatures", "linear_features", "lattice_direction"]


def lattice_direction(direction) -> tuple[int, int]:
    """(p, q) as coprime integers; ValueError if it is not a lattice direction of the unit square.

    Parameters
    ----------
    direction : (int, int)
        Any integer direction (not (0, 0)).

    Returns
    -------
    (int, int)
        It divided by the gcd of its entries.

    Raises
    ------
    ValueError
        Not a pair of integers, or (0, 0).

    Examples
    --------
    >>> from otmesh.exact import lattice_direction
    >>> lattice_direction((2, 4))  # reduced to coprime integers
    (1, 2)
    """
    try:
        p, q = direction
    except (TypeError, ValueError):
        raise ValueError(f"direction must be a pair (p, q), got {direction!r}") from None
    out = []
    for v in (p, q):
        ok = not isinstance(v, bool) and (
            isinstance(v, numbers.Integral)
            or (isinstance(v, (float, np.floating)) and np.isfinite(v) and float(v).is_integer())
        )
        if not ok:
            raise ValueError(
                f"direction {tuple(direction)!r} is not a lattice direction of the periodic unit "
                "square: the separable solution needs integers (p, q) such as (1, 0), (1, 1), (2, -1)"
            )
        out.append(int(v))
    p, q = out
    if p == 0 and q == 0:
        raise ValueError("direction must not be (0, 0)")
    g = math.gcd(p, q)
    return p // g, q // g


class _Factor:
    """One factor rho_i of period L: its cumulative integral R_i and inverse, theta_i."""

    def __init__(self, profile: Profile, L: float, name: str):
        self.profile, self.L, self.name = profile, L, name
        self.cum = _core.Cumulative(profile._core, 1, L)
        self.theta = self.cum.total / L

    def R(self, s) -> np.ndarray:
        s = np.asarray(s, dtype=np.float64)
        k = np.floor(s / self.L)
        s0 = np.clip(s - k * self.L, 0.0, self.L)
        return k * self.theta * self.L + self.cum.value(np.ascontiguousarray(s0.ravel())).reshape(s.shape)

    def R_inv(self, v) -> np.ndarray:
        v = np.asarray(v, dtype=np.float64)
        P = self.theta * self.L  # R(s + L) = R(s) + theta L
        k = np.floor(v / P)
        v0 = np.clip(v - k * P, 0.0, P)
        return k * self.L + self.cum.inverse(np.ascontiguousarray(v0.ravel())).reshape(v.shape)


def _check_period(profile: Profile, L: float, name: str) -> None:
    """rho_i must be L-periodic (the images of the unit square's lattice along e_i)."""
    if profile.period is not None:
        m = L / profile.period
        if abs(m - round(m)) > 1e-9 * max(1.0, m) or round(m) < 1:
            raise ValueError(
                f"{name} has period {profile.period:.6g}, but along this direction it must repeat "
                f"every L = 1/|(p, q)| = {L:.6g} (period L/m for an integer m)"
            )
        return
    s = np.linspace(0.0, L, 97)
    a, b = profile(s), profile(s + L)
    if not np.allclose(a, b, rtol=1e-9, atol=0.0):
        i = int(np.argmax(np.abs(a - b) / np.abs(a)))
        raise ValueError(
            f"{name} is not periodic with period L = 1/|(p, q)| = {L:.6g}: "
            f"{name}({s[i]:.6g}) = {a[i]:.12g} but {name}({s[i] + L:.6g}) = {b[i]:.12g}"
        )


class LinearFeatures:
    """The exact map, Jacobian, metric and skewness for separable linear features.

    Build with :func:`linear_features`. Points xi, eta (computational) and x, y (physical) are
    arrays of any matching shape; the unit square is [0, 1]^2, periodic in both directions.

    Attributes
    ----------
    direction : (int, int)
        The lattice direction (p, q) of e1.
    e1, e2 : ndarray, shape (2,)
        e1 = (p, q)/|(p, q)|, e2 = (-q, p)/|(p, q)|.
    period : float
        L = 1/|(p, q)|, the period of x' = x . e1 and y' = x . e2 on the periodic square.
    theta1, theta2, theta : float
        Means of rho1 and rho2 over a period, and theta = theta1 theta2 (`theta1`).

    Parameters
    ----------
    rho1 : Profile or callable
        The profile across the first family of features.
    rho2 : Profile or callable or None
        Across the second family (None: 1).
    direction : (int, int)
        The lattice direction (p, q) of e1.

    Examples
    --------
    >>> from otmesh.exact import linear_features, periodic_shock
    >>> lf = linear_features(periodic_shock(50), direction=(1, 1))
    >>> lf  # doctest: +ELLIPSIS
    <LinearFeatures direction=(1, 1) rho1=periodic_shock(amplitude=50, ...) rho2=1 theta1=3 theta2=1>
    """

    def __init__(self, rho1: Profile, rho2: Profile | None, direction):
        p, q = lattice_direction(direction)
        self.direction = (p, q)
        norm = math.hypot(p, q)
        self.e1 = np.array([p, q], dtype=np.float64) / norm
        self.e2 = np.array([-q, p], dtype=np.float64) / norm
        self.period = L = 1.0 / norm
        self.rho1 = as_profile(rho1, period=None)
        self.rho2 = None if rho2 is None else as_profile(rho2, period=None)
        _check_period(self.rho1, L, "rho1")
        if self.rho2 is not None:
            _check_period(self.rho2, L, "rho2")
        self._f1 = _Factor(self.rho1, L, "rho1")
        self._f2 = None if self.rho2 is None else _Factor(self.rho2, L, "rho2")
        self.theta1 = self._f1.theta
        self.theta2 = 1.0 if self._f2 is None else self._f2.theta
        self.theta = self.theta1 * self.theta2

    # -- the 1-D functions -------------------------------------------------------------------
    def R1(self, s) -> np.ndarray:
        """R1(s) = int_0^s rho1 (any real s; R1(s + L) = R1(s) + theta1 L).

        Parameters
        ----------
        s : array_like
            Computational coordinate along e1.

        Returns
        -------
        numpy.ndarray
            The physical coordinate R1(s).

        Examples
        --------
        >>> from otmesh.exact import linear_features, periodic_shock
        >>> lf = linear_features(periodic_shock(50), direction=(1, 1))
        >>> round(float(lf.R1(0.1)), 6)
        0.807106
        """
        return self._f1.R(s)

    def R2(self, s) -> np.ndarray:
        """R2(s) = int_0^s rho2 (s itself when rho2 = 1).

        Parameters
        ----------
        s : array_like
            Computational coordinate along e2.

        Returns
        -------
        numpy.ndarray
            R2(s).

        Examples
        --------
        >>> from otmesh.exact import linear_features, periodic_shock
        >>> lf = linear_features(periodic_shock(50), direction=(1, 1))
        >>> round(float(lf.R2(0.1)), 6)  # rho2 = 1: the identity
        0.1
        """
        return np.asarray(s, dtype=np.float64) if self._f2 is None else self._f2.R(s)

    def R1_inv(self, v) -> np.ndarray:
        """The inverse of R1 (monotone, exact to rounding).

        Parameters
        ----------
        v : array_like
            Physical coordinate along e1.

        Returns
        -------
        numpy.ndarray
            s with R1(s) = v.

        Examples
        --------
        >>> from otmesh.exact import linear_features, periodic_shock
        >>> lf = linear_features(periodic_shock(50), direction=(1, 1))
        >>> round(float(lf.R1_inv(lf.R1(0.1))), 12)
        0.1
        """
        return self._f1.R_inv(v)

    def R2_inv(self, v) -> np.ndarray:
        """The inverse of R2.

        Parameters
        ----------
        v : array_like
            Physical coordinate along e2.

        Returns
        -------
        numpy.ndarray
            s with R2(s) = v.

        Examples
        --------
        >>> from otmesh.exact import linear_features, periodic_shock
        >>> lf = linear_features(periodic_shock(50), direction=(1, 1))
        >>> round(float(lf.R2_inv(0.1)), 12)
        0.1
        """
        return np.asarray(v, dtype=np.float64) if self._f2 is None else self._f2.R_inv(v)

    def _rho2(self, s) -> np.ndarray:
        s = np.asarray(s, dtype=np.float64)
        return np.ones_like(s) if self.rho2 is None else self.rho2(s)

    # -- the map and its geometry --------------------------------------------------------------
    def rotated(self, xi, eta):
        """(xi', eta') = (xi . e1, xi . e2).

        Parameters
        ----------
        xi, eta : array_like
            Computational coordinates.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            (x . e1, x . e2).

        Examples
        --------
        >>> from otmesh.exact import linear_features, periodic_shock
        >>> lf = linear_features(periodic_shock(50), direction=(1, 1))
        >>> [round(float(v), 6) for v in lf.rotated(0.1, 0.2)]  # (x . e1, x . e2)
        [0.212132, 0.070711]
        """
        xi, eta = np.broadcast_arrays(np.asarray(xi, dtype=np.float64), np.asarray(eta, dtype=np.float64))
        return xi * self.e1[0] + eta * self.e1[1], xi * self.e2[0] + eta * self.e2[1]

    def map(self, xi, eta):
        """The exact mesh map x(xi) (`xstuff`, `ystuff`): returns (x, y), same shape as xi, eta.

        Parameters
        ----------
        xi, eta : array_like
            Computational coordinates.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            x, y.

        Examples
        --------
        >>> from otmesh.exact import linear_features, periodic_shock
        >>> lf = linear_features(periodic_shock(50), direction=(1, 1))
        >>> [round(float(v), 6) for v in lf.map(0.1, 0.2)]
        [-0.036541, 0.063459]
        """
        s, t = self.rotated(xi, eta)
        xp = self.R1_inv(self.theta1 * s)
        yp = self.R2_inv(self.theta2 * t)
        return xp * self.e1[0] + yp * self.e2[0], xp * self.e1[1] + yp * self.e2[1]

    def mesh(self, n=60):
        """The image of the uniform n x n grid of nodes on [0, 1]^2 (``indexing="ij"``): (x, y).

        Parameters
        ----------
        n : int
            Nodes per axis.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            The exact nodes x, y, shape (n, n).

        Examples
        --------
        >>> from otmesh.exact import linear_features, periodic_shock
        >>> lf = linear_features(periodic_shock(50), direction=(1, 1))
        >>> x, y = lf.mesh(5)
        >>> x.shape
        (5, 5)
        """
        nx, ny = (n, n) if np.ndim(n) == 0 else n
        XI, ETA = np.meshgrid(np.linspace(0, 1, int(nx)), np.linspace(0, 1, int(ny)), indexing="ij")
        return self.map(XI, ETA)

    def rho(self, x, y) -> np.ndarray:
        """rho(x) = rho1(x . e1) rho2(x . e2) (`rhoc`).

        Parameters
        ----------
        x, y : array_like
            Physical coordinates.

        Returns
        -------
        numpy.ndarray
            rho1(x . e1) rho2(x . e2).

        Examples
        --------
        >>> from otmesh.exact import linear_features, periodic_shock
        >>> lf = linear_features(periodic_shock(50), direction=(1, 1))
        >>> round(float(lf.rho(0.1, 0.2)), 6)
        1.0
        """
        xp, yp = self.rotated(x, y)
        return self.rho1(xp) * self._rho2(yp)

    def eigenvalues(self, xi, eta):
        """lambda1 = theta1/rho1(x'), lambda2 = theta2/rho2(y') at computational points (`spotty1`).

        Parameters
        ----------
        xi, eta : array_like
            Computational coordinates.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            The eigenvalues of J on e1 and e2.

        Examples
        --------
        >>> from otmesh.exact import linear_features, periodic_shock
        >>> lf = linear_features(periodic_shock(50), direction=(1, 1))
        >>> [round(float(v), 6) for v in lf.eigenvalues(0.0, 0.0)]  # on the shock
        [0.058824, 1.0]
        """
        s, t = self.rotated(xi, eta)
        xp = self.R1_inv(self.theta1 * s)
        yp = self.R2_inv(self.theta2 * t)
        return self.theta1 / self.rho1(xp), self.theta2 / self._rho2(yp)

    def jacobian(self, xi, eta) -> np.ndarray:
        """J = lambda1 e1 e1^T + lambda2 e2 e2^T (`jacex34`), shape xi.shape + (2, 2).

        Parameters
        ----------
        xi, eta : array_like
            Computational coordinates.

        Returns
        -------
        numpy.ndarray
            J, shape (..., 2, 2).

        Examples
        --------
        >>> from otmesh.exact import linear_features, periodic_shock
        >>> lf = linear_features(periodic_shock(50), direction=(1, 1))
        >>> lf.jacobian(0.0, 0.0).shape
        (2, 2)
        """
        l1, l2 = self.eigenvalues(xi, eta)
        E1, E2 = np.outer(self.e1, self.e1), np.outer(self.e2, self.e2)
        return l1[..., None, None] * E1 + l2[..., None, None] * E2

    def metric_eigenvalues(self, xi, eta):
        """mu1 = theta2 rho1^2/theta1, mu2 = theta1 rho2^2/theta2 (`spotty2`; = theta/lambda_i^2).

        Parameters
        ----------
        xi, eta : array_like
            Computational coordinates.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            The eigenvalues of M on e1 and e2.

        Examples
        --------
        >>> from otmesh.exact import linear_features, periodic_shock
        >>> lf = linear_features(periodic_shock(50), direction=(1, 1))
        >>> [round(float(v), 6) for v in lf.metric_eigenvalues(0.0, 0.0)]
        [867.0, 3.0]
        """
        l1, l2 = self.eigenvalues(xi, eta)
        return self.theta / l1**2, self.theta / l2**2

    def metric(self, xi, eta) -> np.ndarray:
        """M = mu1 e1 e1^T + mu2 e2 e2^T (`jacex35c`), shape xi.shape + (2, 2).

        Parameters
        ----------
        xi, eta : array_like
            Computational coordinates.

        Returns
        -------
        numpy.ndarray
            M, shape (..., 2, 2).

        Examples
        --------
        >>> from otmesh.exact import linear_features, periodic_shock
        >>> lf = linear_features(periodic_shock(50), direction=(1, 1))
        >>> lf.metric(0.0, 0.0).shape
        (2, 2)
        """
        m1, m2 = self.metric_eigenvalues(xi, eta)
        E1, E2 = np.outer(self.e1, self.e1), np.outer(self.e2, self.e2)
        return m1[..., None, None] * E1 + m2[..., None, None] * E2

    def skewness(self, xi, eta) -> np.ndarray:
        """Q_s = (lambda1/lambda2 + lambda2/lambda1)/2 (`cskew`, `qske`).

        Parameters
        ----------
        xi, eta : array_like
            Computational coordinates.

        Returns
        -------
        numpy.ndarray
            Q_s.

        Examples
        --------
        >>> from otmesh.exact import linear_features, periodic_shock
        >>> lf = linear_features(periodic_shock(50), direction=(1, 1))
        >>> round(float(lf.skewness(0.0, 0.0)), 3)
        8.529
        """
        l1, l2 = self.eigenvalues(xi, eta)
        return 0.5 * (l1 / l2 + l2 / l1)

    def density(self) -> _densities.Density:
        """The 2-D density rho(x, y) for :func:`otmesh.solve` (built-in C++ when both factors are).

        Returns
        -------
        Density
            The same rho for :func:`otmesh.solve`.

        Examples
        --------
        >>> from otmesh.exact import linear_features, periodic_shock
        >>> lf = linear_features(periodic_shock(50), direction=(1, 1))
        >>> lf.density()  # the same density for otmesh.solve
        <otmesh density linear_shock(alpha=50, beta=50, direction=(1, 1))>
        """
        p, q = self.direction
        parts = []
        for prof, (a, b) in ((self.rho1, (p, q)), (self.rho2, (-q, p))):
            if prof is None:
                continue
            if "amplitude" in prof.params:
                m = round(self.period / prof.params["period"])
                parts.append(
                    _densities.linear_shock(
                        prof.params["amplitude"], prof.params["alpha"], (m * a, m * b), prof.params["offset"]
                    )
                )
            else:
                e = np.array([a, b], dtype=np.float64) * self.period
                parts.append(_densities.from_callable(lambda x, y, f=prof, e=e: f(x * e[0] + y * e[1])))
        out = parts[0]
        for extra in parts[1:]:
            out = out * extra
        return out

    def __repr__(self) -> str:
        r2 = "1" if self.rho2 is None else self.rho2.description
        return (
            f"<LinearFeatures direction={self.direction} rho1={self.rho1.description} rho2={r2} "
            f"theta1={self.theta1:.10g} theta2={self.theta2:.10g}>"
        )


def linear_features(rho1, rho2=None, direction=(1, 1)) -> LinearFeatures:
    """The exact separable solution of section 3 for rho(x) = rho1(x . e1) rho2(x . e2).

    Parameters
    ----------
    rho1 : Profile or callable
        rho1(x'), periodic with period L = 1/|(p, q)| in x' = x . e1 (or L/m for an integer m),
        e.g. :func:`otmesh.exact.periodic_shock`. A vectorised callable is checked for positivity
        and periodicity.
    rho2 : Profile or callable, optional
        rho2(y'), y' = x . e2, with the same period; None means rho2 = 1.
    direction : (int, int)
        The lattice direction (p, q) of e1 (integers: the separable solution needs the features
        to be periodic on the unit square).

    Returns
    -------
    LinearFeatures

    Examples
    --------
    The single shock of section 3.2.1 (theta = 3, Q_s = 8.529 on the shock):

    >>> from otmesh.exact import linear_features, periodic_shock
    >>> lf = linear_features(periodic_shock(50), direction=(1, 1))
    >>> round(lf.theta, 12)
    3.0
    >>> round(float(lf.skewness(0.0, 0.0)), 3)
    8.529
    """
    return LinearFeatures(rho1, rho2, direction)
