#include "otmesh/multigrid.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <stdexcept>
#include <type_traits>

#include "otmesh/smoother.hpp"

namespace otmesh {

template <int D, class T>
struct Multigrid<D, T>::Level {
    const Stencil<D, T>* A = nullptr;   ///< this level's operator (level 0: the caller's).
    Stencil<D, T> own;                  ///< storage for coarse operators.
    std::unique_ptr<Transfer<D>> down;  ///< to the next coarser level.
    Vector inv_diag;                    ///< 1 / diagonal, for the smoother (double hierarchies).
    Stencil<D, bfloat16> smooth;        ///< A rounded to bfloat16 for the smoother (float hierarchies)
    Array<float> centre;                ///< and its diagonal, absorbing the rounding of the others.
    Vector r, bc, xc;                   ///< work space.
};

template <int D, class T>
struct Multigrid<D, T>::Coarsest {
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> lu;
    Eigen::VectorXd rhs, sol;
};

template <int D, class T>
Multigrid<D, T>::Multigrid(const Stencil<D, T>& fine, const MultigridOptions& options) : opt_(options) {
    if (opt_.pre_smooth < 0 || opt_.post_smooth < 0 || opt_.cycle < 1 || opt_.cycle > 2 || opt_.max_coarse < 4)
        throw std::invalid_argument("multigrid options out of range");
    auto top = std::make_unique<Level>();
    top->A = &fine;
    levels_.push_back(std::move(top));
    std::shared_ptr<const Layout<D>> lay = fine.layout_ptr();
    while (lay->size() > std::size_t(opt_.max_coarse)) {
        auto down = std::make_unique<Transfer<D>>(lay);
        if (!down->coarsens()) break;
        Level& L = *levels_.back();
        lay = down->coarse();
        L.r.resize(L.A ? L.A->size() : 0);
        L.bc.resize(lay->size());
        L.xc.resize(lay->size());
        L.down = std::move(down);
        auto next = std::make_unique<Level>();
        next->own = Stencil<D, T>(lay, StencilPattern::Full);
        next->A = &next->own;
        levels_.push_back(std::move(next));
    }
    coarsest_ = std::make_unique<Coarsest>();
    compute(fine);
}

template <int D, class T>
void Multigrid<D, T>::compute(const Stencil<D, T>& fine) {
    if (fine.size() != levels_[0]->A->size()) throw std::invalid_argument("Multigrid::compute: the grid changed");
    levels_[0]->A = &fine;
    for (std::size_t l = 0; l < levels_.size(); ++l) {
        Level& L = *levels_[l];
        if (L.down) L.down->galerkin(*L.A, levels_[l + 1]->own);
        if (l + 1 < levels_.size()) {
            const auto& d = L.A->slot(Stencil<D, T>::kCentre);
            const std::ptrdiff_t nd = std::ptrdiff_t(d.size());
            if constexpr (!std::is_same_v<T, float>) {
                L.inv_diag.resize(d.size());
#pragma omp parallel for schedule(static) if (nd > 65536)
                for (std::ptrdiff_t k = 0; k < nd; ++k) L.inv_diag[std::size_t(k)] = 1.0 / double(d[std::size_t(k)]);
            } else {
                if (L.smooth.size() != L.A->size() || L.smooth.pattern() != L.A->pattern())
                    L.smooth = Stencil<D, bfloat16>(L.A->layout_ptr(), L.A->pattern());
                // the off-diagonal slots rounded; the diagonal takes their rounding errors, so
                // the smoother's operator annihilates constants exactly as A does
                L.centre.resize(d.size());
                constexpr int kc = Stencil<D, T>::kCentre;
                const Stencil<D, T>& A = *L.A;
                Stencil<D, bfloat16>& S = L.smooth;
                float* centre = L.centre.data();
                const T* dk = d.data();
#pragma omp parallel for schedule(static) if (nd > 65536)
                for (std::ptrdiff_t k = 0; k < nd; ++k) centre[k] = float(dk[k]);
                for (int s = 0; s < Stencil<D, T>::kSlots; ++s) {  // slot by slot: streams
                    if (s == kc || !A.has_slot(s)) continue;
                    const T* c = A.slot(s).data();
                    bfloat16* r = S.slot(s).data();
#pragma omp parallel for schedule(static) if (nd > 65536)
                    for (std::ptrdiff_t k = 0; k < nd; ++k) {
                        r[k] = bfloat16(float(c[k]));
                        centre[k] += float(c[k]) - float(r[k]);  // c - r is exact in float
                    }
                }
            }
        }
    }
    // Dense bordered matrix of the coarsest operator.
    const Stencil<D, T>& C = *levels_.back()->A;
    const Layout<D>& lay = C.layout();
    const int n = int(C.size());
    const int ml = lay.line_length();
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
    for (int k = 0; k < n; ++k) {
        const std::size_t L = std::size_t(k / ml);
        const int j = k % ml;
        for (int s = 0; s < Stencil<D, T>::kSlots; ++s) {
            if (!C.has_slot(s)) continue;
            const std::size_t line = lay.line_neighbour(L, s / 3);
            const int col = int(line) * ml + lay.neighbours(D - 1, s % 3)[std::size_t(j)];
            M(k, col) += double(C.slot(s)[std::size_t(k)]);
        }
        M(k, n) = 1.0;
        M(n, k) = 1.0;
    }
    coarsest_->lu.compute(M);
    coarsest_->rhs.resize(n + 1);
    coarsest_->sol.resize(n + 1);
}

template <int D, class T>
Multigrid<D, T>::~Multigrid() = default;

template <int D, class T>
std::size_t Multigrid<D, T>::level_size(int l) const {
    return levels_.at(std::size_t(l))->A->size();
}

template <int D, class T>
const Stencil<D, T>& Multigrid<D, T>::level_operator(int l) const {
    return *levels_.at(std::size_t(l))->A;
}

template <int D, class T>
void Multigrid<D, T>::cycle_level(std::size_t l, const double* b, double* x) {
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
    auto smooth = [&](bool reverse) {
        if constexpr (std::is_same_v<T, float>)
            gauss_seidel(L.smooth, L.centre.data(), nullptr, b, x, reverse);
        else
            gauss_seidel(*L.A, L.inv_diag.data(), b, x, reverse);
    };
    for (int s = 0; s < opt_.pre_smooth; ++s) smooth(false);
    for (int g = 0; g < opt_.cycle; ++g) {
        L.A->residual(b, x, L.r.data());
        L.down->restrict_to(L.r.data(), L.bc.data());
        std::fill(L.xc.begin(), L.xc.end(), 0.0);
        cycle_level(l + 1, L.bc.data(), L.xc.data());
        L.down->prolong_add(L.xc.data(), x);
    }
    for (int s = 0; s < opt_.post_smooth; ++s) smooth(true);
}

template <int D, class T>
void Multigrid<D, T>::precondition(const double* r, double* z) {
    std::fill(z, z + levels_[0]->A->size(), 0.0);
    cycle_level(0, r, z);
}

template <int D, class T>
void Multigrid<D, T>::cycle(const double* b, double* x) {
    cycle_level(0, b, x);
}

template class Multigrid<2, double>;
template class Multigrid<2, float>;
template class Multigrid<3, double>;
template class Multigrid<3, float>;

}  // namespace otmesh
