// Moving meshes: PMA, the monitor smoothing filter, and the moving-mesh finite-volume solver.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstring>

#include "bindings.hpp"
#include "otmesh/finite_volume.hpp"
#include "otmesh/pma.hpp"

namespace py = pybind11;
using namespace otmesh;

namespace {

using CArray = py::array_t<double, py::array::c_style>;

void require_shape(const CArray& a, py::ssize_t n0, py::ssize_t n1, const char* what) {
    if (a.ndim() != 2 || a.shape(0) != n0 || a.shape(1) != n1)
        throw std::invalid_argument(std::string(what) + " must have shape (" + std::to_string(n0) + ", " +
                                    std::to_string(n1) + ")");
}

CArray array2(py::ssize_t n0, py::ssize_t n1, const double* src) {
    CArray out({n0, n1});
    std::memcpy(out.mutable_data(), src, std::size_t(n0 * n1) * sizeof(double));
    return out;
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
                if (v == "transform") o.solver = PMASolver::Transform;
                else if (v == "multigrid") o.solver = PMASolver::Multigrid;
                else throw std::invalid_argument("PMA solver '" + v + "' not recognised; choose from ['transform', 'multigrid']");
            })
        .def_readwrite("multigrid", &PMAOptions::multigrid)
        .def_readwrite("krylov", &PMAOptions::krylov);

    py::class_<PMA>(m, "PMA")
        .def(py::init<const Grid&, PMAOptions>(), py::arg("grid"), py::arg("options") = PMAOptions{})
        .def("nodes",
             [](const PMA& p) {
                 const auto& g = p.grid();
                 std::vector<double> X(std::size_t(g.x.n) * g.y.n), Y(X.size());
                 p.nodes(X.data(), Y.data());
                 return py::make_tuple(array2(g.x.n, g.y.n, X.data()), array2(g.x.n, g.y.n, Y.data()));
             })
        .def_property(
            "phi", [](const PMA& p) { return py::array_t<double>(py::ssize_t(p.phi().size()), p.phi().data()); },
            [](PMA& p, py::array_t<double, py::array::c_style> v) {
                p.set_phi(std::vector<double>(v.data(), v.data() + v.size()));
            })
        .def("min_det", [](const PMA& p) {
            auto d = p.det();
            return *std::min_element(d.begin(), d.end());
        })
        .def(
            "step",
            [](PMA& p, CArray rho, double dt) {
                require_shape(rho, p.grid().x.n, p.grid().y.n, "rho");
                PMAStep s;
                {
                    py::gil_scoped_release release;
                    s = p.step(rho.data(), dt);
                }
                py::dict d;
                d["accepted"] = s.accepted;
                d["min_det"] = s.min_det;
                d["min_area"] = s.min_area;
                d["max_rhs"] = s.max_rhs;
                d["krylov_iterations"] = s.krylov_iterations;
                d["message"] = s.message;
                return d;
            },
            py::arg("rho").noconvert(), py::arg("dt"));

    m.def(
        "smooth_nodes",
        [](const Grid& g, CArray v, int passes) {
            require_shape(v, g.x.n, g.y.n, "values");
            CArray out = array2(g.x.n, g.y.n, v.data());
            smooth_nodes(g, out.mutable_data(), passes);
            return out;
        },
        py::arg("grid"), py::arg("values").noconvert(), py::arg("passes"));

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
        .def("set_mesh",
             [](MovingFV& s, CArray X, CArray Y) {
                 require_shape(X, s.ncx() + 1, s.ncy() + 1, "x");
                 require_shape(Y, s.ncx() + 1, s.ncy() + 1, "y");
                 s.set_mesh(X.data(), Y.data());
             },
             py::arg("x").noconvert(), py::arg("y").noconvert())
        .def_property(
            "u", [](const MovingFV& s) { return array2(s.ncx(), s.ncy(), s.u().data()); },
            [](MovingFV& s, CArray u) {
                require_shape(u, s.ncx(), s.ncy(), "u");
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
                require_shape(X, s.ncx() + 1, s.ncy() + 1, "x");
                require_shape(Y, s.ncx() + 1, s.ncy() + 1, "y");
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
