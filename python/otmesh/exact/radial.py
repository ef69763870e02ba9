"""The exact radially symmetric optimal-transport map (section 4 of the paper), in d dimensions.

The ball of radius r_star maps onto the ball of radius R_star with circles (spheres) to circles:
x = (R(r)/r) xi, where

    int_0^R rho(s) s^(d-1) ds = theta r^d / d        (`radMA2`, `radMA2nd`)
    theta = d int_0^R_star rho(s) s^(d-1) ds / r_star^d   (`theta`)

R(r) is computed by the C++ core (cumulative integral on adaptive Chebyshev panels, monotone
Newton inverse), exact to rounding. Lemma 4.1 then gives J's eigenvectors (radial and tangential,
`eigvecgen`) and eigenvalues lambda1 = dR/dr, lambda2 = R/r (`eigvalgen`), Q_s (`2dqs`) and the
metric tensor (`MT41`); section 4.1's outer-region asymptotics and boundary values are the
methods ``outer_*`` and ``boundary_*`` (with the exact gamma), so a user can see where they hold.
"""

from __future__ import annotations

import numbers

import numpy as np

from .. import _checks, _core
from .profiles import Profile, as_profile

__all__ = ["RadialSolution", "radial", "radial_with_theta"]


class RadialSolution:
    """The exact radial map for a profile rho(R). Build with :func:`radial`.

    Attributes
    ----------
    rho : Profile
    dim : int
    r_star, R_star : float
        Radii of the computational and physical balls (boundary maps to boundary).
    theta : float
        `theta`: d int_0^R_star rho s^(d-1) ds / r_star^d.
    gamma : float
        The exact mass of f = rho - 1 inside the physical ball, d int_0^R_star (rho - 1) s^(d-1) ds
        (section 4.1's gamma, there the mass to infinity); theta = (R_star^d + gamma)/r_star^d.

    Parameters
    ----------
    rho : Profile
        The radial density.
    r_star, R_star : float
        The matched radii (physical, computational).
    dim : int
        The dimension.

    Raises
    ------
    ValueError
        dim not an integer >= 1, or radii not > 0.

    Examples
    --------
    >>> from otmesh.exact import radial, rho_sech
    >>> sol = radial(rho_sech(50, 100, 0.0))  # the blow-up density, theta = 3
    >>> sol
    <RadialSolution rho=rho_sech(alpha1=50, alpha2=100, a=0) dim=2 r_star=0.5 R_star=0.5 theta=3>
    """

    def __init__(self, rho, r_star, R_star, dim):
        if isinstance(dim, bool) or not isinstance(dim, numbers.Integral) or dim < 1:
            raise ValueError(f"dim must be an integer >= 1, got {dim!r}")
        self.dim = d = int(dim)
        self.r_star = _checks.positive(r_star, "r_star")
        self.R_star = _checks.positive(R_star, "R_star")
        self.rho: Profile = as_profile(rho)
        self._core = _core.RadialMap(self.rho._core, d, self.r_star, self.R_star)
        self.theta = self._core.theta
        self.gamma = d * self._core.cumulative.total - self.R_star**d

    # -- the map -------------------------------------------------------------------------------
    def R(self, r) -> np.ndarray:
        """R(r) for radii r >= 0 (any shape); r > r_star continues the same relation.

        Parameters
        ----------
        r : array_like
            Physical radii.

        Returns
        -------
        numpy.ndarray
            The computational radii.

        Raises
        ------
        ValueError
            Radii not finite and >= 0.

        Examples
        --------
        >>> from otmesh.exact import radial, rho_sech
        >>> sol = radial(rho_sech(50, 100, 0.0))  # the blow-up density, theta = 3
        >>> round(float(sol.R(0.2)), 6)  # the computational radius of the physical radius 0.2
        0.048958
        """
        r = np.asarray(r, dtype=np.float64)
        if r.size and not (np.all(np.isfinite(r)) and r.min() >= 0):
            raise ValueError("radii r must be finite and >= 0")
        return self._core.map(np.ascontiguousarray(r.ravel())).reshape(r.shape)

    def cumulative(self, R) -> np.ndarray:
        """int_0^R rho(s) s^(d-1) ds for 0 <= R <= the largest radius mapped so far.

        Parameters
        ----------
        R : array_like
            Computational radii.

        Returns
        -------
        numpy.ndarray
            The integral of rho(R') R'^(d-1) from 0 to R.

        Examples
        --------
        >>> from otmesh.exact import radial, rho_sech
        >>> sol = radial(rho_sech(50, 100, 0.0))  # the blow-up density, theta = 3
        >>> round(float(sol.cumulative(0.2)), 6)
        0.269832
        """
        R = np.asarray(R, dtype=np.float64)
        return self._core.cumulative.value(np.ascontiguousarray(R.ravel())).reshape(R.shape)

    def eigenvalues(self, r):
        """(lambda1, lambda2) = (dR/dr, R/r) of `eigvalgen` (lambda2 has multiplicity d - 1).

        dR/dr = theta (r/R)^(d-1) / rho(R) is the ODE `radMA` itself; at r = 0 both equal
        (theta / rho(0))^(1/d).

        Parameters
        ----------
        r : array_like
            Physical radii.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            The radial and angular eigenvalues of J.

        Examples
        --------
        >>> from otmesh.exact import radial, rho_sech
        >>> sol = radial(rho_sech(50, 100, 0.0))  # the blow-up density, theta = 3
        >>> [round(float(v), 4) for v in sol.eigenvalues(0.2)]  # radial, angular
        [0.2541, 0.2448]
        """
        r = np.asarray(r, dtype=np.float64)
        R = self.R(r)
        rhoR = self.rho(R)
        d = self.dim
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(r > 0, R / np.where(r > 0, r, 1.0), (self.theta / rhoR) ** (1.0 / d))
        lam2 = ratio
        lam1 = np.where(r > 0, self.theta / (rhoR * ratio ** (d - 1)), ratio)
        return lam1, lam2

    def skewness(self, r) -> np.ndarray:
        """Q_s = tr(J^T J) / (d det(J^T J)^(1/d)); in 2-D (rR'/R + R/(rR'))/2 (`2dqs`).

        Parameters
        ----------
        r : array_like
            Physical radii.

        Returns
        -------
        numpy.ndarray
            Q_s.

        Examples
        --------
        >>> from otmesh.exact import radial, rho_sech
        >>> sol = radial(rho_sech(50, 100, 0.0))  # the blow-up density, theta = 3
        >>> round(float(sol.skewness(0.2)), 4)
        1.0007
        """
        l1, l2 = self.eigenvalues(r)
        d = self.dim
        return (l1**2 + (d - 1) * l2**2) / (d * (l1 * l2 ** (d - 1)) ** (2.0 / d))

    def _skew_of_R(self, R):
        """Q_s as a function of R (no inverse needed): lambda1/lambda2 = d C(R) / (rho(R) R^d)."""
        R = np.asarray(R, dtype=np.float64)
        d = self.dim
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(R > 0, d * self.cumulative(R) / (self.rho(R) * R**d), 1.0)
        return (t**2 + (d - 1)) / (d * t ** (2.0 / d)), t

    def qs_max(self, R_max=None):
        """The exact maximum of Q_s over 0 <= R <= R_max (default R_star) and where it is.

        Q_s is sampled on a fine grid refined around every local maximum by golden-section search
        (to ~1e-12 in R).

        Returns
        -------
        dict with ``qs``, ``R``, ``r`` (the computational radius) and ``stretch`` =
        lambda1/lambda2 there (> 1: stretched radially).

        Parameters
        ----------
        R_max : float, optional
            Search R in (0, R_max] (default R_star).

        Raises
        ------
        ValueError
            R_max not > 0.

        Examples
        --------
        >>> from otmesh.exact import radial, rho_sech
        >>> sol = radial(rho_sech(50, 100, 0.0))  # the blow-up density, theta = 3
        >>> round(sol.qs_max()['qs'], 4)
        6.5082
        """
        Rm = self.R_star if R_max is None else _checks.positive(R_max, "R_max")
        if Rm > self._core.cumulative.end:
            self.R(np.array([self.r_star * (Rm / self.R_star) * 2.0]))
        edges = np.asarray(self._core.cumulative.edges)
        edges = edges[edges <= Rm]
        # 64 samples per Chebyshev panel resolve every bump of Q_s
        s = np.unique(np.concatenate([np.linspace(a, b, 65) for a, b in zip(edges[:-1], edges[1:])] + [[Rm]]))
        q, _ = self._skew_of_R(s)
        cand = [i for i in range(len(s)) if (i == 0 or q[i] >= q[i - 1]) and (i == len(s) - 1 or q[i] >= q[i + 1])]
        best = (-np.inf, 0.0)
        g = (np.sqrt(5) - 1) / 2
        for i in cand:
            lo, hi = s[max(i - 1, 0)], s[min(i + 1, len(s) - 1)]
            a, b = hi - g * (hi - lo), lo + g * (hi - lo)
            fa, fb = self._skew_of_R(a)[0], self._skew_of_R(b)[0]
            for _ in range(80):
                if hi - lo <= 1e-13 * max(1.0, hi):
                    break
                if fa > fb:
                    hi, b, fb = b, a, fa
                    a = hi - g * (hi - lo)
                    fa = self._skew_of_R(a)[0]
                else:
                    lo, a, fa = a, b, fb
                    b = lo + g * (hi - lo)
                    fb = self._skew_of_R(b)[0]
            for x in (lo, hi, s[i]):
                v = float(self._skew_of_R(x)[0])
                if v > best[0]:
                    best = (v, float(x))
        qs, R = best
        C = float(self.cumulative(R))
        r = (self.dim * C / self.theta) ** (1.0 / self.dim)
        return {"qs": qs, "R": R, "r": r, "stretch": float(self._skew_of_R(R)[1])}

    def eigenvalues_of_R(self, R):
        """(lambda1, lambda2) at physical radius R, without inverting: lambda1/lambda2 = d C(R) /
        (rho(R) R^d) and lambda1 lambda2^(d-1) = theta / rho(R) (`eigvalgen`).

        Parameters
        ----------
        R : array_like
            Computational radii.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            The radial and angular eigenvalues of J there.

        Examples
        --------
        >>> from otmesh.exact import radial, rho_sech
        >>> sol = radial(rho_sech(50, 100, 0.0))  # the blow-up density, theta = 3
        >>> [round(float(v), 4) for v in sol.eigenvalues_of_R(0.1)]
        [0.4922, 0.2771]
        """
        R = np.asarray(R, dtype=np.float64)
        if R.size and R.max() > self._core.cumulative.end:
            self.R(np.array([self.r_star * 2.0 * R.max() / self.R_star]))
        _, t = self._skew_of_R(R)
        d = self.dim
        lam2 = (self.theta / (self.rho(R) * t)) ** (1.0 / d)
        return t * lam2, lam2

    # -- 2-D geometry ---------------------------------------------------------------------------
    def _need_2d(self, what):
        if self.dim != 2:
            raise ValueError(f"{what} is defined here for dim = 2 (this solution has dim = {self.dim})")

    def map(self, xi, eta, centre=(0.0, 0.0)):
        """x = centre + (R(r)/r) (xi - centre) for computational points (xi, eta): returns (x, y).

        Parameters
        ----------
        xi, eta : array_like
            Computational coordinates (2-D).
        centre : (float, float)
            The centre of the feature.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            x, y.

        Examples
        --------
        >>> from otmesh.exact import radial, rho_sech
        >>> sol = radial(rho_sech(50, 100, 0.0))  # the blow-up density, theta = 3
        >>> import numpy as np
        >>> x, y = sol.map(np.array([0.1]), np.array([0.0]))
        >>> round(float(x[0]), 6), float(y[0])
        (0.024267, 0.0)
        """
        self._need_2d("map")
        cx, cy = (float(v) for v in centre)
        xi, eta = np.broadcast_arrays(np.asarray(xi, dtype=np.float64), np.asarray(eta, dtype=np.float64))
        u, v = xi - cx, eta - cy
        r = np.hypot(u, v)
        _, lam2 = self.eigenvalues(r)  # R / r, with its limit at r = 0
        return cx + lam2 * u, cy + lam2 * v

    def mesh(self, n=60, half_width=None):
        """The image of a uniform n x n grid on [-w, w]^2, w = r_star by default (the "leaf-like"
        meshes of section 4.3, Figs. meshapprox_0, meshapprox_025): (x, y), ``indexing="ij"``.

        Parameters
        ----------
        n : int
            Nodes per axis.
        half_width : float, optional
            Half the box's width (default R_star).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            The exact nodes.

        Raises
        ------
        ValueError
            half_width not > 0.

        Examples
        --------
        >>> from otmesh.exact import radial, rho_sech
        >>> sol = radial(rho_sech(50, 100, 0.0))  # the blow-up density, theta = 3
        >>> x, y = sol.mesh(5)
        >>> x.shape
        (5, 5)
        """
        self._need_2d("mesh")
        w = self.r_star if half_width is None else _checks.positive(half_width, "half_width")
        g = np.linspace(-w, w, int(n))
        XI, ETA = np.meshgrid(g, g, indexing="ij")
        return self.map(XI, ETA)

    def jacobian(self, xi, eta) -> np.ndarray:
        """J = lambda1 e1 e1^T + lambda2 e2 e2^T with e1 = xi/r (`eigvecgen`); shape (..., 2, 2).

        Parameters
        ----------
        xi, eta : array_like
            Computational coordinates (2-D).

        Returns
        -------
        numpy.ndarray
            J, shape (..., 2, 2).

        Examples
        --------
        >>> from otmesh.exact import radial, rho_sech
        >>> sol = radial(rho_sech(50, 100, 0.0))  # the blow-up density, theta = 3
        >>> import numpy as np
        >>> sol.jacobian(np.array([0.1]), np.array([0.0])).shape
        (1, 2, 2)
        """
        self._need_2d("jacobian")
        xi, eta = np.broadcast_arrays(np.asarray(xi, dtype=np.float64), np.asarray(eta, dtype=np.float64))
        r = np.hypot(xi, eta)
        l1, l2 = self.eigenvalues(r)
        with np.errstate(invalid="ignore", divide="ignore"):
            c = np.where(r > 0, xi / np.where(r > 0, r, 1), 1.0)
            s = np.where(r > 0, eta / np.where(r > 0, r, 1), 0.0)
        J = np.empty(xi.shape + (2, 2))
        J[..., 0, 0] = l1 * c * c + l2 * s * s
        J[..., 0, 1] = J[..., 1, 0] = (l1 - l2) * c * s
        J[..., 1, 1] = l1 * s * s + l2 * c * c
        return J

    def metric(self, xi, eta) -> np.ndarray:
        """M = theta J^-T J^-1: eigenvalues theta/R'^2, theta/psi^2 on e1, e2 (`MT41`).

        Parameters
        ----------
        xi, eta : array_like
            Computational coordinates (2-D).

        Returns
        -------
        numpy.ndarray
            M, shape (..., 2, 2).

        Examples
        --------
        >>> from otmesh.exact import radial, rho_sech
        >>> sol = radial(rho_sech(50, 100, 0.0))  # the blow-up density, theta = 3
        >>> import numpy as np
        >>> sol.metric(np.array([0.1]), np.array([0.0])).shape
        (1, 2, 2)
        """
        J = self.jacobian(xi, eta)
        Ji = np.linalg.inv(J)
        return self.theta * np.swapaxes(Ji, -1, -2) @ Ji

    # -- section 4.1's asymptotics and boundary values (with the exact gamma) --------------------
    def inner_R(self, r):
        """Inner region R << a: R ~ sqrt(theta) r (`innerc`; rho ~ 1 there).

        Parameters
        ----------
        r : array_like
            Physical radii.

        Returns
        -------
        numpy.ndarray
            The small-r asymptote of R(r).

        Examples
        --------
        >>> from otmesh.exact import radial, rho_sech
        >>> sol = radial(rho_sech(50, 100, 0.0))  # the blow-up density, theta = 3
        >>> round(float(sol.inner_R(0.1)), 6)  # the small-r asymptote
        0.173205
        """
        return np.sqrt(self.theta) * np.asarray(r, dtype=np.float64)

    def outer_R(self, r):
        """Outer region R >> a: R ~ (theta r^d - gamma)^(1/d) (`bigmesh` and its n-D form).

        Parameters
        ----------
        r : array_like
            Physical radii.

        Returns
        -------
        numpy.ndarray
            The large-r asymptote of R(r) (nan where it does not apply).

        Examples
        --------
        >>> from otmesh.exact import radial, rho_sech
        >>> sol = radial(rho_sech(50, 100, 0.0))  # the blow-up density, theta = 3
        >>> round(float(sol.outer_R(0.45)), 6)  # the large-r asymptote
        0.327872
        """
        r = np.asarray(r, dtype=np.float64)
        v = self.theta * r**self.dim - self.gamma
        return np.where(v >= 0, np.abs(v), np.nan) ** (1.0 / self.dim)  # NaN where it has no root

    def outer_eigenvalues(self, r):
        """lambda1 ~ sqrt(theta)/sqrt(1 - g), lambda2 ~ sqrt(theta) sqrt(1 - g), g = gamma/(theta r^2) (`lameqn`).

        Parameters
        ----------
        r : array_like
            Physical radii.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            Their large-r asymptotes.

        Examples
        --------
        >>> from otmesh.exact import radial, rho_sech
        >>> sol = radial(rho_sech(50, 100, 0.0))  # the blow-up density, theta = 3
        >>> lam = sol.outer_eigenvalues(0.45)
        >>> len(lam)
        2
        """
        self._need_2d("outer_eigenvalues")
        r = np.asarray(r, dtype=np.float64)
        with np.errstate(invalid="ignore", divide="ignore"):
            w = np.sqrt(1 - self.gamma / (self.theta * r**2))
        return np.sqrt(self.theta) / w, np.sqrt(self.theta) * w

    def outer_skewness(self, r):
        """Q_s ~ (1/(1 - g) + 1 - g)/2, g = gamma/(theta r^2) (`radskew`).

        Parameters
        ----------
        r : array_like
            Physical radii.

        Returns
        -------
        numpy.ndarray
            The large-r asymptote of Q_s.

        Examples
        --------
        >>> from otmesh.exact import radial, rho_sech
        >>> sol = radial(rho_sech(50, 100, 0.0))  # the blow-up density, theta = 3
        >>> import math
        >>> math.isfinite(float(sol.outer_skewness(0.45)))
        True
        """
        self._need_2d("outer_skewness")
        r = np.asarray(r, dtype=np.float64)
        with np.errstate(invalid="ignore", divide="ignore"):
            g = 1 - self.gamma / (self.theta * r**2)
        return 0.5 * (1 / g + g)

    def boundary_values(self):
        """Lemma 4.3 (`theteqn`, `boundskew`, `boundthet`) evaluated with the exact gamma.

        Returns a dict: ``theta`` = (R*^2 + gamma)/r*^2, ``lambda1`` = (R*^2 + gamma)/(R* r*),
        ``lambda2`` = R*/r*, ``qs`` from `boundskew`, and ``qs_thet`` = (theta + 1/theta)/2 from
        `boundthet` (the case r* = R*). They assume rho(R*) = 1; compare with the exact
        :meth:`eigenvalues` at r_star.

        Returns
        -------
        dict
            theta, the eigenvalues and Q_s at the boundary.

        Examples
        --------
        >>> from otmesh.exact import radial, rho_sech
        >>> sol = radial(rho_sech(50, 100, 0.0))  # the blow-up density, theta = 3
        >>> {k: round(v, 6) for k, v in sol.boundary_values().items()}
        {'theta': 3.0, 'lambda1': 3.0, 'lambda2': 1.0, 'qs': 1.666667, 'qs_thet': 1.666667}
        """
        self._need_2d("boundary_values")
        rs, Rs, g = self.r_star, self.R_star, self.gamma
        th = (Rs**2 + g) / rs**2
        return {
            "theta": th,
            "lambda1": (Rs**2 + g) / (Rs * rs),
            "lambda2": Rs / rs,
            "qs": 0.5 * (1 + g / Rs**2 + 1 / (1 + g / Rs**2)),
            "qs_thet": 0.5 * (th + 1 / th),
        }

    def __repr__(self) -> str:
        return (
            f"<RadialSolution rho={self.rho.description} dim={self.dim} r_star={self.r_star:g} "
            f"R_star={self.R_star:g} theta={self.theta:.12g}>"
        )


