"""Moving meshes (section 5.2): PMA against the Newton solver, the conservative moving-mesh
finite volumes (geometric conservation, mass, bounds, convergence) and the Buckley-Leverett run."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import otmesh
from conftest import SQUARE, UNIT, observed_orders
from otmesh import buckley_leverett as bl
from otmesh.conservation import ConservationLaw, cell_averages
from otmesh.errors import MovingMeshError
from otmesh.moving import PMA, smooth

RING = otmesh.densities.ring(10, 200, 0.25)


def test_pma_with_a_fixed_density_converges_to_the_newton_mesh():
    # same discretisation: PMA's steady state rho det(I + H_h phi) = const is the solver's mesh
    # (PMA samples rho at the nodes: the solver's density_points=1)
    m = otmesh.solve(RING, n=33, domain=SQUARE, density_points=1)
    pma = PMA(33, SQUARE, eps=1.0, gamma=0.1)
    steps = pma.relax(RING, dt=0.02, rtol=1e-13)  # explicit in (rho det)^(1/2): a stable step
    diff = max(np.abs(pma.x - m.x).max(), np.abs(pma.y - m.y).max())
    print("PMA steps to steady state", steps, "max node difference", diff)
    assert diff < 1e-9  # the Newton mesh has max|F| <= 1e-10; PMA stops when nodes move < 1e-13


def test_pma_periodic_and_mixed_conditions_converge_too():
    rho = otmesh.densities.sinusoid(20, 50, 0.2)
    m = otmesh.solve(rho, n=(33, 25), domain=SQUARE, bc=("periodic", "neumann"), density_points=1)
    pma = PMA((33, 25), SQUARE, bc=("periodic", "neumann"))
    pma.relax(rho, dt=0.02, rtol=1e-13)
    assert max(np.abs(pma.x - m.x).max(), np.abs(pma.y - m.y).max()) < 1e-9
    # the multigrid solve of (I - gamma Lap) gives the same steps as the exact transform
    p2 = PMA((33, 25), SQUARE, bc=("periodic", "neumann"), solver="multigrid")
    p1 = PMA((33, 25), SQUARE, bc=("periodic", "neumann"))
    for _ in range(5):
        p1.step(rho, 0.005)
        p2.step(rho, 0.005)
    assert np.abs(p1.x - p2.x).max() < 1e-9


def test_pma_refuses_a_tangling_step_and_keeps_its_state():
    pma = PMA(33, SQUARE)
    x0 = pma.x.copy()
    with pytest.raises(MovingMeshError, match=r"PMA step 1: .*dt = 100 would tangle the mesh") as e:
        pma.step(RING, dt=100.0)
    assert e.value.step == 1 and e.value.value == 100.0 and e.value.state is pma
    assert np.array_equal(pma.x, x0) and pma.steps == 0
    pma.step(RING, dt=1e-3)  # a small step is fine


def test_pma_reset_jumps_to_the_equidistributed_mesh_of_a_moved_monitor():
    # the way out when the monitor outruns the mesh: reset solves the current density by Newton
    pma = PMA(33, SQUARE)
    for _ in range(3):
        pma.step(RING, dt=0.01)
    moved = otmesh.densities.ring(10, 200, 0.25, centre=(0.2, -0.1))
    pma.reset(moved)
    m = otmesh.solve(moved, n=33, domain=SQUARE)
    # the same nodes as the solver's mesh, to rounding (phi is copied; its nodes recomputed)
    assert max(np.abs(pma.x - m.x).max(), np.abs(pma.y - m.y).max()) < 1e-13
    assert pma.steps == 3
    pma.step(moved, dt=1e-3)  # and stepping goes on from there


def test_pma_bad_density():
    pma = PMA(17, UNIT)
    pma.step(lambda x, y: 1 + x, 0.01)
    with pytest.raises(
        MovingMeshError, match=r"PMA step 2: rho must be finite and > 0.*rho = -1.0 at node \(0, 0\)"
    ) as e:
        pma.step(lambda x, y: np.where((x < 1e-9) & (y < 1e-9), -1.0, 1.0), 0.01)
    assert e.value.step == 2 and e.value.value == -1.0 and pma.steps == 1
    with pytest.raises(MovingMeshError, match=r"rho has shape \(3, 3\)"):
        pma.step(np.ones((3, 3)), 0.01)
    with pytest.raises(ValueError, match="dt must be > 0"):
        pma.step(np.ones((17, 17)), -1.0)
    with pytest.raises(ValueError, match="eps must be > 0"):
        PMA(17, UNIT, eps=0.0)
    assert np.allclose(smooth(np.full((9, 9), 2.5)), 2.5)  # the filter keeps constants


def _moved_mesh(n, amp, phase=0.0):
    """A smooth interior motion of the uniform (n+1)^2 nodes of [0, 1]^2 (boundary nodes slide)."""
    X, Y = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1), indexing="ij")
    dx = amp * np.sin(np.pi * X) * np.sin(2 * np.pi * Y + phase)
    dy = amp * np.sin(2 * np.pi * X + phase) * np.sin(np.pi * Y)
    return np.ascontiguousarray(X + dx), np.ascontiguousarray(Y + dy)


def test_remap_keeps_constants_mass_and_bounds():
    law = ConservationLaw(24, "linear", 0.0)
    law.u = np.full((24, 24), 0.7)
    for k in range(1, 6):
        law.remap(*_moved_mesh(24, 0.03, 0.7 * k))
    # geometric conservation law: the swept areas tile each cell's change of area exactly
    assert np.max(np.abs(law.u - 0.7)) < 1e-14
    geo = otmesh.analysis.cell_areas((law.x, law.y))
    assert np.max(np.abs(law.areas - geo)) < 1e-15
    rng = np.random.default_rng(3)
    law.u = rng.random((24, 24))
    m0, lo, hi = law.mass(), law.u.min(), law.u.max()
    for k in range(6, 30):
        subs = law.remap(*_moved_mesh(24, 0.06, 0.9 * k))
    assert abs(law.mass() - m0) < 1e-14 * m0  # swept fluxes only move mass between neighbours
    assert law.u.min() >= lo - 1e-14 and law.u.max() <= hi + 1e-14  # flux-corrected: no new extrema
    assert subs >= 1


def test_smooth_advection_converges_at_second_order_on_uniform_meshes():
    # linear advection of a smooth bump with velocity (0.5, 0.25) to t = 0.2 (away from the walls):
    # the limiter clips the bump's top, so L1 converges at about 2 (asserted >= 1.7)
    bump = lambda x, y: np.exp(-((x - 0.35) ** 2 + (y - 0.4) ** 2) / 0.01)
    errors = []
    for n in (32, 64, 128):
        law = ConservationLaw(n, "linear", 0.0, a=0.5, b=0.25)
        law.u = cell_averages(bump, law.x, law.y, q=4)
        t = 0.0
        while t < 0.2 - 1e-14:
            dt = min(law.max_dt(), 0.2 - t)
            law.step(dt)
            t += dt
        exact = cell_averages(lambda x, y: bump(x - 0.1, y - 0.05), law.x, law.y, q=4)
        errors.append(np.sum(np.abs(law.u - exact)) / n**2)
    orders = observed_orders(errors)
    print("smooth advection L1 errors", errors, "orders", orders)
    assert np.all(orders >= 1.7), orders


def test_smooth_advection_converges_at_second_order_on_a_moving_mesh():
    # the same bump advected on a mesh that moves faster than the flow (node speeds up to ~2,
    # phase 40 t): remap to the new mesh, then the PDE step on it. The remap's swept-area fluxes
    # use the same limited linear reconstruction, so the moving mesh keeps second order
    # (measured 2.26, 2.43; asserted >= 1.8)
    bump = lambda x, y: np.exp(-((x - 0.35) ** 2 + (y - 0.4) ** 2) / 0.01)
    errors = []
    for n in (32, 64, 128):
        law = ConservationLaw(n, "linear", 0.0, a=0.5, b=0.25)
        law.set_mesh(*_moved_mesh(n, 0.05, 0.0))
        law.u = cell_averages(bump, law.x, law.y, q=4)
        t = 0.0
        while t < 0.2 - 1e-14:
            dt = min(law.max_dt(), 0.2 - t)
            law.remap(*_moved_mesh(n, 0.05, 40 * (t + dt)))
            dt = min(dt, law.max_dt())  # the bound on the new mesh
            law.step(dt)
            t += dt
        exact = cell_averages(lambda x, y: bump(x - 0.1, y - 0.05), law.x, law.y, q=4)
        errors.append(np.sum(np.abs(law.u - exact) * law.areas))
    orders = observed_orders(errors)
    print("moving-mesh smooth advection L1 errors", errors, "orders", orders)
    assert np.all(orders >= 1.8), orders


def test_reference_averages_are_exact_for_linear_data_inside():
    # the reference's bilinear interpolant reproduces a linear u exactly (away from the half cell
    # at the walls, where it is held constant), and the midpoint rule is exact for a linear
    # integrand in a parallelogram (constant Jacobian): averages over sheared cells are exact
    n = 64
    law = ConservationLaw(n, "linear", 0.0)
    lin = lambda x, y: x + 2 * y
    ref = bl.BLResult(law.x, law.y, cell_averages(lin, law.x, law.y, q=2), 0.0, False, n)
    xi, eta = np.meshgrid(np.linspace(0, 1, 25), np.linspace(0, 1, 25), indexing="ij")
    X, Y = 0.1 + 0.75 * xi + 0.05 * eta, 0.1 + 0.8 * eta
    cx = 0.25 * (X[:-1, :-1] + X[1:, :-1] + X[1:, 1:] + X[:-1, 1:])  # parallelograms: centroids
    cy = 0.25 * (Y[:-1, :-1] + Y[1:, :-1] + Y[1:, 1:] + Y[:-1, 1:])
    res = bl.BLResult(X, Y, lin(cx, cy), 0.0, True, 24)
    assert np.max(np.abs(bl.reference_averages(res, ref) - res.u)) < 1e-13
    assert bl.l1_error(ref, ref) < 1e-15  # a run against itself
    with pytest.raises(ValueError, match="uniform-mesh run"):
        bl.reference_averages(ref, res)
    with pytest.raises(ValueError, match="kind must be"):
        bl.l1_error(res, ref, kind="max")


def test_step_bound_is_enforced():
    law = ConservationLaw(16, "buckley_leverett", bl.MU)
    law.u = cell_averages(bl.initial_condition, law.x, law.y)
    u0, d = law.u.copy(), law.max_dt()
    with pytest.raises(MovingMeshError, match=r"PDE step 1: .*exceeds the step bound max_dt") as e:
        law.step(10 * d)
    assert e.value.value == 10 * d and np.array_equal(law.u, u0)
    with pytest.raises(ValueError, match=r"u must have shape \(16, 16\)"):
        law.u = np.zeros((3, 3))
    with pytest.raises(MovingMeshError, match="area"):
        X, Y = _moved_mesh(16, 0.0)
        X[5, 5], X[6, 5] = X[6, 5], X[5, 5]  # a tangled target mesh
        law.remap(X, Y)


def test_bl_adaptive_run_conserves_and_stays_in_range():
    # accuracy against the converged reference is tested at t = 0.4 below
    r = bl.run(40, 0.1, adaptive=True)
    assert abs(r.mass_error) < 1e-12  # no flux reaches the boundary before t = 0.5
    assert abs(r.outflow) < 1e-14 * r.mass0
    assert r.min_u >= -1e-8 and r.max_u <= 1 + 1e-8
    assert r.min_cell_area > 0  # every remap checks the new mesh; this is the smallest cell seen


@pytest.fixture(scope="module")
def bl_converged():
    """The converged reference at t = 0.4: the uniform 1280 x 1280 run (bench/bl_reference.py, an
    estimated 3e-5 from the truth) block-averaged onto 160 x 160 cells, shipped as float32."""
    d = np.load(Path(__file__).parent / "data" / "bl_reference_160_t0.4.npz")
    u = d["u"].astype(np.float64)
    x, y = np.meshgrid(np.linspace(0, 1, u.shape[0] + 1), np.linspace(0, 1, u.shape[1] + 1), indexing="ij")
    return bl.BLResult(x, y, u, float(d["t"]), False, u.shape[0])


def test_bl_adaptive_40_beats_uniform_40_against_the_converged_reference(bl_converged):
    # t = 0.4, the default monitor (arc-length under the ceiling 6): measured 4.35e-3 against
    # 7.11e-3 (4.60e-3 against the full 1280 x 1280 reference: the 160 x 160 restriction moves the
    # adaptive error by 5%); asserted with room: adaptive below 0.8 of uniform
    a = bl.run(40, 0.4)
    u = bl.run(40, 0.4, adaptive=False)
    assert abs(a.mass_error) < 1e-12 and a.min_u >= -1e-12 and a.max_u <= 1 + 1e-12 and a.min_cell_area > 0
    ea, eu = bl.l1_error(a, bl_converged), bl.l1_error(u, bl_converged)
    print("t = 0.4, 40 x 40 against the converged reference: adaptive", ea, "uniform", eu)
    assert ea < 0.8 * eu


def test_bl_uniform_runs_converge_to_the_converged_reference(bl_converged):
    # the errors of the cell averages fall as the front gets resolved: measured 1.51e-2, 7.11e-3,
    # 2.88e-3 for n = 20, 40, 80 (orders 1.09, 1.30; 1.41, 1.57, 1.83 from 80 to 640 in the
    # benchmark): at least first order
    errs = [bl.l1_error(bl.run(n, 0.4, adaptive=False), bl_converged) for n in (20, 40, 80)]
    orders = observed_orders(errs)
    print("uniform BL L1 errors at t = 0.4 against the converged reference", errs, "orders", orders)
    assert np.all(orders >= 1.0), orders


def test_bl_bad_input():
    with pytest.raises(ValueError, match=r"u must have shape \(10, 10\)"):
        bl.run(10, 0.01, u0=np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"monitor of the initial data .* must be finite and > 0"):
        bl.run(10, 0.05, monitor=lambda ux, uy: np.where(ux > 1e9, 1.0, -1.0))
    # a monitor that turns bad later: the PMA step refuses it, with the last good state
    with pytest.raises(MovingMeshError, match=r"rho must be finite and > 0") as e:
        bl.run(10, 0.05, monitor=lambda ux, uy: np.where(np.abs(ux) > 1e-3, 1.0, -1.0), u0=np.zeros((10, 10)))
    assert isinstance(e.value.state, bl.BLResult) and e.value.state.t == 0.0  # last good state
    with pytest.raises(ValueError, match="n must be an integer >= 4"):
        bl.run(2, 0.1)
    with pytest.raises(ValueError, match="max_compression must be > 1"):
        bl.run(10, 0.1, max_compression=0.5)
    with pytest.raises(ValueError, match="mesh_every must be an integer >= 1"):
        bl.run(10, 0.1, mesh_every=0)


def test_cli_bl(tmp_path):
    out = tmp_path / "bl.npz"
    r = subprocess.run(
        [sys.executable, "-m", "otmesh", "bl", "--n", "16", "--t-end", "0.02", "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    f = np.load(out)
    assert f["x"].shape == (17, 17) and f["u"].shape == (16, 16) and float(f["t"]) == pytest.approx(0.02)
    r = subprocess.run([sys.executable, "-m", "otmesh", "bl", "--out", "x.txt"], capture_output=True, text=True)
    assert r.returncode == 2 and ".npz" in r.stderr
