"""Exceptions raised by otmesh."""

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
    """

    def __init__(self, message: str, step: int, value=None, state=None):
        super().__init__(message)
        self.step = int(step)
        self.value = value
        self.state = state
