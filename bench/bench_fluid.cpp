// Fluid step throughput on the static-drop case (the paper's box, 30^3 and 60^3, η_l = 0.1
// Pa·s, σ = 70.7 mN/m), in cell-steps per second ("items_per_second"). The whole case runs side
// by side with OpenFOAM's interFoam in bench/run_fluid_vs_interfoam.sh.
#include "fluid/fluid_solver.hpp"
#include "fluid/jacobi_cg.hpp"
#include "fluid/multigrid_cg.hpp"
#include "fluid/red_black_cg.hpp"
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

// One viscous solve, to the fluid step's tolerance 10⁻⁶, on the system of the x-velocity at 30³
// in the base case's drop half dried: density 1000 and viscosity 0.1 Pa·s inside a sphere of
// 7.5 cells, 0.83 and 2.4·10⁻⁵ outside, Δt = 9 µs, walls (29 × 30 × 30 faces); the mass term
// ρΔx²/Δt, the couplings η of the faces between, mirror ghosts at the side walls. A random
// right-hand side of the mass term's scale; the start x = 0. Arg 0: the Jacobi CG (JacobiCg),
// 1: CG on the red-black Schur complement (RedBlackCg). Counters: iterations.
void ViscousSolve(benchmark::State& state) {
    const int n = 30, m0 = n - 1;
    const double dx = 1e-3 / n, dt = 9e-6;
    const std::size_t N = std::size_t(m0) * n * n;
    auto idx = [&](int i, int j, int k) { return i + std::size_t(m0) * (j + std::size_t(n) * k); };
    auto inside = [&](double x, double y, double z) {
        return (x - 15) * (x - 15) + (y - 15) * (y - 15) + (z - 15) * (z - 15) < 7.5 * 7.5;
    };
    // Face (i + 1, j, k) of the x-velocity sits at x = i + 1 in cell units.
    auto rho = [&](double x, double y, double z) { return inside(x, y, z) ? 1000.0 : 0.83; };
    auto eta = [&](double x, double y, double z) { return inside(x, y, z) ? 0.1 : 2.4e-5; };
    StencilSystem A;
    A.resize(N);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < m0; ++i) {
                const double x = i + 1, y = j + 0.5, z = k + 0.5;
                const std::size_t c = idx(i, j, k);
                A.diag[c] += rho(x, y, z) * dx * dx / dt;
                const int I[3] = {i, j, k}, len[3] = {m0, n, n};
                for (int d = 0; d < 3; ++d) {
                    double p[3] = {x, y, z};
                    p[d] += 0.5; // between this face and the next along d
                    const double a = (d == 0 ? 2 : 1) * eta(p[0], p[1], p[2]);
                    if (I[d] + 1 < len[d]) {
                        int J[3] = {i, j, k};
                        ++J[d];
                        const std::size_t nb = idx(J[0], J[1], J[2]);
                        A.off[2 * d + 1][c] = a, A.off[2 * d][nb] = a;
                        A.diag[c] += a, A.diag[nb] += a;
                    } else {
                        A.diag[c] += 2 * a; // the wall: Dirichlet (x) or a mirror ghost
                    }
                    if (I[d] == 0) A.diag[c] += 2 * a;
                }
            }
    std::mt19937 rng(2);
    std::normal_distribution<double> normal;
    std::vector<double> b(N), x(N);
    for (std::size_t c = 0; c < N; ++c) b[c] = A.diag[c] * normal(rng);
    JacobiCg jacobi(m0, n, n, {false, false, false});
    RedBlackCg redBlack(m0, n, n, {false, false, false});
    SolveStats st;
    for (auto _ : state) {
        std::fill(x.begin(), x.end(), 0.0);
        st = state.range(0) == 0 ? jacobi.solve(A, b, x, 1e-6) : redBlack.solve(A, b, x, 1e-6);
        benchmark::DoNotOptimize(x.data());
    }
    state.counters["iterations"] = st.iterations;
}

BENCHMARK(ViscousSolve)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

} // namespace
