"""The ``otmesh`` command line: ``otmesh mesh ...`` computes and saves a mesh; ``otmesh tables``
prints the paper's numbers against the exact solutions."""

from __future__ import annotations

import argparse
import sys
import time
import warnings

from . import densities
from .errors import ConvergenceError

__all__ = ["build_parser", "main"]

DENSITIES = {
    # name: (help, default box per axis, default bc, dimensions it exists in)
    "ring": (
        "1 + alpha1 sech^2(alpha2 (R^2 - a^2)) (rho_sech, section 4.2; a sphere in 3-D)",
        (-0.5, 0.5),
        "neumann",
        (2, 3),
    ),
    "blowup": ("the ring with a = 0 (defaults alpha1 = 50, alpha2 = 100)", (-0.5, 0.5), "neumann", (2, 3)),
    "shock": ("periodic linear shock of section 3.2.1 (alpha, beta, direction)", (0.0, 1.0), "periodic", (2, 3)),
    "two-shocks": ("two orthogonal shocks of section 3.2.2", (0.0, 1.0), "periodic", (2,)),
    "sinusoid": (
        "sinusoidal feature of section 5.1 (alpha1, alpha2, amplitude)",
        (-0.5, 0.5),
        "periodic,neumann",
        (2,),
    ),
    "front": ("single planar front 1 + alpha sech^2(beta (x - 1/2))", (0.0, 1.0), "neumann", (2, 3)),
    "uniform": ("rho = 1 (the identity map)", (0.0, 1.0), "neumann", (2, 3)),
}

EPILOG = """examples:
  otmesh mesh --density ring --alpha1 10 --alpha2 200 --a 0.25 --n 60 --bc neumann --out ring.npz
  otmesh mesh --density blowup --n 129 --plot blowup.png
  otmesh mesh --density shock --alpha 50 --direction 1 1 --n 64 --bc periodic --out shock.npz
  otmesh mesh --density sinusoid --alpha1 50 --alpha2 50 --n 60 --bc periodic,neumann
  otmesh mesh --density ring --n 65 65 65 --domain -0.5 0.5 -0.5 0.5 -0.5 0.5 --out ring3d.vtu
  otmesh mesh --density-file rho.npy --domain 0 1 0 1 --n 129 --out adapted.msh
  otmesh mesh --density-callable mydens.py:rho --domain 0 2 0 1 --n 65 --out adapted.vtu

The dimension is that of --domain (4 numbers: 2-D, 6: 3-D), else the number of --n values (3: 3-D),
else --dim. The .npz file holds x, y (and z) physical nodes, xi, eta (zeta), phi, theta, theta_h and
the residual history; read it with numpy.load(path) or otmesh.io.load_npz(path). Mesh files (.vtu,
.xdmf, .msh, ...) hold quadrilaterals (2-D) or hexahedra (3-D), or --cells triangle / tetra.
"""


def _dimension(a) -> int:
    if a.domain is not None:
        if len(a.domain) not in (4, 6):
            raise ValueError(f"--domain takes 4 numbers (X0 X1 Y0 Y1) or 6 (with Z0 Z1), got {len(a.domain)}")
        return len(a.domain) // 2
    if len(a.n) == 3:
        return 3
    return a.dim


def _density_from_args(a, dim: int) -> densities.Density:
    name = a.density
    if dim not in DENSITIES[name][3]:
        raise ValueError(
            f"density {name!r} exists in 2-D only; choose from "
            f"{[k for k, v in DENSITIES.items() if dim in v[3]]} in 3-D"
        )
    centre = None
    if a.centre is not None:
        if len(a.centre) != dim:
            raise ValueError(f"--centre takes {dim} numbers in {dim}-D, got {len(a.centre)}")
        centre = tuple(a.centre)
    if name == "ring":
        return densities.ring(_or(a.alpha1, 10.0), _or(a.alpha2, 200.0), _or(a.a, 0.25), centre)
    if name == "blowup":
        return densities.blowup(_or(a.alpha1, 50.0), _or(a.alpha2, 100.0), centre)
    if name == "shock":
        al = _or(a.alpha, 50.0)
        direction = tuple(a.direction) if a.direction else (1,) * dim
        if len(direction) != dim:
            raise ValueError(f"--direction takes {dim} integers in {dim}-D, got {len(direction)}")
        return densities.linear_shock(al, _or(a.beta, al), direction=direction)
    if name == "two-shocks":
        s1 = densities.linear_shock(_or(a.alpha, 50.0), _or(a.beta, 50.0), direction=(1, 1))
        s2 = densities.linear_shock(10.0, 25.0, direction=(1, -1))
        return densities.product(s1, s2)
    if name == "sinusoid":
        return densities.sinusoid(_or(a.alpha1, 20.0), _or(a.alpha2, 100.0), _or(a.amplitude, 0.2))
    if name == "front":
        return densities.front(_or(a.alpha, 10.0), _or(a.beta, 40.0), normal=(1.0,) + (0.0,) * (dim - 1), offset=0.5)
    return densities.constant(1.0)


