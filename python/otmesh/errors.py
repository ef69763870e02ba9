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
