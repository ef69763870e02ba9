#pragma once
/// Continuation in the strength on one grid: the path t -> (phi(t), s(t)) of
/// t log rho + log det(I + H phi) = s from the identity (t = 0) to the equation (t = 1), each
/// step predicted (by the coarser grid's path where there is one, else by the secant through the
/// last two points) and corrected by LevelSolver's Newton. Internal to the solver: nested
/// iteration (monge_ampere.cpp) calls it on a grid whose plain Newton failed.

#include <algorithm>
#include <cstddef>
#include <vector>

#include "level_solver.hpp"
#include "otmesh/interpolate.hpp"
#include "otmesh/monge_ampere.hpp"

namespace otmesh::detail {

/// A continuation step at full strength whose Newton steps ran out below this max |F| is
/// converging (the path's own steps stop at 1e-4) and is let finish.
inline constexpr double kOnTheWay = 1e-3;

/// An accepted point (t, phi(t), s(t)) of a grid's continuation path in the strength.
struct PathPoint {
    double t = 0.0;
    Vector phi;
    double s = 0.0;
};

/// Where continuation in the strength ended.
template <int D>
struct StrengthPath {
    Vector phi;                             ///< the last accepted point's phi (t = 1 if reached).
    double s = 0.0;                         ///< and its s.
    bool reached = false;                   ///< t = 1 reached, at a mesh whose every cell is valid.
    int steps = 0;                          ///< accepted steps.
    int tangled = 0;                        ///< inverted cell corners of a t = 1 solution (reached is then false).
    typename LevelSolver<D>::Outcome last;  ///< the last accepted step's Newton outcome.
    std::vector<PathPoint> path;            ///< the accepted points, for the next grid to follow.
};

/// Continuation in the strength on grid g from the identity map (t = 0, phi = 0, s = 0), with
/// solver's sampling and base as they are (the caller sets them), to max |F| <= tol at t = 1
/// (the path's own points to max(tol, 1e-4)), within budget - newton_iterations Newton steps
/// (newton_iterations counts the steps taken) and opt.max_continuation_steps steps. With a
/// coarser grid and its converged path, the steps go through that path's strengths, each
/// predicted by the coarser grid's increment over it interpolated to g, as long as they succeed.
template <int D>
StrengthPath<D> continue_in_strength(LevelSolver<D>& solver, const Grid<D>& g, const NewtonOptions& opt, double tol,
                                     int budget, int& newton_iterations, const Grid<D>* coarser,
                                     const std::vector<PathPoint>& coarser_path) {
    StrengthPath<D> out;
    Vector cphi = filled(g.size(), 0.0), save, prev;
    double cs = 0.0, t = 0.0, dt = 0.25, save_s, prev_s = 0.0, prev_t = -1.0;
    bool predict = true, on_path = coarser != nullptr;
    // each step starts near the solution at the last strength (the secant prediction
    // mostly at max|F| 1-2): there the upwinded Jacobian's steps converge only linearly
    // (case 720, one 21 x 26 grid, a step to t = 0.625: max|F| 1.8, 1.65, 1.64, 1.42,
    // 1.06, 0.80, 0.67, then quadratically once below 1), while the exact Jacobian's
    // steps, damped where they would fold the mesh, converge as soon as they are full
    // ones (measured on the reliability campaign: 980 -> 983 converged, 720 among them)
    // (and where a step's model of rho is extrapolated past a sub-cell feature, it is
    // limited: kDensityTrust)
    solver.set_continuation(true);
    // on the coarser grid's path, a step that took at most 4 Newton steps doubles the
    // number of its points the next step covers (predicted by the coarser grid's
    // increment over them), and a failed step that covered several is retried from the
    // same point over half as many: campaign seed 3, case 351 (a sinusoid on a 58 x 34
    // torus, whose every coarser grid's continuation falls short near t = 0.987): its
    // finest grid stepped through all 23 points of the 49 x 29 grid's path, 1-3 Newton
    // steps each, 47 finest-grid steps in all; 14 with the stride (measured)
    std::size_t next = 0;    // the coarser path's point to step to
    std::size_t stride = 1;  // the path's points the next step covers
    while (t < 1.0) {
        const int left = budget - newton_iterations;
        if (out.steps >= opt.max_continuation_steps || dt < 1e-4 || left <= 0) break;
        if (on_path && next >= coarser_path.size()) on_path = false;
        const std::size_t target = on_path ? std::min(coarser_path.size() - 1, next + stride - 1) : 0;
        const double tn = on_path ? coarser_path[target].t : std::min(1.0, t + dt);
        save = cphi;
        save_s = cs;
        // on the coarser grid's path: its step from t to tn, interpolated, predicts this
        // grid's; else the secant predictor along this grid's path (phi(t), s(t)) through
        // the last two accepted points. Newton corrects it (and falls back to the last
        // point if it fails)
        const bool predicted = !on_path && predict && prev_t >= 0.0;
        if (on_path) {
            Vector inc = coarser_path[target].phi;
            double ds = coarser_path[target].s;
            if (next > 0) {
                for (std::size_t k = 0; k < inc.size(); ++k) inc[k] -= coarser_path[next - 1].phi[k];
                ds -= coarser_path[next - 1].s;
            }
            const Vector d = interpolate_cubic(*coarser, inc, g);
            for (std::size_t k = 0; k < cphi.size(); ++k) cphi[k] += d[k];
            cs += ds;
        } else if (predicted) {
            // shortened where the extrapolated map would fold (the state at hand is the
            // last point's)
            for (std::size_t k = 0; k < cphi.size(); ++k) prev[k] = cphi[k] - prev[k];
            const double r = (tn - t) / (t - prev_t) * std::min(1.0, 0.9 * solver.admissible_step(prev));
            for (std::size_t k = 0; k < cphi.size(); ++k) cphi[k] += r * prev[k];
            cs += r * (cs - prev_s);
        }
        const double ctol = tn < 1.0 ? std::max(tol, 1e-4) : tol;
        auto co = solver.newton(cphi, cs, tn, ctol, std::min(left, opt.continuation_newton), nullptr);
        newton_iterations += co.iterations;
        int step_iterations = co.iterations;  // the step's Newton steps (both calls)
        if (co.status == SolveStatus::MaxIterations &&
            ((tn == 1.0 && co.residual < kOnTheWay) || co.contracting || co.full)) {
            // the last step is converging, only not yet to its target, or its last step was
            // a full one (past the damped phase, where it was crawling at the admissible
            // step's edge): let it finish (at full strength near the solution with what is
            // left of the budget, else with one more step's allowance)
            int more = budget - newton_iterations;
            if (!(tn == 1.0 && co.residual < kOnTheWay)) more = std::min(more, opt.continuation_newton);
            if (more > 0) {
                co = solver.newton(cphi, cs, tn, ctol, more, nullptr);
                newton_iterations += co.iterations;
                step_iterations += co.iterations;
            }
        }
        // at full strength, a stall at the rounding level is the end of the path too
        const bool done = co.status == SolveStatus::Converged || (tn == 1.0 && co.status == SolveStatus::Stagnated);
        if (done) {
            prev = save;
            prev_s = save_s;
            prev_t = t;
            if (on_path) {
                dt = tn - t;
                next = target + 1;
                if (step_iterations <= 4) stride *= 2;
            }
            t = tn;
            ++out.steps;
            if (step_iterations <= 4) dt = std::min(1.0, 2.0 * dt);
            out.last = co;
            predict = true;
            out.path.push_back({tn, cphi, cs});
        } else {
            cphi = save;
            cs = save_s;
            if (on_path && target > next) {
                stride = (target - next + 1) / 2;
            } else if (on_path) {
                // off the path: the same step once more from the last point, then as usual
                on_path = false;
                dt = tn - t;
                predict = false;
            } else if (predicted) {
                predict = false;  // the same step once more from the last point
            } else {
                // half the step that failed (dt may reach past t = 1: halving it could
                // try the same step again)
                dt = 0.5 * (tn - t);
            }
        }
        out.reached = done && tn == 1.0;
    }
    solver.set_continuation(false);
    // the path's meshes may have invalid cells (set_continuation): its end must not (the
    // solver's state is that of cphi, its last Newton call's)
    if (out.reached && solver.state().invalid_corners > 0) {
        out.reached = false;
        out.tangled = solver.state().invalid_corners;
    }
    out.phi = std::move(cphi);
    out.s = cs;
    return out;
}

}  // namespace otmesh::detail
