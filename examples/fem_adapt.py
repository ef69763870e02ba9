"""Adapting a finite-element mesh with otmesh: Poisson with a curved internal layer, scikit-fem.

    python examples/fem_adapt.py [--n 17 33 65 129] [--k 40] [--iterations 3] [--plot error.png]

The problem: -Laplace(u) = f on [-1/2, 1/2]^2 with the exact solution u = tanh(K (r^2 - a^2)),
a = 0.3 (a circular layer of width about 1 / (2 K a)), Dirichlet data from u. It is solved with
bilinear (Q1) and linear (P1) elements on uniform meshes and on meshes adapted by the loop a
finite-element user runs:

    solve on the uniform mesh -> monitor from the solution's node values on the current mesh
    -> otmesh (warm-started) -> solve on the new mesh -> ... (``--iterations`` times)

with three monitors: the interpolation-error monitor in the H1 seminorm (otmesh's default for
linear elements) and in L2, and the arc-length monitor. Each mesh goes to scikit-fem the way a
user's file would: ``otmesh.io.to_meshio`` -> ``skfem.io.from_meshio``, with the sides found by
name for the Dirichlet condition. Printed: L2, H1-seminorm and nodal max errors against the exact
solution for each N, their observed orders, and the uniform N whose L2 error matches the
adapted N = 65 (log-log interpolation of the uniform errors).
"""

from __future__ import annotations

import argparse

import numpy as np

import otmesh

A = 0.3
BOX = ((-0.5, 0.5), (-0.5, 0.5))


def exact(K):
    def u(x, y):
        return np.tanh(K * (x * x + y * y - A * A))

    def grad(x, y):
        s = 1.0 - np.tanh(K * (x * x + y * y - A * A)) ** 2
        return 2 * K * x * s, 2 * K * y * s

    def f(x, y):  # -Laplace u
        r2 = x * x + y * y
        t = np.tanh(K * (r2 - A * A))
        s = 1.0 - t * t
        return -(4 * K * s - 8 * K * K * r2 * t * s)

    return u, grad, f


def fem_solve(mesh, cell_type, K):
    """Solve on an otmesh mesh with scikit-fem; return (L2 error, H1-seminorm error, nodal max
    error, the nodal solution on the otmesh grid's shape)."""
    import skfem
    from skfem.helpers import dot, grad
    from skfem.io.meshio import from_meshio

    u_ex, g_ex, f = exact(K)
    fem_mesh = from_meshio(otmesh.io.to_meshio(mesh, cell_type, with_data=False))
    element = skfem.ElementQuad1() if cell_type == "quad" else skfem.ElementTriP1()
    basis = skfem.Basis(fem_mesh, element, intorder=4)

    @skfem.BilinearForm
    def laplace(u, v, _):
        return dot(grad(u), grad(v))

    @skfem.LinearForm
    def load(v, w):
        return f(w.x[0], w.x[1]) * v

    A_ = laplace.assemble(basis)
    b = load.assemble(basis)
    boundary = basis.get_dofs(["left", "right", "bottom", "top"])  # the sides, by name
    x = np.zeros(basis.N)
    x[boundary] = u_ex(fem_mesh.p[0, boundary.flatten()], fem_mesh.p[1, boundary.flatten()])
    uh = skfem.solve(*skfem.condense(A_, b, x=x, D=boundary))

    @skfem.Functional
    def l2(w):
        return (w["uh"] - u_ex(w.x[0], w.x[1])) ** 2

    @skfem.Functional
    def h1(w):
        gx, gy = g_ex(w.x[0], w.x[1])
        return (w["uh"].grad[0] - gx) ** 2 + (w["uh"].grad[1] - gy) ** 2

    e_l2 = np.sqrt(l2.assemble(basis, uh=basis.interpolate(uh)))
    e_h1 = np.sqrt(h1.assemble(basis, uh=basis.interpolate(uh)))
    e_max = np.abs(uh - u_ex(fem_mesh.p[0], fem_mesh.p[1])).max()
    # the nodes of from_meshio are otmesh's nodes in "ij" order (Q1 and P1 dofs are the nodes)
    return e_l2, e_h1, e_max, uh.reshape(mesh.shape)


