#include "otmesh/pma.hpp"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "otmesh/geometry.hpp"
#include "otmesh/symmetric.hpp"

namespace otmesh {
namespace {

/// (I - gamma Lap_h) with the grid's ghost-node rules, as a folded stencil.
template <int D>
std::unique_ptr<Stencil<D>> helmholtz(const std::shared_ptr<const Layout<D>>& lay, double gamma) {
    auto H = std::make_unique<Stencil<D>>(lay, StencilPattern::Edges);
    const Grid<D>& g = lay->grid();
    double diag = 1.0;
    for (int a = 0; a < D; ++a) {
        const double c = gamma / (g.axis(a).h() * g.axis(a).h());
        diag += 2.0 * c;
        for (int s : {-1, 1}) {
            std::array<int, D> o{};
            o[std::size_t(a)] = s;
            std::fill(H->slot(slot_of<D>(o)).begin(), H->slot(slot_of<D>(o)).end(), -c);
        }
    }
    std::fill(H->slot(Stencil<D>::kCentre).begin(), H->slot(Stencil<D>::kCentre).end(), diag);
    H->fold();
    return H;
}

/// The 1-D operator -d^2/dx^2 of an axis on its unknowns (ghost rules folded in), as
/// T = V diag(lambda) V^-1 with V = W^-1/2 Q from the symmetric W^1/2 T W^-1/2 (W: trapezoid
/// weights, which make the reflected Neumann operator self-adjoint).
struct Axis1D {
    Eigen::MatrixXd V, Vinv;
    Eigen::VectorXd lambda;
};

Axis1D diagonalise(const Axis& a) {
    const int m = a.m();
    const double ih2 = 1.0 / (a.h() * a.h());
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(m, m);
    for (int i = 0; i < m; ++i) {
        T(i, i) += 2.0 * ih2;
        T(i, a.prev(i)) -= ih2;
        T(i, a.next(i)) -= ih2;
    }
    Eigen::VectorXd w = Eigen::VectorXd::Ones(m);
    if (a.bc == Boundary::Neumann) w(0) = w(m - 1) = 0.5;
    const Eigen::VectorXd s = w.cwiseSqrt(), si = s.cwiseInverse();
    const Eigen::MatrixXd S = s.asDiagonal() * T * si.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (S + S.transpose()));
    Axis1D out;
    out.lambda = es.eigenvalues();
    out.V = si.asDiagonal() * es.eigenvectors();
    out.Vinv = es.eigenvectors().transpose() * s.asDiagonal();
    return out;
}

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// out = M applied along axis a of the array in (shape: unknowns of the layout).
template <int D>
void along_axis(const Layout<D>& lay, int a, const Eigen::MatrixXd& M, const double* in, double* out) {
    const std::size_t inner = lay.stride(a);
    const Eigen::Index m = lay.grid().axis(a).m();
    const std::size_t outer = lay.size() / (inner * std::size_t(m));
    for (std::size_t o = 0; o < outer; ++o) {
        Eigen::Map<const RowMat> X(in + o * std::size_t(m) * inner, m, Eigen::Index(inner));
        Eigen::Map<RowMat> Y(out + o * std::size_t(m) * inner, m, Eigen::Index(inner));
        Y.noalias() = M * X;
    }
}

}  // namespace

template <int D>
struct PMA<D>::Transform {
    std::array<Axis1D, D> axes;
    Vector scale;  ///< 1 / (1 + gamma sum_a lambda_a) per mode.
    mutable Vector tmp;
    /// u = (I - gamma Lap)^-1 b on the unknowns.
    void solve(const Layout<D>& lay, const double* b, double* u) const {
        const std::size_t n = lay.size();
        tmp.resize(n);
        Vector cur(b, b + n);
        for (int a = 0; a < D; ++a) {
            along_axis(lay, a, axes[std::size_t(a)].Vinv, cur.data(), tmp.data());
            cur.swap(tmp);
        }
        for (std::size_t k = 0; k < n; ++k) cur[k] *= scale[k];
        for (int a = 0; a < D; ++a) {
            along_axis(lay, a, axes[std::size_t(a)].V, cur.data(), tmp.data());
            cur.swap(tmp);
        }
        std::copy(cur.begin(), cur.end(), u);
    }
};

template <int D>
PMA<D>::PMA(const Grid<D>& grid, PMAOptions options) : layout_(std::make_shared<const Layout<D>>(grid)), opt_(options) {
    if (!(opt_.eps > 0.0) || !std::isfinite(opt_.eps)) throw std::invalid_argument("PMA: eps must be > 0");
    if (!(opt_.gamma >= 0.0) || !std::isfinite(opt_.gamma)) throw std::invalid_argument("PMA: gamma must be >= 0");
    if (opt_.solver == PMASolver::Multigrid) {
        H_ = helmholtz(layout_, opt_.gamma);
        mg_ = std::make_unique<Multigrid<D>>(*H_, opt_.multigrid);
    } else {
        tr_ = std::make_unique<Transform>();
        for (int a = 0; a < D; ++a) tr_->axes[std::size_t(a)] = diagonalise(grid.axis(a));
        const std::size_t n = layout_->size();
        tr_->scale.resize(n);
        for (std::size_t k = 0; k < n; ++k) {
            double lam = 0.0;
            for (int a = 0; a < D; ++a) {
                const std::size_t i = (k / layout_->stride(a)) % std::size_t(grid.axis(a).m());
                lam += tr_->axes[std::size_t(a)].lambda(Eigen::Index(i));
            }
            tr_->scale[k] = 1.0 / (1.0 + opt_.gamma * lam);
        }
    }
    phi_.assign(layout_->size(), 0.0);
    w_ = grid.weights();
}

