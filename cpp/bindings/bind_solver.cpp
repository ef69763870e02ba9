#include <optional>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "otmesh/monge_ampere.hpp"

namespace py = pybind11;
using namespace otmesh;
using otmesh_bind::CArray;

namespace {

template <int D>
void bind_solver_dim(py::module_& m, const char* result_name) {
    using R = MongeAmpereResult<D>;
    py::class_<R>(m, result_name, "What solve_monge_ampere returns: phi, theta_h and the solver's report.")
        .def_readonly("grid", &R::grid)
        .def_property_readonly(
            "phi", [](const R& r) { return otmesh_bind::full_array(Layout<D>(r.grid), r.phi); },
            "phi on all nodes (periodic copies repeat), shape (n_0, ..., n_{D-1}), weighted mean zero")
        .def_readonly("log_theta_h", &R::log_theta_h)
        .def_property_readonly(
            "rho_h",
            [](const R& r) -> py::object {
                if (r.rho_h.size() != r.phi.size()) return py::none();
                return otmesh_bind::full_array(Layout<D>(r.grid), r.rho_h);
            },
            "rho as the finest grid sampled it at the returned mesh (node values or dual-cell means), on all nodes")
        .def_readonly("residual", &R::residual, "max |F| at the returned phi")
        .def_readonly("iterations", &R::iterations, "Newton steps on the finest grid")
        .def_readonly("krylov_iterations", &R::krylov_iterations)
        .def_property_readonly(
            "history", [](const R& r) { return CArray(py::ssize_t(r.history.size()), r.history.data()); },
            "max |F| before each Newton step on the finest grid, and at the end")
        .def_readonly("levels", &R::levels)
        .def_property_readonly("status", [](const R& r) { return to_string(r.status); })
        .def_property_readonly("converged", &R::converged)
        .def_readonly("message", &R::message)
        .def_readonly("min_corner_jacobian", &R::min_corner_jacobian)
        .def_readonly("min_det", &R::min_det)
        .def_readonly("rounding_level", &R::rounding_level)
        .def_readonly("warm_started", &R::warm_started, "the mesh came from Newton started at phi0 or the predictor")
        .def_readonly("predicted", &R::predicted, "the mesh came from Newton started at the predictor")
        .def_property_readonly(
            "coarse_phi",
            [](const R& r) {
                py::list out;
                for (const auto& v : r.coarse_phi) out.append(CArray(py::ssize_t(v.size()), v.data()));
                return out;
            },
            "phi on the unknowns of each coarser grid of nested iteration (coarsest first), for coarse_phi0")
        .def_readonly("coarse_residual", &R::coarse_residual,
                      "the max |F| each coarser grid ended at, for coarse_residual0")
        .def_readonly("coarse_points", &R::coarse_points,
                      "how each coarser grid sampled rho, for points0 (with the finest grid's last)");

    m.def(
        "solve_monge_ampere",
        [](const Grid<D>& g, std::shared_ptr<Density> rho, const NewtonOptions& opt, py::object callback,
           std::optional<CArray> phi0, std::optional<std::vector<CArray>> coarse_phi0,
           std::optional<std::vector<double>> coarse_residual0, std::optional<std::vector<int>> points0,
           std::optional<CArray> predictor, double predictor_limit) {
            NewtonCallback cb = [callback](int level, int nlevels, int it, double res) {
                py::gil_scoped_acquire gil;
                if (PyErr_CheckSignals() != 0) throw py::error_already_set();
                if (!callback.is_none()) callback(level, nlevels, it, res);
            };
            // Ctrl-C is looked for before every Newton step and every FGMRES iteration (one
            // multigrid cycle: about 0.1 s at 129^3), not only between Newton steps
            NewtonOptions opt_polled = opt;
            opt_polled.krylov.poll = [] {
                py::gil_scoped_acquire gil;
                if (PyErr_CheckSignals() != 0) throw py::error_already_set();
            };
            if (phi0) {
                const otmesh::Vector start = otmesh_bind::unknowns_of(Layout<D>(g), *phi0, "phi0");
                std::vector<otmesh::Vector> coarse;
                if (coarse_phi0)
                    for (const CArray& c : *coarse_phi0) {
                        if (c.ndim() != 1) throw std::invalid_argument("coarse_phi0: each entry must be 1-D");
                        coarse.emplace_back(c.data(), c.data() + c.size());
                    }
                otmesh::Vector guess;
                if (predictor) guess = otmesh_bind::unknowns_of(Layout<D>(g), *predictor, "predictor");
                py::gil_scoped_release release;
                return solve_monge_ampere<D>(g, *rho, start, opt_polled, cb, coarse_phi0 ? &coarse : nullptr,
                                             coarse_residual0 ? &*coarse_residual0 : nullptr,
                                             points0 ? &*points0 : nullptr, predictor ? &guess : nullptr,
                                             predictor_limit);
            }
            if (predictor) throw std::invalid_argument("predictor needs phi0 (what to start from if it is not used)");
            py::gil_scoped_release release;
            return solve_monge_ampere<D>(g, *rho, opt_polled, cb);
        },
        py::arg("grid"), py::arg("density"), py::arg("options"), py::arg("callback") = py::none(),
        py::arg("phi0") = py::none(), py::arg("coarse_phi0") = py::none(), py::arg("coarse_residual0") = py::none(),
        py::arg("points0") = py::none(), py::arg("predictor") = py::none(), py::arg("predictor_limit") = 0.0,
        "Solve the Monge-Ampere mesh equation on the grid; with phi0 (on all nodes, the grid's shape), "
        "warm-started from it (with coarse_phi0 and coarse_residual0, a previous result's coarse_phi and "
        "coarse_residual: nested iteration on the change; with points0, the previous levels' density_points, "
        "each grid samples rho as before; with predictor (the grid's shape) and predictor_limit, first Newton on the "
        "finest grid alone from the predictor if its mesh is untangled and its max |F| is at most predictor_limit; "
        "falling back to the cold solve if Newton from the starts does not converge).");
    m.def("nested_grids", &nested_grids<D>, py::arg("grid"), py::arg("options"),
          "The grids of nested iteration, coarsest first.");
    m.def("solver_memory_estimate", &solver_memory_estimate<D>, py::arg("grid"), py::arg("options"),
          "Estimated peak memory of a solve, in bytes.");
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
        .def_readwrite("semi_coarsening", &NewtonOptions::semi_coarsening)
        .def_readwrite("nested_ratio", &NewtonOptions::nested_ratio)
        .def_readwrite("coarse_rtol", &NewtonOptions::coarse_rtol)
        .def_readwrite("density_points", &NewtonOptions::density_points)
        .def_readwrite("max_continuation_steps", &NewtonOptions::max_continuation_steps)
        .def_readwrite("continuation_newton", &NewtonOptions::continuation_newton)
        .def_readwrite("armijo", &NewtonOptions::armijo)
        .def_readwrite("min_step", &NewtonOptions::min_step)
        .def_readwrite("forcing_max", &NewtonOptions::forcing_max)
        .def_readwrite("reuse_preconditioner", &NewtonOptions::reuse_preconditioner)
        .def_readwrite("multigrid", &NewtonOptions::multigrid)
        .def_readwrite("krylov", &NewtonOptions::krylov);
    py::class_<LevelReport>(m, "LevelReport", "What happened on one grid of the nested iteration.")
        .def_readonly("nodes", &LevelReport::nodes)
        .def_readonly("newton_iterations", &LevelReport::newton_iterations)
        .def_readonly("density_points", &LevelReport::density_points)
        .def_readonly("krylov_iterations", &LevelReport::krylov_iterations)
        .def_readonly("continuation_steps", &LevelReport::continuation_steps)
        .def_readonly("residual", &LevelReport::residual)
        .def_readonly("seconds", &LevelReport::seconds)
        .def_readonly("converged", &LevelReport::converged)
        .def_readonly("skipped", &LevelReport::skipped)
        .def_readonly("tangled_solution", &LevelReport::tangled_solution,
                      "inverted (cell, corner) pairs of the full-strength solution continuation reached and "
                      "did not keep (0: none reached)")
        .def("__repr__", [](const LevelReport& r) {
            return "LevelReport(nodes=" + otmesh_bind::shape_text(r.nodes) +
                   ", newton_iterations=" + std::to_string(r.newton_iterations) +
                   ", krylov_iterations=" + std::to_string(r.krylov_iterations) +
                   ", continuation_steps=" + std::to_string(r.continuation_steps) +
                   ", converged=" + (r.converged ? "True" : "False") + (r.skipped ? ", skipped=True" : "") + ")";
        });
    bind_solver_dim<2>(m, "MongeAmpereResult2");
    bind_solver_dim<3>(m, "MongeAmpereResult3");
}
