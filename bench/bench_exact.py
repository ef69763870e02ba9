"""Benchmark of the exact solutions (otmesh.exact): the radial map and the linear-feature map.

    python bench/bench_exact.py [--samples 1000000] [--repeat 5]

Radial: for each (alpha1, alpha2, a) and dimension it times the whole solve for 10^6 radii
(build the cumulative integral + invert it at every sample, `radMA2nd`), and in the same run two
numpy references on the same samples: one evaluation of rho (np.cosh) -- the least any method
touching rho per sample can cost -- and, in 2-D, a vectorised bisection on the closed form `FR`
to the same accuracy (the obvious alternative when a closed form exists; none does in 3-D).
Linear features: the map x(xi) of section 3.2.2 (two shocks) on a 1025 x 1025 grid.
Medians over the repeats.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time

import numpy as np

import otmesh
from otmesh import exact


def median_time(fn, repeat):
    ts, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), out


def bisection_FR(r, a1, a2, a, theta, steps=60):
    """R with R^2 + (a1/a2)(tanh(a2(R^2 - a^2)) + tanh(a2 a^2)) = theta r^2, by vectorised bisection."""
    target = theta * r * r
    lo, hi = np.zeros_like(r), np.full_like(r, 1.0)
    ar, t0 = a1 / a2, np.tanh(a2 * a * a)
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        below = mid * mid + ar * (np.tanh(a2 * (mid * mid - a * a)) + t0) < target
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    return 0.5 * (lo + hi)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--samples", type=int, default=10**6)
    p.add_argument("--repeat", type=int, default=5)
    a = p.parse_args(argv)
    print(
        f"# otmesh {otmesh.__version__} on {platform.machine()}, Python {platform.python_version()}, "
        f"numpy {np.__version__}; medians of {a.repeat}"
    )
    r = np.linspace(0.0, 0.5, a.samples)
    print(f"\nradial map, {a.samples:.0e} radii in [0, r*], r* = R* = 1/2 (s = seconds)")
    print(
        f"{'alpha1':>7} {'alpha2':>7} {'a':>5} {'d':>2} {'solve s':>9} {'panels':>7} {'rho eval s':>11} "
        f"{'solve/rho':>9} {'bisect s':>9} {'bisect/solve':>12} {'max|dR| vs bisect':>18}"
    )
    for a1, a2, aa in [(10, 200, 0.0), (50, 100, 0.0), (10, 200, 0.25), (50, 100, 0.25), (1e3, 1e4, 0.25)]:
        prof = exact.rho_sech(a1, a2, aa)
        for d in (2, 3):

            def solve():
                sol = exact.radial(prof, 0.5, 0.5, dim=d)
                return sol, sol.R(r)

            t, (sol, R) = median_time(solve, a.repeat)
            t_rho, _ = median_time(lambda: 1 + a1 / np.cosh(a2 * (r * r - aa * aa)) ** 2, a.repeat)
            if d == 2:
                t_b, Rb = median_time(lambda: bisection_FR(r, a1, a2, aa, sol.theta), max(1, a.repeat // 2))
                extra = f"{t_b:9.3f} {t_b / t:12.1f} {np.max(np.abs(Rb - R)):18.1e}"
            else:
                extra = f"{'-':>9} {'-':>12} {'-':>18}"
            print(
                f"{a1:7g} {a2:7g} {aa:5g} {d:2d} {t:9.3f} {sol._core.cumulative.panels:7d} {t_rho:11.4f} "
                f"{t / t_rho:9.1f} {extra}"
            )
    n = 1025
    lf = exact.linear_features(exact.periodic_shock(50.0), exact.periodic_shock(10.0, 25.0), direction=(1, 1))
    XI, ETA = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n), indexing="ij")
    t, _ = median_time(lambda: lf.map(XI, ETA), a.repeat)
    t_r, _ = median_time(lambda: lf.rho(XI, ETA), a.repeat)
    print(
        f"\nlinear features (two shocks, 3.2.2): map on {n} x {n} nodes {t:.3f} s; one rho(x, y) "
        f"evaluation on the same nodes {t_r:.3f} s (ratio {t / t_r:.1f})"
    )


if __name__ == "__main__":
    main()