template <int D>
PMA<D>::~PMA() = default;
template <int D>
PMA<D>::PMA(PMA&&) noexcept = default;

template <int D>
void PMA<D>::set_phi(const Vector& phi) {
    if (phi.size() != layout_->size()) throw std::invalid_argument("PMA: phi has the wrong size");
    phi_ = phi;
}

template <int D>
Vector PMA<D>::det() const {
    constexpr int NJ = sym_size(D);
    const std::size_t n = layout_->size();
    Vector pts(n * D), J(n * NJ), d(n);
    map_on_unknowns(*layout_, phi_.data(), pts.data(), J.data());
    for (std::size_t k = 0; k < n; ++k) d[k] = sym_det<D>(J.data() + k * NJ);
    return d;
}

template <int D>
PMAStep PMA<D>::step(const double* rho_full, double dt) {
    PMAStep out;
    if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("PMA: dt must be finite and > 0");
    const std::size_t n = layout_->size();
    const Vector rho = layout_->to_unknown(rho_full);
    const Vector d0 = det();
    Vector b(n);
    for (std::size_t k = 0; k < n; ++k) {
        if (!(rho[k] > 0.0) || !std::isfinite(rho[k])) {
            std::ostringstream msg;
            msg << "PMA: rho must be finite and > 0, got " << rho[k] << " at unknown " << k;
            throw std::domain_error(msg.str());
        }
        const double p = rho[k] * std::max(d0[k], 0.0);
        const double r = D == 2 ? std::sqrt(p) : std::cbrt(p);
        out.max_rhs = std::max(out.max_rhs, r);
        b[k] = dt / opt_.eps * r;
    }
    // solve (I - gamma Lap) delta = b; phi += delta
    Vector x = b;  // good initial guess: delta ~ b for small gamma
    KrylovResult kr;
    if (tr_) {
        tr_->solve(*layout_, b.data(), x.data());
        kr.converged = true;
    } else {
        auto A = [&](const double* v, double* y) { H_->apply(v, y); };
        auto M = [&](const double* v, double* y) { mg_->precondition(v, y); };
        kr = fgmres(A, M, b, x, opt_.rtol, opt_.krylov);
    }
    out.krylov_iterations = kr.iterations;
    Vector old = phi_;
    double mean = 0.0, wsum = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        phi_[k] += x[k];
        mean += w_[k] * phi_[k];
        wsum += w_[k];
    }
    mean /= wsum;  // only grad phi matters: keep phi's weighted mean at zero
    for (auto& v : phi_) v -= mean;
    constexpr int NJ = sym_size(D);
    Vector pts(n * D), J(n * NJ);
    map_on_unknowns(*layout_, phi_.data(), pts.data(), J.data());
    bool pd = true;
    out.min_det = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < n; ++k) {
        out.min_det = std::min(out.min_det, sym_det<D>(J.data() + k * NJ));
        pd = pd && sym_positive_definite<D>(J.data() + k * NJ);
    }
    const CellCheck cells = check_cells(*layout_, pts.data());
    out.min_corner = cells.min_corner;
    if (!kr.converged) {
        phi_ = old;
        out.message = "PMA: the (I - gamma Lap) solve did not converge";
        return out;
    }
    if (!pd || cells.invalid > 0 || !(out.min_corner > 0.0)) {
        phi_ = old;
        std::ostringstream msg;
        msg << "PMA: a step of dt = " << dt << " would tangle the mesh (min det(I + H phi) = " << out.min_det
            << ", min corner Jacobian = " << out.min_corner << "); state kept";
        out.message = msg.str();
        return out;
    }
    out.accepted = true;
    return out;
}

template <int D>
void smooth_nodes(const Grid<D>& g, double* v, int passes) {
    if (passes < 0) throw std::invalid_argument("smooth_nodes: passes must be >= 0");
    const Layout<D> lay(g);
    Vector u = lay.to_unknown(v), t(u.size());
    for (int p = 0; p < passes; ++p)
        for (int a = 0; a < D; ++a) {
            const std::size_t inner = lay.stride(a);
            const int m = g.axis(a).m();
            const std::size_t outer = u.size() / (inner * std::size_t(m));
            const auto& prev = lay.neighbours(a, 0);
            const auto& next = lay.neighbours(a, 2);
            for (std::size_t o = 0; o < outer; ++o)
                for (int i = 0; i < m; ++i) {
                    const double* c = u.data() + (o * std::size_t(m) + std::size_t(i)) * inner;
                    const double* lo = u.data() + (o * std::size_t(m) + std::size_t(prev[std::size_t(i)])) * inner;
                    const double* hi = u.data() + (o * std::size_t(m) + std::size_t(next[std::size_t(i)])) * inner;
                    double* dst = t.data() + (o * std::size_t(m) + std::size_t(i)) * inner;
                    for (std::size_t q = 0; q < inner; ++q) dst[q] = 0.25 * (lo[q] + hi[q]) + 0.5 * c[q];
                }
            u.swap(t);
        }
    lay.to_full(u.data(), v);
}

template class PMA<2>;
template class PMA<3>;
template void smooth_nodes<2>(const Grid<2>&, double*, int);
template void smooth_nodes<3>(const Grid<3>&, double*, int);

}  // namespace otmesh
