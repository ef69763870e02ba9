#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstring>
#include <memory>

#include "arrays.hpp"
#include "bindings.hpp"
#include "otmesh/density.hpp"

namespace py = pybind11;
using namespace otmesh;
using otmesh_bind::CArray;

namespace {

/// A density whose values come from a Python callable f(points, gradient) returning rho, or
/// (rho, grad) when gradient is True; points is an (n, d) array. The Python layer wraps the
/// user's function so that what arrives here is validated: C-contiguous float64 arrays of the
/// shapes asked for.
class PyCallableDensity final : public Density {
public:
    PyCallableDensity(py::function f, int dim) : f_(std::move(f)), dim_(dim) {
        if (dim < 1) throw std::invalid_argument("a callable density needs dim >= 1");
    }
    ~PyCallableDensity() override {
        py::gil_scoped_acquire gil;
        f_ = py::function();
    }
    int dim() const override { return dim_; }
    void evaluate(std::size_t n, int d, const double* x, double* rho, double* grad) const override {
        require_dimension(*this, d);
        py::gil_scoped_acquire gil;
        CArray pts({py::ssize_t(n), py::ssize_t(d)});
        std::memcpy(pts.mutable_data(), x, n * std::size_t(d) * sizeof(double));
        py::object out = f_(pts, grad != nullptr);
        auto take = [&](py::handle h, double* dst, std::size_t count, const char* what) {
            auto a = py::cast<CArray>(h);
            if (std::size_t(a.size()) != count)
                throw std::invalid_argument(std::string("density callable returned ") + what + " of the wrong size");
            std::memcpy(dst, a.data(), count * sizeof(double));
        };
        if (grad) {
            auto t = py::cast<py::tuple>(out);
            if (t.size() != 2) throw std::invalid_argument("density callable must return (rho, grad)");
            take(t[0], rho, n, "rho");
            take(t[1], grad, n * std::size_t(d), "grad");
        } else {
            take(out, rho, n, "rho");
        }
    }

private:
    py::function f_;
    int dim_;
};

}  // namespace

void otmesh_bind::bind_density(py::module_& m) {
    py::class_<Density, std::shared_ptr<Density>>(m, "Density")
        .def_property_readonly("dim", &Density::dim, "dimension of the points (0: any)")
        .def(
            "evaluate",
            [](const Density& dens, CArray points, bool gradient) {
                if (points.ndim() != 2) throw std::invalid_argument("evaluate: points must be an (n, d) array");
                const std::size_t n = std::size_t(points.shape(0));
                const int d = int(points.shape(1));
                require_dimension(dens, d);
                CArray r(std::vector<py::ssize_t>{py::ssize_t(n)});
                CArray g(std::vector<py::ssize_t>{gradient ? py::ssize_t(n) : 0, py::ssize_t(d)});
                {
                    py::gil_scoped_release release;
                    dens.evaluate(n, d, points.data(), r.mutable_data(), gradient ? g.mutable_data() : nullptr);
                }
                if (gradient) return py::object(py::make_tuple(r, g));
                return py::object(r);
            },
            py::arg("points").noconvert(), py::arg("gradient") = false,
            "Values (and the gradient, (n, d)) at an (n, d) float64 array of points.");
    py::class_<ConstantDensity, Density, std::shared_ptr<ConstantDensity>>(m, "ConstantDensity")
        .def(py::init<double>(), py::arg("value"));
    py::class_<RingDensity, Density, std::shared_ptr<RingDensity>>(m, "RingDensity")
        .def(py::init<double, double, double, std::vector<double>>(), py::arg("alpha1"), py::arg("alpha2"),
             py::arg("a"), py::arg("centre"));
    py::class_<FrontDensity, Density, std::shared_ptr<FrontDensity>>(m, "FrontDensity")
        .def(py::init<double, double, std::vector<double>, double, bool>(), py::arg("alpha"), py::arg("beta"),
             py::arg("normal"), py::arg("offset"), py::arg("periodic"));
    py::class_<ProductDensity, Density, std::shared_ptr<ProductDensity>>(m, "ProductDensity")
        .def(py::init<std::vector<DensityPtr>>(), py::arg("factors"));
    py::class_<SinusoidDensity, Density, std::shared_ptr<SinusoidDensity>>(m, "SinusoidDensity")
        .def(py::init<double, double, double, double, double, double>(), py::arg("alpha1"), py::arg("alpha2"),
             py::arg("amplitude"), py::arg("period"), py::arg("shift"), py::arg("y0"));
    py::class_<SampledDensity, Density, std::shared_ptr<SampledDensity>>(m, "SampledDensity")
        .def(py::init([](CArray v, std::vector<double> lo, std::vector<double> hi, std::vector<bool> periodic) {
                 std::vector<int> shape(v.shape(), v.shape() + v.ndim());
                 std::vector<double> vals(v.data(), v.data() + v.size());
                 return std::make_shared<SampledDensity>(std::move(vals), std::move(shape), std::move(lo),
                                                         std::move(hi), std::move(periodic));
             }),
             py::arg("values").noconvert(), py::arg("lo"), py::arg("hi"), py::arg("periodic"));
    py::class_<PyCallableDensity, Density, std::shared_ptr<PyCallableDensity>>(m, "CallableDensity")
        .def(py::init<py::function, int>(), py::arg("function"), py::arg("dim"));
}
