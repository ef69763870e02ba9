#include "otmesh/chebyshev.hpp"

#include <cmath>
#include <stdexcept>

namespace otmesh::chebyshev {

std::vector<double> lobatto_points(int p) {
    std::vector<double> x(std::size_t(p) + 1);
    for (int j = 0; j <= p; ++j) x[j] = std::cos(M_PI * j / p);
    return x;
}

std::vector<double> coefficients(const std::vector<double>& f) {
    const int p = int(f.size()) - 1;
    if (p < 1) throw std::invalid_argument("chebyshev: need at least two values");
    std::vector<double> a(std::size_t(p) + 1, 0.0);
    for (int k = 0; k <= p; ++k) {
        double s = 0.5 * (f[0] + (k % 2 ? -f[p] : f[p]));
        for (int j = 1; j < p; ++j) s += f[j] * std::cos(M_PI * double(j) * k / p);
        a[k] = 2.0 * s / p;
    }
    a[0] *= 0.5;
    a[p] *= 0.5;
    return a;
}

std::vector<double> antiderivative(const std::vector<double>& a) {
    const int p = int(a.size()) - 1;
    auto c = [&](int k) { return k <= p ? a[k] : 0.0; };
    std::vector<double> b(std::size_t(p) + 2, 0.0);
    b[1] = c(0) - 0.5 * c(2);
    for (int k = 2; k <= p + 1; ++k) b[k] = (c(k - 1) - c(k + 1)) / (2.0 * k);
    double at_minus_one = 0.0;
    for (int k = 1; k <= p + 1; ++k) at_minus_one += (k % 2 ? -b[k] : b[k]);
    b[0] = -at_minus_one;
    return b;
}

std::vector<double> derivative(const std::vector<double>& a) {
    const int p = int(a.size()) - 1;
    if (p == 0) return {0.0};
    std::vector<double> d(std::size_t(p) + 1, 0.0);  // d_{p} = d_{p+1} = 0
    for (int k = p - 1; k >= 0; --k) d[k] = (k + 2 <= p ? d[k + 2] : 0.0) + 2.0 * (k + 1) * a[k + 1];
    d[0] *= 0.5;
    d.resize(std::size_t(p));
    return d;
}

void gauss_legendre01(int m, std::vector<double>& nodes, std::vector<double>& weights) {
    nodes.assign(std::size_t(m), 0.0);
    weights.assign(std::size_t(m), 0.0);
    for (int i = 0; i < m; ++i) {
        double x = std::cos(M_PI * (i + 0.75) / (m + 0.5));  // Tricomi's initial guess
        double dp = 1.0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1.0, p1 = x;
            for (int k = 2; k <= m; ++k) {
                const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            if (m == 1) p0 = 1.0, p1 = x;
            dp = m * (x * p1 - p0) / (x * x - 1.0);
            const double dx = p1 / dp;
            x -= dx;
            if (std::fabs(dx) < 1e-16) break;
        }
        nodes[i] = 0.5 * (1.0 - x);
        weights[i] = 1.0 / ((1.0 - x * x) * dp * dp);  // 2/((1-x^2)P'^2) halved for [0, 1]
    }
}

}  // namespace otmesh::chebyshev
