"""
From a solution to an adapted mesh: a finite-element loop with scikit-fem
=========================================================================

Poisson's equation with the internal layer u = tanh(100 (r^2 - 0.09)) on [-1/2, 1/2]^2, Q1
elements: solve on a uniform mesh, build the interpolation-error monitor from the solution
(``otmesh.monitors.interpolation_error``), solve Monge-Ampere for the mesh, solve again, three
rounds; the L2 error against the exact u for adapted and uniform meshes of N x N nodes
(``examples/fem_adapt.py`` is the full study, Q1 and P1, three monitors).
"""

import importlib.util
import pathlib

import matplotlib.pyplot as plt

# sphinx-gallery runs the example from its folder, without __file__
here = pathlib.Path(globals().get("__file__", "plot_fem_adapt.py")).resolve().parent
spec = importlib.util.spec_from_file_location("fem_adapt", here.parent / "fem_adapt.py")
fem = importlib.util.module_from_spec(spec)
spec.loader.exec_module(fem)

K = 100.0
uniform_n, adapted_n = [17, 33, 65, 129], [17, 33, 65]
uniform = [fem.fem_solve(fem.otmesh.uniform_mesh(n, fem.BOX), "quad", K)[0] for n in uniform_n]
adapted = [fem.adapted_run(n, "quad", K, "hessian-L2", 3)[0] for n in adapted_n]
for n, e in zip(adapted_n, adapted):
    print(f"N = {n}: adapted L2 error {e:.3e}")
for n, e in zip(uniform_n, uniform):
    print(f"N = {n}: uniform L2 error {e:.3e}")

fig, ax = plt.subplots(figsize=(5, 4))
ax.loglog(uniform_n, uniform, "ks--", label="uniform")
ax.loglog(adapted_n, adapted, "o-", label="adapted (interpolation-error monitor)")
ax.set_xlabel("N (nodes per side)")
ax.set_ylabel("L2 error")
ax.grid(True, which="both", alpha=0.3)
ax.legend()
