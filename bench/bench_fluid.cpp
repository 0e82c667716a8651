// Fluid step throughput on the static-drop case (the paper's box, 30^3 and 60^3, η_l = 0.1
// Pa·s, σ = 70.7 mN/m), in cell-steps per second ("items_per_second"). The whole case runs side
// by side with OpenFOAM's interFoam in bench/run_fluid_vs_interfoam.sh.
#include "fluid/fluid_solver.hpp"

#include <benchmark/benchmark.h>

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

} // namespace
