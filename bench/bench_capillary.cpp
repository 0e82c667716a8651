// Cost of the capillary coupling in a DEM step (MODEL.md §2: "adds under 20 % to a DEM step
// for a particle population that touches the surface"). The same steps are timed without the
// coupling hook and with it, for each surface mode (capillary force only, as in the drying
// runs; the flat surface z = 0, alpha on the paper's grid dx = 2 r), on two scenes of table-2
// particles:
//   raft:    a square lattice in contact (overlap 0.05 r, heights scattered over +-0.4 r),
//            every particle pierced by the surface: the worst case;
//   cluster: a cubic block of 16^3 particles in contact (simple cubic, overlap 0.05 r) that
//            the surface cuts through its middle: one layer touches the surface, every
//            particle is evaluated;
//   wet:     the same cluster with the wet/dry cohesion rule on (alpha sampled at every
//            contact point), as the DEM steps of a drying run are.
// Counter "in_surface" gives the number of particles the surface acts on. On a shared machine
// take the minimum over repetitions: --benchmark_repetitions=7 (docs/BENCHMARKS.md).
#include "coupling/particle_surface_coupling.hpp"
#include "fluid/plic.hpp"
#include "particles/dem.hpp"
#include "validation/dem_scenarios.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <random>

namespace {

using namespace granula;

constexpr double r = kTableTwoRadius;

struct Scene {
    std::unique_ptr<Dem> dem;
    Grid grid;
    std::vector<double> alpha;
};

// The liquid fraction of the flat surface z = 0 over the particles' extent.
void flatAlpha(Scene& s) {
    const auto& x = s.dem->particles().position;
    Vec3 lo = x.front(), hi = x.front();
    for (const auto& p : x)
        for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
    Grid& g = s.grid;
    g.dx = 2 * r;
    g.origin = lo - Vec3(2 * g.dx, 2 * g.dx, 2 * g.dx);
    g.nx = int(std::ceil((hi.x - g.origin.x) / g.dx)) + 2;
    g.ny = int(std::ceil((hi.y - g.origin.y) / g.dx)) + 2;
    g.nz = int(std::ceil((hi.z - g.origin.z) / g.dx)) + 2;
    s.alpha.resize(g.cells());
    const InterfacePlane plane{{0, 0, 1}, 0.0};
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i)
                s.alpha[g.index(i, j, k)] =
                    cutVolumeFraction(plane, g.origin + g.dx * Vec3(i, j, k), g.dx);
}

const Scene& raft() {
    static const Scene made = [] {
        Scene f;
        Particles p;
        std::mt19937_64 rng(11);
        std::uniform_real_distribution<double> u(-0.4, 0.4);
        const double a = 1.95 * r;
        const int side = 64; // 4096 particles
        for (int j = 0; j < side; ++j)
            for (int i = 0; i < side; ++i) p.add({i * a, j * a, u(rng) * r}, {}, r, 2000);
        const Material m = tableTwoMaterial();
        f.dem = std::make_unique<Dem>(std::move(p), m, std::vector<Wall>{}, 0.2 * m.rayleighTime(r),
                                      0.2 * r);
        flatAlpha(f);
        return f;
    }();
    return made;
}

const Scene& cluster() {
    static const Scene made = [] {
        Scene f;
        Particles p;
        std::mt19937_64 rng(5);
        std::uniform_real_distribution<double> u(-0.02, 0.02);
        const double a = 1.95 * r;
        const int side = 16; // 4096 particles, 6 contacts each inside
        for (int k = 0; k < side; ++k)
            for (int j = 0; j < side; ++j)
                for (int i = 0; i < side; ++i)
                    p.add(Vec3(i * a, j * a, (k - side / 2 + 0.3) * a) +
                              r * Vec3(u(rng), u(rng), u(rng)),
                          {}, r, 2000);
        const Material m = tableTwoMaterial();
        f.dem = std::make_unique<Dem>(std::move(p), m, std::vector<Wall>{}, 0.2 * m.rayleighTime(r),
                                      0.2 * r);
        flatAlpha(f);
        return f;
    }();
    return made;
}

