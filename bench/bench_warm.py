"""Warm starts in a time loop: otmesh.MongeAmpereSolver against cold otmesh.solve calls.

    python bench/bench_warm.py [--n 257] [--steps 100] [--dim 2] [--shift 0.005] [--density ring]

A ring (10, 100, a = 0.25) on [-1/2, 1/2]^dim whose centre moves by ``--shift`` (a fraction of
the box) per step along a slow circle; or (``--density front``) a front (50, 40), about 1/40 of
the box wide, tilted by 0.3 rad, moving along its normal by ``--shift`` per step from -0.3.
Each step is solved twice, alternately: warm (the solver starts from the previous step's mesh)
and cold (nested iteration from the identity). Prints per-call medians and totals of seconds
and Newton steps (finest grid), their ratio, the largest node difference between the warm and
cold meshes, and how many warm calls fell back to the cold solve.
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
    a = p.parse_args(argv)
    box = ((-0.5, 0.5),) * a.dim

    def rho(k):
        if a.density == "front":
            normal = (float(np.cos(0.3)), float(np.sin(0.3))) + (0.0,) * (a.dim - 2)
            return otmesh.densities.front(50, 40, normal=normal, offset=-0.3 + a.shift * k)
        ang = 2 * np.pi * k * a.shift / (2 * np.pi * 0.1)  # arc length shift per step on a circle of radius 0.1
        c = [0.1 * np.cos(ang) - 0.1, 0.1 * np.sin(ang)] + [0.0] * (a.dim - 2)
        return otmesh.densities.ring(10, 100, 0.25, centre=tuple(c))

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


if __name__ == "__main__":
    main()
