#pragma once
/// Newton's method with line search on one grid, for one strength t of the equation
/// t log rho + log det(I + H phi) = s (LevelSolver), and the constants its globalisation was
/// measured with. Internal to the solver: nested iteration, the choice of sampling and
/// continuation in the strength and in the grid (monge_ampere.cpp) drive it; the equation's
/// discretisation is MADiscretization, the linear solver FGMRES preconditioned by Multigrid.

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include "otmesh/geometry.hpp"
#include "otmesh/krylov.hpp"
#include "otmesh/ma_discretization.hpp"
#include "otmesh/monge_ampere.hpp"
#include "otmesh/multigrid.hpp"
#include "otmesh/reduce.hpp"
#include "otmesh/stencil.hpp"
#include "otmesh/symmetric.hpp"

namespace otmesh::detail {

/// Below this max |F| Newton is in its quadratic regime: a stall there is rounding, and
/// continuation (which restarts from the identity) cannot help.
inline constexpr double kNearSolution = 1e-6;

/// While max |F| is above this (far from the solution, outside Newton's quadratic range), the
/// Jacobian gets the artificial diffusion |b_a| h_a / 2 along each axis (that of upwinding
/// b . grad): with the density's gradient b large on the cell scale (cell Peclet number
/// |b| h / 2 > 1 where a feature is a few cells wide), central differences make the Newton
/// step oscillate and the admissible step shrinks to ~1% (measured: 0.009 against 0.26 with it).
inline constexpr double kUpwindAbove = 1.0;

/// Inside continuation in the strength, the Newton step's linear model of the density term at
/// a node, t (grad log rho . grad_h delta + the dual-cell mean's dependence on J : H_h delta),
/// may predict a change of t log rho of at most kDensityTrust (a factor e^2 in rho) there: where
/// it predicts more, that node's density terms in the Jacobian are scaled down to it and the step
/// is solved again (at most kDensityTrustRounds times). Near the solution the predicted changes
/// are O(max |F|) and this does not act (Newton stays quadratic); the discrete problem is the
/// same. Why (measured on campaign seed 1's case 0, a ring of height 108 whose wall is 1/11 of a
/// cell along the long axis of a 7.96 x 0.194 box): at the node that limited the admissible step
/// to 3-10% of the Newton step, the step's model of t log rho changed by +11 to +43, where log
/// rho ranges over 4.7 on the whole grid, and its log det by about as much the other way: the
/// model is extrapolated far past the ring's wall, and the step compresses the cell to make up
/// for it. Measured on the reliability campaign (seeds 0, 7, 3; 1000 cases each): converged
/// 993, 993, 996 -> 995, 994, 996 (gained 697, 975, 392, in 185, 168 and 122 finest-grid steps:
/// former failures), the slow cases among those that converged before 110 181 -> 18 finest-grid
/// steps, 87 87 -> 55, 368 165 -> 171, no case under 30 steps before at 30 or more. Limiting it
/// in plain Newton too: 993, 995, 995 converged, and 333 (a bump its start's mesh does not see)
/// 28 -> 45 steps; to 1 instead of 2 there: 992, 994, 995.
inline constexpr double kDensityTrust = 2.0;
inline constexpr int kDensityTrustRounds = 2;

/// The last Newton step solves its linear system to kTolMargin * tol / max |F| (relative). The
/// step's max |F| lands within a few times kTolMargin * tol (measured: at 0.3, 2-D n = 2049
/// ended at 0.86 tol, one unlucky case from an extra Newton step, and 3-D n = 129 took as many
/// Krylov iterations as at 0.1).
inline constexpr double kTolMargin = 0.1;

/// A Newton step the line search cuts below this fraction is crawling (measured on the
/// reliability campaign: from a start too far from the solution, 12-24 steps along the edge of
/// the admissible set at 2-5% of the step, growing by 10-30% a step; or, cut by the decrease
/// test, steps at 1/4, 1/16, ... 1/2048 of the step before the stall test ends them: case 731
/// spent 13 and 12 such finest-grid steps before each of two inserted grids). Where a grid can
/// be inserted before this one, such a step ends Newton (campaign: the same 981 of 1000
/// converged, the cases needing 30 or more finest-grid steps 15 -> 12: 694 40 -> 24, 731
/// 32 -> 26, 833 31 -> 27, none slower).
inline constexpr double kCrawlingStep = 0.25;

/// Newton stalls when kStalledSteps steps in a row are cut by the line search below kStalledStep,
/// by the decrease test or by the cells' validity (measured on the reliability campaign: the means
/// of rho at a sub-cell front, 11 steps at 1e-2..1e-6 of the step moving max |F| from 0.072 to
/// 0.071; node values then converged in 5. Seed 0's case 975, a ring of height 336 on a 0.336 x
/// 8.17 box: the means' first 12 steps on its 109 x 41 grid, from the 92 x 34 grid's mesh, were
/// cut by inverting cells alone, down to 3.6e-6 of the step, max |F| 4.58 -> 4.57; counted as a
/// stall, they end after 6 and the finest grid converges in 33 steps instead of 39. Campaigns
/// seed 0 (2-D) and seed 5 (3-D): no other case changed.)
inline constexpr double kStalledStep = 1.0 / 32.0;
inline constexpr int kStalledSteps = 3;

/// Newton ends after kSlowSteps full steps in a row, each from max |F| below kSlowBelow, that
/// halve neither max |F| nor ||F||_2: where the residual is smooth, full steps there converge
/// quadratically; linear convergence means the residual is not smooth in the mesh (rho sampled
/// across a discontinuity: the means' quadrature points jump it as they cross). Reliability
/// campaign seed 7, case 337 (a sinusoid of height 172 jumping by 70 across its periodic
/// seam, 124 x 93 nodes): the means on its finest grid took full steps at max|F| 0.0216,
/// 0.0191, 0.0189, 0.019, 0.0189, then halved steps down to 0.006, 15 steps before a grid was
/// inserted below, and 12 such steps again after it: 39 finest-grid steps; ended at the third
/// such step, 26 (the grid between is inserted as before). Campaigns seed 0 and 7: the same
/// cases converge.
inline constexpr int kSlowSteps = 3;
inline constexpr double kSlowBelow = 0.1;

/// A Newton call asked to (halve_within) ends once max |F| is not half of what it was
/// kHalvingSteps steps before: progress slower than that is not Newton's, damped or quadratic,
/// but the linear convergence of a residual that is not smooth in the mesh (the means where rho
/// jumps across a periodic seam: see the finest grid's means in monge_ampere.cpp). The same count
/// as the stall and slow tests'.
inline constexpr int kHalvingSteps = 3;

inline double max_abs(const Vector& v) { return otmesh::max_abs(v.data(), v.size()); }

inline double norm2(const Vector& v) {
    const double* p = v.data();
    return std::sqrt(blocked_sum(v.size(), [&](std::size_t k) { return p[k] * p[k]; }));
}

/// y[k] = f(k) for k < n, threaded.
template <class F>
void parallel_set(std::size_t n, double* y, F&& f) {
#pragma omp parallel for schedule(static) if (n > 65536)
    for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) y[k] = f(std::size_t(k));
}

