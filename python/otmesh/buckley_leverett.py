"""The Buckley-Leverett example of section 5.2: a moving mesh following a curved front.

    u_t + f(u)_x + g(u)_y = mu Lap u on [0, 1]^2,  F(u) = u^2 / (u^2 + (1-u)^2),
    f = F/3, g = (F/3)(1 - 5 (1-u)^2),  mu = 1.1e-3,
    u = 1 in the disc of radius sqrt(1/18) about (1/2, 1/2), 0 outside

(the classic problem on [-1.5, 1.5]^2 with diffusion 0.01, rescaled to the unit square). The
adaptive run moves the mesh by PMA once every ``mesh_every`` PDE steps (monitor: the arc-length
monitor sqrt(1 + alpha |grad u|^2) under a smooth ceiling, smoothed), remaps u conservatively onto
the new mesh and takes the PDE steps on it; ``adaptive=False`` keeps the uniform mesh (the
baseline). The initial mesh is the Monge-Ampere mesh (:func:`otmesh.solve`) of the monitor of the
initial disc smoothed over two cells. :data:`PAPER` holds section 5.2's own settings.

The explicit step is bounded by the thinnest cell, so the monitor's ceiling decides the cost: the
paper's monitor (alpha = 1, no ceiling) makes cells ~1e-4 wide and ~5000 steps for t = 0.4 at
n = 80; the default ceiling 6 makes ~500. Errors are measured by :func:`l1_error` against a
finer uniform run (``bench/bl_reference.py``, ``bench/bench_bl.py``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from . import _checks
from .conservation import ConservationLaw, cell_averages
from .errors import MovingMeshError
from .moving import PMA, arc_length_monitor

__all__ = [
    "PAPER",
    "BLResult",
    "ceiling",
    "initial_condition",
    "run",
    "l1_error",
    "reference_averages",
    "reference_function",
]

MU = 1.1e-3
R0 = math.sqrt(1.0 / 18.0)
#: The settings of section 5.2 (Fig. blmesh): the arc-length monitor with alpha = 1 and no ceiling,
#: PMA relaxation time 1, the mesh moved before every PDE step.
PAPER: dict[str, Any] = {"alpha": 1.0, "max_compression": math.inf, "eps": 1.0, "mesh_every": 1}


def initial_condition(x, y):
    """u = 1 inside the disc of radius sqrt(1/18) about (0.5, 0.5), 0 outside.

    Parameters
    ----------
    x, y : array_like
        Coordinates.

    Returns
    -------
    numpy.ndarray
        u0 at the points.

    Examples
    --------
    >>> from otmesh import buckley_leverett as bl
    >>> float(bl.initial_condition(0.5, 0.5)), float(bl.initial_condition(0.0, 0.0))
    (1.0, 0.0)
    """
    return (((np.asarray(x) - 0.5) ** 2 + (np.asarray(y) - 0.5) ** 2) < 1.0 / 18.0).astype(np.float64)


@dataclass
class BLResult:
    """A Buckley-Leverett run: the final mesh nodes x, y (n+1, n+1), cell averages u (n, n), time t.

    Also: steps (outer PMA/PDE alternations), pde_steps, pma_steps (including substeps),
    mass0 / mass (sum u |K| at the start and end), outflow (mass that left through the boundary),
    min_u / max_u over the whole run, min_cell_area over the whole run, seconds and the split
    ``timings`` (monitor, pma, remap, pde), and ``snapshots`` (dicts t, x, y, u) if asked for.

    Examples
    --------
    >>> from otmesh import buckley_leverett as bl
    >>> r = bl.run(8, 0.01)  # 8 x 8 cells to t = 0.01
    >>> r.u.shape, r.x.shape, round(r.t, 12)
    ((8, 8), (9, 9), 0.01)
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
        """(mass + outflow - mass0) / mass0: zero up to rounding for a conservative scheme.

        Examples
        --------
        >>> from otmesh import buckley_leverett as bl
        >>> r = bl.run(8, 0.01)  # 8 x 8 cells to t = 0.01
        >>> abs(r.mass_error) < 1e-12
        True
        """
        return (self.mass + self.outflow - self.mass0) / self.mass0

    def save(self, path) -> str:
        """``.npz`` with x, y, u, t (and the run's figures); numpy.load reads it.

        Parameters
        ----------
        path : str or path-like
            The file (``.npz`` is added if missing).

        Returns
        -------
        str
            The path written.

        Examples
        --------
        >>> from otmesh import buckley_leverett as bl
        >>> r = bl.run(8, 0.01)  # 8 x 8 cells to t = 0.01
        >>> import os, tempfile, numpy as np
        >>> path = r.save(os.path.join(tempfile.mkdtemp(), "bl.npz"))
        >>> sorted(np.load(path))[:4]
        ['adaptive', 'mass', 'mass0', 'outflow']
        """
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


