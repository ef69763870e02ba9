"""Invariances of the optimal-transport mesh: the units of x and of rho do not matter."""

import numpy as np
import pytest

import otmesh

RING = otmesh.densities.ring(10, 200, 0.25)
UNIT = ((-0.5, 0.5), (-0.5, 0.5))


def scaled_solve(s):
    # the same ring drawn on a box s times as large: rho_s(x) = rho(x / s)
    return otmesh.solve(lambda x, y: RING(x / s, y / s), n=33, domain=((-0.5 * s, 0.5 * s),) * 2)


def test_scaling_the_box_scales_the_mesh():
    ref = otmesh.solve(lambda x, y: RING(x, y), n=33, domain=UNIT)
    for s in (2.0**-100, 2.0**90):
        # the solver works on the box rescaled by a power of two, where every coordinate is
        # exact: the mesh is the reference's times s, bit for bit
        m = scaled_solve(s)
        assert np.array_equal(m.x, ref.x * s) and np.array_equal(m.y, ref.y * s)
        assert m.iterations == ref.iterations
    for s in (1e-50, 3e40):
        # other factors round the box's ends: the same mesh to rounding (measured 1e-13)
        m = scaled_solve(s)
        assert np.max(np.abs(m.x / s - ref.x)) < 1e-11
        assert m.theta == pytest.approx(ref.theta, rel=1e-12)


def test_scaling_rho_changes_only_theta():
    ref = otmesh.solve(RING, n=33, domain=UNIT)
    m = otmesh.solve(lambda x, y: 7.0 * RING(x, y), n=33, domain=UNIT)
    # log(7 rho) - log(7 theta) = log rho - log theta: the same equation, up to the rounding of
    # log 7 and the finite-difference gradient of the callable (measured 1e-15)
    assert np.max(np.abs(m.x - ref.x)) < 1e-12
    assert m.theta == pytest.approx(7.0 * ref.theta, rel=1e-12)


@pytest.mark.parametrize(
    "domain, words",
    [
        (((0.0, 1e-160), (0.0, 1e-160)), "has width 1e-160"),
        (((0.0, 1e300), (0.0, 1.0)), r"has width 1e\+300"),
        (((0.0, 1e200), (0.0, 1e200)), "rescale your coordinates"),
        (((1e9, 1e9 + 1e-3), (0.0, 1.0)), "too narrow for its distance from the origin"),
    ],
)
def test_boxes_beyond_double_precision_are_refused(domain, words):
    # phi ~ width^2 and cell volumes ~ width^d must be doubles; nodes must be distinct
    with pytest.raises(ValueError, match=words):
        otmesh.solve(otmesh.densities.constant(), n=9, domain=domain)
