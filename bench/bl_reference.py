"""Compute (once) the reference solution of the Buckley-Leverett problem of section 5.2.

    python bench/bl_reference.py [--n 1280] [--t-end 0.4] [--out DIR]

Runs the uniform second-order scheme on n x n cells (n a multiple of 80, 160, 320, 640 so that the
cell averages restrict exactly onto every benchmark grid) and stores x, y, u, t in
``DIR/bl_reference_n{n}_t{t_end}.npz`` (default DIR: $OTMESH_CACHE or ~/.cache/otmesh), outside
git. ``bench/bench_bl.py`` loads it and reports its own error estimate by refinement
(``--check``): the L1 differences of successive uniform runs against it and the observed order.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from otmesh import buckley_leverett as bl


def cache_dir() -> Path:
    return Path(os.environ.get("OTMESH_CACHE", Path.home() / ".cache" / "otmesh"))


def reference_path(n: int, t_end: float, directory: Path | None = None) -> Path:
    return (directory or cache_dir()) / f"bl_reference_n{n}_t{t_end:g}.npz"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--n", type=int, default=1280)
    p.add_argument("--t-end", type=float, default=0.4)
    p.add_argument("--out", type=Path, default=None, help="cache directory")
    p.add_argument(
        "--restrict",
        nargs=2,
        metavar=("N", "FILE"),
        help="instead write the cached reference's block averages on N x N cells (float32) to FILE "
        "(tests/data/bl_reference_160_t0.4.npz is made this way)",
    )
    a = p.parse_args(argv)
    path = reference_path(a.n, a.t_end, a.out)
    if a.restrict:
        import numpy as np

        m, out = int(a.restrict[0]), Path(a.restrict[1])
        d = np.load(path)
        u = d["u"].reshape(m, a.n // m, m, a.n // m).mean(axis=(1, 3))
        np.savez_compressed(out, u=u.astype(np.float32), t=d["t"], n_reference=np.int64(a.n))
        print(f"{path} restricted to {m} x {m} -> {out} ({out.stat().st_size / 1024:.0f} KB)")
        return 0
    path.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    last = [t0]

    def progress(t, T, steps):
        now = time.perf_counter()
        if now - last[0] > 30:
            last[0] = now
            print(f"  t = {t:.4f} / {T}, {steps} steps, {now - t0:.0f} s", file=sys.stderr, flush=True)

    r = bl.run(a.n, a.t_end, adaptive=False, progress=progress)
    r.save(path)
    print(f"reference {a.n} x {a.n}: {r.pde_steps} steps, {r.seconds:.0f} s, mass error {r.mass_error:.1e} -> {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