def ceiling(rho, top: float, sharpness: float = 4.0) -> np.ndarray:
    """A smooth ceiling of a monitor: rho / (1 + (rho / top)^p)^(1/p), p = ``sharpness``.

    About rho where rho << top, about top where rho >> top, never above top, and smooth (a hard
    min(rho, top) has a kink that stalls Newton's method in the initial Monge-Ampere solve).

    Parameters
    ----------
    rho : array_like
        Monitor values (> 0).
    top : float
        The ceiling (``math.inf``: none).
    sharpness : float
        p: how closely the ceiling follows min(rho, top).

    Returns
    -------
    numpy.ndarray
        The bounded monitor, of rho's shape.

    Examples
    --------
    >>> [round(float(ceiling(r, 6.0)), 4) for r in (1.0, 6.0, 1e6)]
    [0.9998, 5.0454, 6.0]
    """
    r = np.asarray(rho, dtype=np.float64)
    if top == math.inf:
        return r
    return r / (1.0 + (r / top) ** sharpness) ** (1.0 / sharpness)


def _initial_mesh(n: int, monitor: Callable):
    """The Monge-Ampere mesh of the run's monitor of the initial disc, its edge smoothed over two
    cells (u = (1 - tanh((r - R0) / d)) / 2, d = 2 / n)."""
    from . import densities
    from .solver import solve

    d = 2.0 / n

    def rho0(x, y):
        dx, dy = x - 0.5, y - 0.5
        r = np.maximum(np.hypot(dx, dy), 1e-300)
        g = -0.5 / d / np.cosh((r - R0) / d) ** 2  # du/dr
        return monitor(g * dx / r, g * dy / r)

    # a starting mesh: 1e-8 is plenty, and an unconverged but valid last iterate will do (PMA
    # takes over from it); a solve that ends tangled starts PMA from the uniform mesh
    m = solve(
        densities.from_callable(rho0), n=n + 1, domain=((0.0, 1.0), (0.0, 1.0)), bc="neumann", rtol=1e-8, check=False
    )
    return m if m.min_cell_area > 0 else None


