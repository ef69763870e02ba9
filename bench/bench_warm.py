"""Warm starts in a time loop: otmesh.MongeAmpereSolver against cold otmesh.solve calls.

    python bench/bench_warm.py [--n 257] [--steps 100] [--dim 2] [--shift 0.005] [--density ring]
    python bench/bench_warm.py --oracle [--n 257] [--shift 0.005] [--density ring]

A ring (10, 100, a = 0.25) on [-1/2, 1/2]^dim whose centre moves by ``--shift`` (a fraction of
the box) per step along a slow circle; or (``--density front``) a front (50, 40), about 1/40 of
the box wide, tilted by 0.3 rad, moving along its normal by ``--shift`` per step from -0.3.
Each step is solved twice, alternately: warm (the solver starts from the previous step's mesh)
and cold (nested iteration from the identity). Prints per-call medians and totals of seconds
and Newton steps (finest grid), their ratio, the largest node difference between the warm and
cold meshes, and how many warm calls fell back to the cold solve.

``--oracle`` asks how good a warm start would have to be. It solves steps 0 to 3 (rtol 1e-13),
takes the solver's predictor for step 3 (phi extrapolated through steps 0-2) and its error
e = predictor - phi_3, and solves step 3 on the finest grid alone (rho sampled as the cold
solve's finest grid did, as the warm solve samples it there) from phi_3 + eps e for eps = 1,
0.1, ..., 1e-5: a start eps times as far from the solution as the predictor's, with the same
shape of error. Prints each start's
max|F|, its Newton steps and FGMRES iterations, and its time against the cold solve's (medians
of --repeat calls, alternating).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import otmesh


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--n", type=int, default=257)
    p.add_argument("--steps", type=int, default=100)
    p.add_argument("--dim", type=int, choices=[2, 3], default=2)
    p.add_argument("--shift", type=float, default=0.005, help="centre displacement per step (box = 1)")
    p.add_argument("--density", choices=["ring", "front"], default="ring")
    p.add_argument("--oracle", action="store_true", help="time solves from starts eps times the predictor's error")
    p.add_argument("--repeat", type=int, default=7, help="calls per start with --oracle (medians)")
    a = p.parse_args(argv)
    box = ((-0.5, 0.5),) * a.dim

    def rho(k):
        if a.density == "front":
            normal = (float(np.cos(0.3)), float(np.sin(0.3))) + (0.0,) * (a.dim - 2)
            return otmesh.densities.front(50, 40, normal=normal, offset=-0.3 + a.shift * k)
        ang = 2 * np.pi * k * a.shift / (2 * np.pi * 0.1)  # arc length shift per step on a circle of radius 0.1
        c = [0.1 * np.cos(ang) - 0.1, 0.1 * np.sin(ang)] + [0.0] * (a.dim - 2)
        return otmesh.densities.ring(10, 100, 0.25, centre=tuple(c))

    if a.oracle:
        oracle(a, box, rho)
        return
    solver = otmesh.MongeAmpereSolver(n=a.n, domain=box)
    solver.solve(rho(0))
    otmesh.solve(rho(0), n=a.n, domain=box)  # both paths warmed up (memory cache)
    warm_t, cold_t, warm_it, cold_it, diff, fallback = [], [], [], [], 0.0, 0
    for k in range(1, a.steps + 1):
        t0 = time.perf_counter()
        w = solver.solve(rho(k))
        warm_t.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        c = otmesh.solve(rho(k), n=a.n, domain=box)
        cold_t.append(time.perf_counter() - t0)
        warm_it.append(w.iterations)
        cold_it.append(c.iterations)
        fallback += 0 if w.report.warm_started else 1
        diff = max(diff, max(float(np.abs(x - y).max()) for x, y in zip(w.nodes, c.nodes)))
    print(
        f"# otmesh {otmesh.__version__}: {a.steps} steps of a moving {a.density}, n = {a.n}^{a.dim}, "
        f"shift {a.shift} per step"
    )
    print(f"{'':8} {'median s':>10} {'total s':>9} {'Newton/call':>12}")
    print(f"{'warm':8} {statistics.median(warm_t):10.4f} {sum(warm_t):9.2f} {statistics.mean(warm_it):12.2f}")
    print(f"{'cold':8} {statistics.median(cold_t):10.4f} {sum(cold_t):9.2f} {statistics.mean(cold_it):12.2f}")
    print(
        f"warm / cold time: median {statistics.median(w / c for w, c in zip(warm_t, cold_t)):.3f}, "
        f"total {sum(warm_t) / sum(cold_t):.3f}; max |warm - cold| node difference {diff:.1e}; "
        f"warm calls that fell back to the cold solve: {fallback}"
    )


def oracle(a, box, rho) -> None:
    """Solves of step 3 from starts between the predictor's and the solution (see the module doc)."""
    solved = [otmesh.solve(rho(k), n=a.n, domain=box, rtol=1e-13) for k in range(4)]
    exact = [m.phi for m in solved]
    predictor = 3.0 * exact[2] - 3.0 * exact[1] + exact[0]  # MongeAmpereSolver's, through three solves
    error = predictor - exact[3]
    # rho sampled on the finest grid as the cold solve did (the warm solve keeps that sampling)
    points = solved[3].report.density_points
    alone = otmesh.MongeAmpereSolver(n=a.n, domain=box, nested=False, density_points=points)
    otmesh.solve(rho(3), n=a.n, domain=box)  # both paths warmed up (memory cache)
    print(
        f"# otmesh {otmesh.__version__}: a moving {a.density}, n = {a.n}^{a.dim}, shift {a.shift} per step; "
        f"step 3 from phi_3 + eps (predictor - phi_3), max |predictor - phi_3| = {np.abs(error).max():.2e}"
    )
    print(f"{'eps':>8} {'start max|F|':>13} {'Newton':>7} {'FGMRES':>7} {'time / cold':>12}")
    for eps in (1.0, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5):
        start = np.ascontiguousarray(exact[3] + eps * error)
        ratios = []
        for _ in range(a.repeat):
            t0 = time.perf_counter()
            m = alone.solve(rho(3), phi0=start)
            t1 = time.perf_counter()
            otmesh.solve(rho(3), n=a.n, domain=box)
            ratios.append((t1 - t0) / (time.perf_counter() - t1))
        print(
            f"{eps:8.0e} {m.report.history[0]:13.2e} {m.iterations:7d} {m.krylov_iterations:7d} "
            f"{statistics.median(ratios):12.3f}"
        )


if __name__ == "__main__":
    main()
