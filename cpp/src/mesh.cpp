#include "otmesh/mesh.hpp"

#include "otmesh/ma_discretization.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace otmesh {
namespace {

/// Full-node accessor over unknown-grid coordinates.
struct NodeView {
    const Grid& g;
    const double* xu;
    const double* yu;
    void at(int i, int j, double& X, double& Y) const {
        const int mx = g.x.m(), my = g.y.m();
        double sx = 0.0, sy = 0.0;
        if (i >= mx) {
            i -= mx;
            sx = g.x.length();
        }
        if (j >= my) {
            j -= my;
            sy = g.y.length();
        }
        const std::size_t k = std::size_t(i) * my + j;
        X = xu[k] + sx;
        Y = yu[k] + sy;
    }
};

inline double quad_area(double x00, double y00, double x10, double y10, double x11, double y11,
                        double x01, double y01) {
    return 0.5 * ((x11 - x00) * (y01 - y10) - (x01 - x10) * (y11 - y00));
}

}  // namespace

void full_nodes(const Grid& g, const double* xu, const double* yu, double* X, double* Y) {
    const NodeView v{g, xu, yu};
    const int nx = g.x.n, ny = g.y.n;
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) v.at(i, j, X[std::size_t(i) * ny + j], Y[std::size_t(i) * ny + j]);
}

void full_values(const Grid& g, const double* fu, double* F) {
    const int nx = g.x.n, ny = g.y.n, mx = g.x.m(), my = g.y.m();
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j)
            F[std::size_t(i) * ny + j] = fu[std::size_t(i % mx) * my + std::size_t(j % my)];
}

double min_cell_area(const Grid& g, const double* xu, const double* yu) {
    const NodeView v{g, xu, yu};
    const int cx = g.x.n - 1, cy = g.y.n - 1;
    double amin = std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(static) reduction(min : amin) if (cx > 64)
    for (int i = 0; i < cx; ++i)
        for (int j = 0; j < cy; ++j) {
            double x00, y00, x10, y10, x11, y11, x01, y01;
            v.at(i, j, x00, y00);
            v.at(i + 1, j, x10, y10);
            v.at(i + 1, j + 1, x11, y11);
            v.at(i, j + 1, x01, y01);
            amin = std::min(amin, quad_area(x00, y00, x10, y10, x11, y11, x01, y01));
        }
    return amin;
}

std::vector<double> cell_areas(const Grid& g, const double* X, const double* Y) {
    const int nx = g.x.n, ny = g.y.n;
    std::vector<double> a(std::size_t(nx - 1) * (ny - 1));
    for (int i = 0; i + 1 < nx; ++i)
        for (int j = 0; j + 1 < ny; ++j) {
            auto k = [&](int ii, int jj) { return std::size_t(ii) * ny + jj; };
            a[std::size_t(i) * (ny - 1) + j] =
                quad_area(X[k(i, j)], Y[k(i, j)], X[k(i + 1, j)], Y[k(i + 1, j)],
                          X[k(i + 1, j + 1)], Y[k(i + 1, j + 1)], X[k(i, j + 1)], Y[k(i, j + 1)]);
        }
    return a;
}

double integrate_density(const Grid& g, const double* X, const double* Y, const Density& rho) {
    const int nx = g.x.n, ny = g.y.n;
    const double gp[3] = {0.5 - 0.5 * std::sqrt(0.6), 0.5, 0.5 + 0.5 * std::sqrt(0.6)};
    const double gw[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
    auto k = [&](int ii, int jj) { return std::size_t(ii) * ny + jj; };
    auto wrap = [](double v, const Axis& a) {
        if (a.bc != Boundary::Periodic) return v;
        const double L = a.length();
        return a.lo + (v - a.lo) - L * std::floor((v - a.lo) / L);
    };
    // batches of whole cell rows, at most about 2^21 points each
    const int rows_per_batch = std::max(1, int((1 << 21) / (9 * std::max(1, ny - 1))));
    double total = 0.0;
    std::vector<double> px, py, w, r;
    for (int i0 = 0; i0 + 1 < nx; i0 += rows_per_batch) {
        const int i1 = std::min(nx - 1, i0 + rows_per_batch);
        px.clear();
        py.clear();
        w.clear();
        for (int i = i0; i < i1; ++i)
            for (int j = 0; j + 1 < ny; ++j) {
                const double x00 = X[k(i, j)], x10 = X[k(i + 1, j)], x11 = X[k(i + 1, j + 1)],
                             x01 = X[k(i, j + 1)];
                const double y00 = Y[k(i, j)], y10 = Y[k(i + 1, j)], y11 = Y[k(i + 1, j + 1)],
                             y01 = Y[k(i, j + 1)];
                for (int a = 0; a < 3; ++a)
                    for (int b = 0; b < 3; ++b) {
                        const double u = gp[a], v = gp[b];
                        const double xu = (1 - v) * (x10 - x00) + v * (x11 - x01);
                        const double yu = (1 - v) * (y10 - y00) + v * (y11 - y01);
                        const double xv = (1 - u) * (x01 - x00) + u * (x11 - x10);
                        const double yv = (1 - u) * (y01 - y00) + u * (y11 - y10);
                        const double xx = (1 - u) * (1 - v) * x00 + u * (1 - v) * x10 +
                                          u * v * x11 + (1 - u) * v * x01;
                        const double yy = (1 - u) * (1 - v) * y00 + u * (1 - v) * y10 +
                                          u * v * y11 + (1 - u) * v * y01;
                        px.push_back(wrap(xx, g.x));
                        py.push_back(wrap(yy, g.y));
                        w.push_back(gw[a] * gw[b] * std::fabs(xu * yv - xv * yu));
                    }
            }
        r.resize(px.size());
        rho.evaluate(px.size(), px.data(), py.data(), r.data(), nullptr, nullptr);
        for (std::size_t q = 0; q < r.size(); ++q) total += w[q] * r[q];
    }
    return total;
}

std::vector<double> unknown_values(const Grid& g, const double* F) {
    const int mx = g.x.m(), my = g.y.m(), ny = g.y.n;
    std::vector<double> u(g.size());
    for (int i = 0; i < mx; ++i)
        for (int j = 0; j < my; ++j) u[std::size_t(i) * my + j] = F[std::size_t(i) * ny + j];
    return u;
}

void map_geometry(const Grid& g, const double* phi, double* X, double* Y, double* j11, double* j12,
                  double* j22) {
    const std::size_t n = g.size();
    std::vector<double> px(n), py(n), pxx(n), pxy(n), pyy(n);
    grid_derivatives(g, phi, px.data(), py.data(), pxx.data(), pxy.data(), pyy.data());
    const int mx = g.x.m(), my = g.y.m();
    for (int i = 0; i < mx; ++i)
        for (int j = 0; j < my; ++j) {
            const std::size_t k = std::size_t(i) * my + j;
            px[k] += g.x.coord(i);
            py[k] += g.y.coord(j);
            pxx[k] += 1.0;
            pyy[k] += 1.0;
        }
    full_nodes(g, px.data(), py.data(), X, Y);
    if (j11) full_values(g, pxx.data(), j11);
    if (j12) full_values(g, pxy.data(), j12);
    if (j22) full_values(g, pyy.data(), j22);
}

}  // namespace otmesh
