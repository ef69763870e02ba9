#include "otmesh/cumulative.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "otmesh/chebyshev.hpp"

namespace otmesh {
namespace {

constexpr std::ptrdiff_t kParallelMin = 1 << 12;

/// d-th root for the small integer powers used here.
inline double root(double v, int d) {
    if (d == 1) return v;
    if (d == 2) return std::sqrt(v);
    if (d == 3) return std::cbrt(v);
    return std::pow(v, 1.0 / d);
}

inline double ipow(double v, int d) {
    double r = 1.0;
    for (int i = 0; i < d; ++i) r *= v;
    return r;
}

/// Relative size of the last three Chebyshev coefficients (the interpolation error estimate).
double relative_tail(const std::vector<double>& a) {
    double big = 0.0;
    for (double v : a) big = std::max(big, std::fabs(v));
    const std::size_t p = a.size() - 1;
    const double tail = std::max({std::fabs(a[p]), std::fabs(a[p - 1]), std::fabs(a[p - 2])});
    return big > 0.0 ? tail / big : 0.0;
}

/// A panel is resolved when its tail is below the tolerance (floored at the noise of
/// coefficients from rounded values, ~p eps), or when it has reached a plateau: below 1e-9 and
/// no longer shrinking under bisection, which is the profile's own rounding noise (e.g.
/// sech^2(alpha2 (R^2 - a^2)) loses digits in R^2 - a^2). A jump never gets there (its tail stays
/// near 1e-2 at every scale) and is bisected down to rounding width instead.
bool resolved(double tail, double parent_tail, std::size_t size, double tol) {
    const double floor = 4.0 * double(size) * std::numeric_limits<double>::epsilon();
    if (tail <= std::max(tol, floor)) return true;
    return tail <= 1e-9 && tail > 0.25 * parent_tail;
}

struct Panel {
    double a, b;
    std::vector<double> F, dF;
};

}  // namespace

Cumulative::Cumulative(ProfilePtr profile, int dim, double R_end, CumulativeOptions options)
    : profile_(std::move(profile)), dim_(dim), opt_(options) {
    if (!profile_) throw std::invalid_argument("cumulative: profile is null");
    if (dim < 1) throw std::invalid_argument("cumulative: dim must be >= 1");
    if (!(R_end > 0.0) || !std::isfinite(R_end))
        throw std::invalid_argument("cumulative: the interval end must be finite and > 0");
    if (opt_.degree < 4 || opt_.degree > 256) throw std::invalid_argument("cumulative: degree must be in [4, 256]");
    if (opt_.initial_panels < 1) throw std::invalid_argument("cumulative: initial_panels >= 1");
    edges_.push_back(0.0);
    cum_.push_back(0.0);
    add_panels(0.0, R_end);
}

void Cumulative::extend(double R_new) {
    if (!std::isfinite(R_new)) throw std::invalid_argument("cumulative: extension must be finite");
    if (R_new > end()) add_panels(end(), R_new);
}

void Cumulative::add_panels(double lo, double hi) {
    const int p = opt_.degree, d = dim_;
    const auto xs = chebyshev::lobatto_points(p);
    std::vector<double> gl_t, gl_w;
    chebyshev::gauss_legendre01((p + d) / 2 + 2, gl_t, gl_w);
    const std::size_t m = gl_t.size();

    struct Todo {
        double a, b, parent_tail;
    };
    std::vector<Todo> todo;
    const int n0 = opt_.initial_panels;
    for (int i = 0; i < n0; ++i)
        todo.push_back({lo + (hi - lo) * i / n0, i + 1 == n0 ? hi : lo + (hi - lo) * (i + 1) / n0,
                        std::numeric_limits<double>::infinity()});
    std::vector<Panel> done;
    std::vector<double> pts, rho;
    while (!todo.empty()) {
        // one batch evaluation of rho per pass over all unresolved panels
        pts.clear();
        for (const auto& t : todo) {
            const double a = t.a, b = t.b, c = 0.5 * (a + b), hw = 0.5 * (b - a);
            for (double x : xs) pts.push_back(c + hw * x);
            if (a == 0.0)
                for (double x : xs)
                    for (double t : gl_t) pts.push_back((c + hw * x) * t);
        }
        rho.resize(pts.size());
        profile_->evaluate(pts.size(), pts.data(), rho.data());
        for (std::size_t k = 0; k < pts.size(); ++k)
            if (!(rho[k] > 0.0) || !std::isfinite(rho[k])) {
                std::ostringstream msg;
                msg.precision(17);
                msg << "rho must be finite and > 0, but rho(" << pts[k] << ") = " << rho[k];
                throw std::domain_error(msg.str());
            }
        std::vector<Todo> next;
        std::size_t off = 0;
        for (const auto& [a, b, parent_tail] : todo) {
            const double c = 0.5 * (a + b), hw = 0.5 * (b - a);
            std::vector<double> vals(xs.size());
            Panel P{a, b, {}, {}};
            double tail;
            if (a == 0.0) {
                // resolution judged on rho itself; the series held is h(R) = int_0^1 rho(Rt) t^(d-1)
                for (std::size_t j = 0; j < xs.size(); ++j) vals[j] = rho[off + j];
                tail = relative_tail(chebyshev::coefficients(vals));
                const std::size_t base = off + xs.size();
                for (std::size_t j = 0; j < xs.size(); ++j) {
                    double h = 0.0;
                    for (std::size_t i = 0; i < m; ++i) h += gl_w[i] * rho[base + j * m + i] * ipow(gl_t[i], d - 1);
                    vals[j] = h;
                }
                off = base + xs.size() * m;
                P.F = chebyshev::coefficients(vals);
                P.dF = chebyshev::derivative(P.F);
            } else {
                for (std::size_t j = 0; j < xs.size(); ++j) vals[j] = rho[off + j] * ipow(c + hw * xs[j], d - 1);
                off += xs.size();
                auto g = chebyshev::coefficients(vals);
                tail = relative_tail(g);
                P.F = chebyshev::antiderivative(g);
                P.dF = std::move(g);
            }
            const bool tiny = (b - a) <= 64.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(b));
            if (tiny || resolved(tail, parent_tail, xs.size(), opt_.tolerance)) {
                done.push_back(std::move(P));
            } else {
                next.push_back({a, c, tail});
                next.push_back({c, b, tail});
            }
        }
        if (done.size() + next.size() + panels() > std::size_t(opt_.max_panels))
            throw std::runtime_error(
                "cumulative: rho needs more than max_panels panels to be resolved (is it "
                "discontinuous, or narrower than ~1e-12 of the interval?)");
        todo.swap(next);
    }
    std::sort(done.begin(), done.end(), [](const Panel& x, const Panel& y) { return x.a < y.a; });
    for (auto& P : done) {
        const std::size_t k = F_.size();
        F_.push_back(std::move(P.F));
        dF_.push_back(std::move(P.dF));
        edges_.push_back(P.b);
        cum_.push_back(0.0);
        cum_[k + 1] = value_on(k, P.b);
    }
}

