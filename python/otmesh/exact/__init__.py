"""Exact solutions of the paper: separable linear features (section 3) and radial features in
d dimensions (section 4), computed to rounding by the C++ core.

>>> from otmesh import exact
>>> round(exact.radial(exact.rho_sech(50, 100, 0.0)).theta, 9)
3.0
"""

from .linear import LinearFeatures, lattice_direction, linear_features
from .profiles import Profile, as_profile, from_callable, periodic_shock, rho_sech
from .radial import RadialSolution, radial, radial_with_theta

__all__ = [
    "LinearFeatures",
    "linear_features",
    "lattice_direction",
    "Profile",
    "as_profile",
    "from_callable",
    "periodic_shock",
    "rho_sech",
    "RadialSolution",
    "radial",
    "radial_with_theta",
]
