"""Regenerate the paper's figures (sections 2 to 5) with otmesh: ``otmesh figures --out DIR``.

Each figure is a function returning a matplotlib Figure and the numbers otmesh measured on it;
:func:`make_figures` writes one PNG per figure, named by the figure's ``\\label`` (``:`` becomes
``_``), and ``index.md`` with each caption (from the paper) and the measured numbers.
"""

from __future__ import annotations

import math
import os
import time
from typing import Callable

import numpy as np

from . import analysis, densities, exact, plotting
from .examples import sinusoid_example
from .solver import solve

__all__ = ["CAPTIONS", "FIGURES", "Solves", "make_figures", "render"]

SQUARE = ((-0.5, 0.5), (-0.5, 0.5))

CAPTIONS = {
    "fig1:map": "The 2D mapping of a set (K^, a circle) in Omega_c to a physical mesh element (K, an "
    "ellipse) in Omega_p under x(xi). The local anisotropy of the transformation is evident from the "
    "degree of compression and stretching of the ellipse.",
    "R1": "The function R1^-1 for Case 1, theta = 3 + O(exp(-50)).",
    "shocke1": "(Left) A (60x60) mesh generated from the analytical solution of the Monge-Ampere "
    "equation for the density function in Case 1. (Right) A zoom of the region along the shock where "
    "the density function is large.",
    "shocke3": "(Left) A (60x60) mesh generated from the analytical solution of the Monge-Ampere "
    "equation for the density function in Case 2. (Right) A zoom of the region along the shock where "
    "the density function is large.",
    "meshapprox_0": "The mesh generated from the image of a regular square mesh (60x60) under the "
    "action of a radially symmetric solution of the Monge-Ampere equation for a = 0 when alpha1 = 10, "
    "alpha2 = 200, theta = 1.2 (left) and when alpha1 = 50, alpha2 = 100, theta = 3 showing greater "
    "skewness (right). The leaf like structure of the mesh in the outer region is apparent in both.",
    "meshapprox_025": "A mesh generated from a radially symmetric solution of the Monge-Ampere "
    "equation when alpha1 = 10, alpha2 = 200, theta = 1.4 and a = 0.25 (left). An enlargement of the "
    "ring feature (right).",
    "meshapprox3_025": "A mesh generated from a radially symmetric solution of the Monge Ampere "
    "equation when alpha1 = 50, alpha2 = 100, theta = 5 and a = 0.25 (left). An enlargement of the "
    "ring feature (right).",
    "ringmesh3PMA": "The (60x60) mesh computed numerically for the density function (rho_sech) with "
    "alpha1 = 10, alpha2 = 200, and a = 0.25, with boundary Omega_C = Omega_P = [-0.5, 0.5]^2 (left). "
    "The numerically computed skewness measure Q^_s (right).",
    "blowupPMA": "Numerically computed (60x60) mesh in S for the density function (rho_sech), with "
    "alpha1 = 50, alpha2 = 100, and a = 0 (left). The numerically computed skewness measure Q^_s (right).",
    "mesh6": "The numerically computed mesh (60x60) generated for the density function (sin) with "
    "alpha1 = 20, alpha2 = 100, theta = 1.4, with Neumann boundary conditions in the y-direction and "
    "periodic in the x-direction (left), and the circumscribed ellipses of the Jacobian J (right).",
    "metrics_example6b": "The eigenplot for J (red) and J~ (black) along the feature, where Psi is "
    "approximately linear (left). The eigenplot for J (red) and J^ (black) along the feature in a "
    "region of high curvature (right).",
    "sinemesh": "The computed mesh for the density function (sin) with alpha1 = 50, alpha2 = 50, "
    "theta = 3, and a = 0.25 with Neumann boundary conditions in the y-direction and periodic in the "
    "x-direction (left), and an eigenplot of J (right).",
    "qs_sin": "The value of Q^_s for the numerically computed mesh with density function (sin) and "
    "Neumann boundary conditions in the y-direction and periodic in the x-direction when alpha1 = 20, "
    "alpha2 = 100, theta = 1.4, and a = 0.25 (left), alpha1 = 50, alpha2 = 50, theta = 3 (right).",
    "blmesh": "The numerically computed mesh (80x80) with Neumann boundary conditions for the Buckley "
    "Leverett problem at t = 0.4 (left), the solution (right).",
    "blmesh2": "The density function rho at t = 0.44 for the Buckley Leverett problem (left), and "
    "circumscribed ellipses of the Jacobian for the corresponding mesh (right).",
    "ring3d": "(otmesh, beyond the paper) The 3-D ring (rho_sech with alpha1 = 10, alpha2 = 200, a = 0.25) "
    "on the cube [-0.5, 0.5]^3 with Neumann conditions, 49^3 nodes: the computational slice through z = 0 (left) "
    "and one through z = 0.15 (right), each coloured by Q_s.",
    "BL_lin_zoom": "A comparison of the eigenvalues of the Jacobian (red) with those corresponding to the "
    "linear solution (black) in a region of low curvature (left), and those corresponding to the radially "
    "symmetric solution in a region of high curvature (right).",
}


