"""
A mesh following a moving ring (PMA)
====================================

PMA relaxes the mesh toward equidistribution of a density that moves: here a ring whose centre
moves to the right, one PMA step per time step; every step checks that the mesh stays untangled.
"""

import matplotlib.pyplot as plt
import numpy as np

import otmesh

pma = otmesh.moving.PMA(n=41, domain=((-0.5, 0.5), (-0.5, 0.5)))
for k in range(40):
    c = 0.005 * k
    info = pma.step(lambda x, y, c=c: 1 + 10 / np.cosh(100 * ((x - c) ** 2 + y**2 - 0.0625)) ** 2, dt=0.01)
print(f"after {pma.steps} steps: smallest corner Jacobian {info.min_corner:.3g} (> 0: untangled)")

fig, ax = plt.subplots(figsize=(5, 5))
otmesh.plotting.plot_mesh((pma.x, pma.y), ax=ax)
ax.set_title("PMA mesh after 40 steps")