double Cumulative::value_on(std::size_t k, double R) const {
    const double a = edges_[k], b = edges_[k + 1], hw = 0.5 * (b - a);
    const double x = std::clamp((R - 0.5 * (a + b)) / hw, -1.0, 1.0);
    const auto& F = F_[k];
    if (a == 0.0) return ipow(R, dim_) * chebyshev::evaluate(F.data(), int(F.size()), x);
    return cum_[k] + hw * chebyshev::evaluate(F.data(), int(F.size()), x);
}

std::size_t Cumulative::panel_of_point(double R) const {
    auto it = std::upper_bound(edges_.begin(), edges_.end(), R);
    std::size_t k = std::size_t(std::max<std::ptrdiff_t>(it - edges_.begin() - 1, 0));
    return std::min(k, panels() - 1);
}

std::size_t Cumulative::panel_of_value(double c) const {
    auto it = std::upper_bound(cum_.begin(), cum_.end(), c);
    std::size_t k = std::size_t(std::max<std::ptrdiff_t>(it - cum_.begin() - 1, 0));
    return std::min(k, panels() - 1);
}

double Cumulative::inverse_on(std::size_t k, double c) const {
    const double a = edges_[k], b = edges_[k + 1], mid = 0.5 * (a + b), hw = 0.5 * (b - a);
    const auto& F = F_[k];
    const auto& dF = dF_[k];
    const int nF = int(F.size()), ndF = int(dF.size());
    const bool first = (a == 0.0);
    const int d = dim_;
    // f(R) increasing in R with f = 0 at the answer: on the first panel f = R h(R)^(1/d) - c^(1/d)
    // (well conditioned as R -> 0), elsewhere f = C(R) - c.
    const double target = first ? root(c, d) : c;
    auto f_and_df = [&](double R, double& f, double& df) {
        const double x = std::clamp((R - mid) / hw, -1.0, 1.0);
        if (first) {
            const double h = chebyshev::evaluate(F.data(), nF, x);
            const double hp = chebyshev::evaluate(dF.data(), ndF, x) / hw;
            const double hr = root(h, d);
            f = R * hr - target;
            df = hr + R * hr / (d * h) * hp;
        } else {
            f = cum_[k] + hw * chebyshev::evaluate(F.data(), nF, x) - target;
            df = chebyshev::evaluate(dF.data(), ndF, x);
        }
    };
    double lo = a, hi = b;
    const double c0 = first ? 0.0 : cum_[k], c1 = cum_[k + 1];
    double R = c1 > c0 ? a + (b - a) * std::clamp((c - c0) / (c1 - c0), 0.0, 1.0) : mid;
    if (first && c1 > 0.0) R = b * std::clamp(root(c / c1, d), 0.0, 1.0);
    for (int it = 0; it < 100; ++it) {
        double f, df;
        f_and_df(R, f, df);
        // at the rounding level of the target, or of R itself times the slope, no further step
        // can improve R
        if (std::fabs(f) <= 4.0 * std::numeric_limits<double>::epsilon() * (std::fabs(target) + df * std::fabs(R)))
            return R;
        if (f > 0.0)
            hi = R;
        else
            lo = R;
        double Rn = (df > 0.0) ? R - f / df : 0.5 * (lo + hi);
        if (!(Rn > lo && Rn < hi)) Rn = 0.5 * (lo + hi);
        const double step = std::fabs(Rn - R);
        R = Rn;
        if (step <= 2.0 * std::numeric_limits<double>::epsilon() * std::fabs(R) ||
            hi - lo <= 2.0 * std::numeric_limits<double>::epsilon() * std::fabs(hi))
            break;
    }
    return R;
}

void Cumulative::value(std::size_t n, const double* R, double* C) const {
#pragma omp parallel for schedule(static) if (std::ptrdiff_t(n) > kParallelMin)
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) C[i] = value_on(panel_of_point(R[i]), R[i]);
}

void Cumulative::inverse(std::size_t n, const double* c, double* R) const {
#pragma omp parallel for schedule(static) if (std::ptrdiff_t(n) > kParallelMin)
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
        if (c[i] <= 0.0) {
            R[i] = 0.0;
            continue;
        }
        R[i] = inverse_on(panel_of_value(c[i]), c[i]);
    }
}

}  // namespace otmesh
