#pragma once
// Shared declarations of the binding translation units (one per concept).
#include <pybind11/pybind11.h>

namespace otmesh_bind {
void bind_grid(pybind11::module_& m);
void bind_density(pybind11::module_& m);
void bind_solver(pybind11::module_& m);
void bind_geometry(pybind11::module_& m);
void bind_exact(pybind11::module_& m);
void bind_moving(pybind11::module_& m);
}  // namespace otmesh_bind
