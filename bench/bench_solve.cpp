// otmesh-bench: time the C++ Monge-Ampere solver on the built-in ring and blow-up densities.
//
//   otmesh-bench [--density ring|blowup|both] [--n 65,129,...] [--repeat R] [--rtol 1e-10]
//
// Prints one line per (density, n): Newton steps on the finest grid, FGMRES iterations (all
// grids), median wall seconds over R repeats, seconds per node and the final max |F|.
// The Python script bench/bench_core.py adds the DCT Poisson work unit to these figures.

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

int main(int argc, char** argv) {
    std::string which = "both";
    std::vector<int> ns = {65, 129, 257, 513, 1025, 2049};
    int repeat = 3;
    NewtonOptions opt;
    bool verbose = false;
    for (int a = 1; a < argc; ++a) {
        auto arg = [&](const char* name) { return std::strcmp(argv[a], name) == 0 && a + 1 < argc; };
        if (arg("--density")) which = argv[++a];
        else if (arg("--n")) ns = parse_list(argv[++a]);
        else if (arg("--repeat")) repeat = std::atoi(argv[++a]);
        else if (arg("--rtol")) opt.rtol = std::atof(argv[++a]);
        else if (arg("--pre")) opt.multigrid.pre_smooth = std::atoi(argv[++a]);
        else if (arg("--post")) opt.multigrid.post_smooth = std::atoi(argv[++a]);
        else if (arg("--cycle")) opt.multigrid.cycle = std::atoi(argv[++a]);
        else if (arg("--coarsest")) opt.coarsest_cells = std::atoi(argv[++a]);
        else if (arg("--coarse-rtol")) opt.coarse_rtol = std::atof(argv[++a]);
        else if (std::strcmp(argv[a], "--no-nested") == 0) opt.nested = false;
        else if (std::strcmp(argv[a], "--verbose") == 0) verbose = true;
        else if (std::strcmp(argv[a], "--help") == 0) {
            std::printf("usage: otmesh-bench [--density ring|blowup|both] [--n 65,129] [--repeat R]\n"
                        "                    [--rtol T] [--pre K] [--post K] [--cycle 1|2]\n"
                        "                    [--coarsest C] [--coarse-rtol T] [--no-nested] [--verbose]\n");
            return 0;
        } else {
            std::fprintf(stderr, "otmesh-bench: unknown argument %s (try --help)\n", argv[a]);
            return 2;
        }
    }
    std::vector<std::pair<std::string, RingDensity>> cases;
    if (which == "ring" || which == "both") cases.push_back({"ring", RingDensity(10, 200, 0.25, 0, 0)});
    if (which == "blowup" || which == "both") cases.push_back({"blowup", RingDensity(50, 100, 0.0, 0, 0)});
    std::printf("%-7s %6s %7s %7s %10s %12s %10s %s\n", "density", "n", "newton", "krylov", "seconds",
                "s_per_node", "residual", "status");
    for (auto& [name, rho] : cases) {
        for (int n : ns) {
            const Grid g(Axis(n, -0.5, 0.5, Boundary::Neumann), Axis(n, -0.5, 0.5, Boundary::Neumann));
            std::vector<double> times;
            MongeAmpereResult r;
            for (int k = 0; k < repeat; ++k) {
                const auto t0 = std::chrono::steady_clock::now();
                r = solve_monge_ampere(g, rho, opt);
                times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            }
            std::sort(times.begin(), times.end());
            const double med = times[times.size() / 2];
            std::printf("%-7s %6d %7d %7d %10.4f %12.3e %10.2e %s\n", name.c_str(), n, r.iterations,
                        r.krylov_iterations, med, med / (double(n) * n), r.residual,
                        to_string(r.status).c_str());
            if (verbose)
                for (const auto& L : r.levels)
                    std::printf("    level %5dx%-5d newton %3d krylov %4d cont %3d res %.2e %.4fs%s\n", L.nx,
                                L.ny, L.newton_iterations, L.krylov_iterations, L.continuation_steps,
                                L.residual, L.seconds, L.skipped ? " skipped" : "");
            std::fflush(stdout);
        }
    }
    return 0;
}