/// Newton's method with line search on one grid, for one strength t.
template <int D>
class LevelSolver {
public:
    LevelSolver(const Grid<D>& g, const Density& rho, const NewtonOptions& opt, int level, int nlevels,
                const NewtonCallback& cb)
        : g_(g),
          disc_(g, rho, opt.density_points > 0 ? opt.density_points : 1),
          rho_(rho),
          opt_(opt),
          level_(level),
          nlevels_(nlevels),
          cb_(cb),
          w_(g.weights()),
          volume_(g.volume()) {}

    struct Outcome {
        SolveStatus status = SolveStatus::MaxIterations;
        int iterations = 0;
        double residual = 0.0;
        bool contracting = false;  ///< the last step was a full Newton step that halved max |F| or ||F||_2.
        bool full = false;         ///< the last step was a full Newton step (past the damped phase).
        double target = 0.0;       ///< the max |F| the call aimed at (tol, or rel times the start's).
    };

    /// Newton from (phi, s) at strength t to max |F| <= max(tol, rel * (max |F| at the start))
    /// within maxit steps. On return (phi, s) hold the last accepted iterate.
    /// With fast_only, a step that is not a full one halving max |F| ends the call (status
    /// MaxIterations): a trial of a cheaper discretisation. With stop_crawling, so does a step the
    /// line search cut below kCrawlingStep (to stay untangled or to decrease ||F||_2): a start too
    /// far for Newton (see between_grids). With halve_within, so does a max |F| above half the
    /// one kHalvingSteps steps before.
    Outcome newton(Vector& phi, double& s, double t, double tol, int maxit, Vector* history, double rel = 0.0,
                   bool fast_only = false, bool stop_crawling = false, bool halve_within = false) {
        Outcome out;
        // the state of phi may already be at hand (make_admissible, initial_s)
        if (!current_) disc_.evaluate(phi.data(), true, st_);
        current_ = false;
        // on every return st_ is the state of (phi, s) at strength t (see final_state)
        last_phi_ = &phi;
        last_t_eval_ = t;
        if (!st_.admissible) {
            out.status = SolveStatus::NotAdmissible;
            out.residual = INFINITY;
            last_s_ = s;
            return out;
        }
        disc_.residual(t, s, st_);
        const std::size_t n = g_.size();
        Vector rhs(n + 1), z(n + 1);
        Vector trial_phi(n), delta(n);
        double fprev = INFINITY;
        int stalled = 0;           // consecutive steps the line search cut below kStalledStep
        int slow = 0;              // consecutive full steps that halved neither norm below kSlowBelow
        std::vector<double> seen;  // max |F| before each step (halve_within)
        for (int it = 0;; ++it) {
            const double fmax = max_abs(st_.F), f2 = norm2(st_.F);
            out.residual = fmax;
            if (history) history->push_back(fmax);
            if (cb_) cb_(level_, nlevels_, it, fmax);
            if (it == 0) tol = std::max(tol, rel * fmax);
            out.target = tol;
            if (fmax <= tol) {
                out.status = SolveStatus::Converged;
                last_s_ = s;
                return out;
            }
            if (halve_within) {
                seen.push_back(fmax);
                if (it >= kHalvingSteps && fmax > 0.5 * seen[std::size_t(it - kHalvingSteps)]) {
                    out.status = SolveStatus::MaxIterations;
                    last_s_ = s;
                    return out;
                }
            }
            if (it >= maxit) {
                out.status = SolveStatus::MaxIterations;
                last_s_ = s;
                return out;
            }
            // --- Newton direction from the bordered system [L -1; w^T/|W| 0] (delta, sigma) = (-F, 0)
            // near the solution the operator changes by O(max |F|) between steps: the previous
            // step's preconditioner is as good, and its setup is skipped
            const bool rebuild = !mg_ || !(fmax < opt_.reuse_preconditioner) || last_t_ != t;
            const double upwind = !in_continuation_ && fmax > kUpwindAbove ? 1.0 : 0.0;
            disc_.linearize(st_, t, op_, L_, rebuild, upwind);
            if (!mg_)
                mg_ = std::make_unique<Multigrid<D, float>>(L_, opt_.multigrid);
            else if (rebuild)
                mg_->compute(L_);
            last_t_ = t;
            Multigrid<D, float>& mg = *mg_;
            parallel_set(n, rhs.data(), [&](std::size_t k) { return -st_.F[k]; });
            rhs[n] = 0.0;
            std::fill(z.begin(), z.end(), 0.0);
            const std::ptrdiff_t nn = std::ptrdiff_t(n);
            const double* w = w_.data();
            const double vol = volume_;
            auto A = [&](const double* v, double* y) {
                op_.apply(v, y);
                const double sigma = v[n];
#pragma omp parallel for schedule(static) if (nn > 32768)
                for (std::ptrdiff_t k = 0; k < nn; ++k) y[k] -= sigma;
                y[n] = blocked_sum(n, [&](std::size_t k) { return w[k] * v[k]; }) / vol;
            };
            // w (trapezoid weights) is the left null vector of L where L is in divergence form
            // (exactly so at the continuous solution), so it fixes sigma; multigrid does the rest.
            r0_.resize(n);
            auto M = [&](const double* r, double* y) {
                const double sigma = -blocked_sum(n, [&](std::size_t k) { return w[k] * r[k]; }) / vol;
#pragma omp parallel for schedule(static) if (nn > 32768)
                for (std::ptrdiff_t k = 0; k < nn; ++k) r0_[std::size_t(k)] = r[k] + sigma;
                mg.precondition(r0_.data(), y);
                const double shift = r[n] - blocked_sum(n, [&](std::size_t k) { return w[k] * y[k]; }) / vol;
#pragma omp parallel for schedule(static) if (nn > 32768)
                for (std::ptrdiff_t k = 0; k < nn; ++k) y[k] += shift;
                y[n] = sigma;
            };
            // inexact Newton: relative tolerance ~ |F| (quadratic convergence), never tighter
            // than needed to reach tol (kTolMargin), never looser than forcing_max.
            double eta = std::min(opt_.forcing_max, fmax);
            eta = std::max(eta, kTolMargin * tol / fmax);
            eta = std::min(eta, opt_.forcing_max);
            KrylovResult kr = fgmres(A, M, rhs, z, eta, opt_.krylov, krylov_work_);
            krylov_ += kr.iterations;
            // (in continuation) where the step's linear model of the density term predicts more
            // change of t log rho than kDensityTrust at a node, that node's density terms are
            // scaled down to it and the step solved again
            for (int round = 0; in_continuation_ && round < kDensityTrustRounds; ++round) {
                if (!limit_density_model(z.data(), round == 0)) break;
                disc_.linearize(st_, t, op_, L_, true, upwind, density_scale_.data());
                mg.compute(L_);
                std::fill(z.begin(), z.end(), 0.0);
                kr = fgmres(A, M, rhs, z, eta, opt_.krylov, krylov_work_);
                krylov_ += kr.iterations;
            }
            parallel_set(n, delta.data(), [&](std::size_t k) { return z[k]; });
            const double dsigma = z[n];
            // --- line search: admissible (untangled) and sufficient decrease of ||F||_2
            const double amax = disc_.max_admissible_step(st_, delta.data());
            const double first_alpha = amax > 1.0 ? 1.0 : 0.9 * amax;
            double alpha = first_alpha;
            bool accepted = false;
            while (alpha >= opt_.min_step) {
#pragma omp parallel for schedule(static) if (nn > 32768)
                for (std::ptrdiff_t k = 0; k < nn; ++k)
                    trial_phi[std::size_t(k)] = phi[std::size_t(k)] + alpha * delta[std::size_t(k)];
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
            // a step the line search cut below kStalledStep moves phi by next to nothing: a few
            // in a row are a stall (the residual is not smooth enough there for Newton's model,
            // or its steps invert cells however short), not a slow start. (Steps at 0.9 of the
            // admissible step, not cut, are the crawl of a start far from the solution, which
            // kCrawlingStep deals with.)
            stalled = accepted && alpha < first_alpha && alpha < kStalledStep ? stalled + 1 : 0;
            if (!accepted) {
                out.status = fmax < kNearSolution ? SolveStatus::Stagnated : SolveStatus::LineSearchFailed;
                last_s_ = s;
                return out;
            }
            // pin the additive constant: weighted mean of phi is zero (F does not see it)
            const double mean = blocked_sum(n, [&](std::size_t k) { return w_[k] * trial_phi[k]; }) / volume_;
            parallel_set(n, phi.data(), [&](std::size_t k) { return trial_phi[k] - mean; });
            s += alpha * dsigma;
            std::swap(st_, trial_);  // phi differs from trial_phi by a constant, which F does not see
            // near the solution each step must at least halve max |F|; twice failing to is
            // rounding error, not a hard problem
            const double fnew = max_abs(st_.F);
            // the call ends after this (accepted) step, for the reason given
            auto stop = [&](SolveStatus why) {
                out.residual = fnew;
                if (history) history->push_back(fnew);
                out.status = why;
                last_s_ = s;
                return out;
            };
            if (fmax < kNearSolution && fnew > 0.5 * fmax && fprev < kNearSolution && fmax > 0.5 * fprev && fnew > tol)
                return stop(SolveStatus::Stagnated);
            if (stalled >= kStalledSteps && fnew > tol)
                return stop(fmax < kNearSolution ? SolveStatus::Stagnated : SolveStatus::LineSearchFailed);
            out.contracting = alpha == 1.0 && (fnew < 0.5 * fmax || norm2(st_.F) < 0.5 * f2);
            out.full = alpha == 1.0;
            // full steps that neither halve max |F| nor ||F||_2 where Newton on a smooth residual
            // would converge quadratically: linear convergence, not a start too far away
            slow = out.full && !out.contracting && fmax < kSlowBelow ? slow + 1 : 0;
            if (slow >= kSlowSteps && fnew > tol)
                return stop(fmax < kNearSolution ? SolveStatus::Stagnated : SolveStatus::LineSearchFailed);
            if (((fast_only && !out.contracting) || (stop_crawling && alpha < kCrawlingStep)) && fnew > tol)
                return stop(SolveStatus::MaxIterations);
            fprev = fmax;
        }
    }

    /// Scales down (density_scale_, reset to ones when `fresh`) the density terms of the nodes
    /// where the Newton step delta's linear model predicts a change of t log rho larger than
    /// kDensityTrust: L delta - tr(J^-1 H_h delta), the part of the change of F that is not
    /// log det's. Returns whether any node was scaled (the step is then solved again).
    bool limit_density_model(const double* delta, bool fresh) {
        const std::size_t n = g_.size();
        if (fresh) density_scale_.assign(n, 1.0);
        log_det_.resize(n);
        applied_.resize(n);
        disc_.log_det_change(st_, delta, log_det_.data());
        op_.apply(delta, applied_.data());
        bool any = false;
        double* scale = density_scale_.data();
        const double *applied = applied_.data(), *log_det = log_det_.data();
#pragma omp parallel for schedule(static) reduction(|| : any) if (n > 65536)
        for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
            const double change = std::abs(applied[k] - log_det[k]);
            if (change > kDensityTrust) {
                scale[k] *= kDensityTrust / change;
                any = true;
            }
        }
        return any;
    }