def _fig(ncols=2, size=5.0):
    return plotting.figure(ncols, size)


def _nearest(m, px, py):
    k = np.argmin(np.hypot(m.x - px, m.y - py))
    return np.unravel_index(k, m.x.shape)


def fig_map(cache):
    m = cache.ring()
    q = analysis.skewness(m)
    i, j = np.unravel_index(np.argmax(q), q.shape)
    J = analysis.jacobian(m)[i, j]
    ax_ = analysis.singular_values(J)
    fig, (a0, a1) = _fig()
    t = np.linspace(0, 2 * np.pi, 200)
    a0.plot(np.cos(t), np.sin(t), "k-")
    a0.set_title("K^ in Omega_c: unit circle about xi")
    pts = J @ np.vstack([np.cos(t), np.sin(t)])
    a1.plot(pts[0], pts[1], "k-")
    for s, u, c in ((ax_.sigma1, ax_.u1, "r"), (ax_.sigma2, ax_.u2, "b")):
        a1.plot([-s * u[0], s * u[0]], [-s * u[1], s * u[1]], c + "-", label=f"sigma = {float(s):.3f}")
    a1.legend(loc="upper right")
    a1.set_title(f"K = J K^ at x = ({m.x[i, j]:.3f}, {m.y[i, j]:.3f}), Q_s = {float(q[i, j]):.3f}")
    lim = 1.1 * max(1.0, float(ax_.sigma1))
    for a in (a0, a1):
        a.set_xlim(-lim, lim)
        a.set_ylim(-lim, lim)
        a.set_aspect("equal")
    return fig, {
        "node": (int(i), int(j)),
        "sigma1": float(ax_.sigma1),
        "sigma2": float(ax_.sigma2),
        "Q_s": float(q[i, j]),
    }


def fig_R1(cache):
    lf = cache.shock1()
    fig, (a0,) = _fig(1)
    plotting.plot_R_inverse(lf, ax=a0, periods=2)
    v = np.linspace(0, 2 * lf.theta1 * lf.period, 20001)
    slope = np.gradient(lf.R1_inv(v), v)
    return fig, {
        "theta1": lf.theta1,
        "min slope (= 1/max rho1 = 1/51)": float(slope.min()),
        "max slope (= 1)": float(slope.max()),
    }


def _exact_mesh_fig(x, y, zoom):
    fig, (a0, a1) = _fig()
    plotting.plot_mesh((x, y), ax=a0)
    plotting.plot_mesh((x, y), ax=a1, zoom=zoom, linewidth=0.6)
    return fig


def fig_shocke1(cache):
    lf = cache.shock1()
    x, y = lf.mesh(60)
    fig = _exact_mesh_fig(x, y, ((0.35, 0.65), (0.35, 0.65)))
    L = lf.period
    return fig, {
        "theta": lf.theta,
        "Q_s on the shock": float(lf.skewness(0.0, 0.0)),
        "Q_s between shocks": float(lf.skewness(*(L / 2 * lf.e1))),
    }


def fig_shocke3(cache):
    lf = cache.shocks2()
    x, y = lf.mesh(60)
    fig = _exact_mesh_fig(x, y, ((0.35, 0.65), (0.35, 0.65)))
    xi, eta = np.meshgrid(np.linspace(0, 1, 60), np.linspace(0, 1, 60), indexing="ij")
    q = lf.skewness(xi, eta)
    return fig, {
        "theta1": lf.theta1,
        "theta2": lf.theta2,
        "Q_s max on the mesh": float(q.max()),
        "Q_s min": float(q.min()),
    }


