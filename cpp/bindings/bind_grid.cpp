#include <pybind11/stl.h>

#include "bindings.hpp"
#include "otmesh/density.hpp"
#include "otmesh/grid.hpp"
#include "otmesh/seam.hpp"
#include "otmesh/vector.hpp"

namespace py = pybind11;
using namespace otmesh;

namespace {

template <int D>
void bind_grid_dim(py::module_& m, const char* name) {
    py::class_<Grid<D>>(m, name)
        .def(py::init([](const std::vector<Axis>& axes) {
                 if (axes.size() != std::size_t(D))
                     throw std::invalid_argument("a " + std::to_string(D) + "-D grid needs " + std::to_string(D) +
                                                 " axes, got " + std::to_string(axes.size()));
                 std::array<Axis, D> a;
                 for (int k = 0; k < D; ++k) a[std::size_t(k)] = axes[std::size_t(k)];
                 return Grid<D>(a);
             }),
             py::arg("axes"))
        .def_property_readonly("axes", [](const Grid<D>& g) { return std::vector<Axis>(g.axes.begin(), g.axes.end()); })
        .def_property_readonly("dim", [](const Grid<D>&) { return D; })
        .def_property_readonly("size", &Grid<D>::size, "number of unknowns")
        .def_property_readonly("full_size", &Grid<D>::full_size, "number of nodes")
        .def_property_readonly("nodes", [](const Grid<D>& g) {
            const auto n = g.nodes();
            return std::vector<int>(n.begin(), n.end());
        });
    m.def(
        "seam_jumps",
        [](const Grid<D>& g, std::shared_ptr<Density> rho) {
            std::vector<SeamJump> jumps;
            {
                py::gil_scoped_release release;
                jumps = seam_jumps<D>(g, *rho);
            }
            std::vector<py::tuple> out;
            for (const SeamJump& s : jumps) out.push_back(py::make_tuple(s.axis, s.jump, s.top));
            return out;
        },
        py::arg("grid"), py::arg("density"),
        "(axis, jump, top) for each periodic axis where rho, at the grid's nodes of the box's two "
        "sides, differs across the seam by more than 1e-3 of its largest value there (top).");
}

}  // namespace

void otmesh_bind::bind_grid(py::module_& m) {
    py::enum_<Boundary>(m, "Boundary").value("neumann", Boundary::Neumann).value("periodic", Boundary::Periodic);
    py::class_<Axis>(m, "Axis")
        .def(py::init<int, double, double, Boundary>(), py::arg("n"), py::arg("lo"), py::arg("hi"), py::arg("bc"))
        .def_readonly("n", &Axis::n)
        .def_readonly("lo", &Axis::lo)
        .def_readonly("hi", &Axis::hi)
        .def_readonly("bc", &Axis::bc)
        .def_property_readonly("m", &Axis::m)
        .def_property_readonly("h", &Axis::h);
    bind_grid_dim<2>(m, "Grid2");
    bind_grid_dim<3>(m, "Grid3");
    m.def(
        "make_grid",
        [](const std::vector<Axis>& axes) -> py::object {
            if (axes.size() == 2) return py::cast(Grid<2>({axes[0], axes[1]}));
            if (axes.size() == 3) return py::cast(Grid<3>({axes[0], axes[1], axes[2]}));
            throw std::invalid_argument("otmesh grids have 2 or 3 axes, got " + std::to_string(axes.size()));
        },
        py::arg("axes"), "A Grid2 or Grid3 from a list of axes.");
    m.def("release_cached_memory", &release_cached_memory,
          "Free the cache of large blocks kept for reuse between solves; returns the bytes freed.");
    m.def(
        "cached_memory", [] { return BlockCache::instance().bytes(); },
        "Bytes held by the cache of large blocks kept for reuse between solves.");
}
