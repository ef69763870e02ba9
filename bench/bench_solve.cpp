// otmesh-bench: time the C++ Monge-Ampere solver on the built-in ring and blow-up densities.
//
//   otmesh-bench [--dim 2|3] [--density ring|blowup|both] [--n 65,129,...] [--repeat R] [--rtol 1e-10]
//
// Prints one line per (density, n): Newton steps on the finest grid, FGMRES iterations (all
// grids), median wall seconds over R repeats, seconds per node and the final max |F|, on the
// square or cube [-1/2, 1/2]^dim with Neumann conditions. The Python script bench/bench_core.py
// adds the DCT Poisson work unit to these figures.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "otmesh/density.hpp"
#include "otmesh/grid.hpp"
#include "otmesh/monge_ampere.hpp"

using namespace otmesh;

static std::vector<int> parse_list(const char* s) {
    std::vector<int> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ',')) out.push_back(std::atoi(item.c_str()));
    return out;
}

template <int D>
static void run(const std::vector<std::pair<std::string, std::vector<double>>>& cases, const std::vector<int>& ns,
                int repeat, const NewtonOptions& opt, bool verbose) {
    for (const auto& [name, p] : cases) {
        const RingDensity rho(p[0], p[1], p[2], std::vector<double>(D, 0.0));
        for (int n : ns) {
            std::array<Axis, D> axes;
            for (auto& a : axes) a = Axis(n, -0.5, 0.5, Boundary::Neumann);
            const Grid<D> g(axes);
            std::vector<double> times;
            MongeAmpereResult<D> r;
            for (int k = 0; k < repeat; ++k) {
                const auto t0 = std::chrono::steady_clock::now();
                r = solve_monge_ampere<D>(g, rho, opt);
                times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            }
            std::sort(times.begin(), times.end());
            const double med = times[times.size() / 2];
            std::printf("%-7s %2d %6d %7d %7d %10.4f %12.3e %10.2e %s\n", name.c_str(), D, n, r.iterations,
                        r.krylov_iterations, med, med / double(g.size()), r.residual, to_string(r.status).c_str());
            if (verbose)
                for (const auto& L : r.levels) {
                    std::string nodes;
                    for (int v : L.nodes) nodes += (nodes.empty() ? "" : "x") + std::to_string(v);
                    std::printf("    level %-15s newton %3d krylov %4d cont %3d res %.2e %.4fs%s\n", nodes.c_str(),
                                L.newton_iterations, L.krylov_iterations, L.continuation_steps, L.residual, L.seconds,
                                L.skipped ? " skipped" : "");
                }
            if (verbose) {
                std::printf("    repeats (s):");
                for (double t : times) std::printf(" %.3f", t);
                std::printf("\n    finest-grid history:");
                for (double h : r.history) std::printf(" %.2e", h);
                std::printf("\n");
            }
            std::fflush(stdout);
        }
    }
}

int main(int argc, char** argv) {
    std::string which = "both";
    std::vector<int> ns;
    int repeat = 3, dim = 2;
    NewtonOptions opt;
    bool verbose = false;
    for (int a = 1; a < argc; ++a) {
        auto arg = [&](const char* name) { return std::strcmp(argv[a], name) == 0 && a + 1 < argc; };
        if (arg("--density"))
            which = argv[++a];
        else if (arg("--dim"))
            dim = std::atoi(argv[++a]);
        else if (arg("--n"))
            ns = parse_list(argv[++a]);
        else if (arg("--repeat"))
            repeat = std::atoi(argv[++a]);
        else if (arg("--rtol"))
            opt.rtol = std::atof(argv[++a]);
        else if (arg("--pre"))
            opt.multigrid.pre_smooth = std::atoi(argv[++a]);
        else if (arg("--post"))
            opt.multigrid.post_smooth = std::atoi(argv[++a]);
        else if (arg("--cycle"))
            opt.multigrid.cycle = std::atoi(argv[++a]);
        else if (arg("--restart"))
            opt.krylov.restart = std::atoi(argv[++a]);
        else if (arg("--coarsest"))
            opt.coarsest_cells = std::atoi(argv[++a]);
        else if (arg("--ratio"))
            opt.nested_ratio = std::atof(argv[++a]);
        else if (arg("--reuse"))
            opt.reuse_preconditioner = std::atof(argv[++a]);
        else if (arg("--forcing"))
            opt.forcing_max = std::atof(argv[++a]);
        else if (arg("--coarse-rtol"))
            opt.coarse_rtol = std::atof(argv[++a]);
        else if (std::strcmp(argv[a], "--no-nested") == 0)
            opt.nested = false;
        else if (std::strcmp(argv[a], "--verbose") == 0)
            verbose = true;
        else if (std::strcmp(argv[a], "--help") == 0) {
            std::printf(
                "usage: otmesh-bench [--dim 2|3] [--density ring|blowup|both] [--n 65,129] [--repeat R]\n"
                "                    [--rtol T] [--pre K] [--post K] [--cycle 1|2] [--restart M]\n"
                "                    [--coarsest C] [--ratio R] [--coarse-rtol T] [--reuse R] [--forcing E]\n"
                "                    [--no-nested] [--verbose]\n");
            return 0;
        } else {
            std::fprintf(stderr, "otmesh-bench: unknown argument %s (try --help)\n", argv[a]);
            return 2;
        }
    }
    if (dim != 2 && dim != 3) {
        std::fprintf(stderr, "otmesh-bench: --dim must be 2 or 3\n");
        return 2;
    }
    if (ns.empty()) ns = dim == 2 ? std::vector<int>{65, 129, 257, 513, 1025, 2049} : std::vector<int>{33, 65, 129};
    std::vector<std::pair<std::string, std::vector<double>>> cases;
    if (which == "ring" || which == "both") cases.push_back({"ring", {10, 200, 0.25}});
    if (which == "blowup" || which == "both") cases.push_back({"blowup", {50, 100, 0.0}});
    std::printf("%-7s %2s %6s %7s %7s %10s %12s %10s %s\n", "density", "d", "n", "newton", "krylov", "seconds",
                "s_per_node", "residual", "status");
    if (dim == 2)
        run<2>(cases, ns, repeat, opt, verbose);
    else
        run<3>(cases, ns, repeat, opt, verbose);
    return 0;
}