def fig_meshapprox_0(cache):
    fig, axes = _fig()
    nums = {}
    for ax, (a1, a2) in zip(axes, ((10.0, 200.0), (50.0, 100.0))):
        sol = exact.radial(exact.rho_sech(a1, a2, 0.0), 0.5, 0.5)
        plotting.plot_mesh(sol.mesh(60), ax=ax)
        mx = sol.qs_max()
        ax.set_title(f"alpha = ({a1:g}, {a2:g}), theta = {sol.theta:.4g}")
        nums[f"({a1:g},{a2:g})"] = {
            "theta": sol.theta,
            "Q_s boundary": float(sol.skewness(0.5)),
            "Q_s max": mx["qs"],
            "at R": mx["R"],
        }
    return fig, nums


def _ring_fig(a1, a2):
    sol = exact.radial(exact.rho_sech(a1, a2, 0.25), 0.5, 0.5)
    x, y = sol.mesh(60)
    fig = _exact_mesh_fig(x, y, ((0.1, 0.45), (-0.175, 0.175)))
    mx = sol.qs_max()
    return fig, {
        "theta": sol.theta,
        "Q_s boundary": float(sol.skewness(0.5)),
        "Q_s at R = a": float(sol._skew_of_R(np.array([0.25]))[0][0]),
        "Q_s max": mx["qs"],
        "at R": mx["R"],
    }


def fig_meshapprox_025(cache):
    return _ring_fig(10.0, 200.0)


def fig_meshapprox3_025(cache):
    return _ring_fig(50.0, 100.0)


def _numerical_fig(m, points):
    fig, (a0, a1) = _fig()
    plotting.plot_mesh(m, ax=a0)
    plotting.plot_field(m, "skewness", ax=a1)
    q = analysis.skewness(m)
    nums = {"theta": m.theta, "residual": m.residual, "Q_s max": float(q.max())}
    for name, (px, py) in points.items():
        nums[f"Q_s at {name}"] = float(q[_nearest(m, px, py)])
    return fig, nums, q


def fig_ringmesh3PMA(cache):
    m = cache.ring()
    a = 0.25
    fig, nums, q = _numerical_fig(
        m,
        {
            "(0,0)": (0, 0),
            "(a,0)": (a, 0),
            "(1/2,0)": (0.5, 0),
            "(a/sqrt2,a/sqrt2)": (a / math.sqrt(2), a / math.sqrt(2)),
            "(1/2,1/2)": (0.5, 0.5),
        },
    )
    nums["paper"] = "Q^_s 1, 3.1, 1.2 at (0,0), (a,0), (1/2,0); 1, 3.3, 1 at (0,0), (a/sqrt2,a/sqrt2), (1/2,1/2)"
    return fig, nums


def fig_blowupPMA(cache):
    m = cache.blowup()
    fig, nums, q = _numerical_fig(m, {"(0,0)": (0, 0), "(1/2,0)": (0.5, 0), "(1/2,1/2)": (0.5, 0.5)})
    jmid = int(np.argmin(np.abs(m.eta)))
    nums["Q_s max along y = 0"] = float(q[:, jmid].max())
    nums["Q_s max along y = x"] = float(np.diagonal(q).max())
    nums["paper"] = "Q^_s 1 and 4.4 at (0,0), (1/2,0); max 7.1; along y = x max 3, 1.2 at the boundary"
    return fig, nums


def fig_mesh6(cache):
    ex = cache.sinusoid(20.0, 100.0)
    m = ex["m"]
    fig, (a0, a1) = _fig()
    plotting.plot_mesh(m, ax=a0)
    plotting.plot_mesh(m, ax=a1, color="0.7")
    plotting.plot_ellipses(m, ax=a1, every=3, scale=1.0)
    return fig, {"theta": m.theta, "Q_s max": float(np.nanmax(analysis.skewness(m)))}


