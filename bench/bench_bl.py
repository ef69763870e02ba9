"""Accuracy per second on the Buckley-Leverett problem of section 5.2: the Pareto table.

    python bench/bench_bl.py [--uniform 80 160 320 640] [--adaptive 40 80 160] [--repeat 3]
                             [--check] [--plot docs/gallery/bl_pareto.png]

Every row is measured against one converged reference: the uniform second-order run on 1280 x 1280
cells (``bench/bl_reference.py`` computes it once, ~45 min on one core, and caches it outside git;
this script runs it if the cache is missing). The error of a run is the L1 distance of its cell
averages from the reference's averages over the same cells (``otmesh.buckley_leverett.l1_error``);
the sampled error (the piecewise-constant run against the reference at its centroids, which adds
the O(h) error of representing u by constants) is printed beside it.

``--check`` states how far the reference itself is from the truth: the uniform runs' errors
against it, their observed orders, and the reference's error extrapolated from the last two
(e(1280) ~ e(640) (640 / 1280)^p, with p the observed order between 320 and 640, an estimate that
assumes the order holds one grid further).

Times are medians of ``--repeat`` runs (one run above 20 s), all in this process, so the ratios
are same-run. At equal L1 the uniform time is interpolated between the uniform rows in log-log.
"""

from __future__ import annotations

import argparse
import math
import resource
import statistics
import sys
from pathlib import Path

import numpy as np

import otmesh
from otmesh import buckley_leverett as bl

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bl_reference  # noqa: E402


def load_reference(n: int, t_end: float) -> bl.BLResult:
    path = bl_reference.reference_path(n, t_end)
    if not path.exists():
        print(f"# no cached reference at {path}: computing it (uniform {n} x {n}, this takes long)")
        bl_reference.main(["--n", str(n), "--t-end", str(t_end)])
    d = np.load(path)
    r = bl.BLResult(d["x"], d["y"], d["u"], float(d["t"]), False, d["u"].shape[0])
    r.seconds = float(d["seconds"])
    return r


def timed(repeat: int, fn):
    runs = [fn()]
    if runs[0].seconds < 20:
        runs += [fn() for _ in range(repeat - 1)]
    return runs[-1], statistics.median(r.seconds for r in runs)


def uniform_time_at(error: float, rows) -> float:
    """Seconds a uniform run would take for this L1 error: log-log interpolation between the
    uniform rows (nan outside their range)."""
    pts = sorted((e, s) for e, s in rows)
    for (e0, s0), (e1, s1) in zip(pts, pts[1:]):
        if e0 <= error <= e1:
            w = math.log(error / e0) / math.log(e1 / e0)
            return math.exp(math.log(s0) + w * (math.log(s1) - math.log(s0)))
    return math.nan


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--ref", type=int, default=1280, help="reference cells per axis (default 1280)")
    p.add_argument("--uniform", type=int, nargs="*", default=[80, 160, 320, 640])
    p.add_argument("--adaptive", type=int, nargs="*", default=[40, 80, 160])
    p.add_argument("--paper", action="store_true", help="also the adaptive 80 run with the paper's settings")
    p.add_argument("--t-end", type=float, default=0.4)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--check", action="store_true", help="estimate the reference's own error by refinement")
    p.add_argument("--plot", type=Path, help="save the log-log plot of L1 error against seconds here")
    a = p.parse_args(argv)
    print(f"# otmesh {otmesh.__version__}: Buckley-Leverett (section 5.2), t = {a.t_end}, mu = {bl.MU}")
    ref = load_reference(a.ref, a.t_end)
    print(f"# reference: uniform {a.ref} x {a.ref} ({ref.seconds:.0f} s when computed)")
    rows = []
    for n in a.uniform:
        r, s = timed(a.repeat, lambda n=n: bl.run(n, a.t_end, adaptive=False))
        rows.append((f"uniform {n}", r, s))
    for n in a.adaptive:
        r, s = timed(a.repeat, lambda n=n: bl.run(n, a.t_end))
        rows.append((f"adaptive {n}", r, s))
    if a.paper:
        r, s = timed(1, lambda: bl.run(80, a.t_end, **bl.PAPER))
        rows.append(("adaptive 80 paper", r, s))
    print(
        f"{'run':>18} {'L1 error':>10} {'order':>6} {'(sampled)':>10} {'seconds':>8} {'PDE steps':>9} "
        f"{'mass err':>9} {'min u':>9} {'max u - 1':>9} {'uniform s at this L1':>20}"
    )
    errors = {name: bl.l1_error(r, ref) for name, r, _ in rows}
    uni = [(errors[name], s) for name, r, s in rows if not r.adaptive]
    prev = None
    for name, r, s in rows:
        e = errors[name]
        order = ""
        if not r.adaptive:
            if prev is not None:
                order = f"{math.log(prev[1] / e) / math.log(r.n / prev[0]):.2f}"
            prev = (r.n, e)
        at = uniform_time_at(e, uni) if r.adaptive else math.nan
        speed = f"{at:8.2f} ({at / s:.1f}x)" if at == at else ""
        print(
            f"{name:>18} {e:10.3e} {order:>6} {bl.l1_error(r, ref, 'sampled'):10.2e} {s:8.2f} {r.pde_steps:9d} "
            f"{r.mass_error:9.1e} {r.min_u:9.1e} {r.max_u - 1:9.1e} {speed:>20}"
        )
    for name, r, _s in rows:
        if r.adaptive:
            tm = r.timings
            print(
                f"# {name}: {r.steps} mesh moves, {r.pde_steps} PDE steps; time: initial mesh "
                f"{tm['initial_mesh']:.2f} s, monitor {tm['monitor']:.2f} s, PMA {tm['pma']:.2f} s, remap "
                f"{tm['remap']:.2f} s, PDE {tm['pde']:.2f} s; min cell area {r.min_cell_area:.2e}"
            )
    if a.check:
        us = sorted((r.n, errors[name]) for name, r, _ in rows if not r.adaptive)
        if len(us) >= 2:
            (n0, e0), (n1, e1) = us[-2], us[-1]
            order = math.log(e0 / e1) / math.log(n1 / n0)
            est = e1 * (n1 / a.ref) ** order
            print(
                f"# reference check: uniform errors against it {', '.join(f'{n}: {e:.2e}' for n, e in us)}; "
                f"order {order:.2f} between {n0} and {n1}, so the {a.ref} x {a.ref} reference is about "
                f"{est:.1e} from the truth ({est / min(errors.values()):.0%} of the smallest error above)"
            )
    if a.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(5.5, 4))
        for adaptive, style, label in ((False, "o-", "uniform"), (True, "s-", "adaptive (PMA)")):
            pts = [(s, errors[name], r.n) for name, r, s in rows if r.adaptive == adaptive and "paper" not in name]
            if pts:
                ax.loglog([q[0] for q in pts], [q[1] for q in pts], style, label=label)
                for s, e, n in pts:
                    ax.annotate(f"{n}", (s, e), textcoords="offset points", xytext=(4, 4), fontsize=8)
        for name, _r, s in rows:
            if "paper" in name:
                ax.loglog([s], [errors[name]], "k^", label="adaptive 80, paper's monitor")
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel("L1 error of the cell averages")
        ax.set_title(f"Buckley-Leverett, t = {a.t_end}: error against time")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(a.plot, dpi=110)
        print(f"# plot saved to {a.plot}")
    print(f"# peak memory {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")


if __name__ == "__main__":
    main()