def _load_callable(spec: str):
    """``module:function`` or ``path/to/file.py:function`` -> the function (ValueError naming
    what is missing)."""
    import importlib
    import importlib.util
    import os

    if ":" not in spec:
        raise ValueError(f"--density-callable takes MODULE:FUNCTION or FILE.py:FUNCTION, got {spec!r}")
    where, _, name = spec.rpartition(":")
    if where.endswith(".py"):
        if not os.path.isfile(where):
            raise ValueError(f"--density-callable: no such file {where!r}")
        mod_spec = importlib.util.spec_from_file_location("_otmesh_user_density", where)
        if mod_spec is None or mod_spec.loader is None:
            raise ValueError(f"--density-callable: cannot load {where!r} as Python")
        module = importlib.util.module_from_spec(mod_spec)
        try:
            mod_spec.loader.exec_module(module)
        except Exception as e:
            raise ValueError(f"--density-callable: running {where!r} failed: {type(e).__name__}: {e}") from None
    else:
        try:
            module = importlib.import_module(where)
        except ImportError as e:
            raise ValueError(f"--density-callable: cannot import module {where!r} ({e})") from None
    f = getattr(module, name, None)
    if f is None:
        raise ValueError(f"--density-callable: {where!r} has no {name!r}")
    if not callable(f):
        raise ValueError(f"--density-callable: {where}:{name} is not callable")
    return f


def _user_density(a, dim: int, domain):
    """The density of --density-file (samples of rho on a uniform grid of the domain, .npy) or
    --density-callable, or None."""
    import numpy as np

    if a.density_file and a.density_callable:
        raise ValueError("give --density-file or --density-callable, not both")
    if a.density_file:
        try:
            values = np.load(a.density_file, allow_pickle=False)
        except FileNotFoundError:
            raise ValueError(f"--density-file: no such file {a.density_file!r}") from None
        except Exception as e:
            raise ValueError(f"--density-file: {a.density_file!r} is not a .npy array ({e})") from None
        if values.ndim != dim:
            raise ValueError(
                f"--density-file: the array has {values.ndim} axes but the domain has {dim}; "
                "give --domain with one interval per axis of the array"
            )
        return densities.sampled(values, domain)
    if a.density_callable:
        return densities.from_callable(_load_callable(a.density_callable), dim=dim)
    return None


def _or(value, default):
    return default if value is None else value


def _bar(frac: float, elapsed: float, width: int = 24) -> tuple[str, str]:
    """The bar "[###---]" for a fraction done, and the estimated time left."""
    left = elapsed * (1 - frac) / frac if frac > 0.02 else float("nan")
    done = int(round(width * min(max(frac, 0.0), 1.0)))
    return "[" + "#" * done + "-" * (width - done) + "]", (f"{left:5.1f}s left" if left == left else "  ...     ")


class _Progress:
    """A one-line progress bar on stderr: grid, Newton step, residual, estimated time left."""

    def __init__(self, stream, sizes):
        self.stream = stream
        self.t0 = time.perf_counter()
        total = float(sum(sizes))
        self.before = [sum(sizes[:k]) / total for k in range(len(sizes))]
        self.share = [s / total for s in sizes]
        self.sizes = sizes

    def __call__(self, level, nlevels, iteration, residual):
        # each grid's share of the work is its size; within a grid assume ~4 Newton steps
        frac = self.before[level] + self.share[level] * min(iteration / 4.0, 0.95)
        bar, eta = _bar(frac, time.perf_counter() - self.t0)
        self.stream.write(f"\r{bar} grid {level + 1}/{nlevels} step {iteration:2d} max|F| {residual:8.2e} {eta}")
        self.stream.flush()

    def close(self):
        self.stream.write("\r" + " " * 79 + "\r")
        self.stream.flush()