def fig_metrics_example6b(cache):
    ex = cache.sinusoid(20.0, 100.0)
    fig, (a0, a1) = _fig()
    plotting.plot_mesh(ex["m"], ax=a0, color="0.8")
    plotting.plot_eigen_comparison(
        ex["straight_vs_linear"], ax=a0, every=2, scale=1.0, zoom=((-0.12, 0.12), (-0.12, 0.12))
    )
    a0.set_title("J (red) vs J~ (black), straight part")
    plotting.plot_mesh(ex["m"], ax=a1, color="0.8")
    plotting.plot_eigen_comparison(
        ex["curved_vs_curved"], ax=a1, every=2, scale=1.0, zoom=((0.13, 0.37), (-0.3, -0.06))
    )
    a1.set_title("J (red) vs J^ (black), curved part")
    n = ex["numbers"]
    return fig, {k: n[k] for k in ("theta", "straight_vs_linear", "curved_vs_curved", "curved_vs_linear")}


def fig_sinemesh(cache):
    ex = cache.sinusoid(50.0, 50.0)
    m = ex["m"]
    fig, (a0, a1) = _fig()
    plotting.plot_mesh(m, ax=a0)
    plotting.plot_mesh(m, ax=a1, color="0.8")
    plotting.plot_eigen_comparison(ex["straight_vs_linear"], ax=a1, every=3, scale=1.0)
    plotting.plot_eigen_comparison(ex["curved_vs_curved"], ax=a1, every=3, scale=1.0)
    n = ex["numbers"]
    return fig, {k: n[k] for k in ("theta", "straight_vs_linear", "curved_vs_curved", "curved_vs_linear")}


def fig_qs_sin(cache):
    fig, axes = _fig()
    nums = {}
    for ax, (a1, a2) in zip(axes, ((20.0, 100.0), (50.0, 50.0))):
        m = cache.sinusoid(a1, a2)["m"]
        plotting.plot_field(m, "skewness", ax=ax)
        q = analysis.skewness(m)
        nums[f"({a1:g},{a2:g})"] = {
            "theta": m.theta,
            "Q_s max": float(q.max()),
            "Q_s max on the boundaries y = +-1/2": float(max(q[:, 0].max(), q[:, -1].max())),
        }
    return fig, nums


def fig_blmesh(cache):
    r = cache.bl()
    s = [q for q in r.snapshots if abs(q["t"] - 0.4) < 1e-9][0]
    fig, (a0, a1) = _fig()
    plotting.plot_mesh((s["x"], s["y"]), ax=a0, linewidth=0.3)
    pc = a1.pcolormesh(s["x"], s["y"], s["u"], shading="flat", vmin=0, vmax=1)
    fig.colorbar(pc, ax=a1, label="u")
    a1.set_aspect("equal")
    areas = analysis.cell_areas((s["x"], s["y"]))
    return fig, {
        "t": s["t"],
        "cells": int(areas.size),
        "min cell area": float(areas.min()),
        "max/min cell area": float(areas.max() / areas.min()),
        "run seconds (to t = 0.44)": r.seconds,
        "mass error": r.mass_error,
        "u range": f"[{r.min_u:.3g}, {r.max_u:.15g}]",
    }


def _bl_feature(m):
    """The t = 0.44 front: its strong curved arc (rho >= max/2), a circle fitted to it by least
    squares (centre, radius), and the nearly straight right flank (x > 0.8, 0.3 < y < 0.65)."""
    rho = m.density(m.x, m.y)
    arc = rho >= 0.5 * rho.max()
    X, Y = m.x[arc], m.y[arc]
    A = np.column_stack([2 * X, 2 * Y, np.ones_like(X)])  # Kasa fit: x^2 + y^2 = 2 a x + 2 b y + c
    (cx, cy, c), *_ = np.linalg.lstsq(A, X**2 + Y**2, rcond=None)
    radius = float(np.sqrt(c + cx**2 + cy**2))
    d = np.hypot(m.x - cx, m.y - cy)
    core = rho >= 1 + 0.1 * (rho.max() - 1)
    curved = core & (np.abs(d - radius) < 0.05) & (m.y > cy)
    straight = core & (m.x > 0.8) & (m.y > 0.3) & (m.y < 0.65)
    # rho^ = 1 + alpha1 sech^2(alpha2 (R^2 - a^2)): alpha1 from the peak, alpha2 from the
    # half-maximum width Delta R = 2 * 0.8814 / (2 alpha2 a) across the arc
    a1 = float(rho[curved].max() - 1)
    half = curved & (rho - 1 >= 0.5 * a1)
    width = float(np.percentile(d[half], 95) - np.percentile(d[half], 5)) if half.sum() > 3 else 0.01
    a2 = 0.8814 / (radius * max(width, 1e-4))
    return {
        "centre": (float(cx), float(cy)),
        "radius": radius,
        "alpha": (a1, a2),
        "curved": curved,
        "straight": straight,
    }


