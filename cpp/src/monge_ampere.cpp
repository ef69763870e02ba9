#include "otmesh/monge_ampere.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <cstdio>
#include <cstdlib>

#include "otmesh/interpolate.hpp"
#include "otmesh/ma_discretization.hpp"
#include "otmesh/stencil.hpp"

namespace otmesh {

std::string to_string(SolveStatus s) {
    switch (s) {
        case SolveStatus::Converged: return "converged";
        case SolveStatus::MaxIterations: return "max_iterations";
        case SolveStatus::LineSearchFailed: return "line_search_failed";
        case SolveStatus::ContinuationFailed: return "continuation_failed";
        case SolveStatus::NotAdmissible: return "not_admissible";
        case SolveStatus::Stagnated: return "stagnated";
    }
    return "unknown";
}

std::vector<Grid> nested_grids(const Grid& grid, const NewtonOptions& opt) {
    std::vector<Grid> out{grid};
    if (!opt.nested) return out;
    const int floor_cells = std::max(2, opt.coarsest_cells);
    while (true) {
        const Grid& g = out.back();
        auto coarser = [&](const Axis& a) {
            const int cells = a.n - 1;
            const int half = (cells + 1) / 2;
            return half >= floor_cells ? a.with_nodes(half + 1) : a;
        };
        Grid c(coarser(g.x), coarser(g.y));
        if (c.x.n == g.x.n && c.y.n == g.y.n) break;
        out.push_back(c);
    }
    std::reverse(out.begin(), out.end());
    return out;
}

namespace {

using Clock = std::chrono::steady_clock;

/// Below this max |F| Newton is in its quadratic regime: a stall there is rounding, and
/// continuation (which restarts from the identity) cannot help.
constexpr double kNearSolution = 1e-6;

double max_abs(const std::vector<double>& v) {
    double m = 0.0;
    for (double a : v) m = std::max(m, std::fabs(a));
    return m;
}

double norm2(const std::vector<double>& v) {
    double s = 0.0;
    for (double a : v) s += a * a;
    return std::sqrt(s);
}

/// Newton's method with line search on one grid, for one strength t.
class LevelSolver {
public:
    LevelSolver(const Grid& g, const Density& rho, const NewtonOptions& opt, int level, int nlevels,
                const NewtonCallback& cb)
        : g_(g), disc_(g, rho), opt_(opt), level_(level), nlevels_(nlevels), cb_(cb),
          w_(g.weights()), area_(g.area()), L_(g) {}

    struct Outcome {
        SolveStatus status = SolveStatus::MaxIterations;
        int iterations = 0;
        double residual = 0.0;
    };