    /// Make the start phi admissible by moving it towards a map known to be admissible, as
    /// little as the folding cells require: phi -> anchor + beta (phi - anchor), beta in (0, 1].
    /// The anchor is safe() when that map is admissible (the finer grid's convex interpolant of
    /// the coarser solution, computed only when phi folds), else the identity (phi = 0). I + H(anchor + beta d) is
    /// positive definite for every beta below the first crossing, so start at 0.9 of it and halve while cells still
    /// fold. The state of the result is kept for the first Newton step, which starts from it (set_base(phi) with a zero
    /// unknown is the same map). Returns false when the anchor had to be the identity (safe() folds cells too): the
    /// start then keeps only part of the map it was given.
    bool make_admissible(Vector& phi, const std::function<Vector()>& safe = {}) {
        disc_.evaluate(phi.data(), true, st_);
        current_ = st_.admissible;
        if (st_.admissible) return true;
        Vector anchor = safe ? safe() : Vector(), d(phi.size()), trial(phi.size());
        bool anchored = false;
        if (anchor.size() == phi.size()) {
            disc_.evaluate(anchor.data(), true, st_);
            anchored = st_.admissible;
        }
        if (!anchored) {
            anchor = filled(phi.size(), 0.0);
            disc_.evaluate(anchor.data(), false, st_);
        }
        for (std::size_t q = 0; q < phi.size(); ++q) d[q] = phi[q] - anchor[q];
        double beta = std::min(1.0, 0.9 * disc_.max_admissible_step(st_, d.data()));
        for (int k = 0; k < 60; ++k, beta *= 0.5) {
            for (std::size_t q = 0; q < phi.size(); ++q) trial[q] = anchor[q] + beta * d[q];
            disc_.evaluate(trial.data(), true, st_);
            if (st_.admissible) break;
        }
        if (!st_.admissible) {  // (beta 2^-60: the anchor itself, admissible)
            trial = anchor;
            disc_.evaluate(trial.data(), true, st_);
        }
        current_ = st_.admissible;
        phi = trial;
        return anchored;
    }

