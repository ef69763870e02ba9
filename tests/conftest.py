import numpy as np
import pytest



def assert_untangled(m):
    """Every solve the tests run must return an untangled mesh: all signed cell areas > 0."""
    from otmesh import _core

    areas = _core.cell_areas(_grid_of(m), m.x, m.y)
    assert areas.min() > 0, f"tangled mesh: min cell area {areas.min()}"
    assert m.min_cell_area > 0


def _grid_of(m):
    from otmesh.solver import _make_grid

    return _make_grid(m.shape, m.domain, m.bc)[0]


@pytest.fixture
def untangled():
    return assert_untangled


def observed_orders(errors):
    """Orders log2(e_k / e_{k+1}) for errors on grids halving h."""
    e = np.asarray(errors, dtype=float)
    return np.log2(e[:-1] / e[1:])


SQUARE = ((-0.5, 0.5), (-0.5, 0.5))
UNIT = ((0.0, 1.0), (0.0, 1.0))
