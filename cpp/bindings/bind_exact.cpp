// Profiles rho(s), the cumulative integral and the exact radial map (otmesh.exact's core).
#include <pybind11/numpy.h>

#include <cstring>
#include <memory>

#include "bindings.hpp"
#include "otmesh/cumulative.hpp"
#include "otmesh/profile.hpp"
#include "otmesh/radial.hpp"

namespace py = pybind11;
using namespace otmesh;

namespace {

using CArray = py::array_t<double, py::array::c_style>;

/// A profile whose values come from a Python callable f(s) -> rho (validated by the Python
/// layer: a float64 array of the same length).
class PyCallableProfile final : public Profile {
public:
    explicit PyCallableProfile(py::function f) : f_(std::move(f)) {}
    ~PyCallableProfile() override {
        py::gil_scoped_acquire gil;
        f_ = py::function();
    }
    void evaluate(std::size_t n, const double* s, double* rho) const override {
        py::gil_scoped_acquire gil;
        CArray sa{py::ssize_t(n)};
        std::memcpy(sa.mutable_data(), s, n * sizeof(double));
        auto out = py::cast<CArray>(f_(sa));
        if (out.ndim() != 1 || std::size_t(out.shape(0)) != n)
            throw std::invalid_argument("profile callable returned an array of the wrong size");
        std::memcpy(rho, out.data(), n * sizeof(double));
    }

private:
    py::function f_;
};

CArray batch(const CArray& in, const char* what) {
    if (in.ndim() != 1) throw std::invalid_argument(std::string(what) + " must be 1-D");
    return CArray(in.shape(0));
}

}  // namespace

void otmesh_bind::bind_exact(py::module_& m) {
    py::class_<Profile, std::shared_ptr<Profile>>(m, "Profile")
        .def(
            "evaluate",
            [](const Profile& p, CArray s) {
                CArray out = batch(s, "s");
                {
                    py::gil_scoped_release release;
                    p.evaluate(std::size_t(s.shape(0)), s.data(), out.mutable_data());
                }
                return out;
            },
            py::arg("s").noconvert(), "rho at a 1-D float64 array of points.");
    py::class_<SechProfile, Profile, std::shared_ptr<SechProfile>>(m, "SechProfile")
        .def(py::init<double, double, double>(), py::arg("alpha1"), py::arg("alpha2"), py::arg("a"));
    py::class_<PeriodicSechProfile, Profile, std::shared_ptr<PeriodicSechProfile>>(m, "PeriodicSechProfile")
        .def(py::init<double, double, double, double>(), py::arg("amplitude"), py::arg("alpha"), py::arg("period"),
             py::arg("offset"));
    py::class_<PyCallableProfile, Profile, std::shared_ptr<PyCallableProfile>>(m, "CallableProfile")
        .def(py::init<py::function>(), py::arg("function"));

    py::class_<CumulativeOptions>(m, "CumulativeOptions")
        .def(py::init<>())
        .def_readwrite("degree", &CumulativeOptions::degree)
        .def_readwrite("initial_panels", &CumulativeOptions::initial_panels)
        .def_readwrite("tolerance", &CumulativeOptions::tolerance)
        .def_readwrite("max_panels", &CumulativeOptions::max_panels);

    py::class_<Cumulative>(m, "Cumulative")
        .def(py::init([](std::shared_ptr<Profile> p, int dim, double end, CumulativeOptions o) {
                 return Cumulative(p, dim, end, o);
             }),
             py::arg("profile"), py::arg("dim"), py::arg("end"),
             py::arg_v("options", CumulativeOptions{}, "CumulativeOptions()"), py::call_guard<py::gil_scoped_release>())
        .def_property_readonly("end", &Cumulative::end)
        .def_property_readonly("total", &Cumulative::total)
        .def_property_readonly("panels", &Cumulative::panels)
        .def_property_readonly(
            "edges", [](const Cumulative& c) { return CArray(py::ssize_t(c.edges().size()), c.edges().data()); })
        .def("extend", &Cumulative::extend, py::arg("end"), py::call_guard<py::gil_scoped_release>())
        .def(
            "value",
            [](const Cumulative& c, CArray R) {
                CArray out = batch(R, "R");
                py::gil_scoped_release release;
                c.value(std::size_t(R.shape(0)), R.data(), out.mutable_data());
                return out;
            },
            py::arg("R").noconvert(), "C(R) = int_0^R rho(s) s^(d-1) ds.")
        .def(
            "inverse",
            [](const Cumulative& c, CArray v) {
                CArray out = batch(v, "c");
                py::gil_scoped_release release;
                c.inverse(std::size_t(v.shape(0)), v.data(), out.mutable_data());
                return out;
            },
            py::arg("c").noconvert(), "R with C(R) = c.");

    py::class_<RadialMap>(m, "RadialMap")
        .def(py::init([](std::shared_ptr<Profile> p, int dim, double rs, double Rs, CumulativeOptions o) {
                 return RadialMap(p, dim, rs, Rs, o);
             }),
             py::arg("profile"), py::arg("dim"), py::arg("r_star"), py::arg("R_star"),
             py::arg_v("options", CumulativeOptions{}, "CumulativeOptions()"), py::call_guard<py::gil_scoped_release>())
        .def_property_readonly("theta", &RadialMap::theta)
        .def_property_readonly("dim", &RadialMap::dim)
        .def_property_readonly("cumulative", &RadialMap::cumulative, py::return_value_policy::reference_internal)
        .def(
            "map",
            [](RadialMap& rm, CArray r) {
                CArray out = batch(r, "r");
                py::gil_scoped_release release;
                rm.map(std::size_t(r.shape(0)), r.data(), out.mutable_data());
                return out;
            },
            py::arg("r").noconvert(), "R(r) for a 1-D float64 array of radii r >= 0.");
}