    /// The state at (phi, s) for the equation itself (t = 1), evaluated into the solver's own
    /// storage: what the returned mesh is, whatever the last Newton iterate was. When phi is
    /// the vector the last Newton call returned, at t = 1 and the s it returned, that call's
    /// state is this state (up to the constant removed from phi) and is not evaluated again.
    const MAState<D>& final_state(const Vector& phi, double s) {
        if (&phi == last_phi_ && last_t_eval_ == 1.0 && st_.admissible && st_.F.size() == phi.size() && s == last_s_)
            return st_;
        disc_.evaluate(phi.data(), false, trial_);
        if (trial_.admissible) disc_.residual(1.0, s, trial_);
        return trial_;
    }

    /// The next final_state() evaluates its phi afresh (the last Newton call's state was discarded).
    void forget_state() {
        last_phi_ = nullptr;
        current_ = false;
    }

    /// The largest alpha for which the map of the current state's phi + alpha delta keeps
    /// I + H positive definite (see MADiscretization::max_admissible_step).
    double admissible_step(const Vector& delta) const { return disc_.max_admissible_step(st_, delta.data()); }

    /// Sample rho at points^D points of each node's dual cell from now on (1: at the node).
    void set_points(int points) {
        disc_.set_points(points);
        current_ = false;
        last_t_ = -1.0;  // the preconditioner is rebuilt for the new operator
    }
    int points() const { return disc_.points(); }

