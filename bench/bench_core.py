"""Benchmark of the Monge-Ampere solver against the DCT Poisson work unit, in 2-D or 3-D.

    python bench/bench_core.py [--dim 2|3] [--n 65 129 ...] [--repeat 3] [--density ring blowup]
                               [--compare OTHER_PYTHON]

For each density and n it times ``otmesh.solve`` (rtol 1e-10, Neumann, [-1/2, 1/2]^dim: the ring
(10, 200, a = 0.25) and the blow-up (50, 100)) and, beside every solve, one Neumann Poisson solve
by DCT-I (scipy.fft: forward transform, divide by the eigenvalues, inverse transform) on the same
nodes: the work unit (WU), with scipy's default single worker (WU1) and with 2 workers (WU2; the
solver uses both cores). Each case runs in a fresh process that solves ``--repeat`` times, each
solve right after its work units, so that a ratio compares timings taken together (this
machine's cores are shared and its speed drifts); the table shows medians of seconds and of the
ratios, seconds per node, and the peak memory the solve added to the process (MB and bytes per
node; unreliable below about 10 MB, where the import's own peak hides it).

``--compare PYTHON`` runs every case also with another interpreter (say a virtual environment
with an older otmesh), alternating the two run by run, and prints both medians and their ratio:
the before-and-after table of a change, measured in the same run.
"""

from __future__ import annotations

import argparse
import json
import platform
import resource
import statistics
import subprocess
import sys
import time

import numpy as np
import scipy.fft

DENSITIES = {"ring": (10.0, 200.0, 0.25), "blowup": (50.0, 100.0, 0.0)}


def dct_poisson(f: np.ndarray, workers: int) -> np.ndarray:
    """Solve -Lap u = f - mean(f) with homogeneous Neumann conditions on the nodes (DCT-I)."""
    fh = scipy.fft.dctn(f, type=1, workers=workers)
    lam = np.zeros(f.shape)
    for a, n in enumerate(f.shape):
        k = (2 - 2 * np.cos(np.pi * np.arange(n) / (n - 1))) * (n - 1) ** 2
        lam = lam + k.reshape([-1 if b == a else 1 for b in range(f.ndim)])
    lam.flat[0] = 1.0
    fh /= lam
    fh.flat[0] = 0.0
    return scipy.fft.idctn(fh, type=1, workers=workers)


def median_time(fn, repeat):
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def single(a) -> None:
    """One case in this process: print JSON with every solve's seconds and the memory added."""
    import otmesh

    a1, a2, ra = DENSITIES[a.density[0]]
    rho = otmesh.densities.ring(a1, a2, ra)
    n = a.n[0]
    f = np.random.default_rng(0).standard_normal((n,) * a.dim)
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    out: dict = {"seconds": [], "wu1": [], "wu2": []}
    for _ in range(a.repeat):
        out["wu1"].append(median_time(lambda: dct_poisson(f, 1), 3))
        out["wu2"].append(median_time(lambda: dct_poisson(f, 2), 3))
        t0 = time.perf_counter()
        m = otmesh.solve(rho, n=n, domain=((-0.5, 0.5),) * a.dim, rtol=a.rtol, check=False)
        out["seconds"].append(time.perf_counter() - t0)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    out.update(
        newton=int(m.iterations),
        krylov=int(m.krylov_iterations),
        residual=float(m.residual),
        converged=bool(m.converged),
        status=str(m.status),
        added_kb=int(peak - base),
        version=otmesh.__version__,
    )
    print(json.dumps(out))


def run_case(python, a, density, n, repeat):
    cmd = [python, __file__, "--single", "--dim", str(a.dim), "--density", density, "--n", str(n)]
    cmd += ["--repeat", str(repeat), "--rtol", str(a.rtol)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{r.stderr}")
    return json.loads(r.stdout.strip().splitlines()[-1])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--dim", type=int, choices=[2, 3], default=2)
    p.add_argument("--n", type=int, nargs="+", help="nodes per axis (default 65 ... 2049 in 2-D, 33 65 129 in 3-D)")
    p.add_argument("--repeat", type=int, default=3, help="solves per case (default 3); the table shows medians")
    p.add_argument("--density", nargs="+", default=["ring", "blowup"], choices=list(DENSITIES))
    p.add_argument("--rtol", type=float, default=1e-10)
    p.add_argument("--compare", metavar="PYTHON", help="also run every case with this interpreter, alternating")
    p.add_argument("--rounds", type=int, default=1, help="with --compare: alternations per case (default 1)")
    p.add_argument("--single", action="store_true", help=argparse.SUPPRESS)
    a = p.parse_args(argv)
    if a.n is None:
        a.n = [65, 129, 257, 513, 1025, 2049] if a.dim == 2 else [33, 65, 129]
    if a.single:
        return single(a)
    print(
        f"# otmesh on {platform.machine()} {platform.processor() or ''}, Python {platform.python_version()}, "
        f"numpy {np.__version__}, scipy {scipy.__version__}; {a.dim}-D, rtol {a.rtol:g}"
    )
    print(
        f"# medians of {a.repeat} solves per process, each after its work units; WU = one DCT-I Neumann Poisson "
        "solve of the same size (ratio = median of the solves' ratios)"
    )
    hdr = (
        f"{'density':8s} {'n':>5s} {'newton':>6s} {'krylov':>6s} {'seconds':>9s} {'s/node':>9s} "
        f"{'WU1 s':>8s} {'ratio1':>7s} {'WU2 s':>8s} {'ratio2':>7s} {'max|F|':>8s} {'MB':>7s} {'B/node':>7s}"
    )
    if a.compare:
        hdr += f" {'other s':>9s} {'new/other':>9s}"
    print(hdr)
    for name in a.density:
        for n in a.n:
            mine, other, wu1, wu2 = [], [], [], []
            for _ in range(a.rounds if a.compare else 1):
                r = run_case(sys.executable, a, name, n, a.repeat)
                mine += r["seconds"]
                wu1 += r["wu1"]
                wu2 += r["wu2"]
                if a.compare:
                    other += run_case(a.compare, a, name, n, a.repeat)["seconds"]
            sec = statistics.median(mine)
            ratio1 = statistics.median([s / w for s, w in zip(mine, wu1)])
            ratio2 = statistics.median([s / w for s, w in zip(mine, wu2)])
            nodes = n**a.dim
            flag = "" if r["converged"] else f"  ({r['status']})"
            line = (
                f"{name:8s} {n:5d} {r['newton']:6d} {r['krylov']:6d} {sec:9.4f} {sec / nodes:9.2e} "
                f"{statistics.median(wu1):8.4f} {ratio1:7.1f} {statistics.median(wu2):8.4f} {ratio2:7.1f} "
                f"{r['residual']:8.1e} {r['added_kb'] / 1024:7.0f} {r['added_kb'] * 1024 / nodes:7.0f}"
            )
            if a.compare:
                so = statistics.median(other)
                line += f" {so:9.4f} {sec / so:9.3f}"
            print(line + flag, flush=True)


if __name__ == "__main__":
    main()
