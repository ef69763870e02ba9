#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstring>

#include "bindings.hpp"
#include "otmesh/ma_discretization.hpp"
#include "otmesh/mesh.hpp"
#include "otmesh/monge_ampere.hpp"

namespace py = pybind11;
using namespace otmesh;

namespace {

using CArray = py::array_t<double, py::array::c_style>;

CArray full_array(const Grid& g, const std::vector<double>& unknowns) {
    CArray out({py::ssize_t(g.x.n), py::ssize_t(g.y.n)});
    full_values(g, unknowns.data(), out.mutable_data());
    return out;
}

/// Unknown-grid values from a full (nx, ny) array.
std::vector<double> unknowns_of(const Grid& g, const CArray& full) {
    if (full.ndim() != 2 || full.shape(0) != g.x.n || full.shape(1) != g.y.n)
        throw std::invalid_argument("array shape does not match the grid's (nx, ny)");
    return unknown_values(g, full.data());
}

py::dict geometry(const Grid& g, const std::vector<double>& phi) {
    const py::ssize_t nx = g.x.n, ny = g.y.n;
    CArray X({nx, ny}), Y({nx, ny}), j11({nx, ny}), j12({nx, ny}), j22({nx, ny});
    map_geometry(g, phi.data(), X.mutable_data(), Y.mutable_data(), j11.mutable_data(), j12.mutable_data(),
                 j22.mutable_data());
    py::dict d;
    d["x"] = X;
    d["y"] = Y;
    d["j11"] = j11;
    d["j12"] = j12;
    d["j22"] = j22;
    return d;
}

}  // namespace

void otmesh_bind::bind_solver(py::module_& m) {
    py::class_<MultigridOptions>(m, "MultigridOptions")
        .def(py::init<>())
        .def_readwrite("pre_smooth", &MultigridOptions::pre_smooth)
        .def_readwrite("post_smooth", &MultigridOptions::post_smooth)
        .def_readwrite("cycle", &MultigridOptions::cycle)
        .def_readwrite("max_coarse", &MultigridOptions::max_coarse);
    py::class_<KrylovOptions>(m, "KrylovOptions")
        .def(py::init<>())
        .def_readwrite("restart", &KrylovOptions::restart)
        .def_readwrite("max_iterations", &KrylovOptions::max_iterations);
    py::class_<NewtonOptions>(m, "NewtonOptions")
        .def(py::init<>())
        .def_readwrite("max_iterations", &NewtonOptions::max_iterations)
        .def_readwrite("rtol", &NewtonOptions::rtol)
        .def_readwrite("nested", &NewtonOptions::nested)
        .def_readwrite("coarsest_cells", &NewtonOptions::coarsest_cells)
        .def_readwrite("coarse_rtol", &NewtonOptions::coarse_rtol)
        .def_readwrite("max_continuation_steps", &NewtonOptions::max_continuation_steps)
        .def_readwrite("continuation_newton", &NewtonOptions::continuation_newton)
        .def_readwrite("armijo", &NewtonOptions::armijo)
        .def_readwrite("min_step", &NewtonOptions::min_step)
        .def_readwrite("forcing_max", &NewtonOptions::forcing_max)
        .def_readwrite("multigrid", &NewtonOptions::multigrid)
        .def_readwrite("krylov", &NewtonOptions::krylov);

    m.def(
        "solve_monge_ampere",
        [](const Grid& g, std::shared_ptr<Density> rho, const NewtonOptions& opt,
           py::object callback) {
            NewtonCallback cb = [callback](int level, int nlevels, int it, double res) {
                py::gil_scoped_acquire gil;
                if (PyErr_CheckSignals() != 0) throw py::error_already_set();
                if (!callback.is_none()) callback(level, nlevels, it, res);
            };
            MongeAmpereResult r;
            {
                py::gil_scoped_release release;
                r = solve_monge_ampere(g, *rho, opt, cb);
            }
            py::dict d;
            d["phi"] = full_array(g, r.phi);
            d["log_theta_h"] = r.log_theta_h;
            d["residual"] = r.residual;
            d["iterations"] = r.iterations;
            d["krylov_iterations"] = r.krylov_iterations;
            d["history"] = py::array_t<double>(py::ssize_t(r.history.size()), r.history.data());
            d["status"] = to_string(r.status);
            d["converged"] = r.converged();
            d["message"] = r.message;
            d["min_cell_area"] = r.min_cell_area;
            d["min_det"] = r.min_det;
            d["rounding_level"] = r.rounding_level;
            py::list levels;
            for (const auto& L : r.levels) {
                py::dict l;
                l["nx"] = L.nx;
                l["ny"] = L.ny;
                l["newton_iterations"] = L.newton_iterations;
                l["krylov_iterations"] = L.krylov_iterations;
                l["continuation_steps"] = L.continuation_steps;
                l["residual"] = L.residual;
                l["seconds"] = L.seconds;
                l["converged"] = L.converged;
                l["skipped"] = L.skipped;
                levels.append(l);
            }
            d["levels"] = levels;
            return d;
        },
        py::arg("grid"), py::arg("density"), py::arg("options"), py::arg("callback") = py::none(),
        "Solve the Monge-Ampere mesh equation; returns a dict of numpy arrays and figures.");

    m.def("nested_grids", &nested_grids, py::arg("grid"), py::arg("options"),
          "The grids of nested iteration, coarsest first.");

    m.def(
        "map_geometry",
        [](const Grid& g, CArray phi_full) { return geometry(g, unknowns_of(g, phi_full)); },
        py::arg("grid"), py::arg("phi").noconvert(),
        "Nodes x, y and Jacobian entries j11, j12, j22 of x = xi + grad phi (full (nx, ny)).");

    m.def(
        "integrate_density",
        [](const Grid& g, CArray X, CArray Y, std::shared_ptr<Density> rho) {
            if (X.ndim() != 2 || X.shape(0) != g.x.n || X.shape(1) != g.y.n || Y.ndim() != 2 ||
                Y.shape(0) != g.x.n || Y.shape(1) != g.y.n)
                throw std::invalid_argument("integrate_density: X, Y must be (nx, ny)");
            py::gil_scoped_release release;
            return integrate_density(g, X.data(), Y.data(), *rho);
        },
        py::arg("grid"), py::arg("x").noconvert(), py::arg("y").noconvert(), py::arg("density"));

    m.def(
        "cell_areas",
        [](const Grid& g, CArray X, CArray Y) {
            if (X.ndim() != 2 || X.shape(0) != g.x.n || X.shape(1) != g.y.n || Y.ndim() != 2 ||
                Y.shape(0) != g.x.n || Y.shape(1) != g.y.n)
                throw std::invalid_argument("cell_areas: X, Y must be (nx, ny)");
            auto a = cell_areas(g, X.data(), Y.data());
            CArray out({py::ssize_t(g.x.n - 1), py::ssize_t(g.y.n - 1)});
            std::memcpy(out.mutable_data(), a.data(), a.size() * sizeof(double));
            return out;
        },
        py::arg("grid"), py::arg("x").noconvert(), py::arg("y").noconvert());
}
