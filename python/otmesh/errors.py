"""Exceptions and warnings raised by otmesh."""

from __future__ import annotations

import numpy as np


class ConvergenceError(RuntimeError):
    """A solve did not reach its tolerance, or could not keep the mesh untangled.

    Attributes
    ----------
    history : numpy.ndarray
        max |F| before each Newton step on the finest grid (and at the end).
    result : MeshResult
        The last iterate (``result.converged`` is False); its mesh is never tangled.

    Examples
    --------
    >>> import otmesh
    >>> try:
    ...     otmesh.solve(otmesh.densities.ring(10, 200, 0.25), n=33, max_iterations=1)
    ... except otmesh.ConvergenceError as e:
    ...     print(e.result.status, e.result.min_cell_area > 0)
    max_iterations True
    """

    def __init__(self, message: str, history, result=None):
        super().__init__(message)
        self.history = np.asarray(history, dtype=float)
        self.result = result


class MovingMeshError(ValueError):
    """A moving-mesh step was refused: it would tangle the mesh, break the step bound (CFL), or
    the density or state was not valid. The solver's state is the last good one.

    Attributes
    ----------
    step : int
        The step (counted from 1) that was refused.
    value : float
        The offending value (the time step, the density value, ...).
    state : object
        The last good state (the solver itself, or a partial result of a run).

    Examples
    --------
    >>> import numpy as np, otmesh
    >>> pma = otmesh.moving.PMA(n=9)
    >>> try:
    ...     pma.step(lambda x, y: -np.ones_like(x), dt=0.1)
    ... except otmesh.errors.MovingMeshError as e:
    ...     print(e.step, 'rho' in str(e))
    1 True
    """

    def __init__(self, message: str, step: int, value=None, state=None):
        super().__init__(message)
        self.step = int(step)
        self.value = value
        self.state = state


class PeriodicityWarning(UserWarning):
    """A density that is not periodic on a periodic axis: it jumps across the box's seam there.

    On a periodic axis the solve wraps positions into the box, so such a density is discontinuous
    on the torus, and its sampled equation is discontinuous in the mesh where cells straddle the
    seam (the reliability campaign's failures include sinusoidal layers whose density jumps by
    2.7-140 across a periodic side). Issued before the solve when the density on the two sides
    differs by more than 1e-3 of its largest value there; the solve then goes on as asked.

    Examples
    --------
    >>> import warnings, otmesh
    >>> layer = otmesh.densities.sinusoid(50, 10)  # periodic in x, not in y
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     m = otmesh.solve(layer, n=17, bc=("periodic", "periodic"), check=False)
    >>> [str(w.message).split(":")[0] for w in caught]
    ['rho is not periodic on axis 1 (periodic)']
    """