def _parse_bc(text):
    parts = [p.strip() for p in text.split(",")]
    return parts[0] if len(parts) == 1 else tuple(parts)


def _mesh(a) -> int:
    from . import io
    from .solver import make_grid, solve

    if a.density_file and a.domain is None:
        import numpy as np

        try:
            ndim = np.load(a.density_file, mmap_mode="r", allow_pickle=False).ndim
        except Exception:
            ndim = None
        if ndim in (2, 3):
            a.dim = ndim
    dim = _dimension(a)
    info = DENSITIES[a.density]
    if a.domain is None and (a.density_file or a.density_callable):
        domain = ((0.0, 1.0),) * dim  # a user's density: the unit box unless --domain says
    elif a.domain is None:
        domain = (info[1],) * dim
    else:
        domain = tuple((a.domain[2 * k], a.domain[2 * k + 1]) for k in range(dim))
    bc = _parse_bc(a.bc or info[2])
    if len(a.n) not in (1, dim):
        raise ValueError(f"--n takes one value or {dim} (one per axis) in {dim}-D, got {len(a.n)}")
    n = a.n[0] if len(a.n) == 1 else tuple(a.n)
    rho = _user_density(a, dim, domain) or _density_from_args(a, dim)
    label = (
        f"file {a.density_file}"
        if a.density_file
        else f"callable {a.density_callable}"
        if a.density_callable
        else a.density
    )
    if a.out:
        io.check_path(a.out)  # an unknown suffix or a missing meshio fails before the solve
        if a.cells is not None and a.cells not in io.CELL_TYPES[dim]:
            raise ValueError(f"--cells {a.cells} is not a {dim}-D cell type; choose from {list(io.CELL_TYPES[dim])}")
    if a.plot:
        from .plotting import check_figure_path

        check_figure_path(a.plot)
    grid, _, _ = make_grid(n, domain, bc)  # bad n, domain or bc fail here, before any work
    show = a.progress == "on" or (a.progress == "auto" and sys.stderr.isatty())
    progress = None
    if show:
        from ._core import NewtonOptions

        opt = NewtonOptions()
        opt.coarsest_cells = a.coarsest
        progress = _Progress(sys.stderr, _nested_sizes(grid, opt))
    try:
        m = solve(
            rho,
            n=n,
            domain=domain,
            bc=bc,
            rtol=a.rtol,
            max_iterations=a.max_iterations,
            progress=progress,
            coarsest=a.coarsest,
            check=False,
        )
    finally:
        if progress is not None:
            progress.close()
    if a.out:
        io.save(m, a.out, cell_type=a.cells)
    if a.plot:
        from .plotting import save_mesh_picture

        save_mesh_picture(m, a.plot, title=f"{label}: {' x '.join(str(v) for v in m.shape)} nodes")
    state = "converged" if m.converged else f"NOT converged ({m.status})"
    print(
        f"{label} {'x'.join(str(v) for v in m.shape)} bc={','.join(m.bc)}: {state}, "
        f"{m.iterations} Newton steps on the finest grid, max|F| = {m.residual:.2e}, "
        f"theta = {m.theta:.6g}, {m.seconds:.3f} s, min cell {'area' if dim == 2 else 'volume'} = {m.min_cell_area:.3e}"
        + (f", saved {a.out}" if a.out else "")
        + (f", plot {a.plot}" if a.plot else "")
    )
    if not m.converged:
        print(f"otmesh: {m.message}", file=sys.stderr)
        return 1
    return 0


def _nested_sizes(grid, opt):
    from ._core import nested_grids

    return [g.full_size for g in nested_grids(grid, opt)]


