"""The worked finite-element example (examples/fem_adapt.py) with scikit-fem: the adapted mesh
beats the uniform one at equal N by the margin the README quotes."""

import importlib.util
import pathlib

import pytest

pytest.importorskip("skfem")
pytest.importorskip("meshio")

spec = importlib.util.spec_from_file_location(
    "fem_adapt", pathlib.Path(__file__).resolve().parents[1] / "examples" / "fem_adapt.py"
)
fem_adapt = importlib.util.module_from_spec(spec)
spec.loader.exec_module(fem_adapt)


@pytest.mark.parametrize("cell_type", ["quad", "triangle"])
def test_interpolation_error_monitor_beats_uniform_by_3x_in_l2(cell_type):
    K = 100.0
    uniform = fem_adapt.fem_solve(fem_adapt.otmesh.uniform_mesh(65, fem_adapt.BOX), cell_type, K)
    adapted = fem_adapt.adapted_run(65, cell_type, K, "hessian-L2", 3)
    # measured 6.1x (Q1) and 5.6x (P1); the issue asks for at least 3x
    assert uniform[0] / adapted[0] > 3.0
    # and the adapted solution is better in the H1 seminorm and at the nodes too
    assert adapted[1] < uniform[1] and adapted[2] < uniform[2]


def test_uniform_q1_converges_at_its_orders():
    # on uniform meshes the errors fall at the element's orders: 2 in L2, 1 in H1
    e = [fem_adapt.fem_solve(fem_adapt.otmesh.uniform_mesh(n, fem_adapt.BOX), "quad", 20.0) for n in (33, 65, 129)]
    import numpy as np

    l2 = np.log2(e[1][0] / e[2][0])
    h1 = np.log2(e[1][1] / e[2][1])
    assert 1.9 < l2 < 2.1 and 0.95 < h1 < 1.05
