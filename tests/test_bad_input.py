"""Bad input gets a clear exception naming the problem; failures are never silent."""

import numpy as np
import pytest

import otmesh
from otmesh import densities as D


@pytest.mark.parametrize(
    "bad, word",
    [(np.nan, "NaN"), (np.inf, "infinite"), (0.0, "zero"), (-1.0, "negative")],
)
def test_bad_density_values_are_named(bad, word):
    def f(x, y):
        r = np.ones_like(x)
        r[x > 0.7] = bad
        return r

    with pytest.raises(ValueError, match=word) as e:
        otmesh.solve(f, n=11)
    msg = str(e.value)
    assert "of 121 values" in msg and "first at (x, y)" in msg


def test_wrong_shape_and_dtype():
    with pytest.raises(ValueError, match="shape"):
        otmesh.solve(lambda x, y: 1.0, n=9)
    with pytest.raises(ValueError, match="shape"):
        otmesh.solve(lambda x, y: np.ones((3, 3)), n=9)
    with pytest.raises(TypeError, match="dtype"):
        otmesh.solve(lambda x, y: np.ones_like(x) + 0j, n=9)
    with pytest.raises(TypeError, match="dtype"):
        otmesh.solve(lambda x, y: np.array(["a"] * x.size), n=9)


def test_exception_in_callable_comes_out_unchanged():
    class Boom(Exception):
        pass

    def f(x, y):
        raise Boom("from the user's density")

    with pytest.raises(Boom, match="from the user's density"):
        otmesh.solve(f, n=9)


def test_grid_and_option_errors():
    rho = D.constant()
    with pytest.raises(ValueError, match="at least 3"):
        otmesh.solve(rho, n=2)
    with pytest.raises(ValueError, match="at least 3"):
        otmesh.solve(rho, n=(10, 1))
    with pytest.raises(TypeError, match="int"):
        otmesh.solve(rho, n=10.5)
    with pytest.raises(ValueError, match=r"bc 'nuemann' not recognised; choose from \['neumann', 'periodic'\]"):
        otmesh.solve(rho, n=9, bc="nuemann")
    with pytest.raises(ValueError, match="zero or negative width"):
        otmesh.solve(rho, n=9, domain=((0, 0), (0, 1)))
    with pytest.raises(ValueError, match="zero or negative width"):
        otmesh.solve(rho, n=9, domain=((0, 1), (1, 0)))
    with pytest.raises(ValueError, match="finite"):
        otmesh.solve(rho, n=9, domain=((0, np.inf), (0, 1)))
    with pytest.raises(ValueError, match="rtol"):
        otmesh.solve(rho, n=9, rtol=-1)
    with pytest.raises(TypeError, match="rho must be"):
        otmesh.solve("ring", n=9)
    # (not truthiness: "no" would switch it on)
    with pytest.raises(TypeError, match="semi_coarsening must be True or False, got 'no'"):
        otmesh.solve(rho, n=9, semi_coarsening="no")
    with pytest.raises(TypeError, match="semi_coarsening must be True or False"):
        otmesh.MongeAmpereSolver(n=9, semi_coarsening=1)


def test_bad_density_parameters():
    with pytest.raises(ValueError, match="alpha1"):
        D.ring(alpha1=-2, alpha2=10)
    with pytest.raises(ValueError, match="lattice direction"):
        D.linear_shock(50, direction=(1, 0.5))
    with pytest.raises(ValueError, match=r"\(0, 0\)"):
        D.linear_shock(50, direction=(0, 0))
    with pytest.raises(ValueError, match="> 0"):
        D.sampled(np.zeros((4, 4)), ((0, 1), (0, 1)))
    with pytest.raises(ValueError, match="3 x 3"):
        D.sampled(np.ones((2, 4)), ((0, 1), (0, 1)))


def test_non_convergence_raises_with_history():
    rho = D.ring(10, 200, 0.25)
    with pytest.raises(otmesh.ConvergenceError) as e:
        otmesh.solve(rho, n=65, domain=((-0.5, 0.5), (-0.5, 0.5)), max_iterations=1, nested=False, continuation=False)
    assert len(e.value.history) >= 2 and e.value.history[-1] > 1e-10
    assert e.value.result is not None and not e.value.result.converged
    assert e.value.result.min_cell_area > 0  # even the failed iterate is untangled


def test_check_false_returns_unconverged_result():
    rho = D.ring(10, 200, 0.25)
    m = otmesh.solve(
        rho, n=65, domain=((-0.5, 0.5), (-0.5, 0.5)), max_iterations=1, nested=False, continuation=False, check=False
    )
    assert not m.converged and m.status != "converged" and m.residual > 1e-10
    assert m.min_cell_area > 0


