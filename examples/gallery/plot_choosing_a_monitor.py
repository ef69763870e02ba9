"""
Choosing a monitor: the meshes they give
========================================

The same solution u = tanh(50 (r^2 - 0.09)) on [-1, 1]^2 and three densities built from it, on
65 x 65 nodes: the arc-length monitor sqrt(1 + alpha (grad u)^2) puts the nodes where the
gradient peaks (on the layer's centre line, where u'' vanishes); the interpolation-error
monitors (1 + norm(H u) / alpha)^gamma for L2 and H1 spread them over the layer's flanks, where
the curvature is, which is what linear finite elements need. Each monitor's alpha puts half the
nodes into the feature. (On 33 or 41 nodes the arc-length monitor's layer is narrower than the
cells and its solve ends in ``continuation_failed``; the L2 monitor converges there.)
"""

import matplotlib.pyplot as plt
import numpy as np

import otmesh

box = ((-1.0, 1.0), (-1.0, 1.0))


def u(x, y):
    return np.tanh(50 * (x**2 + y**2 - 0.09))


monitors = {
    "arc-length": otmesh.monitors.arc_length(u, domain=box),
    "interpolation error, L2": otmesh.monitors.interpolation_error(u, "L2", domain=box),
    "interpolation error, H1": otmesh.monitors.interpolation_error(u, "H1", domain=box),
}
fig, axes = plt.subplots(1, 3, figsize=(13, 4.5))
for ax, (name, rho) in zip(axes, monitors.items()):
    m = otmesh.solve(rho, n=65, domain=box)
    otmesh.plotting.plot_mesh(m, ax=ax, zoom=((0.0, 0.6), (0.0, 0.6)))
    ax.set_title(name)
    print(f"{name}: {m.report.message}")
fig.tight_layout()