MONITORS = {
    "hessian-H1": lambda uh, m: otmesh.monitors.interpolation_error(uh, "H1", mesh=m),
    "hessian-L2": lambda uh, m: otmesh.monitors.interpolation_error(uh, "L2", mesh=m),
    "arc-length": lambda uh, m: otmesh.monitors.arc_length(uh, None, mesh=m),
}


def adapted_run(n, cell_type, K, monitor, iterations):
    """The fixed-point loop: uniform -> monitor -> mesh -> solve, ``iterations`` times."""
    mesh = otmesh.uniform_mesh(n, BOX)
    solver = otmesh.MongeAmpereSolver(n=n, domain=BOX)
    e = fem_solve(mesh, cell_type, K)
    for _ in range(iterations):
        rho = MONITORS[monitor](e[3], mesh)
        mesh = solver.solve(rho)
        e = fem_solve(mesh, cell_type, K)
    return e[:3]


def matching_uniform_n(ns, errors, target):
    """The uniform N whose error equals target, by log-log interpolation of (N, error)."""
    ln, le = np.log(np.asarray(ns, float)), np.log(np.asarray(errors, float))
    order = np.argsort(le)  # np.interp needs increasing abscissae: errors, smallest first
    return float(np.exp(np.interp(np.log(target), le[order], ln[order])))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--n", type=int, nargs="+", default=[17, 33, 65, 129])
    p.add_argument("--uniform-n", type=int, nargs="+", default=[17, 33, 65, 129, 257])
    p.add_argument("--k", type=float, default=40.0, help="layer sharpness K (default 40)")
    p.add_argument("--iterations", type=int, default=3, help="solve -> monitor -> mesh rounds (default 3)")
    p.add_argument("--monitors", nargs="+", default=list(MONITORS), choices=list(MONITORS))
    p.add_argument("--plot", help="save error against N (log-log) to this PNG")
    a = p.parse_args(argv)
    table: dict = {}
    print(f"# -Laplace u = f, u = tanh({a.k:g} (r^2 - {A}^2)) on [-1/2, 1/2]^2; errors against the exact u")
    for ct, label in (("quad", "Q1"), ("triangle", "P1")):
        uni = [fem_solve(otmesh.uniform_mesh(n, BOX), ct, a.k)[:3] for n in a.uniform_n]
        table[(label, "uniform")] = (a.uniform_n, uni)
        for mon in a.monitors:
            table[(label, mon)] = (a.n, [adapted_run(n, ct, a.k, mon, a.iterations) for n in a.n])
        print(f"\n{label} elements            N      L2 err   order      H1 err   order     max err")
        for (lab, kind), (ns, errs) in table.items():
            if lab != label:
                continue
            for i, (n, e) in enumerate(zip(ns, errs)):
                orders = ["", ""]
                if i:
                    orders = [
                        f"{np.log(errs[i - 1][k] / e[k]) / np.log((n - 1) / (ns[i - 1] - 1)):6.2f}" for k in (0, 1)
                    ]
                print(f"  {kind:18} {n:5d}  {e[0]:10.3e} {orders[0]:>7} {e[1]:11.3e} {orders[1]:>7} {e[2]:11.3e}")
        if 65 in a.n:
            un, ue = table[(label, "uniform")]
            for mon in a.monitors:
                ns, errs = table[(label, mon)]
                e65 = errs[ns.index(65)][0]
                n_match = matching_uniform_n(un, [e[0] for e in ue], e65)
                gain = np.interp(65, un, [e[0] for e in ue]) / e65
                print(
                    f"  {mon}: adapted N = 65 L2 {e65:.3e}, {gain:.1f}x smaller than uniform N = 65; "
                    f"uniform needs N = {n_match:.0f} for it"
                )
    if a.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
        for ax, label in zip(axes, ("Q1", "P1")):
            for (lab, kind), (ns, errs) in table.items():
                if lab == label:
                    ax.loglog(ns, [e[0] for e in errs], "o-" if kind != "uniform" else "ks--", label=kind)
            ticks = sorted(set(a.uniform_n) | set(a.n))
            ax.set_xticks(ticks, [str(t) for t in ticks])
            ax.minorticks_off()
            ax.set_xlabel("N (nodes per side)")
            ax.set_ylabel("L2 error")
            ax.set_title(f"{label}: u = tanh({a.k:g}(r^2 - {A}^2))")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend()
        fig.savefig(a.plot, dpi=110)
        print(f"saved {a.plot}")
    return table


if __name__ == "__main__":
    main()
