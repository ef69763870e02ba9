// Moving meshes: PMA (2-D and 3-D), the monitor smoothing filter, and the moving-mesh
// finite-volume solver (2-D).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstring>

#include "arrays.hpp"
#include "bindings.hpp"
#include "otmesh/finite_volume.hpp"
#include "otmesh/geometry.hpp"
#include "otmesh/pma.hpp"

namespace py = pybind11;
using namespace otmesh;
using otmesh_bind::CArray;

namespace {

void require_shape2(const CArray& a, py::ssize_t n0, py::ssize_t n1, const char* what) {
    otmesh_bind::require_shape(a, {n0, n1}, what);
}

CArray array2(py::ssize_t n0, py::ssize_t n1, const double* src) {
    CArray out({n0, n1});
    std::memcpy(out.mutable_data(), src, std::size_t(n0 * n1) * sizeof(double));
    return out;
}

template <int D>
void bind_pma_dim(py::module_& m, const char* name) {
    py::class_<PMA<D>>(m, name)
        .def(py::init<const Grid<D>&, PMAOptions>(), py::arg("grid"),
             py::arg_v("options", PMAOptions{}, "PMAOptions()"))
        .def_property_readonly("grid", &PMA<D>::grid)
        .def(
            "nodes",
            [](const PMA<D>& p) {
                const auto shape = otmesh_bind::full_shape(p.grid());
                std::vector<CArray> X;
                std::array<double*, D> ptr{};
                for (int a = 0; a < D; ++a) {
                    X.emplace_back(shape);
                    ptr[std::size_t(a)] = X.back().mutable_data();
                }
                map_geometry<D>(p.layout(), p.phi().data(), ptr, nullptr);
                return py::tuple(py::cast(X));
            },
            "The physical nodes: a tuple of D full-grid arrays.")
        .def_property(
            "phi", [](const PMA<D>& p) { return CArray(py::ssize_t(p.phi().size()), p.phi().data()); },
            [](PMA<D>& p, CArray v) {
                if (v.ndim() != 1) throw std::invalid_argument("PMA: phi must be the flat array of the unknowns");
                p.set_phi(otmesh::Vector(v.data(), v.data() + v.size()));
            },
            "phi on the unknowns, flat (periodic axes drop their last node)")
        .def("min_det",
             [](const PMA<D>& p) {
                 auto d = p.det();
                 return *std::min_element(d.begin(), d.end());
             })
        .def(
            "step",
            [](PMA<D>& p, CArray rho, double dt) {
                otmesh_bind::require_shape(rho, otmesh_bind::full_shape(p.grid()), "rho");
                py::gil_scoped_release release;
                return p.step(rho.data(), dt);
            },
            py::arg("rho").noconvert(), py::arg("dt"));
    m.def(
        "smooth_nodes",
        [](const Grid<D>& g, CArray v, int passes) {
            otmesh_bind::require_shape(v, otmesh_bind::full_shape(g), "values");
            CArray out(otmesh_bind::full_shape(g));
            std::memcpy(out.mutable_data(), v.data(), std::size_t(v.size()) * sizeof(double));
            smooth_nodes(g, out.mutable_data(), passes);
            return out;
        },
        py::arg("grid"), py::arg("values").noconvert(), py::arg("passes"));
}

}  // namespace