double contactsPerParticle(Dem& dem) {
    dem.recordNextForces();
    dem.computeForces();
    return 2.0 * double(dem.diagnostics().contacts) / double(dem.particles().size());
}

// range(0): scene (0 raft, 1 cluster, 2 wet cluster); range(1): -1 no coupling, -2 a hook that
// does nothing (what the hook itself costs the DEM step), else the SurfaceMode; range(2):
// threads.
void DemStepWithCapillary(benchmark::State& state) {
    const Scene& f = state.range(0) == 0 ? raft() : cluster();
    Dem dem = *f.dem;
    if (state.range(0) == 2) dem.setLiquidFraction({&f.grid, &f.alpha});
    const int mode = int(state.range(1));
    omp_set_num_threads(int(state.range(2)));
    CouplingParams c;
    // A tiny sigma keeps the configuration as it is while timing (the full force would throw
    // the particles about within a few hundred steps); the work per particle is the same.
    c.law = CapillaryLawParams::from(1e-9, std::numbers::pi / 3);
    Surface s = PlaneSurface{{0, 0, 0}, {0, 0, 1}};
    if (mode == int(SurfaceMode::AlphaGradient)) {
        AlphaGradientSurface a;
        a.update(f.grid, f.alpha);
        s = std::move(a);
    } else if (mode == int(SurfaceMode::Plic)) {
        PlicSurface p;
        p.update(f.grid, f.alpha);
        s = std::move(p);
    }
    ParticleSurfaceCoupling coupling(c, std::move(s));
    if (mode >= 0) dem.couplingForces = [&](double, Particles& q) { coupling.apply(q); };
    if (mode == -2) dem.couplingForces = [](double, Particles&) {};
    for (auto _ : state) dem.step();
    long inSurface = 0;
    for (std::size_t i = 0; i < dem.particles().size(); ++i) {
        const SurfaceSample q = coupling.sample(dem.particles().position[i], r);
        inSurface += q.surface && std::abs(q.h) < r;
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(dem.particles().size()));
    state.counters["in_surface"] = double(inSurface);
    state.counters["contacts_per_particle"] = contactsPerParticle(dem);
    static const char* scenes[] = {"raft, ", "cluster, ", "wet cluster, "};
    state.SetLabel(std::string(scenes[state.range(0)]) +
                   (mode == -1   ? "no coupling"
                    : mode == -2 ? "empty hook"
                                 : surfaceModeName(SurfaceMode(mode))));
}
BENCHMARK(DemStepWithCapillary)
    ->ArgsProduct({{0, 1, 2}, {-1, -2, 0, 1, 2}, {1}})
    ->Iterations(1000) // the same steps for every variant: the packing evolves alike
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// The drag's part of the coupling as a drying run with drag on evaluates it at every DEM
// sub-step: every particle of the cluster samples a cell-centred fluid velocity with the
// liquid-weighted transfer stencil (grid_transfer.hpp). range(0): 0 capillary force only
// (the baseline), 1 with the drag.
void DragCoupling(benchmark::State& state) {
    const Scene& f = cluster();
    Particles p = f.dem->particles();
    std::vector<Vec3> u(f.grid.cells());
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> d(-0.01, 0.01);
    for (auto& v : u) v = {d(rng), d(rng), d(rng)};
    omp_set_num_threads(1);
    CouplingParams c;
    c.law = CapillaryLawParams::from(1e-9, std::numbers::pi / 3);
    c.drag = state.range(0) == 1;
    c.liquidViscosity = 1e-3, c.gasViscosity = 2.4e-5;
    AlphaGradientSurface a;
    a.update(f.grid, f.alpha);
    ParticleSurfaceCoupling coupling(c, std::move(a));
    coupling.setFluidVelocity(f.grid, u, &f.alpha);
    DragSplit split;
    for (auto _ : state) {
        coupling.apply(p, &split);
        benchmark::DoNotOptimize(split.fluidVelocity.data());
    }
    omp_set_num_threads(omp_get_num_procs()); // the next benchmark's default
    state.SetItemsProcessed(state.iterations() * std::int64_t(p.size()));
    state.SetLabel(c.drag ? "capillary and drag" : "capillary only");
}
BENCHMARK(DragCoupling)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

} // namespace
