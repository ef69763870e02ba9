"""The Buckley-Leverett example of section 5.2: a moving mesh following a curved front.

    u_t + f(u)_x + g(u)_y = mu Lap u on [0, 1]^2,  F(u) = u^2 / (u^2 + (1-u)^2),
    f = F/3, g = (F/3)(1 - 5 (1-u)^2),  mu = 1.1e-3,
    u = 1 in the disc of radius sqrt(1/18) about (1/2, 1/2), 0 outside

(the classic problem on [-1.5, 1.5]^2 with diffusion 0.01, rescaled to the unit square). The
adaptive run alternates a PMA step of the mesh (arc-length monitor sqrt(1 + |grad u|^2), smoothed)
with the conservative remap of u and a PDE step on the new mesh; ``adaptive=False`` keeps the
uniform mesh (the baseline). The initial mesh is the Monge-Ampere mesh (:func:`otmesh.solve`) of
the monitor of the initial disc smoothed over two cells.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from . import _checks
from .conservation import ConservationLaw, cell_averages
from .errors import MovingMeshError
from .moving import PMA, arc_length_monitor

__all__ = ["BLResult", "initial_condition", "run", "l1_error"]

MU = 1.1e-3
R0 = math.sqrt(1.0 / 18.0)


def initial_condition(x, y):
    """u = 1 inside the disc of radius sqrt(1/18) about (0.5, 0.5), 0 outside."""
    return (((np.asarray(x) - 0.5) ** 2 + (np.asarray(y) - 0.5) ** 2) < 1.0 / 18.0).astype(np.float64)


@dataclass
class BLResult:
    """A Buckley-Leverett run: the final mesh nodes x, y (n+1, n+1), cell averages u (n, n), time t.

    Also: steps (outer PMA/PDE alternations), pde_steps, pma_steps (including substeps),
    mass0 / mass (sum u |K| at the start and end), outflow (mass that left through the boundary),
    min_u / max_u over the whole run, min_cell_area over the whole run, seconds and the split
    ``timings`` (monitor, pma, remap, pde), and ``snapshots`` (dicts t, x, y, u) if asked for.
    """

    x: np.ndarray
    y: np.ndarray
    u: np.ndarray
    t: float
    adaptive: bool
    n: int
    steps: int = 0
    pde_steps: int = 0
    pma_steps: int = 0
    mass0: float = 0.0
    mass: float = 0.0
    outflow: float = 0.0
    min_u: float = 0.0
    max_u: float = 1.0
    min_cell_area: float = 0.0
    seconds: float = 0.0
    timings: dict = field(default_factory=dict)
    snapshots: list = field(default_factory=list)

    @property
    def mass_error(self) -> float:
        """(mass + outflow - mass0) / mass0: zero up to rounding for a conservative scheme."""
        return (self.mass + self.outflow - self.mass0) / self.mass0

    def save(self, path) -> str:
        """``.npz`` with x, y, u, t (and the run's figures); numpy.load reads it."""
        import os

        p = os.fspath(path)
        np.savez(
            p,
            x=self.x,
            y=self.y,
            u=self.u,
            t=np.float64(self.t),
            adaptive=np.bool_(self.adaptive),
            mass0=np.float64(self.mass0),
            mass=np.float64(self.mass),
            outflow=np.float64(self.outflow),
            steps=np.int64(self.steps),
            seconds=np.float64(self.seconds),
        )
        return p if p.endswith(".npz") else p + ".npz"


def _initial_mesh(n: int):
    from . import densities
    from .solver import solve

    d = 2.0 / n  # the initial disc's edge smoothed over two cells

    def rho0(x, y):
        r = np.hypot(x - 0.5, y - 0.5)
        return np.sqrt(1.0 + (0.5 / d / np.cosh((r - R0) / d) ** 2) ** 2)

    return solve(densities.from_callable(rho0), n=n + 1, domain=((0.0, 1.0), (0.0, 1.0)), bc="neumann")


def run(
    n: int = 80,
    t_end: float = 0.4,
    adaptive: bool = True,
    *,
    mu: float = MU,
    eps: float = 1.0,
    gamma: float = 0.1,
    smoothing: int = 8,
    cfl: float = 0.9,
    alpha: float = 1.0,
    u0=None,
    monitor: Callable | None = None,
    snapshot_times=(),
    progress: Callable | None = None,
    max_pma_substeps: int = 64,
) -> BLResult:
    """Run the Buckley-Leverett problem of section 5.2 to ``t_end``.

    Parameters
    ----------
    n : int
        Cells per axis (the paper's 80).
    t_end : float
        Final time (0.4 for Fig. blmesh, 0.44 for Fig. blmesh2).
    adaptive : bool
        Move the mesh by PMA (True) or keep it uniform.
    mu : float
        Diffusion (1.1e-3).
    eps, gamma, smoothing : PMA parameters (see :class:`otmesh.moving.PMA`); 8 passes of the
        monitor filter (measured at n = 80, t = 0.4: 2, 4, 8, 16 passes give L1 errors 2.24e-3,
        2.01e-3, 1.92e-3, 2.00e-3 in 19.9, 18.0, 15.4, 11.9 s).
    cfl : float
        Fraction of the scheme's monotone step bound.
    alpha : float
        The monitor is sqrt(1 + alpha |grad u|^2); the paper's alpha = 1 puts about a third of the
        cells into the front (smaller alpha: fewer, and larger time steps).
    u0 : callable or array (n, n), optional
        Initial data: a function of (x, y) averaged over the cells, or cell averages on the initial
        mesh. Default: the disc of section 5.2.
    monitor : callable, optional
        rho = monitor(ux, uy) from grad u at the nodes; default the arc-length monitor.
    snapshot_times : sequence of float
        Times at which to keep a copy of (x, y, u) in ``result.snapshots``.
    progress : callable, optional
        progress(t, t_end, steps) after every step.

    Raises
    ------
    MovingMeshError
        If the monitor returns non-positive values, or the mesh cannot be kept untangled even with
        ``max_pma_substeps`` PMA substeps. ``error.state`` is the last good state as a BLResult.
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 4:
        raise ValueError(f"n must be an integer >= 4 (cells per axis), got {n!r}")
    n = int(n)
    T = _checks.positive(t_end, "t_end")
    snaps = sorted(_checks.positive(s, "snapshot time", allow_zero=True) for s in snapshot_times)
    timings = {"initial_mesh": 0.0, "monitor": 0.0, "pma": 0.0, "remap": 0.0, "pde": 0.0}
    t_start = time.perf_counter()
    fv = ConservationLaw(n, "buckley_leverett", mu, cfl=cfl)
    pma = None
    if adaptive:
        a = time.perf_counter()
        m0 = _initial_mesh(n)
        pma = PMA(n + 1, ((0.0, 1.0), (0.0, 1.0)), "neumann", eps=eps, gamma=gamma, smoothing=smoothing, start=m0)
        fv.set_mesh(pma.x, pma.y)
        timings["initial_mesh"] = time.perf_counter() - a
    if u0 is None or callable(u0):
        fv.u = cell_averages(initial_condition if u0 is None else u0, fv.x, fv.y)
    else:
        fv.u = u0  # validated: shape (n, n), finite
    al = _checks.positive(alpha, "alpha")
    mon = monitor or (lambda ux, uy: arc_length_monitor(ux, uy, al))
    res = BLResult(
        fv.x,
        fv.y,
        fv.u,
        0.0,
        adaptive,
        n,
        mass0=fv.mass(),
        min_u=float(fv.u.min()),
        max_u=float(fv.u.max()),
        min_cell_area=float(fv.areas.min()),
    )

    def snapshot():
        snap = {"t": fv.t, "x": fv.x.copy(), "y": fv.y.copy(), "u": fv.u.copy()}
        if pma is not None:  # the mesh as a MeshResult (J, analysis, plotting) with its monitor
            ux, uy = fv.node_gradient()
            snap["mesh"] = pma.as_result(mon(ux, uy))
        res.snapshots.append(snap)

    def finish():
        res.x, res.y, res.u, res.t = fv.x, fv.y, fv.u, fv.t
        res.mass, res.outflow, res.pde_steps = fv.mass(), fv.boundary_outflow, fv.steps
        res.pma_steps = 0 if pma is None else pma.steps
        res.seconds = time.perf_counter() - t_start
        res.timings = dict(timings)
        return res

    while snaps and snaps[0] <= 0.0:
        snapshot()
        snaps.pop(0)
    t = 0.0
    predicted = np.inf  # the step bound on the mesh after the last move: meshes compress gradually
    while t < T * (1 - 1e-13):
        target = min(T, snaps[0]) if snaps else T
        # the bound after the last move predicts this one (meshes compress gradually); the PDE
        # substeps below take care of any shortfall
        dt = min(fv.max_dt() if predicted == np.inf else 0.97 * predicted, target - t)
        if pma is not None:
            a = time.perf_counter()
            ux, uy = fv.node_gradient()
            rho = mon(ux, uy)
            b = time.perf_counter()
            timings["monitor"] += b - a
            phi0, k = pma._core.phi.copy(), 1
            steps0, t0 = pma.steps, pma.t
            while True:
                try:
                    for _ in range(k):
                        pma.step(rho, dt / k)
                    break
                except MovingMeshError as e:
                    if "tangle" not in str(e) or k >= max_pma_substeps:
                        raise MovingMeshError(
                            f"Buckley-Leverett at t = {t:.6g} (step {res.steps + 1}): {e}",
                            res.steps + 1,
                            e.value,
                            finish(),
                        ) from None
                    pma._core.phi = phi0
                    pma.steps, pma.t, pma._nodes = steps0, t0, None
                    k *= 2
            c = time.perf_counter()
            timings["pma"] += c - b
            fv.remap(pma.x, pma.y)
            timings["remap"] += time.perf_counter() - c
            predicted = fv.max_dt()
        a = time.perf_counter()
        rem = dt
        while rem > 1e-15 * T:
            h = min(fv.max_dt(), rem)
            info = fv.step(h)
            rem -= h
            res.min_u = min(res.min_u, info["min_u"])
            res.max_u = max(res.max_u, info["max_u"])
        timings["pde"] += time.perf_counter() - a
        t += dt
        res.steps += 1
        if pma is not None:
            res.min_cell_area = min(res.min_cell_area, float(fv.areas.min()))
        if snaps and t >= snaps[0] * (1 - 1e-13):
            snapshot()
            snaps.pop(0)
        if progress is not None:
            progress(t, T, res.steps)
    return finish()


def l1_error(result: BLResult, reference: BLResult) -> float:
    """The L1 difference of two runs' piecewise-constant solutions over [0, 1]^2, sampled at the
    reference's cell centroids (point location in the result's quadrilateral mesh, exact)."""
    from ._locate import locate_in_quads

    xr, yr = reference.x, reference.y
    cx = 0.25 * (xr[:-1, :-1] + xr[1:, :-1] + xr[1:, 1:] + xr[:-1, 1:])
    cy = 0.25 * (yr[:-1, :-1] + yr[1:, :-1] + yr[1:, 1:] + yr[:-1, 1:])
    cells = locate_in_quads(result.x, result.y, cx.ravel(), cy.ravel())
    if (cells < 0).any():
        raise ValueError(f"{int((cells < 0).sum())} reference points fall outside the mesh")
    uh = result.u.ravel()[cells]
    area = 0.5 * (
        (xr[1:, 1:] - xr[:-1, :-1]) * (yr[:-1, 1:] - yr[1:, :-1])
        - (xr[:-1, 1:] - xr[1:, :-1]) * (yr[1:, 1:] - yr[:-1, :-1])
    )
    return float(np.sum(np.abs(uh - reference.u.ravel()) * area.ravel()))