    /// Newton from (phi, s) at strength t to max |F| <= tol within maxit steps. On return
    /// (phi, s) hold the last accepted iterate.
    Outcome newton(std::vector<double>& phi, double& s, double t, double tol, int maxit,
                   std::vector<double>* history) {
        Outcome out;
        disc_.evaluate(phi.data(), true, st_);
        if (!st_.admissible) {
            out.status = SolveStatus::NotAdmissible;
            out.residual = INFINITY;
            return out;
        }
        disc_.residual(t, s, st_);
        const std::size_t n = g_.size();
        Eigen::VectorXd rhs(Eigen::Index(n + 1)), z(Eigen::Index(n + 1));
        std::vector<double> trial_phi(n), delta(n);
        double fprev = INFINITY;
        for (int it = 0;; ++it) {
            const double fmax = max_abs(st_.F), f2 = norm2(st_.F);
            out.residual = fmax;
            if (history) history->push_back(fmax);
            if (cb_) cb_(level_, nlevels_, it, fmax);
            if (fmax <= tol) {
                out.status = SolveStatus::Converged;
                return out;
            }
            if (it >= maxit) {
                out.status = SolveStatus::MaxIterations;
                return out;
            }
            // --- Newton direction from the bordered system [L -1; w^T/|W| 0] (delta, sigma) = (-F, 0)
            disc_.linearize(st_, t, L_);
            Multigrid mg(L_, opt_.multigrid);
            for (std::size_t k = 0; k < n; ++k) rhs[Eigen::Index(k)] = -st_.F[k];
            rhs[Eigen::Index(n)] = 0.0;
            z.setZero();
            const std::ptrdiff_t nn = std::ptrdiff_t(n);
            const double* w = w_.data();
            auto A = [&](const Eigen::VectorXd& v, Eigen::VectorXd& y) {
                L_.apply(v.data(), y.data());
                const double sigma = v[Eigen::Index(n)];
                double m = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : m) if (nn > 32768)
                for (std::ptrdiff_t k = 0; k < nn; ++k) {
                    y[k] -= sigma;
                    m += w[k] * v[k];
                }
                y[Eigen::Index(n)] = m / area_;
            };
            // w (trapezoid weights) is the left null vector of L where L is in divergence form
            // (exactly so at the continuous solution), so it fixes sigma; multigrid does the rest.
            r0_.resize(n);
            auto M = [&](const Eigen::VectorXd& r, Eigen::VectorXd& y) {
                double wr = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : wr) if (nn > 32768)
                for (std::ptrdiff_t k = 0; k < nn; ++k) wr += w[k] * r[k];
                const double sigma = -wr / area_;
#pragma omp parallel for schedule(static) if (nn > 32768)
                for (std::ptrdiff_t k = 0; k < nn; ++k) r0_[std::size_t(k)] = r[k] + sigma;
                mg.precondition(r0_.data(), y.data());
                double m = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : m) if (nn > 32768)
                for (std::ptrdiff_t k = 0; k < nn; ++k) m += w[k] * y[k];
                const double shift = r[Eigen::Index(n)] - m / area_;
#pragma omp parallel for schedule(static) if (nn > 32768)
                for (std::ptrdiff_t k = 0; k < nn; ++k) y[k] += shift;
                y[Eigen::Index(n)] = sigma;
            };
            // inexact Newton: relative tolerance ~ |F| (quadratic convergence), never tighter
            // than needed to reach tol, never looser than forcing_max.
            double eta = std::min(opt_.forcing_max, fmax);
            eta = std::max(eta, 0.1 * tol / fmax);
            eta = std::min(eta, opt_.forcing_max);
            const KrylovResult kr = fgmres(A, M, rhs, z, eta, opt_.krylov);
            krylov_ += kr.iterations;
            for (std::size_t k = 0; k < n; ++k) delta[k] = z[Eigen::Index(k)];
            const double dsigma = z[Eigen::Index(n)];
            // --- line search: admissible (untangled) and sufficient decrease of ||F||_2
            const double amax = disc_.max_admissible_step(st_, delta.data());
            double alpha = amax > 1.0 ? 1.0 : 0.9 * amax;
            bool accepted = false;
            while (alpha >= opt_.min_step) {
#pragma omp parallel for schedule(static) if (nn > 32768)
                for (std::ptrdiff_t k = 0; k < nn; ++k) trial_phi[std::size_t(k)] = phi[std::size_t(k)] + alpha * delta[std::size_t(k)];
                disc_.evaluate(trial_phi.data(), true, trial_);
                if (trial_.admissible) {
                    disc_.residual(t, s + alpha * dsigma, trial_);
                    if (norm2(trial_.F) <= (1.0 - opt_.armijo * alpha) * f2) {
                        accepted = true;
                        break;
                    }
                }
                alpha *= 0.5;
            }
            ++out.iterations;
            if (!accepted) {
                out.status = fmax < kNearSolution ? SolveStatus::Stagnated
                                                  : SolveStatus::LineSearchFailed;
                return out;
            }
            // pin the additive constant: weighted mean of phi is zero (F does not see it)
            double mean = 0.0;
            for (std::size_t k = 0; k < n; ++k) mean += w_[k] * trial_phi[k];
            mean /= area_;
            for (std::size_t k = 0; k < n; ++k) phi[k] = trial_phi[k] - mean;
            s += alpha * dsigma;
            std::swap(st_, trial_);
            // near the solution each step must at least halve max |F|; twice failing to is
            // rounding error, not a hard problem
            const double fnew = max_abs(st_.F);
            if (fmax < kNearSolution && fnew > 0.5 * fmax && fprev < kNearSolution &&
                fmax > 0.5 * fprev && fnew > tol) {
                out.residual = fnew;
                if (history) history->push_back(fnew);
                out.status = SolveStatus::Stagnated;
                return out;
            }
            fprev = fmax;
        }
    }

    /// Scale phi towards the identity (phi -> beta phi, beta in (0, 1]) until the map is
    /// admissible: I + beta H is positive definite for all beta below the first crossing, so
    /// start at 0.9 of it and halve while cells still fold.
    void make_admissible(std::vector<double>& phi) {
        disc_.evaluate(phi.data(), false, st_);
        if (st_.admissible) return;
        std::vector<double> zero(phi.size(), 0.0), trial(phi.size());
        disc_.evaluate(zero.data(), false, st_);
        double beta = std::min(1.0, 0.9 * disc_.max_admissible_step(st_, phi.data()));
        for (int k = 0; k < 60; ++k, beta *= 0.5) {
            for (std::size_t q = 0; q < phi.size(); ++q) trial[q] = beta * phi[q];
            disc_.evaluate(trial.data(), false, st_);
            if (st_.admissible) break;
        }
        phi = trial;
    }

    /// Use phi as the fixed part of the unknown (see MADiscretization::set_base).
    void set_base(const std::vector<double>& phi) { disc_.set_base(phi); }

    int krylov_iterations() const { return krylov_; }
    const MAState& state() const { return st_; }
    const MADiscretization& discretization() const { return disc_; }

    /// Initial s for phi = 0: log of the weighted mean of rho at the grid nodes.
    double initial_s(const std::vector<double>& phi) {
        disc_.evaluate(phi.data(), false, st_);
        if (!st_.admissible) return 0.0;
        double m = 0.0;
        for (std::size_t k = 0; k < g_.size(); ++k) m += w_[k] * st_.rho[k];
        return std::log(m / area_);
    }