def test_unreachable_tolerance_is_reported():
    # 1e-17 is below what double precision resolves on this grid: Newton stagnates and says so
    rho = D.ring(10, 200, 0.25)
    with pytest.raises(otmesh.ConvergenceError, match="rounding"):
        otmesh.solve(rho, n=65, domain=((-0.5, 0.5), (-0.5, 0.5)), rtol=1e-17)


def test_callback_sees_finest_steps():
    seen = []
    rho = D.ring(10, 200, 0.25)
    m = otmesh.solve(rho, n=65, domain=((-0.5, 0.5), (-0.5, 0.5)), callback=lambda k, r: seen.append((k, r)))
    assert [k for k, _ in seen] == list(range(len(seen)))
    assert seen[-1][1] == pytest.approx(m.residual, rel=1e-6)
    with pytest.raises(TypeError):
        otmesh.solve(rho, n=9, callback=3)


def test_sampled_bad_values_are_counted_once_and_located():
    a = np.ones((5, 5))
    a[2, 3] = np.nan
    a[1, 1] = -np.inf
    a[4, 0] = -2.0
    with pytest.raises(ValueError) as info:
        otmesh.densities.sampled(a, ((0.0, 1.0), (0.0, 1.0)))
    msg = str(info.value)
    # -inf is infinite, not also negative; the first bad sample in "ij" order is (0.25, 0.25)
    assert "3 of 25 values are not (1 NaN, 1 infinite, 1 negative)" in msg
    assert "first at (x, y) = (0.25, 0.25) with value -inf" in msg
    # samples spanning 1e-300 .. 1e300 are valid (finite, positive) and accepted
    x = np.linspace(0.0, 1.0, 9)[:, None] * np.ones((1, 9))
    rho = otmesh.densities.sampled(np.exp(np.log(1e-300) * (1 - x) + np.log(1e300) * x), ((0, 1), (0, 1)))
    assert np.isclose(float(rho(0.5, 0.5)), 1.0, rtol=1e-9)


def test_a_density_not_periodic_on_a_periodic_axis_is_named():
    import warnings

    from otmesh.errors import PeriodicityWarning

    # The paper's sinusoidal layer (50, 10) on the unit box: periodic in x (period 1), not in y,
    # where rho is 51 at y = 0 (the layer crosses it) and 1 + 50 sech^2(10 (1 - 0.2 sin)) ~ 1 at
    # y = 1: a jump of about 50 across the y seam of a torus
    layer = D.sinusoid(50, 10)
    with pytest.warns(PeriodicityWarning, match=r"axis 1 \(periodic\): it differs by up to 5\d") as rec:
        otmesh.solve(layer, n=17, bc=("periodic", "periodic"), check=False)
    assert len(rec) == 1  # not on axis 0, where the layer is periodic
    # periodic where the box is: no warning (the layer with a Neumann y axis, a periodic shock)
    with warnings.catch_warnings():
        warnings.simplefilter("error", PeriodicityWarning)
        otmesh.solve(layer, n=17, bc=("periodic", "neumann"))
        otmesh.solve(D.linear_shock(10, 20, (1, 2)), n=17, bc="periodic")
        otmesh.MongeAmpereSolver(n=17, bc="periodic").solve(D.linear_shock(10, 20, (1, 2)))
    # and the reusable solver names it too
    with pytest.warns(PeriodicityWarning, match="axis 1"):
        otmesh.MongeAmpereSolver(n=17, bc="periodic").solve(layer, check=False)
    # in 3-D, on the one axis where rho is not periodic: 1 + cos(2 pi x) / 2 + z / 10 on a
    # 1 x 2 x 3 box differs by exactly 3 / 10 between z = 0 and z = 3 (of at most 1.8 there)
    with pytest.warns(PeriodicityWarning, match=r"axis 2 \(periodic\): it differs by up to 0\.3 \(of 1\.8\)") as rec:
        otmesh.solve(
            lambda x, y, z: 1 + 0.5 * np.cos(2 * np.pi * x) + 0.1 * z,
            n=9,
            domain=((0, 1), (0, 2), (0, 3)),
            bc="periodic",
            check=False,
        )
    assert len(rec) == 1


def test_the_cli_says_a_warning_in_one_line(capsys):
    from otmesh.cli import main

    # a ring centred at (0.4, 0.4) of the unit box, cut by both seams of the torus
    args = ["mesh", "--density", "ring", "--centre", "0.4", "0.4", "--n", "17", "--bc", "periodic"]
    assert main([*args, "--progress", "off"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2 and all(line.startswith("otmesh: warning: rho is not periodic on axis") for line in err)