def fig_blmesh2(cache):
    s = [q for q in cache.bl().snapshots if abs(q["t"] - 0.44) < 1e-9][0]
    m = s["mesh"]
    fig, (a0, a1) = _fig()
    plotting.plot_field(m, "rho", ax=a0)
    plotting.plot_mesh(m, ax=a1, color="0.8", linewidth=0.3)
    plotting.plot_ellipses(m, ax=a1, every=2, scale=1.0, linewidth=0.5)
    q = analysis.skewness(m)
    return fig, {
        "t": s["t"],
        "rho max": float(m.density(m.x, m.y).max()),
        "theta": m.theta,
        "Q_s max": float(np.nanmax(q)),
    }


def fig_BL_lin_zoom(cache):
    from . import prediction

    s = [q for q in cache.bl().snapshots if abs(q["t"] - 0.44) < 1e-9][0]
    m = s["mesh"]
    # the front's level set: u = 1/2 at the nodes (the average of the adjacent cells)
    u = s["u"]
    un = np.pad(u, 1, mode="edge")
    un = 0.25 * (un[:-1, :-1] + un[1:, :-1] + un[:-1, 1:] + un[1:, 1:])
    f = _bl_feature(m)
    lin = prediction.predict_linear(m, un - 0.5)
    rad = prediction.predict_curved(m, f["centre"], f["radius"], alpha=f["alpha"])
    c_lin = prediction.compare(m, lin, f["straight"])
    c_rad = prediction.compare(m, rad, f["curved"])
    c_rad_lin = prediction.compare(m, lin, f["curved"])
    fig, (a0, a1) = _fig()
    for ax, c in ((a0, c_lin), (a1, c_rad)):
        plotting.plot_mesh(m, ax=ax, color="0.85", linewidth=0.3)
        if c.angle.size:
            plotting.plot_eigen_comparison(c, ax=ax, scale=1.0)
            (i, j) = c.index
            ax.set_xlim(m.x[i, j].min() - 0.03, m.x[i, j].max() + 0.03)
            ax.set_ylim(m.y[i, j].min() - 0.03, m.y[i, j].max() + 0.03)
    a0.set_title("J (red) vs linear J~ (black)")
    a1.set_title(f"J (red) vs radial J^ (black), a = {f['radius']:.3f}")
    return fig, {
        "fitted ring (centre, radius, alpha1, alpha2)": f"({f['centre'][0]:.3f}, {f['centre'][1]:.3f}), "
        f"{f['radius']:.3f}, {f['alpha'][0]:.1f}, {f['alpha'][1]:.0f} (the paper's: (0.62, 0.72), 0.2, 70, 500)",
        "low curvature vs J~": c_lin.summary(),
        "high curvature vs J^": c_rad.summary(),
        "high curvature vs J~": c_rad_lin.summary(),
    }


def fig_ring3d(cache):
    """The 3-D ring: two slices of the 49^3 mesh with Q_s, and its agreement with the ball."""
    rho = densities.ring(10.0, 200.0, 0.25)
    m = solve(rho, n=49, domain=((-0.5, 0.5),) * 3)
    fig, (a0, a1) = _fig()
    plotting.plot_slice(m, axis=2, ax=a0)  # the plane z = 0 (a symmetry plane: nodes stay in it)
    k = int(np.argmin(np.abs(m.zeta - 0.15)))
    plotting.plot_slice(m, axis=2, index=k, ax=a1)
    rs = (3 / (4 * math.pi)) ** (1 / 3)
    sol = exact.radial(exact.rho_sech(10.0, 200.0, 0.25), rs, rs, dim=3)
    q = analysis.skewness(m)
    R = np.sqrt(m.x**2 + m.y**2 + m.z**2)
    along = (R > 0.2) & (R < 0.3)
    return fig, {
        "nodes": "49 x 49 x 49",
        "Newton steps on the finest grid": m.iterations,
        "seconds": round(m.seconds, 2),
        "theta (mesh quadrature)": m.theta,
        "theta of the ball of equal volume (exact)": sol.theta,
        "Q_s max along the ring": float(q[along].max()),
        "exact Q_s max (ball)": sol.qs_max()["qs"],
        "right slice": f"zeta = {m.zeta[k]:.3f}",
    }


