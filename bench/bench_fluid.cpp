// Fluid step throughput on the static-drop case (the paper's box, 30^3 and 60^3, η_l = 0.1
// Pa·s, σ = 70.7 mN/m), in cell-steps per second ("items_per_second"). The whole case runs side
// by side with OpenFOAM's interFoam in bench/run_fluid_vs_interfoam.sh.
#include "fluid/fluid_solver.hpp"
#include "fluid/multigrid_cg.hpp"
#include "fluid/struct_solver.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace {

using namespace granula;

void BM_FluidStaticDropStep(benchmark::State& state) {
    const int n = int(state.range(0));
    Grid g;
    g.nx = g.ny = g.nz = n;
    g.dx = 1e-3 / n;
    FluidProperties p;
    p.surfaceTension = 0.0707;
    FluidSolver s(g, p, FluidOptions{});
    s.setSphere({5e-4, 5e-4, 5e-4}, 2.5e-4);
    // Past the first transient, as in the middle of a run.
    for (int i = 0; i < 5; ++i) s.step(s.stableTimeStep());
    for (auto _ : state) s.step(s.stableTimeStep());
    state.SetItemsProcessed(state.iterations() * int64_t(g.cells()));
}

BENCHMARK(BM_FluidStaticDropStep)->Arg(30)->Arg(60)->Unit(benchmark::kMillisecond);

// The pressure solve alone, to the fluid step's tolerance 10⁻¹⁰, on the system of a drying
// drop at 30³: a wrinkled drop (radius 7.5 cells ± 20 %) of density 1000 in gas of 0.83, the
// face coefficient Δt/ρ_f, cell 0 pinned; a random divergence. Arg 0: hypre's PFMG-CG
// (StructSolver), 1: granula's aggregation multigrid CG (MultigridCg). Counters: iterations.
void PressureSolve(benchmark::State& state) {
    const int n = 30;
    const std::size_t N = std::size_t(n) * n * n;
    auto idx = [&](int i, int j, int k) { return i + std::size_t(n) * (j + std::size_t(n) * k); };
    std::vector<double> rho(N);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const double x = i + 0.5 - 15, y = j + 0.5 - 15, z = k + 0.5 - 15;
                const double r = std::sqrt(x * x + y * y + z * z);
                const double theta = std::acos(r > 0 ? z / r : 1.0), phi = std::atan2(y, x);
                const double R = 7.5 * (1 + 0.2 * std::sin(5 * theta) * std::cos(3 * phi));
                rho[idx(i, j, k)] = r < R ? 1000.0 : 0.83;
            }
    StencilSystem A;
    A.resize(N);
    const double dt = 5e-6;
    double betaMax = 0;
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const int I[3] = {i, j, k};
                for (int d = 0; d < 3; ++d) {
                    if (I[d] + 1 >= n) continue;
                    int J[3] = {i, j, k};
                    ++J[d];
                    const std::size_t c = idx(i, j, k), m = idx(J[0], J[1], J[2]);
                    const double beta = dt / (0.5 * (rho[c] + rho[m]));
                    A.off[2 * d + 1][c] = beta, A.off[2 * d][m] = beta;
                    A.diag[c] += beta, A.diag[m] += beta;
                    betaMax = std::max(betaMax, beta);
                }
            }
    A.diag[0] += betaMax;
    std::mt19937 rng(1);
    std::normal_distribution<double> normal;
    std::vector<double> b(N), x(N);
    double mean = 0;
    for (double& v : b) mean += (v = normal(rng));
    for (double& v : b) v -= mean / double(N);
    StructSolver pfmg(n, n, n, {false, false, false});
    MultigridCg aggregation(n, n, n, {false, false, false});
    SolveStats st;
    for (auto _ : state) {
        std::fill(x.begin(), x.end(), 0.0);
        st = state.range(0) == 0 ? pfmg.solve(A, b, x, 1e-10) : aggregation.solve(A, b, x, 1e-10);
        benchmark::DoNotOptimize(x.data());
    }
    state.counters["iterations"] = st.iterations;
}

BENCHMARK(PressureSolve)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

} // namespace