private:
    Grid g_;
    MADiscretization disc_;
    const NewtonOptions& opt_;
    int level_, nlevels_;
    const NewtonCallback& cb_;
    std::vector<double> w_;
    double area_;
    Stencil9 L_;
    MAState st_, trial_;
    std::vector<double> r0_;
    int krylov_ = 0;
};

}  // namespace

MongeAmpereResult solve_monge_ampere(const Grid& grid, const Density& rho,
                                     const NewtonOptions& opt, const NewtonCallback& cb) {
    if (!(opt.rtol > 0.0) || opt.max_iterations < 1 || opt.max_continuation_steps < 0 ||
        opt.continuation_newton < 1 || !(opt.min_step > 0.0) || !(opt.forcing_max > 0.0) ||
        !(opt.forcing_max < 1.0))
        throw std::invalid_argument("Newton options out of range");
    const std::vector<Grid> grids = nested_grids(grid, opt);
    const int nl = int(grids.size());
    MongeAmpereResult res;
    res.grid = grid;
    std::vector<double> phi;
    double s = 0.0;
    bool have_guess = false;
    for (int l = 0; l < nl; ++l) {
        const auto t0 = Clock::now();
        const Grid& g = grids[std::size_t(l)];
        const bool finest = l == nl - 1;
        const double tol = finest ? opt.rtol : std::max(opt.rtol, opt.coarse_rtol);
        LevelSolver solver(g, rho, opt, l, nl, cb);
        LevelReport rep;
        rep.nx = g.x.n;
        rep.ny = g.y.n;
        std::vector<double>* hist = finest ? &res.history : nullptr;
        LevelSolver::Outcome o;
        std::vector<double> base;  // phi = base + (Newton's unknown)
        if (have_guess) {
            phi = interpolate_cubic(grids[std::size_t(l - 1)], phi, g);
            solver.make_admissible(phi);
            base = phi;
            solver.set_base(base);
            phi.assign(g.size(), 0.0);
            o = solver.newton(phi, s, 1.0, tol, opt.max_iterations, hist);
        } else {
            phi.assign(g.size(), 0.0);
            s = solver.initial_s(phi);
            o = solver.newton(phi, s, 1.0, tol, std::min(opt.max_iterations, 2 * opt.continuation_newton), hist);
        }
        rep.newton_iterations += o.iterations;
        if (o.status != SolveStatus::Converged && o.status != SolveStatus::Stagnated &&
            opt.max_continuation_steps > 0) {
            // continuation in the strength t from the identity map (t = 0, phi = 0, s = 0)
            std::vector<double> cphi(g.size(), 0.0), save;
            double cs = 0.0, t = 0.0, dt = 0.25, save_s;
            solver.set_base({});
            int steps = 0;
            bool ok = true;
            while (t < 1.0) {
                if (steps >= opt.max_continuation_steps || dt < 1e-4) {
                    ok = false;
                    break;
                }
                const double tn = std::min(1.0, t + dt);
                save = cphi;
                save_s = cs;
                const double ctol = tn < 1.0 ? std::max(tol, 1e-4) : tol;
                const int cmax = tn < 1.0 ? opt.continuation_newton : opt.max_iterations;
                auto co = solver.newton(cphi, cs, tn, ctol, cmax, nullptr);
                rep.newton_iterations += co.iterations;
                if (co.status == SolveStatus::Converged) {
                    t = tn;
                    ++steps;
                    if (co.iterations <= 4) dt = std::min(1.0, 2.0 * dt);
                    o = co;
                } else {
                    cphi = save;
                    cs = save_s;
                    dt *= 0.5;
                    o = co;
                }
            }
            rep.continuation_steps = steps;
            if (ok && t >= 1.0) {
                phi = cphi;
                s = cs;
                base.clear();
                o.status = SolveStatus::Converged;
            } else {
                o.status = SolveStatus::ContinuationFailed;
            }
            if (finest && hist) hist->push_back(solver.state().F.empty() ? INFINITY : max_abs(solver.state().F));
        }
        rep.krylov_iterations = solver.krylov_iterations();
        rep.residual = o.residual;
        rep.converged = o.status == SolveStatus::Converged;
        rep.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        res.krylov_iterations += rep.krylov_iterations;
        // the final state, evaluated with the split phi = base + psi (before they are summed)
        MAState final_state;
        solver.discretization().evaluate(phi.data(), false, final_state);
        double rounding = 0.0;
        {
            // eps |psi| / h^2 from the stored unknown, eps |grad phi| / h from the nested
            // differences of the fixed part
            double pmax = 0.0, gmax = 1.0;
            for (double v : phi) pmax = std::max(pmax, std::fabs(v));
            const double hx = g.x.h(), hy = g.y.h();
            rounding = 8.0 * 2.2e-16 *
                       (pmax * (1.0 / (hx * hx) + 1.0 / (hy * hy)) + gmax * (1.0 / hx + 1.0 / hy));
        }
        if (!base.empty())
            for (std::size_t k = 0; k < phi.size(); ++k) phi[k] += base[k];
        if (!rep.converged && !finest) {
            // an unresolved coarse grid: drop it, the next grid starts from the identity
            rep.skipped = true;
            have_guess = false;
            res.levels.push_back(rep);
            continue;
        }
        res.levels.push_back(rep);
        have_guess = true;
        if (finest) {
            res.status = o.status;
            res.iterations = rep.newton_iterations;
            const MAState& st = final_state;
            res.min_det = st.min_det;
            res.min_cell_area = st.min_cell_area;
            if (st.admissible) {
                MAState tmp = st;
                solver.discretization().residual(1.0, s, tmp);
                res.residual = max_abs(tmp.F);
            } else {
                res.residual = INFINITY;
            }
            res.rounding_level = rounding;
        }
    }
    res.phi = phi;
    res.log_theta_h = s;
    std::ostringstream msg;
    if (res.status == SolveStatus::Converged) {
        msg << "converged: max|F| = " << res.residual << " <= rtol = " << opt.rtol << " after "
            << res.iterations << " Newton steps on the finest grid";
    } else {
        msg << "not converged (" << to_string(res.status) << "): max|F| = " << res.residual
            << " > rtol = " << opt.rtol << " after " << res.iterations
            << " Newton steps on the finest grid";
        if (res.status == SolveStatus::Stagnated)
            msg << "; the residual is at the rounding level of this grid (about "
                << res.rounding_level << "): ask for rtol above it";
    }
    res.message = msg.str();
    return res;
}

}  // namespace otmesh