def radial_with_theta(rho, theta: float, R_star: float, dim: int = 2) -> RadialSolution:
    """The radial solution on the ball of radius R_star whose theta is prescribed.

    r_star follows from `radMA2nd` at the boundary: theta r_star^d / d = int_0^R_star rho s^(d-1).
    This is the local model of section 5.1 for a curved feature, where theta is that of the whole
    (non-radial) problem rather than of the ball.

    Parameters
    ----------
    rho : Profile or callable
        The radial density.
    theta : float
        The theta to match.
    R_star : float
        The computational radius.
    dim : int
        The dimension.

    Returns
    -------
    RadialSolution
        The solution with that theta.

    Raises
    ------
    ValueError
        theta not > 0.

    Examples
    --------
    >>> from otmesh.exact import radial_with_theta, rho_sech
    >>> sol = radial_with_theta(rho_sech(50, 100, 0.0), 3.0, 0.5)
    >>> round(sol.r_star, 9)  # the physical radius that theta = 3 gives
    0.5
    """
    th = _checks.positive(theta, "theta")
    probe = RadialSolution(rho, 1.0, R_star, dim)
    r_star = (probe.dim * probe._core.cumulative.total / th) ** (1.0 / probe.dim)
    return RadialSolution(probe.rho, r_star, R_star, dim)


def radial(rho, r_star: float = 0.5, R_star: float = 0.5, dim: int = 2) -> RadialSolution:
    """The exact radially symmetric map of section 4 for a density rho(R) on the ball.

    Parameters
    ----------
    rho : Profile, callable or positive number
        rho(R) > 0, e.g. :func:`otmesh.exact.rho_sech`; a vectorised callable of R works too (it
        is also called beyond R_star when radii beyond r_star are mapped).
    r_star, R_star : float
        Radii of the computational and the physical ball (> 0); the boundary maps to the boundary.
    dim : int
        Dimension d >= 1 (`radMA2nd`).

    Returns
    -------
    RadialSolution

    Examples
    --------
    The ring of section 4.3.2 with (alpha1, alpha2) = (10, 200), a = 0.25: theta = 1.4.

    >>> from otmesh.exact import radial, rho_sech
    >>> sol = radial(rho_sech(10, 200, 0.25))
    >>> round(sol.theta, 9)
    1.4
    """
    return RadialSolution(rho, r_star, R_star, dim)
