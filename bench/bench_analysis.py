"""Benchmark of the mesh analysis (otmesh.analysis, otmesh.prediction) on a large result.

    python bench/bench_analysis.py [--n 1025] [--repeat 5]

Solves the ring (10, 200, a = 0.25) on n x n nodes once, then times each analysis function and
"everything" (summary + metric tensor + alignment against it + a curved-feature prediction and
its comparison), as medians, with the solve's own time in the same run for scale.
"""

from __future__ import annotations

import argparse
import statistics
import time

import otmesh
from otmesh import analysis as A
from otmesh import prediction as P


def median_time(fn, repeat):
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--n", type=int, default=1025)
    p.add_argument("--repeat", type=int, default=5)
    a = p.parse_args(argv)
    t0 = time.perf_counter()
    m = otmesh.solve(otmesh.densities.ring(10, 200, 0.25), n=a.n, domain=((-0.5, 0.5), (-0.5, 0.5)))
    t_solve = time.perf_counter() - t0
    _ = m.theta  # the lazy quadrature for theta, part of the result

    def everything():
        A.summary(m)
        M = A.metric_tensor(m)
        A.alignment(m, M)
        P.compare(m, P.predict_curved(m, (0, 0), 0.25, alpha=(10, 200)))

    rows = [
        ("singular_values", lambda: A.singular_values(m)),
        ("skewness", lambda: A.skewness(m)),
        ("metric_tensor", lambda: A.metric_tensor(m)),
        ("alignment (own M)", lambda: A.alignment(m, A.metric_tensor(m))),
        ("equidistribution_error", lambda: A.equidistribution_error(m)),
        ("cell_areas", lambda: A.cell_areas(m)),
        ("min_angles", lambda: A.min_angles(m)),
        ("aspect_ratios", lambda: A.aspect_ratios(m)),
        ("summary (all of the above)", lambda: A.summary(m)),
        ("predict_curved + compare", lambda: P.compare(m, P.predict_curved(m, (0, 0), 0.25, alpha=(10, 200)))),
        ("everything", everything),
    ]
    print(f"# otmesh {otmesh.__version__}, n = {a.n} ({a.n * a.n} nodes), solve {t_solve:.2f} s; medians of {a.repeat}")
    print(f"{'function':30} {'seconds':>9} {'x solve':>8}")
    for name, fn in rows:
        t = median_time(fn, a.repeat)
        print(f"{name:30} {t:9.3f} {t / t_solve:8.3f}")


if __name__ == "__main__":
    main()