void otmesh_bind::bind_moving(py::module_& m) {
    py::class_<PMAOptions>(m, "PMAOptions")
        .def(py::init<>())
        .def_readwrite("eps", &PMAOptions::eps)
        .def_readwrite("gamma", &PMAOptions::gamma)
        .def_readwrite("rtol", &PMAOptions::rtol)
        .def_property(
            "solver", [](const PMAOptions& o) { return o.solver == PMASolver::Transform ? "transform" : "multigrid"; },
            [](PMAOptions& o, const std::string& v) {
                if (v == "transform")
                    o.solver = PMASolver::Transform;
                else if (v == "multigrid")
                    o.solver = PMASolver::Multigrid;
                else
                    throw std::invalid_argument("PMA solver '" + v +
                                                "' not recognised; choose from ['transform', 'multigrid']");
            })
        .def_readwrite("multigrid", &PMAOptions::multigrid)
        .def_readwrite("krylov", &PMAOptions::krylov);
    py::class_<PMAStep>(m, "PMAStep", "What one PMA step did.")
        .def_readonly("accepted", &PMAStep::accepted)
        .def_readonly("min_det", &PMAStep::min_det)
        .def_readonly("min_corner", &PMAStep::min_corner)
        .def_readonly("max_rhs", &PMAStep::max_rhs)
        .def_readonly("krylov_iterations", &PMAStep::krylov_iterations)
        .def_readonly("message", &PMAStep::message);
    bind_pma_dim<2>(m, "PMA2");
    bind_pma_dim<3>(m, "PMA3");

    py::class_<ScalarFlux>(m, "ScalarFlux")
        .def(py::init([](const std::string& kind, double a, double b) {
                 ScalarFlux f;
                 f.kind = flux_kind_from_string(kind);
                 f.a = a;
                 f.b = b;
                 return f;
             }),
             py::arg("kind"), py::arg("a"), py::arg("b"))
        .def("eval", [](const ScalarFlux& f, double u) {
            double a, b;
            f.eval(u, a, b);
            return py::make_tuple(a, b);
        });

    py::class_<FVOptions>(m, "FVOptions")
        .def(py::init<>())
        .def_readwrite("mu", &FVOptions::mu)
        .def_readwrite("flux", &FVOptions::flux)
        .def_readwrite("cfl", &FVOptions::cfl)
        .def_readwrite("second_order", &FVOptions::second_order)
        .def_readwrite("remap_fraction", &FVOptions::remap_fraction);

    py::class_<MovingFV>(m, "MovingFV")
        .def(py::init<int, int, FVOptions>(), py::arg("ncx"), py::arg("ncy"), py::arg("options"))
        .def(
            "set_mesh",
            [](MovingFV& s, CArray X, CArray Y) {
                require_shape2(X, s.ncx() + 1, s.ncy() + 1, "x");
                require_shape2(Y, s.ncx() + 1, s.ncy() + 1, "y");
                s.set_mesh(X.data(), Y.data());
            },
            py::arg("x").noconvert(), py::arg("y").noconvert())
        .def_property(
            "u", [](const MovingFV& s) { return array2(s.ncx(), s.ncy(), s.u().data()); },
            [](MovingFV& s, CArray u) {
                require_shape2(u, s.ncx(), s.ncy(), "u");
                s.set_state(u.data());
            })
        .def_property_readonly("areas", [](const MovingFV& s) { return array2(s.ncx(), s.ncy(), s.areas().data()); })
        .def_property_readonly("x", [](const MovingFV& s) { return array2(s.ncx() + 1, s.ncy() + 1, s.X().data()); })
        .def_property_readonly("y", [](const MovingFV& s) { return array2(s.ncx() + 1, s.ncy() + 1, s.Y().data()); })
        .def("mass", &MovingFV::mass)
        .def("boundary_outflow", &MovingFV::boundary_outflow)
        .def("max_dt", &MovingFV::max_dt)
        .def(
            "step",
            [](MovingFV& s, double dt) {
                FVStepInfo i;
                {
                    py::gil_scoped_release release;
                    i = s.step(dt);
                }
                py::dict d;
                d["dt"] = i.dt;
                d["max_dt"] = i.max_dt;
                d["boundary_mass"] = i.boundary_mass;
                d["min_u"] = i.min_u;
                d["max_u"] = i.max_u;
                return d;
            },
            py::arg("dt"))
        .def(
            "remap",
            [](MovingFV& s, CArray X, CArray Y) {
                require_shape2(X, s.ncx() + 1, s.ncy() + 1, "x");
                require_shape2(Y, s.ncx() + 1, s.ncy() + 1, "y");
                py::gil_scoped_release release;
                return s.remap(X.data(), Y.data());
            },
            py::arg("x").noconvert(), py::arg("y").noconvert())
        .def("node_gradient", [](const MovingFV& s) {
            std::vector<double> ux(std::size_t(s.ncx() + 1) * (s.ncy() + 1)), uy(ux.size());
            s.node_gradient(ux.data(), uy.data());
            return py::make_tuple(array2(s.ncx() + 1, s.ncy() + 1, ux.data()),
                                  array2(s.ncx() + 1, s.ncy() + 1, uy.data()));
        });
}
