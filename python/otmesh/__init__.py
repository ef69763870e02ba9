"""otmesh: r-adaptive meshes by optimal transport.

Given a density (monitor function) rho > 0 on a rectangle or a box, :func:`solve` computes the
mesh that equidistributes rho while staying as close as possible to the uniform grid: the image of
the grid under x = grad P, where P solves the Monge-Ampere equation rho(grad P) det Hess P = theta
(Budd, Russell & Walsh, *The Geometry of r-Adaptive Meshes Generated Using Optimal Transport
Methods*), in 2-D and 3-D.

Examples
--------
>>> import otmesh
>>> rho = otmesh.densities.ring(alpha1=10, alpha2=200, a=0.25)
>>> m = otmesh.solve(rho, n=61, domain=((-0.5, 0.5), (-0.5, 0.5)), bc="neumann")
>>> m.converged, m.x.shape
(True, (61, 61))
"""

import os as _os

# libgomp's default wait policy spins a waiting thread for a long time; on shared cores (two
# processes, 2 cores) that made solves 20x slower. A short spin costs ~3% when the cores are
# free. Set before the compiled core (and libgomp) loads; a user's own setting wins.
_os.environ.setdefault("GOMP_SPINCOUNT", "20000")

from . import (  # noqa: E402
    analysis,
    conservation,
    densities,  # noqa: E402
    exact,
    io,
    mapping,
    monitors,
    moving,
    plotting,
    prediction,
)
from .analysis import jacobian, skewness
from .errors import ConvergenceError, MovingMeshError
from .mesh import Mesh, MeshResult, SolveReport
from .solver import MongeAmpereSolver, release_memory, solve, uniform_mesh

__version__ = "0.1.0"

__all__ = [
    "analysis",
    "conservation",
    "exact",
    "io",
    "mapping",
    "monitors",
    "moving",
    "plotting",
    "prediction",
    "ConvergenceError",
    "MovingMeshError",
    "Mesh",
    "MeshResult",
    "SolveReport",
    "densities",
    "jacobian",
    "skewness",
    "release_memory",
    "solve",
    "MongeAmpereSolver",
    "uniform_mesh",
    "__version__",
]