    /// How far rho's means over the dual cells of phi's mesh (at points^D points) are from its
    /// values at the nodes (both inf if phi's mesh is not admissible).
    struct SamplingGap {
        double node = INFINITY;  ///< max over the nodes of |log(mean / value)|.
        double mass = INFINITY;  ///< |log| of the ratio of the masses, sum w rho det, by the two.
    };
    /// Evaluates into the trial state only.
    SamplingGap sampling_gap(const Vector& phi, int points) {
        const int keep = disc_.points();
        SamplingGap gap;
        disc_.set_points(1);
        disc_.evaluate(phi.data(), false, trial_);
        if (trial_.admissible) {
            const Vector nodes = trial_.rho;
            const double* d = trial_.det.data();
            const double* w = w_.data();
            const double node_mass = blocked_sum(g_.size(), [&](std::size_t q) { return w[q] * nodes[q] * d[q]; });
            disc_.set_points(points);
            disc_.evaluate(phi.data(), false, trial_);
            if (trial_.admissible) {
                gap.node = 0.0;
                for (std::size_t k = 0; k < nodes.size(); ++k)
                    gap.node = std::max(gap.node, std::abs(std::log(trial_.rho[k] / nodes[k])));
                const double* r = trial_.rho.data();
                d = trial_.det.data();
                gap.mass = std::abs(
                    std::log(node_mass / blocked_sum(g_.size(), [&](std::size_t q) { return w[q] * r[q] * d[q]; })));
            }
        }
        disc_.set_points(keep);  // st_ (evaluated with `keep`) still describes phi
        return gap;
    }

