#include <pybind11/stl.h>

#include "bindings.hpp"
#include "otmesh/grid.hpp"

namespace py = pybind11;
using namespace otmesh;

void otmesh_bind::bind_grid(py::module_& m) {
    py::enum_<Boundary>(m, "Boundary")
        .value("neumann", Boundary::Neumann)
        .value("periodic", Boundary::Periodic);
    py::class_<Axis>(m, "Axis")
        .def(py::init<int, double, double, Boundary>(), py::arg("n"), py::arg("lo"), py::arg("hi"),
             py::arg("bc"))
        .def_readonly("n", &Axis::n)
        .def_readonly("lo", &Axis::lo)
        .def_readonly("hi", &Axis::hi)
        .def_readonly("bc", &Axis::bc)
        .def_property_readonly("m", &Axis::m)
        .def_property_readonly("h", &Axis::h);
    py::class_<Grid>(m, "Grid")
        .def(py::init<const Axis&, const Axis&>(), py::arg("x"), py::arg("y"))
        .def_readonly("x", &Grid::x)
        .def_readonly("y", &Grid::y)
        .def_property_readonly("size", &Grid::size);
}
