#pragma once
// numpy arrays at the binding: C-contiguous float64, grids as arrays of shape (n_0, ..., n_{D-1}).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "otmesh/grid.hpp"
#include "otmesh/layout.hpp"

namespace otmesh_bind {

namespace py = pybind11;
using CArray = py::array_t<double, py::array::c_style>;

/// The shape (n_0, ..., n_{D-1}) of full-grid arrays.
template <int D>
std::vector<py::ssize_t> full_shape(const otmesh::Grid<D>& g) {
    std::vector<py::ssize_t> s;
    for (int a = 0; a < D; ++a) s.push_back(g.axis(a).n);
    return s;
}

/// The shape of per-cell arrays, (n_a - 1) per axis.
template <int D>
std::vector<py::ssize_t> cell_shape(const otmesh::Grid<D>& g) {
    std::vector<py::ssize_t> s;
    for (int a = 0; a < D; ++a) s.push_back(g.axis(a).n - 1);
    return s;
}

/// "(n0, n1[, n2])" for messages.
template <class V>
std::string shape_text(const V& shape) {
    std::string s = "(";
    for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? ", " : "") + std::to_string(shape[k]);
    return s + ")";
}

/// Throws ValueError unless `a` has exactly `shape`.
inline void require_shape(const CArray& a, const std::vector<py::ssize_t>& shape, const char* what) {
    bool ok = a.ndim() == py::ssize_t(shape.size());
    for (std::size_t k = 0; ok && k < shape.size(); ++k) ok = a.shape(py::ssize_t(k)) == shape[k];
    if (!ok) {
        std::vector<py::ssize_t> got(a.shape(), a.shape() + a.ndim());
        throw std::invalid_argument(std::string(what) + " must have shape " + shape_text(shape) + ", got " +
                                    shape_text(got));
    }
}

/// A full-grid numpy array of a scalar on the unknowns.
template <int D>
CArray full_array(const otmesh::Layout<D>& lay, const otmesh::Vector& unknowns) {
    CArray out(full_shape(lay.grid()));
    lay.to_full(unknowns.data(), out.mutable_data());
    return out;
}

/// The unknown-grid values of a full-grid array (checked shape).
template <int D>
otmesh::Vector unknowns_of(const otmesh::Layout<D>& lay, const CArray& full, const char* what) {
    require_shape(full, full_shape(lay.grid()), what);
    return lay.to_unknown(full.data());
}

/// Pointers to D full-grid coordinate arrays (checked shapes).
template <int D>
std::array<const double*, D> coordinate_arrays(const otmesh::Grid<D>& g, const std::vector<CArray>& X) {
    if (X.size() != std::size_t(D))
        throw std::invalid_argument("expected " + std::to_string(D) + " node coordinate arrays, got " +
                                    std::to_string(X.size()));
    std::array<const double*, D> p{};
    const auto shape = full_shape(g);
    for (int a = 0; a < D; ++a) {
        require_shape(X[std::size_t(a)], shape, "node coordinates");
        p[std::size_t(a)] = X[std::size_t(a)].data();
    }
    return p;
}

}  // namespace otmesh_bind