    /// The points per axis of rho's means over the dual cells of phi's mesh: from `first` up by
    /// 2, the first whose means are within `gap` (max |log ratio|) of the next one's, at most
    /// `most`. Each mean is evaluated once; into the trial state only.
    int converged_points(const Vector& phi, int first, int most, double gap) {
        const int keep = disc_.points();
        int p = first;
        Vector previous;
        disc_.set_points(p);
        disc_.evaluate(phi.data(), false, trial_);
        while (trial_.admissible && p + 2 <= most) {
            previous = trial_.rho;
            disc_.set_points(p + 2);
            disc_.evaluate(phi.data(), false, trial_);
            if (!trial_.admissible) break;
            double d = 0.0;
            for (std::size_t k = 0; k < previous.size(); ++k)
                d = std::max(d, std::abs(std::log(trial_.rho[k] / previous[k])));
            if (d <= gap) break;
            p += 2;
        }
        disc_.set_points(keep);  // st_ (evaluated with `keep`) still describes phi
        return p;
    }

    /// Evaluate the state of phi now (it is then the first Newton step's).
    void refresh(const Vector& phi) {
        disc_.evaluate(phi.data(), true, st_);
        current_ = st_.admissible;
    }

    /// Use phi as the fixed part of the unknown (see MADiscretization::set_base).
    void set_base(const Vector& phi) { disc_.set_base(phi); }

