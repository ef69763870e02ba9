"""Accuracy per second on the Buckley-Leverett problem of section 5.2 (t = 0.4).

    python bench/bench_bl.py [--ref 400] [--uniform 80 160 320] [--adaptive 80] [--t-end 0.4]

Runs the reference (uniform, --ref cells per axis), the uniform baselines and the adaptive (PMA)
runs, and prints for each: L1 error against the reference (sampled at the reference's cell
centroids by exact point location), wall time, steps, mass error (relative, after adding the
boundary outflow) and the range of u; for the uniform runs the observed L1 order; for the adaptive
runs the split of time between the monitor, PMA, the remap and the PDE, and peak memory.
"""

from __future__ import annotations

import argparse
import math
import resource
import time

import otmesh
from otmesh import buckley_leverett as bl


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--ref", type=int, default=400)
    p.add_argument("--uniform", type=int, nargs="*", default=[80, 160, 320])
    p.add_argument("--adaptive", type=int, nargs="*", default=[80])
    p.add_argument("--t-end", type=float, default=0.4)
    p.add_argument(
        "--alpha",
        type=float,
        nargs="*",
        default=[0.1],
        help="extra adaptive runs with the monitor sqrt(1 + alpha |grad u|^2)",
    )
    p.add_argument(
        "--smoothing", type=int, nargs="*", default=[4, 16], help="extra adaptive runs with these monitor filter passes"
    )
    a = p.parse_args(argv)
    print(f"# otmesh {otmesh.__version__}: Buckley-Leverett (section 5.2), t = {a.t_end}, mu = {bl.MU}")
    t0 = time.perf_counter()
    ref = bl.run(a.ref, a.t_end, adaptive=False)
    print(f"# reference: uniform {a.ref} x {a.ref}, {ref.pde_steps} steps, {time.perf_counter() - t0:.1f} s")
    print(
        f"{'run':>16} {'L1 error':>10} {'order':>6} {'seconds':>8} {'steps':>6} {'mass err':>9} "
        f"{'min u':>10} {'max u - 1':>10}"
    )
    prev = None
    rows = []
    for n in a.uniform:
        r = bl.run(n, a.t_end, adaptive=False)
        e = bl.l1_error(r, ref)
        order = "" if prev is None else f"{math.log(prev[1] / e) / math.log(n / prev[0]):6.2f}"
        prev = (n, e)
        rows.append((f"uniform {n}", r, e, order))
    for n in a.adaptive:
        r = bl.run(n, a.t_end, adaptive=True)
        rows.append((f"adaptive {n}", r, bl.l1_error(r, ref), ""))
        for sm in a.smoothing:
            r = bl.run(n, a.t_end, adaptive=True, smoothing=sm)
            rows.append((f"adapt. {n} sm={sm}", r, bl.l1_error(r, ref), ""))
        for al in a.alpha:
            r = bl.run(n, a.t_end, adaptive=True, alpha=al)
            rows.append((f"adapt. {n} a={al:g}", r, bl.l1_error(r, ref), ""))
    for name, r, e, order in rows:
        print(
            f"{name:>16} {e:10.3e} {order:>6} {r.seconds:8.2f} {r.pde_steps:6d} {r.mass_error:9.1e} "
            f"{r.min_u:10.1e} {r.max_u - 1:10.1e}"
        )
    for name, r, _e, _order in rows:
        if r.adaptive:
            tm = r.timings
            print(
                f"# {name}: {r.steps} PMA/PDE alternations, {r.pde_steps} PDE steps; time: initial mesh "
                f"{tm['initial_mesh']:.2f} s, monitor {tm['monitor']:.2f} s, PMA {tm['pma']:.2f} s, remap "
                f"{tm['remap']:.2f} s, PDE {tm['pde']:.2f} s; min cell area {r.min_cell_area:.2e}"
            )
    print(f"# peak memory {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")


if __name__ == "__main__":
    main()
