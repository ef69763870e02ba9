"""
The ring mesh and its geometry
==============================

The paper's ring density rho = 1 + 10 sech^2(200 (r^2 - 1/16)) on [-1/2, 1/2]^2: the mesh, and
the ellipses of its Jacobian (size, shape and orientation of each cell), with the anisotropy
measured across the ring.
"""

import matplotlib.pyplot as plt

import otmesh

rho = otmesh.densities.ring(10, 200, 0.25)
m = otmesh.solve(rho, n=61, domain=((-0.5, 0.5), (-0.5, 0.5)))
print(m.report.message)

fig, (a, b) = plt.subplots(1, 2, figsize=(10, 5))
otmesh.plotting.plot_mesh(m, ax=a)
a.set_title("ring mesh, 61 x 61")
otmesh.plotting.plot_ellipses(m, ax=b, every=3)
b.set_title("Jacobian ellipses (every third node)")
s = otmesh.analysis.summary(m)
print({k: s[k] for k in list(s)[:4]})
