// otmesh._core: the compiled core. The Python package validates user input before calling it.
#include "bindings.hpp"

PYBIND11_MODULE(_core, m) {
    m.doc() =
        "otmesh compiled core: grids, densities and the Monge-Ampere Newton-multigrid solver in 2-D and "
        "3-D, the geometry of maps, the exact radial map, moving meshes";
    otmesh_bind::bind_grid(m);
    otmesh_bind::bind_density(m);
    otmesh_bind::bind_solver(m);
    otmesh_bind::bind_geometry(m);
    otmesh_bind::bind_exact(m);
    otmesh_bind::bind_moving(m);
}
