"""Benchmark of the Monge-Ampere solver against the DCT Poisson work unit.

    python bench/bench_core.py [--n 65 129 257 513 1025 2049] [--repeat 3] [--density ring blowup]

For each density and n it times ``otmesh.solve`` (rtol 1e-10, Neumann, [-1/2, 1/2]^2) and, in
the same run, one Neumann Poisson solve by DCT-I (scipy.fft: forward transform, divide by the
eigenvalues, inverse transform) on the same n x n nodes: the work unit (WU). It prints medians
over the repeats, the ratio solve / WU for scipy's default (1 worker) and for 2 workers (the
solver uses both cores), seconds per node, and the peak resident memory of the process.
"""

from __future__ import annotations

import argparse
import platform
import resource
import statistics
import time

import numpy as np
import scipy.fft

import otmesh


def dct_poisson(f: np.ndarray, workers: int) -> np.ndarray:
    """Solve -Lap u = f - mean(f) with homogeneous Neumann conditions on the nodes (DCT-I)."""
    n0, n1 = f.shape
    fh = scipy.fft.dctn(f, type=1, workers=workers)
    k0 = 2 - 2 * np.cos(np.pi * np.arange(n0) / (n0 - 1))
    k1 = 2 - 2 * np.cos(np.pi * np.arange(n1) / (n1 - 1))
    lam = k0[:, None] * (n0 - 1) ** 2 + k1[None, :] * (n1 - 1) ** 2
    lam[0, 0] = 1.0
    fh /= lam
    fh[0, 0] = 0.0
    return scipy.fft.idctn(fh, type=1, workers=workers)


def median_time(fn, repeat):
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--n", type=int, nargs="+", default=[65, 129, 257, 513, 1025, 2049])
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--density", nargs="+", default=["ring", "blowup"], choices=["ring", "blowup"])
    p.add_argument("--rtol", type=float, default=1e-10)
    a = p.parse_args(argv)
    dens = {
        "ring": otmesh.densities.ring(alpha1=10, alpha2=200, a=0.25),
        "blowup": otmesh.densities.blowup(alpha1=50, alpha2=100),
    }
    print(
        f"# otmesh {otmesh.__version__} on {platform.machine()} {platform.processor() or ''}, "
        f"Python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}"
    )
    print(f"# rtol {a.rtol:g}, median of {a.repeat}; WU = one DCT-I Neumann Poisson solve of the same size")
    hdr = (
        f"{'density':8s} {'n':>5s} {'newton':>6s} {'krylov':>6s} {'seconds':>9s} {'s/node':>9s} "
        f"{'WU1 s':>8s} {'ratio1':>7s} {'WU2 s':>8s} {'ratio2':>7s} {'max|F|':>8s} {'peakMB':>7s}"
    )
    print(hdr)
    for name in a.density:
        rho = dens[name]
        for n in a.n:
            f = np.random.default_rng(0).standard_normal((n, n))
            wu1, _ = median_time(lambda: dct_poisson(f, 1), max(5, a.repeat))
            wu2, _ = median_time(lambda: dct_poisson(f, 2), max(5, a.repeat))
            sec, m = median_time(
                lambda: otmesh.solve(rho, n=n, domain=((-0.5, 0.5), (-0.5, 0.5)), rtol=a.rtol, check=False),
                a.repeat,
            )
            peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
            flag = "" if m.converged else f"  ({m.status})"
            print(
                f"{name:8s} {n:5d} {m.iterations:6d} {m.krylov_iterations:6d} {sec:9.4f} {sec / n**2:9.2e} "
                f"{wu1:8.4f} {sec / wu1:7.1f} {wu2:8.4f} {sec / wu2:7.1f} {m.residual:8.1e} {peak:7.0f}{flag}",
                flush=True,
            )


if __name__ == "__main__":
    main()