FIGURES: dict[str, Callable] = {
    "fig1:map": fig_map,
    "R1": fig_R1,
    "shocke1": fig_shocke1,
    "shocke3": fig_shocke3,
    "meshapprox_0": fig_meshapprox_0,
    "meshapprox_025": fig_meshapprox_025,
    "meshapprox3_025": fig_meshapprox3_025,
    "ringmesh3PMA": fig_ringmesh3PMA,
    "blowupPMA": fig_blowupPMA,
    "mesh6": fig_mesh6,
    "metrics_example6b": fig_metrics_example6b,
    "sinemesh": fig_sinemesh,
    "qs_sin": fig_qs_sin,
    "blmesh": fig_blmesh,
    "blmesh2": fig_blmesh2,
    "BL_lin_zoom": fig_BL_lin_zoom,
    "ring3d": fig_ring3d,
}


class Solves:
    """Solves shared between figures (each is computed once): pass one to :func:`render` for
    several figures of the same mesh.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from otmesh.figures import Solves, render
    >>> solves = Solves()
    >>> figs = [render(label, solves)[0] for label in ("shocke1", "shocke3")]  # one solve
    >>> len(figs)
    2
    """

    def __init__(self):
        self._d = {}

    def _get(self, key, f):
        if key not in self._d:
            self._d[key] = f()
        return self._d[key]

    def ring(self):
        """The ring (10, 200, 0.25) on 60 x 60 nodes (Figs. meshapprox_025, ringmesh3PMA).

        Returns
        -------
        MeshResult
            Computed on the first call, then kept.

        Examples
        --------
        >>> from otmesh.figures import Solves
        >>> solves = Solves()
        >>> solves.ring() is solves.ring()  # solved once
        True
        """
        return self._get("ring", lambda: solve(densities.ring(10, 200, 0.25), n=60, domain=SQUARE))

    def blowup(self):
        """The blow-up (50, 100) on 60 x 60 nodes (Figs. meshapprox_0, blowupPMA).

        Returns
        -------
        MeshResult
            Computed on the first call, then kept.

        Examples
        --------
        >>> from otmesh.figures import Solves
        >>> solves = Solves()
        >>> solves.blowup().converged
        True
        """
        return self._get("blowup", lambda: solve(densities.blowup(50, 100), n=60, domain=SQUARE))

    def shock1(self):
        """The single shock of section 3.2.1, exactly (Figs. R1, shocke1).

        Returns
        -------
        LinearFeatures
            Computed on the first call, then kept.

        Examples
        --------
        >>> from otmesh.figures import Solves
        >>> solves = Solves()
        >>> round(solves.shock1().theta, 12)
        3.0
        """
        return self._get("s1", lambda: exact.linear_features(exact.periodic_shock(50.0), direction=(1, 1)))

    def shocks2(self):
        """The two shocks of section 3.2.2, exactly (Fig. shocke3).

        Returns
        -------
        LinearFeatures
            Computed on the first call, then kept.

        Examples
        --------
        >>> from otmesh.figures import Solves
        >>> solves = Solves()
        >>> solves.shocks2().direction
        (1, 1)
        """
        return self._get(
            "s2",
            lambda: exact.linear_features(
                exact.periodic_shock(50.0), exact.periodic_shock(10.0, 25.0), direction=(1, 1)
            ),
        )

    def bl(self):
        """Section 5.2's Buckley-Leverett run with the paper's settings to t = 0.44 (Figs. blmesh,
        blmesh2, BL_lin_zoom).

        Returns
        -------
        BLResult
            Computed on the first call, then kept.

        Examples
        --------
        >>> from otmesh.figures import Solves
        >>> solves = Solves()
        >>> run = solves.bl()  # doctest: +SKIP
        >>> run.t  # doctest: +SKIP
        0.44
        """
        from . import buckley_leverett

        run = buckley_leverett.run
        return self._get("bl", lambda: run(80, 0.44, True, snapshot_times=(0.4, 0.44), **buckley_leverett.PAPER))

    def sinusoid(self, a1, a2):
        """Section 5.1's Example 1 (Figs. mesh6, metrics_example6b, sinemesh, qs_sin).

        Parameters
        ----------
        a1, a2 : float
            The density's height and sharpness.

        Returns
        -------
        dict
            As :func:`otmesh.examples.sinusoid_example` returns.

        Examples
        --------
        >>> from otmesh.figures import Solves
        >>> solves = Solves()
        >>> solves.sinusoid(50.0, 50.0)['m'].converged
        True
        """
        return self._get(("sin", a1, a2), lambda: sinusoid_example(a1, a2, n=60))