    /// Whether Newton runs inside continuation in the strength: its steps start near a
    /// solution, so the Jacobian is not upwinded far from it (kUpwindAbove), and each step's
    /// model of the density is limited (kDensityTrust).
    /// Its meshes need J positive definite at every node, not valid cells
    /// (MADiscretization::set_require_cells): the path's full-strength solution is checked
    /// instead. Measured on the reliability campaign's 3-D case 1 (seed 5, a ring of height 262
    /// on a 22 x 31 x 19 grid): with valid cells asked for all along, 215 of its 650 Newton steps
    /// were cut by the cells alone (J positive definite at the full step), 200 of them below
    /// 1e-3, and continuation stalled near t = 0.94 on all three grids (87 s); relaxed, it
    /// reached t = 1 on each in 5-6 steps (28 s), at a solution whose mesh has inverted cells.
    void set_continuation(bool on) {
        in_continuation_ = on;
        disc_.set_require_cells(!on);
        current_ = false;
    }

    int krylov_iterations() const { return krylov_; }
    const MAState<D>& state() const { return st_; }
    const MADiscretization<D>& discretization() const { return disc_; }

    /// The s that best fits the current state (after make_admissible): the weighted mean of
    /// log(rho det J), which minimises the weighted 2-norm of F over s (0 if not admissible).
    double best_s() const {
        if (!st_.admissible || st_.rho.size() != g_.size()) return 0.0;
        const double* r = st_.rho.data();
        const double* d = st_.det.data();
        const double* w = w_.data();
        return blocked_sum(g_.size(), [&](std::size_t k) { return w[k] * std::log(r[k] * d[k]); }) / volume_;
    }

    /// max |F| at full strength of the current state (after refresh) with this s; the state is
    /// kept for the first Newton step. Inf if the state's mesh is not admissible.
    double start_residual(double s) {
        if (!current_ || !st_.admissible) return INFINITY;
        disc_.residual(1.0, s, st_);
        return max_abs(st_.F);
    }

    /// Initial s for phi = 0: log of the weighted mean of rho at the grid nodes.
    double initial_s(const Vector& phi) {
        // without the gradient: a density that fails is reported at the grid's own points
        disc_.evaluate(phi.data(), false, st_);
        current_ = false;
        if (!st_.admissible) return 0.0;
        double m = 0.0;
        for (std::size_t k = 0; k < g_.size(); ++k) m += w_[k] * st_.rho[k];
        return std::log(m / volume_);
    }

    /// How far `mass` is from the midpoint rule's integral of rho over the cells of the mesh of
    /// the whole phi (no split): |log| of their ratio (cells by the absolute value of their
    /// Jacobian: meant for a valid mesh). One density evaluation per cell.
    double mesh_mass_gap(const Vector& phi, double mass) const {
        const Layout<D>& lay = *disc_.layout();
        std::vector<Vector> X(D, Vector(g_.full_size()));
        std::array<double*, D> out;
        std::array<const double*, D> in;
        for (int a = 0; a < D; ++a) {
            out[std::size_t(a)] = X[std::size_t(a)].data();
            in[std::size_t(a)] = X[std::size_t(a)].data();
        }
        map_geometry<D>(lay, phi.data(), out, nullptr);
        return std::abs(std::log(mass / integrate_density<D>(g_, in, rho_, 1)));
    }

private:
    Grid<D> g_;
    MADiscretization<D> disc_;
    const Density& rho_;
    const NewtonOptions& opt_;
    int level_, nlevels_;
    const NewtonCallback& cb_;
    Vector w_;
    double volume_;
    NewtonOperator<D> op_;                     ///< the Newton operator, applied by FGMRES.
    Stencil<D, float> L_;                      ///< the same operator for the preconditioner.
    std::unique_ptr<Multigrid<D, float>> mg_;  ///< the preconditioner's hierarchy, recomputed each step.
    KrylovWorkspace krylov_work_;
    Vector density_scale_, log_det_, applied_;  ///< limit_density_model's scale and work arrays.
    MAState<D> st_, trial_;
    Vector r0_;
    int krylov_ = 0;
    double last_t_ = -1.0;              ///< the strength the preconditioner was built for.
    bool current_ = false;              ///< st_ is the state (with gradient) of the next newton's phi.
    bool in_continuation_ = false;      ///< see set_continuation.
    const Vector* last_phi_ = nullptr;  ///< the phi of the last newton call, its strength and s
    double last_t_eval_ = -1.0, last_s_ = 0.0;
};

}  // namespace otmesh::detail