def build_parser() -> argparse.ArgumentParser:
    """The ``otmesh`` command's argument parser (sub-commands mesh, tables, figures, bl).

    Returns
    -------
    argparse.ArgumentParser
        The parser.

    Examples
    --------
    >>> from otmesh.cli import build_parser
    >>> a = build_parser().parse_args(["mesh", "--density", "ring", "--n", "17"])
    >>> a.command, a.n
    ('mesh', [17])
    """
    p = argparse.ArgumentParser(
        prog="otmesh",
        description="r-adaptive meshes by optimal transport (Monge-Ampere equation).",
    )
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    mp = sub.add_parser(
        "mesh",
        help="compute the mesh for a density and save it",
        description="Compute the optimal-transport mesh for a built-in density or your own "
        "(--density-file, --density-callable); print a one-line "
        "summary (iterations, residual, time, min cell area) and optionally save it (.npz) and plot it.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    mp.add_argument(
        "--density",
        default="ring",
        choices=list(DENSITIES),
        help="density family: " + "; ".join(f"{k}: {v[0]}" for k, v in DENSITIES.items()),
    )
    mp.add_argument(
        "--density-file",
        metavar="FILE.npy",
        help="your own density: samples of rho > 0 on a uniform grid of --domain including both ends "
        "(a 2-D or 3-D numpy array saved with numpy.save, indexing='ij'; the unit box without --domain), "
        "interpolated smoothly between them",
    )
    mp.add_argument(
        "--density-callable",
        metavar="MODULE:FUNCTION",
        help="your own density: a Python function rho(x, y) or rho(x, y, z) on numpy arrays, from an "
        "importable module (mypkg.dens:rho) or a file (path/to/dens.py:rho); the unit box without --domain",
    )
    g = mp.add_argument_group("density parameters (defaults depend on --density)")
    g.add_argument("--alpha1", type=float, help="feature height (ring, blowup, sinusoid)")
    g.add_argument("--alpha2", type=float, help="feature sharpness (ring, blowup, sinusoid)")
    g.add_argument("--a", type=float, help="ring radius (ring)")
    g.add_argument(
        "--centre",
        type=float,
        nargs="+",
        metavar="X",
        help="feature centre, 2 or 3 numbers (ring, blowup); default the origin",
    )
    g.add_argument("--alpha", type=float, help="shock height (shock, front)")
    g.add_argument("--beta", type=float, help="shock sharpness (shock, front); default alpha")
    g.add_argument(
        "--direction",
        type=int,
        nargs="+",
        metavar="P",
        help="lattice direction of the shock normal, 2 or 3 integers (shock); default all ones",
    )
    g.add_argument("--amplitude", type=float, help="amplitude of the sine (sinusoid)")
    s = mp.add_argument_group("grid and solver")
    s.add_argument(
        "--n",
        type=int,
        nargs="+",
        default=[61],
        metavar="N",
        help="nodes per axis: one value, or NX NY, or NX NY NZ; default 61",
    )
    s.add_argument(
        "--dim", type=int, choices=[2, 3], default=2, help="dimension when neither --domain nor --n says (default 2)"
    )
    s.add_argument("--bc", help="neumann, periodic, or one per axis such as periodic,neumann")
    s.add_argument(
        "--domain",
        type=float,
        nargs="+",
        metavar="X0",
        help="the box: X0 X1 Y0 Y1 (2-D) or X0 X1 Y0 Y1 Z0 Z1 (3-D); default depends on --density",
    )
    s.add_argument("--rtol", type=float, default=1e-10, help="target max |F| (default 1e-10)")
    s.add_argument(
        "--max-iterations",
        type=int,
        default=200,
        help="Newton steps on the finest grid, continuation included; a coarser grid with k times "
        "fewer nodes may take min(k, 4) times as many (default 200)",
    )
    s.add_argument("--coarsest", type=int, default=16, help="cells per axis of the coarsest nested grid (default 16)")
    o = mp.add_argument_group("output")
    o.add_argument(
        "--out",
        help="save the mesh: .npz (arrays), or any mesh format meshio writes "
        '(.vtu, .xdmf, .msh, ...; needs pip install "otmesh[io]") with Q_s, rho, det J and '
        "the equidistribution error as point data",
    )
    o.add_argument(
        "--cells",
        choices=["quad", "triangle", "hexahedron", "tetra"],
        default=None,
        help="cell type of mesh files: quad (default) or triangle in 2-D, hexahedron (default) or tetra in 3-D",
    )
    o.add_argument(
        "--plot", help="save a picture of the mesh to this file (.png, .pdf, ...; 3-D: the middle z-slice with Q_s)"
    )
    o.add_argument(
        "--progress",
        choices=["auto", "on", "off"],
        default="auto",
        help="progress bar on stderr (auto: when a terminal)",
    )
    tp = sub.add_parser(
        "tables",
        help="print the paper's numbers (sections 3.2, 4.3) against otmesh's exact values",
        description="For every number sections 3.2 and 4.3 of the paper state (theta, Q_s inside "
        "and outside the features, the four regions of the two-shock example, Q_s at the boundary, "
        "the maximum of Q_s and where it is), print the paper's value, the exact value otmesh "
        "computes, the paper's approximation where it used one, and whether they agree (and why not).",
    )
    tp.add_argument("--json", action="store_true", help="print the rows as JSON (for machines)")
    bp = sub.add_parser(
        "bl",
        help="run the Buckley-Leverett moving-mesh example of section 5.2",
        description="Solve u_t + f(u)_x + g(u)_y = mu Lap u (the Buckley-Leverett problem of section 5.2) "
        "on an n x n mesh that follows the front by PMA (or a uniform mesh with --uniform), and save the "
        "final mesh nodes x, y ((n+1) x (n+1)), cell averages u (n x n) and t to a .npz file.",
        epilog="examples:\n  otmesh bl --n 80 --t-end 0.4 --out bl.npz\n"
        "  otmesh bl --n 80 --t-end 0.4 --out bl.npz --frames frames/\n"
        "  otmesh bl --n 160 --uniform --out uniform160.npz\n"
        "  otmesh bl --n 80 --paper --out paper.npz   # section 5.2's monitor and PMA settings",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    bp.add_argument("--n", type=int, default=80, help="cells per axis (default 80)")
    bp.add_argument("--t-end", type=float, default=0.4, help="final time (default 0.4)")
    bp.add_argument("--out", help="save x, y, u, t to this .npz file")
    bp.add_argument("--frames", help="save a picture of the mesh and u at 20 times into this directory")
    bp.add_argument("--uniform", action="store_true", help="keep the mesh uniform (the baseline)")
    bp.add_argument("--eps", type=float, default=0.1, help="PMA relaxation time scale (default 0.1)")
    bp.add_argument("--gamma", type=float, default=0.1, help="PMA smoothing of the mesh velocity (default 0.1)")
    bp.add_argument("--smoothing", type=int, default=8, help="passes of the monitor filter (default 8)")
    bp.add_argument(
        "--alpha", type=float, default=0.1, help="monitor sqrt(1 + alpha |grad u|^2) under a ceiling (default 0.1)"
    )
    bp.add_argument(
        "--max-compression",
        type=float,
        default=6.0,
        help="ceiling of the monitor: no cell more than this many times smaller than where u is flat (default 6)",
    )
    bp.add_argument(
        "--mesh-every", type=int, default=4, help="move the mesh once every this many PDE steps (default 4)"
    )
    bp.add_argument(
        "--paper",
        action="store_true",
        help="the paper's settings instead (alpha 1, no ceiling, eps 1, mesh moved every step: ~5000 steps)",
    )
    bp.add_argument(
        "--progress",
        choices=["auto", "on", "off"],
        default="auto",
        help="progress bar on stderr (auto: when a terminal)",
    )
    fp = sub.add_parser(
        "figures",
        help="regenerate the paper's figures as PNG files with an index",
        description="Regenerate every figure of sections 2 to 5 of the paper that otmesh computes "
        "(exact and numerical meshes, ellipses, Q_s fields, eigen comparisons): one PNG per figure "
        "named by its LaTeX label, and index.md with each caption and the numbers measured on it.",
        epilog="example:\n  otmesh figures --out figures/\n  otmesh figures --out figs --only shocke1 mesh6",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    fp.add_argument("--out", required=True, help="directory to write the PNG files and index.md into")
    fp.add_argument("--only", nargs="+", metavar="LABEL", help="just these figures (labels as in the paper)")
    fp.add_argument("--dpi", type=int, default=110, help="resolution of the PNG files (default 110)")
    return p


def _bl(a) -> int:
    from . import buckley_leverett as bl

    if a.out and not a.out.lower().endswith(".npz"):
        raise ValueError(f"--out must be a .npz file, got {a.out!r}")
    show = a.progress == "on" or (a.progress == "auto" and sys.stderr.isatty())
    t0 = time.perf_counter()

    def progress(t, T, steps):
        bar, eta = _bar(t / T, time.perf_counter() - t0)
        sys.stderr.write(f"\r{bar} t = {t:.4f} / {T:g}, step {steps:6d}, {eta}")

    if a.frames:
        import os

        try:
            os.makedirs(a.frames, exist_ok=True)
        except OSError as e:
            raise ValueError(f"--frames {a.frames!r}: cannot create the folder ({e.strerror})") from None
    snaps = [a.t_end * k / 20 for k in range(21)] if a.frames else []
    settings = (
        dict(bl.PAPER)
        if a.paper
        else {"alpha": a.alpha, "max_compression": a.max_compression, "eps": a.eps, "mesh_every": a.mesh_every}
    )
    r = bl.run(
        a.n,
        a.t_end,
        adaptive=not a.uniform,
        gamma=a.gamma,
        smoothing=a.smoothing,
        snapshot_times=snaps,
        progress=progress if show else None,
        **settings,
    )
    if show:
        sys.stderr.write("\n")
    if a.out:
        r.save(a.out)
    if a.frames:
        import os

        from .plotting import save_bl_frame

        for k, s in enumerate(r.snapshots):
            save_bl_frame(s, os.path.join(a.frames, f"frame_{k:03d}.png"))
    kind = "uniform" if a.uniform else "adaptive"
    print(
        f"bl {kind} {a.n}x{a.n}: t = {r.t:.4g}, {r.pde_steps} PDE steps, {r.pma_steps} PMA steps, "
        f"{r.seconds:.2f} s, mass error {r.mass_error:.1e}, u in [{r.min_u:.2e}, {r.max_u:.12g}], "
        f"min cell area {r.min_cell_area:.2e}"
        + (f", saved {a.out}" if a.out else "")
        + (f", frames in {a.frames}" if a.frames else "")
    )
    return 0


def _figures(a) -> int:
    from .figures import make_figures

    make_figures(a.out, a.only, log=lambda s: print(s, flush=True), dpi=a.dpi)
    return 0


def _tables(a) -> int:
    import json

    from .exact.tables import format_table, paper_tables

    rows = paper_tables()
    if a.json:
        print(json.dumps(rows, indent=1))
    else:
        print(format_table(rows))
        bad = sum(not r["agrees"] for r in rows)
        print(
            f"\n{len(rows)} numbers; {len(rows) - bad} agree with the paper's printed digits, "
            f"{bad} differ (reasons above)."
        )
    return 0


def main(argv=None) -> int:
    """Run the ``otmesh`` command with ``argv`` (default: the process's arguments); returns the
    exit status (0 on success, 2 for a usage error, 1 when the work failed, with the reason on
    stderr).

    Parameters
    ----------
    argv : list of str, optional
        The arguments after ``otmesh`` (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status.

    Examples
    --------
    >>> from otmesh.cli import main
    >>> main(["mesh", "--density", "ring", "--n", "17", "--progress", "off"])  # doctest: +ELLIPSIS
    ring 17x17 ...: converged, ...
    0
    """
    parser = build_parser()
    a = parser.parse_args(argv)
    with warnings.catch_warnings():
        # a warning (a density not periodic on a periodic axis, a tangled export) is one line,
        # said once, whatever the interpreter's warning filters
        warnings.simplefilter("default")
        warnings.showwarning = _one_line_warning
        return _command(parser, a)


def _one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    print(f"otmesh: warning: {message}", file=sys.stderr)


def _command(parser: argparse.ArgumentParser, a: argparse.Namespace) -> int:
    """The command a names, run (see main)."""
    if a.command is None:
        parser.print_help()
        return 2
    if a.command == "tables":
        return _tables(a)
    if a.command == "bl":
        try:
            return _bl(a)
        except ValueError as e:
            parser.exit(2, f"otmesh: error: {e}\n")
    if a.command == "figures":
        try:
            return _figures(a)
        except ValueError as e:
            parser.exit(2, f"otmesh: error: {e}\n")
    try:
        return _mesh(a)
    except (ValueError, TypeError, ImportError) as e:
        parser.exit(2, f"otmesh: error: {e}\n")
    except OSError as e:  # a file that could not be written after all (disk full, permissions)
        parser.exit(1, f"otmesh: error: {e.strerror or e}: {e.filename!r}\n")
    except ConvergenceError as e:  # pragma: no cover - check=False above
        print(f"otmesh: {e}", file=sys.stderr)
        return 1
    return 0
