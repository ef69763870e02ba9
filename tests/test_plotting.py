"""otmesh.plotting under Agg: the figures' content (lines, ellipse axes, data), not just files."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.collections import LineCollection, QuadMesh  # noqa: E402
from matplotlib.patches import Ellipse  # noqa: E402

import otmesh  # noqa: E402
from conftest import SQUARE  # noqa: E402
from otmesh import analysis, exact, plotting, prediction  # noqa: E402


@pytest.fixture(scope="module")
def ring():
    return otmesh.solve(otmesh.densities.ring(10, 200, 0.25), n=(33, 41), domain=SQUARE)


def _lines(ax):
    return [c for c in ax.collections if isinstance(c, LineCollection)]


def test_plot_mesh_draws_every_grid_line(ring):
    fig, ax = plt.subplots()
    out = plotting.plot_mesh(ring, ax=ax)
    assert out is ax
    (lc,) = _lines(ax)
    segs = lc.get_segments()
    assert len(segs) == 33 + 41  # one polyline per grid line of each family
    assert np.allclose(segs[0], np.column_stack([ring.x[0], ring.y[0]]))  # xi = const line
    ax2 = plotting.plot_mesh(ring, every=4, zoom=((0.1, 0.4), (-0.1, 0.1)))
    assert len(_lines(ax2)[0].get_segments()) == len(range(0, 33, 4)) + len(range(0, 41, 4))
    assert ax2.get_xlim() == (0.1, 0.4) and ax2.get_ylim() == (-0.1, 0.1)
    plt.close("all")


def test_plot_mesh_of_node_arrays_and_errors():
    sol = exact.radial(exact.rho_sech(50, 100, 0.0), 0.5, 0.5)
    ax = plotting.plot_mesh(sol.mesh(21))
    assert len(_lines(ax)[0].get_segments()) == 42
    with pytest.raises(ValueError, match="every must be >= 1"):
        plotting.plot_mesh(sol.mesh(21), every=0)
    with pytest.raises(TypeError, match="MeshResult or a pair"):
        plotting.plot_mesh(3.0)
    plt.close("all")


def test_ellipse_axes_are_the_singular_values(ring):
    ax = plotting.plot_ellipses(ring, every=8, scale=0.5)
    ells = [p for p in ax.patches if isinstance(p, Ellipse)]
    rows, cols = np.meshgrid(range(0, 33, 8), range(0, 41, 8), indexing="ij")
    assert len(ells) == rows.size
    axs = analysis.singular_values(ring)
    h = min(1 / 32, 1 / 40) * 0.5
    for e, i, j in zip(ells, rows.ravel(), cols.ravel()):
        assert e.center == pytest.approx((ring.x[i, j], ring.y[i, j]))
        assert e.width == pytest.approx(2 * h * axs.sigma1[i, j], rel=1e-12)
        assert e.height == pytest.approx(2 * h * axs.sigma2[i, j], rel=1e-12)
        u = axs.u1[i, j]
        assert np.isclose(np.cos(np.radians(e.angle)), u[0]) and np.isclose(np.sin(np.radians(e.angle)), u[1])
    (seg,) = _lines(ax)  # semi-axes: two segments per ellipse, lengths 2 sigma_i h
    s = np.array(seg.get_segments())
    lengths = np.hypot(*(s[:, 1] - s[:, 0]).T)
    assert np.allclose(lengths[0::2], [e.width for e in ells]) and np.allclose(lengths[1::2], [e.height for e in ells])
    plt.close("all")


def test_plot_field_values(ring):
    ax = plotting.plot_field(ring, "skewness", colorbar=False)
    (qm,) = [c for c in ax.collections if isinstance(c, QuadMesh)]
    assert np.allclose(np.asarray(qm.get_array()).ravel(), analysis.skewness(ring).ravel())
    with pytest.raises(ValueError, match="choose from"):
        plotting.plot_field(ring, "nonsense")
    with pytest.raises(ValueError, match="values have shape"):
        plotting.plot_field(ring, np.zeros((3, 3)))
    plt.close("all")


def test_eigen_comparison_red_computed_black_predicted(ring):
    p = prediction.predict_curved(ring, (0, 0), 0.25, alpha=(10, 200))
    c = prediction.compare(ring, p)
    ax = plotting.plot_eigen_comparison(c, scale=1.0)
    red, black = _lines(ax)
    assert np.allclose(red.get_colors()[0][:3], (1, 0, 0)) and np.allclose(black.get_colors()[0][:3], (0, 0, 0))
    h = 1 / 40
    sb = np.array(black.get_segments())
    half = np.hypot(*(sb[:, 1] - sb[:, 0]).T) / 2
    assert np.allclose(half[0::2], h * p.lambda1[c.index]) and np.allclose(half[1::2], h * p.lambda2[c.index])
    plt.close("all")


def test_radial_profile_and_R_inverse(ring):
    sol = exact.radial(exact.rho_sech(10, 200, 0.25), 0.5, 0.5)
    ax = plotting.plot_radial_profile(sol, ring, quantity="skewness")
    exact_line, numeric = ax.get_lines()
    R, q = exact_line.get_data()
    assert np.allclose(q, sol._skew_of_R(R)[0])
    assert len(numeric.get_xdata()) == ring.x.size
    lf = exact.linear_features(exact.periodic_shock(50.0))
    ax = plotting.plot_R_inverse(lf)
    v, xp = ax.get_lines()[0].get_data()
    assert np.allclose(xp, lf.R1_inv(v)) and v[-1] == pytest.approx(2 * 3 / np.sqrt(2))
    plt.close("all")
