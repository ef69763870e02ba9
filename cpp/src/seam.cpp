#include "otmesh/seam.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace otmesh {

template <int D>
std::vector<SeamJump> seam_jumps(const Grid<D>& g, const Density& rho, double relative) {
    require_dimension(rho, D);
    std::vector<SeamJump> out;
    for (int a = 0; a < D; ++a) {
        const Axis& ax = g.axis(a);
        if (ax.bc != Boundary::Periodic) continue;
        // the side's nodes: every node of the other axes, axis a at lo, then the same at hi
        std::size_t m = 1;
        for (int b = 0; b < D; ++b)
            if (b != a) m *= std::size_t(g.axis(b).n);
        std::vector<double> x(2 * m * D), r(2 * m);
        for (std::size_t k = 0; k < m; ++k) {
            std::size_t rest = k;
            for (int b = D - 1; b >= 0; --b) {
                double v = 0.0;
                if (b != a) {
                    const Axis& bx = g.axis(b);
                    v = bx.coord(int(rest % std::size_t(bx.n)));
                    rest /= std::size_t(bx.n);
                }
                x[k * D + std::size_t(b)] = b == a ? ax.lo : v;
                x[(m + k) * D + std::size_t(b)] = b == a ? ax.hi : v;
            }
        }
        rho.evaluate(2 * m, D, x.data(), r.data(), nullptr);
        SeamJump s;
        s.axis = a;
        for (std::size_t k = 0; k < m; ++k) {
            s.jump = std::max(s.jump, std::abs(r[k] - r[m + k]));
            s.top = std::max({s.top, std::abs(r[k]), std::abs(r[m + k])});
        }
        if (s.jump > relative * s.top) out.push_back(s);
    }
    return out;
}

template std::vector<SeamJump> seam_jumps<2>(const Grid<2>&, const Density&, double);
template std::vector<SeamJump> seam_jumps<3>(const Grid<3>&, const Density&, double);

}  // namespace otmesh
