// The geometry of a map and of its physical mesh: nodes, Jacobians, cell measures, quadrature.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "otmesh/geometry.hpp"

namespace py = pybind11;
using namespace otmesh;
using otmesh_bind::CArray;

namespace {

template <int D>
void bind_geometry_dim(py::module_& m) {
    m.def(
        "map_geometry",
        [](const Grid<D>& g, CArray phi_full, bool jacobian) -> py::tuple {
            const Layout<D> lay(g);
            const otmesh::Vector phi = otmesh_bind::unknowns_of(lay, phi_full, "phi");
            auto shape = otmesh_bind::full_shape(g);
            std::vector<CArray> X;
            std::array<double*, D> p{};
            for (int a = 0; a < D; ++a) {
                X.emplace_back(shape);
                p[std::size_t(a)] = X.back().mutable_data();
            }
            if (!jacobian) {
                {
                    py::gil_scoped_release release;
                    map_geometry<D>(lay, phi.data(), p, nullptr);
                }
                return py::make_tuple(py::tuple(py::cast(X)), py::none());
            }
            shape.push_back(D);
            shape.push_back(D);
            CArray J(shape);
            {
                py::gil_scoped_release release;
                map_geometry<D>(lay, phi.data(), p, J.mutable_data());
            }
            return py::make_tuple(py::tuple(py::cast(X)), J);
        },
        py::arg("grid"), py::arg("phi").noconvert(), py::arg("jacobian") = true,
        "Nodes (a tuple of D arrays of the grid's shape) and the Jacobian J = I + H phi, shape "
        "(n_0, ..., n_{D-1}, D, D), of x = xi + grad phi (None unless jacobian).");
    m.def(
        "cell_geometry",
        [](const Grid<D>& g, const std::vector<CArray>& nodes) {
            const auto X = otmesh_bind::coordinate_arrays(g, nodes);
            const auto shape = otmesh_bind::cell_shape(g);
            CArray measure(shape), corner(shape);
            {
                py::gil_scoped_release release;
                cell_geometry<D>(g, X, measure.mutable_data(), corner.mutable_data());
            }
            return py::make_tuple(measure, corner);
        },
        py::arg("grid"), py::arg("nodes"),
        "Signed measures (area, volume) and minimum corner Jacobians of the cells, shape (n_a - 1, ...).");
    m.def(
        "integrate_density",
        [](const Grid<D>& g, const std::vector<CArray>& nodes, std::shared_ptr<Density> rho) {
            const auto X = otmesh_bind::coordinate_arrays(g, nodes);
            py::gil_scoped_release release;
            return integrate_density<D>(g, X, *rho);
        },
        py::arg("grid"), py::arg("nodes"), py::arg("density"),
        "Integral of rho over the physical domain (Gauss quadrature on each mesh cell).");
    m.def(
        "integrate_density_cells",
        [](const Grid<D>& g, const std::vector<CArray>& nodes, std::shared_ptr<Density> rho) {
            const auto X = otmesh_bind::coordinate_arrays(g, nodes);
            CArray out(otmesh_bind::cell_shape(g));
            {
                py::gil_scoped_release release;
                integrate_density_cells<D>(g, X, *rho, out.mutable_data());
            }
            return out;
        },
        py::arg("grid"), py::arg("nodes"), py::arg("density"),
        "Integral of rho over each physical cell (the quadrature of integrate_density), shape (n_a - 1, ...).");
}

}  // namespace

void otmesh_bind::bind_geometry(py::module_& m) {
    bind_geometry_dim<2>(m);
    bind_geometry_dim<3>(m);
}
