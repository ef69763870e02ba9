"""
A 3-D ring and a slice of its mesh
==================================

The 3-D solver on [-1/2, 1/2]^3: a spherical shell density, and the mesh's middle slice.
"""

import matplotlib.pyplot as plt

import otmesh

m = otmesh.solve(otmesh.densities.ring(10, 50, 0.25), n=25, domain=((-0.5, 0.5),) * 3)
print(m.report.message)
fig, ax = plt.subplots(figsize=(5, 5))
otmesh.plotting.plot_slice(m, ax=ax)
ax.set_title("3-D ring mesh: the slice z = 0")
