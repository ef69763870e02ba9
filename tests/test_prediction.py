"""Section 5: predicting J from the feature (J~ straight, J^ curved) and the paper's Example 1."""

import numpy as np
import pytest

import otmesh
from conftest import SQUARE, UNIT
from otmesh import exact, prediction
from otmesh.examples import sinusoid_example, sinusoid_psi


@pytest.fixture(scope="module")
def ex50():
    return sinusoid_example(50.0, 50.0, n=60)


def test_example_1_straight_parts_follow_the_linear_prediction(ex50):
    # (alpha1, alpha2) = (50, 50), 60 x 60, periodic in x, Neumann in y: theta = 3
    assert ex50["m"].converged and ex50["m"].theta == pytest.approx(3.0, rel=1e-4)
    s = ex50["straight_vs_linear"].summary()
    print("straight parts vs J~:", s)
    # measured: median 2.4 deg, max 3.7 deg over 578 nodes; eigenvalue ratios 0.94 (normal), 1.05
    assert s["nodes"] > 200
    assert s["median_angle_deg"] < 3.0 and s["max_angle_deg"] < 5.0
    assert abs(s["median_ratio_normal"] - 1) < 0.1 and abs(s["median_ratio_tangent"] - 1) < 0.1


def test_example_1_curved_parts_need_the_radial_prediction(ex50):
    # along the curved parts J~'s eigenvalues are off (the paper's observation) and the radial J^
    # does much better; J~'s eigenvectors (grad Psi) stay good along the whole curve
    c_rad = ex50["curved_vs_curved"].summary()
    c_lin = ex50["curved_vs_linear"].summary()
    print("curved parts: J^", c_rad, "J~", c_lin)
    assert c_rad["median_abs_log_ratio_normal"] < 0.5 * c_lin["median_abs_log_ratio_normal"]
    assert c_lin["median_angle_deg"] < 3.0


def test_linear_prediction_is_exact_for_a_linear_feature():
    # a numerical periodic solve of the single shock: Psi = x . e1 is linear, so the computed
    # eigenvectors are grad Psi exactly up to discretisation, and the eigenvalues theta / rho, 1
    lf = exact.linear_features(exact.periodic_shock(50.0), direction=(1, 1))
    m = otmesh.solve(lf.density(), n=129, domain=UNIT, bc="periodic")
    p = prediction.predict_linear(m, lambda x, y: (x + y) / np.sqrt(2))
    c = prediction.compare(m, p, mask=np.ones(m.x.shape, bool))
    s = c.summary()
    # J's eigenvectors are e1, e2 by the symmetry of the discrete problem: rounding only (arccos of
    # 1 - eps is ~1e-6 degrees)
    assert s["max_angle_deg"] < 1e-5
    assert abs(s["median_ratio_normal"] - 1) < 1e-2 and abs(s["median_ratio_tangent"] - 1) < 1e-2


def test_curved_prediction_on_the_ring():
    # the ring on the square: J^ about the centre with radius a (and the square's theta) predicts J
    # along the ring; measured at n = 129: median angle 0.31 deg, max 1.23 deg (the square's
    # corners), median eigenvalue ratios 0.999 and 1.0002
    m = otmesh.solve(otmesh.densities.ring(10, 200, 0.25), n=129, domain=SQUARE)
    p = prediction.predict_curved(m, (0.0, 0.0), 0.25, alpha=(10, 200))
    c = prediction.compare(m, p)
    s = c.summary()
    assert s["median_angle_deg"] < 0.5 and s["max_angle_deg"] < 2.0
    assert abs(s["median_ratio_normal"] - 1) < 0.01 and abs(s["median_ratio_tangent"] - 1) < 0.01


def test_psi_as_node_values_matches_callable(ex50):
    m = ex50["m"]
    n1 = prediction.feature_normal(m, sinusoid_psi)
    n2 = prediction.feature_normal(m, sinusoid_psi(m.x, m.y))
    core = ex50["straight"]
    # node values are differentiated on the grid (O(h^2)): a degree or so on a 60 x 60 mesh
    ang = np.degrees(np.arccos(np.clip(np.abs(np.sum(n1 * n2, -1)), 0, 1)))
    assert np.median(ang[core]) < 2.0


def test_bad_input(ex50):
    m = ex50["m"]
    with pytest.raises(ValueError, match=r"psi has shape \(10, 10\) but the mesh has \(60, 60\)"):
        prediction.predict_linear(m, np.zeros((10, 10)))
    with pytest.raises(ValueError, match="mask has shape"):
        prediction.compare(m, ex50["linear"], mask=np.ones((3, 3), bool))
    with pytest.raises(ValueError, match="profile= or alpha="):
        prediction.predict_curved(m, (0, 0), 0.25)
    with pytest.raises(TypeError, match="MeshResult"):
        prediction.predict_linear(np.zeros((3, 3)), sinusoid_psi)
