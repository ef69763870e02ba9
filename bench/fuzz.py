"""Reliability campaign: random densities, boxes, sizes and boundary conditions through otmesh.solve.

Every case must either converge (residual <= rtol, every cell valid, theta_h finite) or raise
ConvergenceError whose result is a valid mesh with the residual it reports (history[-1] equal to
it). Anything else is a defect: an exception of another type (crash), NaN, an invalid cell, a
report that disagrees with its mesh. Prints the counts, the worst residuals and the slowest cases.

    python bench/fuzz.py --cases 1000 --seed 0          # outside CI's budget (tens of minutes)
    python bench/fuzz.py --cases 50 --max-n 65          # a quick look
    python bench/fuzz.py --cases 100 --dim3 0.3         # a third of the cases in 3-D
    python bench/fuzz.py --cases 100 --dim3 1 --max-n 64 --min-n-3d 17   # 3-D at n = 17..32
    python bench/fuzz.py --cases 1000 --only 0 2 4 --csv a.csv           # some cases, one line each
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

import otmesh
from otmesh.errors import ConvergenceError


def localised(rng: np.random.Generator, kind: str, amp: float, size: float, centre: tuple):
    """A ring, bump or front of height amp in any dimension (len(centre)), its width drawn from a
    tenth of the box (size) down to a fraction of a uniform cell."""
    if kind == "ring":
        a = rng.uniform(0.1, 0.4) * size
        width = size * 10 ** rng.uniform(-2, -0.5)
        return otmesh.densities.ring(amp, 1.0 / (2 * a * width), a, centre=centre)
    if kind == "bump":
        width = size * 10 ** rng.uniform(-1.5, -0.3)
        return otmesh.densities.ring(amp, 1.0 / width**2, 0.0, centre=centre)
    if len(centre) == 2:
        angle = rng.uniform(0, np.pi)
        normal: tuple = (math.cos(angle), math.sin(angle))
    else:
        v = rng.standard_normal(len(centre))
        normal = tuple(float(c) for c in v / np.linalg.norm(v))
    offset = float(np.dot(normal, centre))
    return otmesh.densities.front(amp, 1.0 / (size * 10 ** rng.uniform(-2, -0.5)), normal, offset)


def random_case(rng: np.random.Generator, max_n: int):
    """(description, density, n, domain, bc) of one random 2-D case."""
    w, h = 10 ** rng.uniform(-1, 1, size=2)
    x0, y0 = rng.uniform(-2, 2, size=2)
    domain = ((x0, x0 + w), (y0, y0 + h))
    n = tuple(int(v) for v in rng.integers(17, max_n + 1, size=2))
    bc = tuple(str(rng.choice(["neumann", "periodic"])) for _ in range(2))
    size = min(w, h)
    centre = (x0 + rng.uniform(0, w), y0 + rng.uniform(0, h))
    kind = str(rng.choice(["ring", "bump", "front", "shock", "sinusoid", "product", "sampled"]))
    if kind in ("ring", "bump", "front", "product"):
        bc = ("neumann", "neumann")  # these densities are not periodic: a periodic box would cut them
    amp = 10 ** rng.uniform(0, 2.7)  # heights 1 .. 500
    if kind in ("ring", "bump", "front"):
        rho = localised(rng, kind, amp, size, centre)
    elif kind == "shock":
        p, q = (int(v) for v in rng.integers(-2, 3, size=2))
        if p == 0 and q == 0:
            p = 1
        rho = otmesh.densities.linear_shock(amp, 10 ** rng.uniform(0.5, 2), (p, q), period=(w, h))
        bc = ("periodic", "periodic")
    elif kind == "sinusoid":
        rho = otmesh.densities.sinusoid(
            amp, 10 ** rng.uniform(0.5, 1.7) / h, 0.2 * h, period=w, shift=x0, y0=y0 + 0.5 * h
        )
        bc = ("periodic", str(rng.choice(["neumann", "periodic"])))
    elif kind == "product":
        f1 = otmesh.densities.front(amp, 1.0 / (w * 10 ** rng.uniform(-1.5, -0.5)), (1.0, 0.0), centre[0])
        f2 = otmesh.densities.front(amp, 1.0 / (h * 10 ** rng.uniform(-1.5, -0.5)), (0.0, 1.0), centre[1])
        rho = otmesh.densities.product(f1, f2)
    else:
        m = int(rng.integers(9, 65))
        xs = np.linspace(0, 1, m)
        X, Y = np.meshgrid(xs, xs, indexing="ij")
        cx, cy = rng.uniform(0.2, 0.8, size=2)
        vals = 1 + amp * np.exp(-((X - cx) ** 2 + (Y - cy) ** 2) / (2 * 10 ** rng.uniform(-2.5, -1)))
        if bc[0] == "periodic":
            vals[-1, :] = vals[0, :]
        if bc[1] == "periodic":
            vals[:, -1] = vals[:, 0]
        rho = otmesh.densities.sampled(vals, domain, periodic=tuple(b == "periodic" for b in bc))
    return f"{kind} amp={amp:.3g} n={n} bc={bc} box={w:.3g}x{h:.3g}", rho, n, domain, bc


def random_case_3d(rng: np.random.Generator, max_n: int, min_n: int = 9):
    """(description, density, n, domain, bc) of one random 3-D case (n from min_n up to max_n // 2)."""
    sides = 10 ** rng.uniform(-1, 1, size=3)
    lo = rng.uniform(-2, 2, size=3)
    domain = tuple((float(a), float(a + s)) for a, s in zip(lo, sides))
    n = tuple(int(v) for v in rng.integers(min_n, max(min_n + 1, max_n // 2) + 1, size=3))
    size = float(min(sides))
    centre = tuple(float(a + rng.uniform(0.2, 0.8) * s) for a, s in zip(lo, sides))
    kind = str(rng.choice(["ring", "bump", "front"]))
    amp = 10 ** rng.uniform(0, 2.7)
    rho = localised(rng, kind, amp, size, centre)
    box = "x".join(f"{s:.3g}" for s in sides)
    return f"3-D {kind} amp={amp:.3g} n={n} box={box}", rho, n, domain, ("neumann",) * 3


def check_mesh(m, rtol, converged_expected) -> str | None:
    """A defect of the returned mesh or its report, or None."""
    if not all(np.all(np.isfinite(c)) for c in m.nodes) or not math.isfinite(m.theta_h):
        return "NaN in the mesh"
    if m.invalid_cells != 0:
        return f"{m.invalid_cells} invalid cells"
    if not math.isfinite(m.residual):
        return "infinite residual"
    if m.history[-1] != m.residual:
        return "history[-1] != residual"
    if converged_expected and not m.residual <= rtol:
        return "converged above rtol"
    return None


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cases", type=int, default=1000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--max-n", type=int, default=257)
    p.add_argument("--rtol", type=float, default=1e-10)
    p.add_argument("--dim3", type=float, default=0.0, help="fraction of 3-D cases (n up to max-n / 2)")
    p.add_argument("--min-n-3d", type=int, default=9, help="smallest nodes per axis of the 3-D cases")
    p.add_argument("--density-points", type=int, default=None, help="density_points of otmesh.solve (default: auto)")
    p.add_argument("--only", type=int, nargs="*", help="run only these case numbers (drawn as usual)")
    p.add_argument("--csv", help="also write one line per case to this file (to compare two runs case by case)")
    a = p.parse_args(argv)
    rng = np.random.default_rng(a.seed)
    counts = {"converged": 0, "ConvergenceError": 0, "defect": 0, "crash": 0}
    rows, defects = [], []
    for i in range(a.cases):
        three = rng.uniform() < a.dim3
        desc, rho, n, domain, bc = random_case_3d(rng, a.max_n, a.min_n_3d) if three else random_case(rng, a.max_n)
        if a.only and i not in a.only:
            continue
        t0 = time.perf_counter()
        try:
            m = otmesh.solve(rho, n=n, domain=domain, bc=bc, rtol=a.rtol, density_points=a.density_points)
            status, bad = "converged", check_mesh(m, a.rtol, True)
        except ConvergenceError as e:
            m = e.result
            status = "ConvergenceError"
            bad = "no result" if m is None else check_mesh(m, a.rtol, False)
        except Exception as e:  # noqa: BLE001 - a crash is what this counts
            m, status, bad = None, "crash", f"{type(e).__name__}: {e}"
        seconds = time.perf_counter() - t0
        if bad is not None:
            counts["defect" if status != "crash" else "crash"] += 1
            defects.append((i, desc, bad))
        else:
            counts[status] += 1
        steps = m.iterations if m is not None else -1
        residual = m.residual if m is not None else float("nan")
        # how far the discrete mass is from the quadrature of rho over the mesh's cells: large
        # where the grid's samples of rho miss (or overweight) a feature narrower than the cells
        theta_off = abs(m.theta_h / m.theta - 1.0) if m is not None and bad is None else float("nan")
        # continuation reached a solution of the finest grid's equations whose mesh is tangled
        tangled = m.report.levels[-1].tangled_solution if m is not None and m.report.levels else 0
        rows.append((seconds, residual, steps, status, i, desc, theta_off, tangled))
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("case,status,finest_steps,seconds,residual,theta_off,tangled\n")
            for seconds, residual, steps, status, i, _, theta_off, tangled in sorted(rows, key=lambda r: r[4]):
                f.write(f"{i},{status},{steps},{seconds:.3f},{residual:.3g},{theta_off:.3g},{tangled}\n")
    total = len(rows)
    print(
        f"# otmesh {otmesh.__version__}: {total} random cases ({a.dim3:.0%} 3-D), seed {a.seed}, "
        f"density_points {a.density_points}, "
        f"n 17..{a.max_n} (3-D {a.min_n_3d}..{max(a.min_n_3d + 1, a.max_n // 2)}), rtol {a.rtol}"
    )
    for k, v in counts.items():
        print(f"{k:>18s} {v:6d}  ({100.0 * v / total:.1f}%)")
    conv = [r for r in rows if r[3] == "converged"]
    if conv:
        print(
            f"finest-grid Newton steps of converged cases: median {np.median([r[2] for r in conv]):.0f}, "
            f"max {max(r[2] for r in conv)}; {sum(r[2] >= 30 for r in conv)} took 30 or more "
            f"({' '.join(str(r[4]) for r in conv if r[2] >= 30)})"
        )
        off = [r for r in conv if r[6] > 0.05]
        print(
            f"converged cases whose theta_h is more than 5% from the quadrature of rho over their mesh: "
            f"{len(off)} ({' '.join(f'{r[4]}:{r[6]:.2g}' for r in sorted(off, key=lambda r: -r[6]))})"
        )
    print("worst residuals:")
    for r in sorted(rows, key=lambda r: -(r[1] if math.isfinite(r[1]) else 1e300))[:5]:
        print(f"  {r[1]:.3g}  {r[3]}  case {r[4]}: {r[5]}")
    print("slowest:")
    for r in sorted(rows, key=lambda r: -r[0])[:5]:
        print(f"  {r[0]:.2f} s  {r[3]}  case {r[4]}: {r[5]}")
    failed = sorted(r[4] for r in rows if r[3] != "converged")
    print("not converged:", " ".join(map(str, failed)))
    tangled = [f"{r[4]}:{r[7]}" for r in sorted(rows, key=lambda r: r[4]) if r[3] != "converged" and r[7] > 0]
    print(
        "  of which continuation reached a solution of the finest grid's equations with inverted cell "
        f"corners (case:corners): {len(tangled)} ({' '.join(tangled)})"
    )
    for d in defects[:20]:
        print("DEFECT", d)


if __name__ == "__main__":
    main()
