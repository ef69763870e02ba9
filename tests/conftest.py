import numpy as np
import pytest


def assert_untangled(m):
    """Every solve the tests run must return an untangled mesh: every cell valid (all its corner
    Jacobians > 0, which implies a positive signed area or volume)."""
    from otmesh import analysis

    corners = analysis.corner_jacobians(tuple(m.nodes))
    assert corners.min() > 0, f"tangled mesh: min corner Jacobian {corners.min()}"
    assert m.min_cell_area > 0


@pytest.fixture
def untangled():
    return assert_untangled


def observed_orders(errors):
    """Orders log2(e_k / e_{k+1}) for errors on grids halving h."""
    e = np.asarray(errors, dtype=float)
    return np.log2(e[:-1] / e[1:])


SQUARE = ((-0.5, 0.5), (-0.5, 0.5))
UNIT = ((0.0, 1.0), (0.0, 1.0))
