#include <pybind11/numpy.h>

#include <cstring>
#include <memory>

#include "bindings.hpp"
#include "otmesh/density.hpp"

namespace py = pybind11;
using namespace otmesh;

namespace {

using CArray = py::array_t<double, py::array::c_style>;

/// A density whose values come from a Python callable f(x, y, gradient) returning rho, or
/// (rho, rho_x, rho_y) when gradient is True. The Python layer wraps the user's function so that
/// what arrives here is validated: C-contiguous float64 arrays of the length asked for.
class PyCallableDensity final : public Density {
public:
    explicit PyCallableDensity(py::function f) : f_(std::move(f)) {}
    ~PyCallableDensity() override {
        py::gil_scoped_acquire gil;
        f_ = py::function();
    }
    void evaluate(std::size_t n, const double* x, const double* y, double* rho, double* rho_x,
                  double* rho_y) const override {
        py::gil_scoped_acquire gil;
        CArray xa{py::ssize_t(n)}, ya{py::ssize_t(n)};
        std::memcpy(xa.mutable_data(), x, n * sizeof(double));
        std::memcpy(ya.mutable_data(), y, n * sizeof(double));
        const bool grad = rho_x && rho_y;
        py::object out = f_(xa, ya, grad);
        auto take = [&](py::handle h, double* dst, const char* what) {
            auto a = py::cast<CArray>(h);
            if (a.ndim() != 1 || std::size_t(a.shape(0)) != n)
                throw std::invalid_argument(std::string("density callable returned ") + what +
                                            " of the wrong size");
            std::memcpy(dst, a.data(), n * sizeof(double));
        };
        if (grad) {
            auto t = py::cast<py::tuple>(out);
            if (t.size() != 3) throw std::invalid_argument("density callable must return 3 arrays");
            take(t[0], rho, "rho");
            take(t[1], rho_x, "rho_x");
            take(t[2], rho_y, "rho_y");
        } else {
            take(out, rho, "rho");
        }
    }

private:
    py::function f_;
};

CArray as_output(std::size_t n) { return CArray(py::ssize_t(n)); }

}  // namespace

void otmesh_bind::bind_density(py::module_& m) {
    py::class_<Density, std::shared_ptr<Density>>(m, "Density")
        .def(
            "evaluate",
            [](const Density& d, py::array_t<double, py::array::c_style> x,
               py::array_t<double, py::array::c_style> y, bool gradient) {
                if (x.ndim() != 1 || y.ndim() != 1 || x.shape(0) != y.shape(0))
                    throw std::invalid_argument("evaluate: x and y must be 1-D of equal length");
                const std::size_t n = std::size_t(x.shape(0));
                CArray r = as_output(n), gx = as_output(gradient ? n : 0),
                       gy = as_output(gradient ? n : 0);
                {
                    py::gil_scoped_release release;
                    d.evaluate(n, x.data(), y.data(), r.mutable_data(),
                               gradient ? gx.mutable_data() : nullptr,
                               gradient ? gy.mutable_data() : nullptr);
                }
                if (gradient) return py::object(py::make_tuple(r, gx, gy));
                return py::object(r);
            },
            py::arg("x").noconvert(), py::arg("y").noconvert(), py::arg("gradient") = false,
            "Values (and gradient) at 1-D float64 arrays of points.");
    py::class_<ConstantDensity, Density, std::shared_ptr<ConstantDensity>>(m, "ConstantDensity")
        .def(py::init<double>(), py::arg("value"));
    py::class_<RingDensity, Density, std::shared_ptr<RingDensity>>(m, "RingDensity")
        .def(py::init<double, double, double, double, double>(), py::arg("alpha1"),
             py::arg("alpha2"), py::arg("a"), py::arg("cx"), py::arg("cy"));
    py::class_<FrontDensity, Density, std::shared_ptr<FrontDensity>>(m, "FrontDensity")
        .def(py::init<double, double, double, double, double, bool>(), py::arg("alpha"),
             py::arg("beta"), py::arg("p"), py::arg("q"), py::arg("offset"), py::arg("periodic"));
    py::class_<ProductDensity, Density, std::shared_ptr<ProductDensity>>(m, "ProductDensity")
        .def(py::init<DensityPtr, DensityPtr>(), py::arg("first"), py::arg("second"));
    py::class_<SinusoidDensity, Density, std::shared_ptr<SinusoidDensity>>(m, "SinusoidDensity")
        .def(py::init<double, double, double, double, double, double>(), py::arg("alpha1"),
             py::arg("alpha2"), py::arg("amplitude"), py::arg("period"), py::arg("shift"),
             py::arg("y0"));
    py::class_<SampledDensity, Density, std::shared_ptr<SampledDensity>>(m, "SampledDensity")
        .def(py::init([](py::array_t<double, py::array::c_style> v, double x0, double x1, double y0,
                         double y1, bool px, bool py_) {
                 if (v.ndim() != 2) throw std::invalid_argument("sampled: values must be 2-D");
                 std::vector<double> vals(v.data(), v.data() + v.size());
                 return std::make_shared<SampledDensity>(std::move(vals), int(v.shape(0)),
                                                         int(v.shape(1)), x0, x1, y0, y1, px, py_);
             }),
             py::arg("values").noconvert(), py::arg("x0"), py::arg("x1"), py::arg("y0"),
             py::arg("y1"), py::arg("periodic_x"), py::arg("periodic_y"));
    py::class_<PyCallableDensity, Density, std::shared_ptr<PyCallableDensity>>(m, "CallableDensity")
        .def(py::init<py::function>(), py::arg("function"));
}
