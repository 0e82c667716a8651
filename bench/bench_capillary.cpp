// Cost of the capillary coupling in a DEM step (MODEL.md §2: "adds under 20 % to a DEM step
// for a particle population that touches the surface"). A raft of table-2 particles in
// contact (square lattice, overlap 0.05 r, heights scattered over +-0.4 r) straddles the plane
// z = 0, so every particle is pierced by the surface; the same steps are timed without the
// coupling hook and with it, for each surface mode (drag on, as the costlier setting).
// Counter "particles_in_surface" confirms the population.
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
constexpr int kSide = 64; // 4096 particles

struct Raft {
    std::unique_ptr<Dem> dem;
    Grid grid;
    std::vector<double> alpha;
};

const Raft& raft() {
    static const Raft made = [] {
        Raft f;
        Particles p;
        std::mt19937_64 rng(11);
        std::uniform_real_distribution<double> u(-0.4, 0.4);
        const double a = 1.95 * r;
        for (int j = 0; j < kSide; ++j)
            for (int i = 0; i < kSide; ++i) p.add({i * a, j * a, u(rng) * r}, {}, r, 2000);
        const Material m = tableTwoMaterial();
        f.dem = std::make_unique<Dem>(std::move(p), m, std::vector<Wall>{}, 0.2 * m.rayleighTime(r),
                                      0.2 * r);
        // The liquid fraction of the flat surface z = 0 on the paper's grid, dx = 2 r.
        f.grid.dx = 2 * r;
        f.grid.nx = f.grid.ny = int(std::ceil(kSide * a / f.grid.dx)) + 2;
        f.grid.nz = 8;
        f.grid.origin = Vec3(-f.grid.dx, -f.grid.dx, -4 * f.grid.dx);
        f.alpha.resize(f.grid.cells());
        const InterfacePlane plane{{0, 0, 1}, 0.0};
        for (int k = 0; k < f.grid.nz; ++k)
            for (int j = 0; j < f.grid.ny; ++j)
                for (int i = 0; i < f.grid.nx; ++i)
                    f.alpha[f.grid.index(i, j, k)] = cutVolumeFraction(
                        plane, f.grid.origin + f.grid.dx * Vec3(i, j, k), f.grid.dx);
        return f;
    }();
    return made;
}

// range(0): -1 no coupling, else the SurfaceMode; range(1): threads.
void DemStepWithCapillary(benchmark::State& state) {
    const Raft& f = raft();
    Dem dem = *f.dem;
    const int mode = int(state.range(0));
    omp_set_num_threads(int(state.range(1)));
    CouplingParams c;
    c.law = CapillaryLawParams::from(0.0707, std::numbers::pi / 3);
    c.drag = true;
    c.liquidViscosity = 0.1, c.gasViscosity = 2.4e-5;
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
    for (auto _ : state) dem.step();
    long inSurface = 0;
    for (std::size_t i = 0; i < dem.particles().size(); ++i) {
        const SurfaceSample q = coupling.sample(dem.particles().position[i], r);
        inSurface += q.surface && std::abs(q.h) < r;
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(dem.particles().size()));
    state.counters["particles_in_surface"] = double(inSurface);
    state.SetLabel(mode < 0 ? "no coupling" : surfaceModeName(SurfaceMode(mode)));
}
BENCHMARK(DemStepWithCapillary)
    ->ArgsProduct({{-1, 0, 1, 2}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

} // namespace
