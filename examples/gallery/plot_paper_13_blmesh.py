"""
Figs. blmesh, blmesh2 and BL_lin_zoom (the paper): Buckley-Leverett
===================================================================

Section 5.2's moving-mesh run with the paper's settings (arc-length monitor, PMA, the mesh moved
before every PDE step) to t = 0.44: the mesh and u at t = 0.4 and 0.44, and the zoom on the
front with the linear-feature prediction. One run serves the three figures.
"""

from otmesh.figures import Solves, render

solves = Solves()
for label in ("blmesh", "blmesh2", "BL_lin_zoom"):
    fig, numbers = render(label, solves)
    print(label)
    for key, value in numbers.items():
        print(f"  {key}: {value}")