def _fmt(v, depth=0):
    if isinstance(v, dict):
        return "\n".join(
            f"{'  ' * depth}- {k}: " + (("\n" + _fmt(x, depth + 1)) if isinstance(x, dict) else _fmt(x))
            for k, x in v.items()
        )
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def render(label: str, cache=None):
    """One of the paper's figures as a matplotlib figure, with the numbers measured on it.

    Parameters
    ----------
    label : str
        The figure's LaTeX label (``FIGURES`` lists them; ``CAPTIONS`` has their captions).
    cache : Solves, optional
        Shares solves between calls (as :func:`make_figures` does); default a new one.

    Returns
    -------
    (matplotlib.figure.Figure, dict)
        The figure and its measured numbers.

    Raises
    ------
    ValueError
        An unknown label.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from otmesh.figures import render
    >>> fig, numbers = render("R1")
    >>> type(fig).__name__, len(numbers) > 0
    ('Figure', True)
    """
    if label not in FIGURES:
        raise ValueError(f"figure {label!r} not recognised; choose from {list(FIGURES)}")
    return FIGURES[label](cache if cache is not None else Solves())


def make_figures(out: str, only: list | None = None, log=print, dpi: int = 110) -> dict:
    """Write every figure (or those in ``only``) to ``out`` as PNG plus ``index.md``.

    Parameters
    ----------
    out : str
        Folder to write into (created if missing).
    only : list of str, optional
        Figure labels as in the paper (``FIGURES`` lists them); default all.
    log : callable
        Called with one line per figure.
    dpi : int
        Resolution of the PNG files.

    Returns
    -------
    dict
        label -> {"file", "numbers", "seconds"}.

    Raises
    ------
    ValueError
        An unknown label (the message lists the known ones).

    Examples
    --------
    >>> import os, tempfile
    >>> from otmesh.figures import make_figures
    >>> done = make_figures(tempfile.mkdtemp(), only=["R1"], log=lambda line: None)
    >>> done["R1"]["file"]
    'R1.png'
    """
    labels = list(FIGURES) if not only else list(only)
    unknown = [k for k in labels if k not in FIGURES]
    if unknown:
        raise ValueError(f"figure(s) {unknown} not recognised; choose from {list(FIGURES)}")
    os.makedirs(out, exist_ok=True)
    cache = Solves()
    done = {}
    t_all = time.perf_counter()
    for k, label in enumerate(labels, 1):
        t0 = time.perf_counter()
        fig, nums = render(label, cache)
        name = label.replace(":", "_") + ".png"
        fig.suptitle(label)
        fig.savefig(os.path.join(out, name), dpi=dpi, bbox_inches="tight")
        done[label] = {"file": name, "numbers": nums, "seconds": time.perf_counter() - t0}
        log(f"[{k:2d}/{len(labels)}] {label:18s} {done[label]['seconds']:6.2f} s -> {name}")
    lines = [
        "# The paper's figures, regenerated by otmesh",
        "",
        "`otmesh figures --out DIR` (Budd, Russell & Walsh, sections 2 to 5). Numbers are measured by otmesh on "
        "the figure's mesh; `paper` lines quote the paper's own values.",
        "",
    ]
    for label, d in done.items():
        lines += [f"## {label}", "", f"![{label}]({d['file']})", "", f"*{CAPTIONS[label]}*", "", _fmt(d["numbers"]), ""]
    with open(os.path.join(out, "index.md"), "w") as f:
        f.write("\n".join(lines))
    log(f"{len(done)} figures in {time.perf_counter() - t_all:.1f} s; index: {os.path.join(out, 'index.md')}")
    return done