def run(
    n: int = 80,
    t_end: float = 0.4,
    adaptive: bool = True,
    *,
    mu: float = MU,
    eps: float = 0.1,
    gamma: float = 0.1,
    smoothing: int = 8,
    cfl: float = 0.9,
    alpha: float = 0.1,
    max_compression: float = 6.0,
    mesh_every: int = 4,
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
    eps, gamma, smoothing : PMA parameters (see :class:`otmesh.moving.PMA`): relaxation time
        0.1 (the paper's 1 lets the mesh lag the front), velocity smoothing, 8 passes of the
        monitor filter.
    cfl : float
        Fraction of the scheme's monotone step bound.
    alpha, max_compression : float
        The monitor is sqrt(1 + alpha |grad u|^2) under the smooth ceiling ``max_compression``
        (:func:`ceiling`): the arc-length monitor bounded so that no cell is asked to be more
        than ``max_compression`` times smaller (in area) than where u is flat. The ceiling
        bounds the explicit step (the paper's monitor, alpha = 1 with no ceiling, makes cells
        ~1e-4 wide and takes ~5000 steps; ``bench/bench_bl.py`` measures the trade-off).
    mesh_every : int
        Move the mesh (monitor, PMA step, remap) once every ``mesh_every`` PDE steps, by the
        whole interval at once.
    u0 : callable or array (n, n), optional
        Initial data: a function of (x, y) averaged over the cells, or cell averages on the initial
        mesh (for these the initial mesh is uniform). Default: the disc of section 5.2, whose
        initial mesh is the Monge-Ampere mesh of the monitor of the disc smoothed over two cells.
    monitor : callable, optional
        rho = monitor(ux, uy) from grad u at the nodes, used as given (``alpha`` and
        ``max_compression`` shape the default monitor only).
    snapshot_times : sequence of float
        Times at which to keep a copy of (x, y, u) in ``result.snapshots``.
    progress : callable, optional
        progress(t, t_end, steps) after every step.
    max_pma_substeps : int
        A PMA step that would tangle the mesh is split into up to this many substeps.

    Returns
    -------
    BLResult
        The final state and the run's figures.

    Raises
    ------
    ValueError
        A bad argument (named), or a monitor that is not finite and > 0 on the initial data.
    MovingMeshError
        If the monitor returns non-positive values, or the mesh cannot be kept untangled even with
        ``max_pma_substeps`` PMA substeps. ``error.state`` is the last good state as a BLResult.

    Examples
    --------
    >>> from otmesh import buckley_leverett as bl
    >>> r = bl.run(8, 0.01)  # 8 x 8 cells to t = 0.01
    >>> r.pde_steps > 0, r.min_u >= 0, r.max_u <= 1 + 1e-12
    (True, True, True)
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 4:
        raise ValueError(f"n must be an integer >= 4 (cells per axis), got {n!r}")
    n = int(n)
    T = _checks.positive(t_end, "t_end")
    snaps = sorted(_checks.positive(s, "snapshot time", allow_zero=True) for s in snapshot_times)
    timings = {"initial_mesh": 0.0, "monitor": 0.0, "pma": 0.0, "remap": 0.0, "pde": 0.0}
    t_start = time.perf_counter()
    fv = ConservationLaw(n, "buckley_leverett", mu, cfl=cfl)
    al = _checks.positive(alpha, "alpha")
    cap = float(max_compression)
    if not cap > 1.0:
        raise ValueError(f"max_compression must be > 1 (or inf), got {max_compression!r}")
    if isinstance(mesh_every, bool) or not isinstance(mesh_every, (int, np.integer)) or mesh_every < 1:
        raise ValueError(f"mesh_every must be an integer >= 1, got {mesh_every!r}")
    mon = monitor or (lambda ux, uy: ceiling(arc_length_monitor(ux, uy, al), cap))
    pma = None
    if adaptive:
        a = time.perf_counter()
        try:  # the disc's own initial mesh; other initial data start on the uniform mesh
            m0 = None if u0 is not None else _initial_mesh(n, mon)
        except ValueError as e:
            raise ValueError(f"the monitor of the initial data (for the initial mesh): {e}") from None
        pma = PMA(n + 1, ((0.0, 1.0), (0.0, 1.0)), "neumann", eps=eps, gamma=gamma, smoothing=smoothing, start=m0)
        fv.set_mesh(pma.x, pma.y)
        timings["initial_mesh"] = time.perf_counter() - a
    if u0 is None or callable(u0):
        fv.u = cell_averages(initial_condition if u0 is None else u0, fv.x, fv.y)
    else:
        fv.u = u0  # validated: shape (n, n), finite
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
        bound = fv.max_dt() if predicted == np.inf else 0.97 * predicted
        dt = min(bound * (mesh_every if pma is not None else 1), target - t)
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


def _is_uniform_grid(x: np.ndarray, y: np.ndarray) -> bool:
    gx = np.linspace(x[0, 0], x[-1, 0], x.shape[0])
    gy = np.linspace(y[0, 0], y[0, -1], y.shape[1])
    return bool(np.allclose(x, gx[:, None], rtol=0, atol=1e-12) and np.allclose(y, gy[None, :], rtol=0, atol=1e-12))


def reference_function(reference: BLResult) -> Callable:
    """The bilinear interpolant of a uniform-grid run's cell averages (at the cell centres; the
    values of the edge cells held to the walls): a second-order accurate u(x, y) of the reference.

    Parameters
    ----------
    reference : BLResult
        A uniform-mesh run.

    Returns
    -------
    callable
        u(x, y) on arrays.

    Raises
    ------
    ValueError
        The reference is not a uniform-mesh run.

    Examples
    --------
    >>> from otmesh import buckley_leverett as bl
    >>> ref = bl.run(8, 0.01, adaptive=False)
    >>> f = bl.reference_function(ref)
    >>> round(float(f(0.5, 0.5)), 2)  # inside the disc
    1.0
    """
    if not _is_uniform_grid(reference.x, reference.y):
        raise ValueError("the reference must be a uniform-mesh run (adaptive=False)")
    u = np.asarray(reference.u, dtype=np.float64)
    nx, ny = u.shape
    x0, x1, y0, y1 = reference.x[0, 0], reference.x[-1, 0], reference.y[0, 0], reference.y[0, -1]
    hx, hy = (x1 - x0) / nx, (y1 - y0) / ny

    def f(x, y):
        s = np.clip((np.asarray(x) - x0) / hx - 0.5, 0.0, nx - 1.0)
        t = np.clip((np.asarray(y) - y0) / hy - 0.5, 0.0, ny - 1.0)
        i = np.minimum(s.astype(np.int64), nx - 2)
        j = np.minimum(t.astype(np.int64), ny - 2)
        a, b = s - i, t - j
        return (1 - a) * ((1 - b) * u[i, j] + b * u[i, j + 1]) + a * ((1 - b) * u[i + 1, j] + b * u[i + 1, j + 1])

    return f


def reference_averages(result: BLResult, reference: BLResult) -> np.ndarray:
    """The reference's averages over the result's cells: exact block averages when the result is a
    uniform grid nested in the reference's, otherwise q x q midpoint quadrature in each cell of the
    reference's bilinear interpolant (:func:`reference_function`), q chosen so the points are at
    most one reference cell apart in the largest cell.

    Parameters
    ----------
    result : BLResult
        The run whose cells to average over.
    reference : BLResult
        A finer uniform run.

    Returns
    -------
    numpy.ndarray
        One average per cell of ``result``.

    Examples
    --------
    >>> from otmesh import buckley_leverett as bl
    >>> ref = bl.run(16, 0.01, adaptive=False)
    >>> coarse = bl.run(8, 0.01, adaptive=False)
    >>> bl.reference_averages(coarse, ref).shape  # exact block averages: a nested uniform grid
    (8, 8)
    """
    f = reference_function(reference)
    x, y = result.x, result.y
    (nr, mr), (n, m) = np.shape(reference.u), (x.shape[0] - 1, x.shape[1] - 1)
    if (
        _is_uniform_grid(x, y)
        and nr % n == 0
        and mr % m == 0
        and np.allclose(
            [x[0, 0], x[-1, 0], y[0, 0], y[0, -1]],
            [reference.x[0, 0], reference.x[-1, 0], reference.y[0, 0], reference.y[0, -1]],
            rtol=0,
            atol=1e-12,
        )
    ):  # a uniform grid nested in the reference's: the exact block averages
        return np.asarray(reference.u, dtype=np.float64).reshape(n, nr // n, m, mr // m).mean(axis=(1, 3))
    h_ref = min(np.diff(reference.x[:, 0]).min(), np.diff(reference.y[0, :]).min())
    edge = max(
        float(np.hypot(np.diff(x, axis=0), np.diff(y, axis=0)).max()),
        float(np.hypot(np.diff(x, axis=1), np.diff(y, axis=1)).max()),
    )
    q = int(min(32, max(2, np.ceil(edge / h_ref))))
    return cell_averages(f, x, y, q=q)


def l1_error(result: BLResult, reference: BLResult, kind: str = "average") -> float:
    """The L1 distance of a run from a reference run over [0, 1]^2.

    Parameters
    ----------
    result, reference : BLResult
        ``reference`` a finer uniform run (for ``kind="average"``).
    kind : "average" or "sampled"
        ``"average"`` (default): sum over the result's cells K of |u_K - ref_K| |K|, with ref_K the
        reference's average over K (:func:`reference_averages`): the error of the scheme's cell
        averages, the quantity a finite-volume scheme computes. ``"sampled"``: the piecewise
        constant result against the reference at the reference's cell centroids (exact point
        location), which adds the first-order error of representing u by constants on the
        result's cells.

    Returns
    -------
    float
        The L1 distance.

    Raises
    ------
    ValueError
        An unknown ``kind``, a non-uniform reference, or reference points outside the mesh.

    Examples
    --------
    >>> from otmesh import buckley_leverett as bl
    >>> ref = bl.run(16, 0.01, adaptive=False)
    >>> e = bl.l1_error(bl.run(8, 0.01, adaptive=False), ref)
    >>> 0 < e < 0.1
    True
    """
    if kind == "average":
        ref = reference_averages(result, reference)
        from .analysis import cell_areas

        area = cell_areas((result.x, result.y))
        return float(np.sum(np.abs(np.asarray(result.u) - ref) * area))
    if kind != "sampled":
        raise ValueError(f"kind must be 'average' or 'sampled', got {kind!r}")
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
