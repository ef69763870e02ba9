#include "otmesh/multigrid.hpp"

#include <Eigen/Dense>
#include <array>
#include <stdexcept>

namespace otmesh {

// ---------------------------------------------------------------------------------------------
// Transfer operators

namespace {
bool can_coarsen(const Axis& a) { return a.m() >= 5; }
}  // namespace

Prolongation1D::Prolongation1D(const Axis& fine, bool coarsen) {
    const int m = fine.m();
    p0.assign(std::size_t(m), -1);
    p1.assign(std::size_t(m), -1);
    w0.assign(std::size_t(m), 0.0);
    w1.assign(std::size_t(m), 0.0);
    if (!coarsen) {
        identity = true;
        coarse = fine;
        children.resize(std::size_t(m));
        for (int k = 0; k < m; ++k) {
            p0[std::size_t(k)] = k;
            w0[std::size_t(k)] = 1.0;
            children[std::size_t(k)] = {{k, 1.0}};
        }
        return;
    }
    int mc;
    if (fine.bc == Boundary::Neumann) {
        mc = (m % 2 == 1) ? (m + 1) / 2 : m / 2 + 1;
        coarse = Axis(mc, fine.lo, fine.hi, Boundary::Neumann);
    } else {
        mc = (m + 1) / 2;
        coarse = Axis(mc + 1, fine.lo, fine.hi, Boundary::Periodic);
    }
    for (int k = 0; k < m; ++k) {
        const std::size_t u = std::size_t(k);
        if (fine.bc == Boundary::Neumann && k == m - 1) {
            p0[u] = mc - 1;
            w0[u] = 1.0;
        } else if (k % 2 == 0) {
            p0[u] = k / 2;
            w0[u] = 1.0;
        } else {
            p0[u] = (k - 1) / 2;
            p1[u] = ((k + 1) / 2) % mc;  // wraps to 0 on a periodic axis
            w0[u] = w1[u] = 0.5;
        }
    }
    children.resize(std::size_t(mc));
    for (int k = 0; k < m; ++k) {
        const std::size_t u = std::size_t(k);
        children[std::size_t(p0[u])].push_back({k, w0[u]});
        if (p1[u] >= 0) children[std::size_t(p1[u])].push_back({k, w1[u]});
    }
}

namespace {

/// Slot offset (0, 1, 2 for -1, 0, +1) of coarse column K seen from coarse row I.
inline int offset_slot(const std::array<std::vector<int>, 3>& nb, int I, int K) {
    if (K == I) return 1;
    if (K == nb[2][std::size_t(I)]) return 2;  // folded stencils keep duplicates at +1
    if (K == nb[0][std::size_t(I)]) return 0;
    return -1;
}

void restrict_to(const Prolongation1D& px, const Prolongation1D& py, const double* rf, int myf,
                 double* rc) {
    const int mxc = int(px.children.size()), myc = int(py.children.size());
#pragma omp parallel for schedule(static) if (mxc > 64)
    for (int I = 0; I < mxc; ++I) {
        for (int J = 0; J < myc; ++J) {
            double s = 0.0;
            for (const auto& [i, wi] : px.children[std::size_t(I)]) {
                const double* row = rf + std::size_t(i) * myf;
                double t = 0.0;
                for (const auto& [j, wj] : py.children[std::size_t(J)]) t += wj * row[j];
                s += wi * t;
            }
            rc[std::size_t(I) * myc + J] = s;
        }
    }
}

void prolong_add(const Prolongation1D& px, const Prolongation1D& py, const double* xc, int myf,
                 double* xf) {
    const int mxf = int(px.p0.size());
    const int myc = int(py.children.size());
#pragma omp parallel for schedule(static) if (mxf > 64)
    for (int i = 0; i < mxf; ++i) {
        const std::size_t u = std::size_t(i);
        const double* r0 = xc + std::size_t(px.p0[u]) * myc;
        const double* r1 = px.p1[u] >= 0 ? xc + std::size_t(px.p1[u]) * myc : nullptr;
        const double a0 = px.w0[u], a1 = px.w1[u];
        double* out = xf + u * myf;
        for (int j = 0; j < myf; ++j) {
            const std::size_t v = std::size_t(j);
            const int q0 = py.p0[v], q1 = py.p1[v];
            double val = a0 * (py.w0[v] * r0[q0] + (q1 >= 0 ? py.w1[v] * r0[q1] : 0.0));
            if (r1) val += a1 * (py.w0[v] * r1[q0] + (q1 >= 0 ? py.w1[v] * r1[q1] : 0.0));
            out[j] += val;
        }
    }
}

}  // namespace

namespace {

/// Weights W[c][d][e]: how the fine stencil entry at offset d (0..2) of the c-th child of coarse
/// index J contributes to the coarse entry at offset e, including the child's weight.
struct CoarseRowWeights {
    std::vector<int> child;                      ///< fine indices of the children
    std::vector<std::array<double, 9>> w;        ///< per child: w[3 d + e]
};

std::vector<CoarseRowWeights> coarse_row_weights(const Prolongation1D& p,
                                                 const std::array<std::vector<int>, 3>& fine_nb,
                                                 const std::array<std::vector<int>, 3>& coarse_nb) {
    std::vector<CoarseRowWeights> out(p.children.size());
    for (std::size_t J = 0; J < p.children.size(); ++J) {
        for (const auto& [j, wj] : p.children[J]) {
            std::array<double, 9> w{};
            for (int d = 0; d < 3; ++d) {
                const std::size_t l = std::size_t(fine_nb[std::size_t(d)][std::size_t(j)]);
                for (int pp = 0; pp < 2; ++pp) {
                    const int L = pp ? p.p1[l] : p.p0[l];
                    if (L < 0) continue;
                    const int e = offset_slot(coarse_nb, int(J), L);
                    if (e < 0) throw std::logic_error("galerkin: coarse stencil wider than nine points");
                    w[std::size_t(3 * d + e)] += wj * (pp ? p.w1[l] : p.w0[l]);
                }
            }
            out[J].child.push_back(j);
            out[J].w.push_back(w);
        }
    }
    return out;
}

}  // namespace

Stencil9 galerkin(const Stencil9& A, const Prolongation1D& px, const Prolongation1D& py) {
    // P = px (x) py, so R A P = (px^T (x) I) [(I (x) py^T) A (I (x) py)] (px (x) I): two 1-D passes.
    const Grid& gf = A.grid();
    const Grid mid_grid(gf.x, py.coarse), coarse_grid(px.coarse, py.coarse);
    Stencil9 B(mid_grid), C(coarse_grid);
    const int mxf = gf.x.m(), myf = gf.y.m(), myc = coarse_grid.y.m(), mxc = coarse_grid.x.m();
    {
        const auto wy = coarse_row_weights(py, A.nby(), B.nby());
#pragma omp parallel for schedule(static) if (mxf > 64)
        for (int i = 0; i < mxf; ++i)
            for (int J = 0; J < myc; ++J) {
                const auto& cw = wy[std::size_t(J)];
                double out[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
                for (std::size_t c = 0; c < cw.child.size(); ++c) {
                    const std::size_t kf = std::size_t(i) * myf + std::size_t(cw.child[c]);
                    const auto& w = cw.w[c];
                    for (int di = 0; di < 3; ++di)
                        for (int dj = 0; dj < 3; ++dj) {
                            const double a = A.slot(3 * di + dj)[kf];
                            for (int e = 0; e < 3; ++e) out[3 * di + e] += a * w[std::size_t(3 * dj + e)];
                        }
                }
                const std::size_t kb = std::size_t(i) * myc + J;
                for (int q = 0; q < 9; ++q) B.slot(q)[kb] = out[q];
            }
    }
    {
        const auto wx = coarse_row_weights(px, B.nbx(), C.nbx());
#pragma omp parallel for schedule(static) if (mxc > 64)
        for (int I = 0; I < mxc; ++I) {
            const auto& cw = wx[std::size_t(I)];
            for (int J = 0; J < myc; ++J) {
                double out[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
                for (std::size_t c = 0; c < cw.child.size(); ++c) {
                    const std::size_t kb = std::size_t(cw.child[c]) * myc + J;
                    const auto& w = cw.w[c];
                    for (int di = 0; di < 3; ++di)
                        for (int dj = 0; dj < 3; ++dj) {
                            const double a = B.slot(3 * di + dj)[kb];
                            for (int e = 0; e < 3; ++e) out[3 * e + dj] += a * w[std::size_t(3 * di + e)];
                        }
                }
                const std::size_t kc = std::size_t(I) * myc + J;
                for (int q = 0; q < 9; ++q) C.slot(q)[kc] = out[q];
            }
        }
    }
    return C;
}

// ---------------------------------------------------------------------------------------------
// Hierarchy and cycles

struct Multigrid::Level {
    const Stencil9* A = nullptr;  ///< this level's operator (level 0: the caller's)
    Stencil9 own;                 ///< storage for coarse operators
    std::unique_ptr<Prolongation1D> px, py;  ///< to the next coarser level
    std::vector<double> r, bc, xc;           ///< work space
};

struct Multigrid::Coarsest {
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> lu;
    Eigen::VectorXd rhs, sol;
};

Multigrid::Multigrid(const Stencil9& fine, const MultigridOptions& options) : opt_(options) {
    if (opt_.pre_smooth < 0 || opt_.post_smooth < 0 || opt_.cycle < 1 || opt_.cycle > 2 ||
        opt_.max_coarse < 4)
        throw std::invalid_argument("multigrid options out of range");
    auto top = std::make_unique<Level>();
    top->A = &fine;
    levels_.push_back(std::move(top));
    while (true) {
        Level& L = *levels_.back();
        const Grid& g = L.A->grid();
        const bool cx = can_coarsen(g.x), cy = can_coarsen(g.y);
        if (g.size() <= std::size_t(opt_.max_coarse) || (!cx && !cy)) break;
        L.px = std::make_unique<Prolongation1D>(g.x, cx);
        L.py = std::make_unique<Prolongation1D>(g.y, cy);
        auto next = std::make_unique<Level>();
        next->own = galerkin(*L.A, *L.px, *L.py);
        next->A = &next->own;
        L.r.resize(g.size());
        const std::size_t nc = next->own.size();
        L.bc.resize(nc);
        L.xc.resize(nc);
        levels_.push_back(std::move(next));
    }
    // Dense bordered matrix of the coarsest operator.
    const Stencil9& C = *levels_.back()->A;
    const int mx = C.grid().x.m(), my = C.grid().y.m();
    const int n = mx * my;
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
    for (int i = 0; i < mx; ++i)
        for (int j = 0; j < my; ++j) {
            const int k = i * my + j;
            for (int di = 0; di < 3; ++di)
                for (int dj = 0; dj < 3; ++dj) {
                    const int col = C.nbx()[std::size_t(di)][std::size_t(i)] * my +
                                    C.nby()[std::size_t(dj)][std::size_t(j)];
                    M(k, col) += C.slot(3 * di + dj)[std::size_t(k)];
                }
            M(k, n) = 1.0;
            M(n, k) = 1.0;
        }
    coarsest_ = std::make_unique<Coarsest>();
    coarsest_->lu.compute(M);
    coarsest_->rhs.resize(n + 1);
    coarsest_->sol.resize(n + 1);
}

Multigrid::~Multigrid() = default;

std::size_t Multigrid::level_size(int l) const { return levels_.at(std::size_t(l))->A->size(); }

void Multigrid::cycle_level(std::size_t l, const double* b, double* x) {
    Level& L = *levels_[l];
    const std::size_t n = L.A->size();
    if (l + 1 == levels_.size()) {
        auto& cs = *coarsest_;
        for (std::size_t k = 0; k < n; ++k) cs.rhs[Eigen::Index(k)] = b[k];
        cs.rhs[Eigen::Index(n)] = 0.0;
        cs.sol = cs.lu.solve(cs.rhs);
        for (std::size_t k = 0; k < n; ++k) x[k] = cs.sol[Eigen::Index(k)];
        return;
    }
    for (int s = 0; s < opt_.pre_smooth; ++s) L.A->gauss_seidel(b, x, false);
    const int my = L.A->grid().y.m();
    for (int g = 0; g < opt_.cycle; ++g) {
        L.A->residual(b, x, L.r.data());
        restrict_to(*L.px, *L.py, L.r.data(), my, L.bc.data());
        std::fill(L.xc.begin(), L.xc.end(), 0.0);
        cycle_level(l + 1, L.bc.data(), L.xc.data());
        prolong_add(*L.px, *L.py, L.xc.data(), my, x);
    }
    for (int s = 0; s < opt_.post_smooth; ++s) L.A->gauss_seidel(b, x, true);
}

void Multigrid::precondition(const double* r, double* z) {
    std::fill(z, z + levels_[0]->A->size(), 0.0);
    cycle_level(0, r, z);
}

void Multigrid::cycle(const double* b, double* x) { cycle_level(0, b, x); }

}  // namespace otmesh
