#include "otmesh/pma.hpp"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "otmesh/ma_discretization.hpp"
#include "otmesh/mesh.hpp"

namespace otmesh {
namespace {

/// (I - gamma Lap_h) with the grid's ghost-node rules, as a folded nine-point stencil.
Stencil9 helmholtz(const Grid& g, double gamma) {
    Stencil9 H(g);
    const double ax = gamma / (g.x.h() * g.x.h()), ay = gamma / (g.y.h() * g.y.h());
    for (std::size_t k = 0; k < g.size(); ++k) {
        H.slot(4)[k] = 1.0 + 2.0 * ax + 2.0 * ay;
        H.slot(1)[k] = H.slot(7)[k] = -ax;  // (di = -1, dj = 0), (+1, 0)
        H.slot(3)[k] = H.slot(5)[k] = -ay;  // (0, -1), (0, +1)
    }
    H.fold();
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

}  // namespace

struct PMA::Transform {
    Axis1D x, y;
    Eigen::MatrixXd scale;  ///< 1 / (1 + gamma (lambda_x + lambda_y))
    using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    /// u = (I - gamma Lap)^-1 b on the unknowns (row-major i * my + j).
    void solve(const double* b, double* u) const {
        const Eigen::Index mx = x.lambda.size(), my = y.lambda.size();
        Eigen::Map<const RowMat> B(b, mx, my);
        Eigen::Map<RowMat> U(u, mx, my);
        RowMat C = x.Vinv * B * y.Vinv.transpose();
        C.array() *= scale.array();
        U = x.V * C * y.V.transpose();
    }
};

PMA::PMA(const Grid& grid, PMAOptions options) : grid_(grid), opt_(options) {
    if (!(opt_.eps > 0.0) || !std::isfinite(opt_.eps)) throw std::invalid_argument("PMA: eps must be > 0");
    if (!(opt_.gamma >= 0.0) || !std::isfinite(opt_.gamma))
        throw std::invalid_argument("PMA: gamma must be >= 0");
    if (opt_.solver == PMASolver::Multigrid) {
        H_ = helmholtz(grid_, opt_.gamma);
        mg_ = std::make_unique<Multigrid>(H_, opt_.multigrid);
    } else {
        tr_ = std::make_unique<Transform>();
        tr_->x = diagonalise(grid_.x);
        tr_->y = diagonalise(grid_.y);
        const Eigen::Index mx = tr_->x.lambda.size(), my = tr_->y.lambda.size();
        tr_->scale.resize(mx, my);
        for (Eigen::Index i = 0; i < mx; ++i)
            for (Eigen::Index j = 0; j < my; ++j)
                tr_->scale(i, j) = 1.0 / (1.0 + opt_.gamma * (tr_->x.lambda(i) + tr_->y.lambda(j)));
    }
    phi_.assign(grid_.size(), 0.0);
    w_ = grid_.weights();
}

PMA::~PMA() = default;
PMA::PMA(PMA&&) noexcept = default;

void PMA::set_phi(const std::vector<double>& phi) {
    if (phi.size() != grid_.size()) throw std::invalid_argument("PMA: phi has the wrong size");
    phi_ = phi;
}

void PMA::nodes(double* X, double* Y) const { map_geometry(grid_, phi_.data(), X, Y); }

std::vector<double> PMA::det() const {
    const std::size_t n = grid_.size();
    std::vector<double> px(n), py(n), pxx(n), pxy(n), pyy(n), d(n);
    grid_derivatives(grid_, phi_.data(), px.data(), py.data(), pxx.data(), pxy.data(), pyy.data());
    for (std::size_t k = 0; k < n; ++k) d[k] = (1.0 + pxx[k]) * (1.0 + pyy[k]) - pxy[k] * pxy[k];
    return d;
}

PMAStep PMA::step(const double* rho_full, double dt) {
    PMAStep out;
    if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("PMA: dt must be finite and > 0");
    const std::size_t n = grid_.size();
    const std::vector<double> rho = unknown_values(grid_, rho_full);
    const std::vector<double> d0 = det();
    Eigen::VectorXd b(static_cast<Eigen::Index>(n));
    for (std::size_t k = 0; k < n; ++k) {
        if (!(rho[k] > 0.0) || !std::isfinite(rho[k])) {
            std::ostringstream msg;
            msg << "PMA: rho must be finite and > 0, got " << rho[k] << " at unknown " << k;
            throw std::domain_error(msg.str());
        }
        const double r = std::sqrt(rho[k] * std::max(d0[k], 0.0));
        out.max_rhs = std::max(out.max_rhs, r);
        b[Eigen::Index(k)] = dt / opt_.eps * r;
    }
    // solve (I - gamma Lap) delta = b; phi += delta
    Eigen::VectorXd x = b;  // good initial guess: delta ~ b for small gamma
    KrylovResult kr;
    if (tr_) {
        tr_->solve(b.data(), x.data());
        kr.converged = true;
    } else {
        auto A = [&](const Eigen::VectorXd& v, Eigen::VectorXd& y) { H_.apply(v.data(), y.data()); };
        auto M = [&](const Eigen::VectorXd& v, Eigen::VectorXd& y) { mg_->precondition(v.data(), y.data()); };
        kr = fgmres(A, M, b, x, opt_.rtol, opt_.krylov);
    }
    out.krylov_iterations = kr.iterations;
    std::vector<double> old = phi_;
    double mean = 0.0, wsum = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        phi_[k] += x[Eigen::Index(k)];
        mean += w_[k] * phi_[k];
        wsum += w_[k];
    }
    mean /= wsum;  // only grad phi matters: keep phi's weighted mean at zero
    for (auto& v : phi_) v -= mean;
    const std::vector<double> d1 = det();
    out.min_det = *std::min_element(d1.begin(), d1.end());
    std::vector<double> X(std::size_t(grid_.x.n) * grid_.y.n), Y(X.size());
    nodes(X.data(), Y.data());
    const auto areas = cell_areas(grid_, X.data(), Y.data());
    out.min_area = *std::min_element(areas.begin(), areas.end());
    if (!kr.converged) {
        phi_ = old;
        out.message = "PMA: the (I - gamma Lap) solve did not converge";
        return out;
    }
    if (!(out.min_det > 0.0) || !(out.min_area > 0.0)) {
        phi_ = old;
        std::ostringstream msg;
        msg << "PMA: a step of dt = " << dt << " would tangle the mesh (min det(I + H phi) = "
            << out.min_det << ", min cell area = " << out.min_area << "); state kept";
        out.message = msg.str();
        return out;
    }
    out.accepted = true;
    return out;
}

void smooth_nodes(const Grid& g, double* v, int passes) {
    if (passes < 0) throw std::invalid_argument("smooth_nodes: passes must be >= 0");
    std::vector<double> u = unknown_values(g, v), t(u.size());
    const int mx = g.x.m(), my = g.y.m();
    for (int p = 0; p < passes; ++p) {
        for (int i = 0; i < mx; ++i) {
            const int im = g.x.prev(i), ip = g.x.next(i);
            for (int j = 0; j < my; ++j) {
                const int jm = g.y.prev(j), jp = g.y.next(j);
                auto at = [&](int a, int b) { return u[std::size_t(a) * my + b]; };
                t[std::size_t(i) * my + j] =
                    (4.0 * at(i, j) + 2.0 * (at(im, j) + at(ip, j) + at(i, jm) + at(i, jp)) +
                     at(im, jm) + at(im, jp) + at(ip, jm) + at(ip, jp)) / 16.0;
            }
        }
        u.swap(t);
    }
    full_values(g, u.data(), v);
}

}  // namespace otmesh
