// Fluid validation scenarios (see fluid_scenarios.hpp).
#include "validation/fluid_scenarios.hpp"

#include "io/progress.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

namespace granula {

double laplaceJump(const FluidSolver& s, const Vec3& centre, double radius) {
    const Grid& g = s.grid();
    double in = 0, out = 0;
    long nIn = 0, nOut = 0;
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const double r = norm(g.cellCentre(i, j, k) - centre);
                const double p = s.pressure()[g.index(i, j, k)];
                if (r < radius - 2 * g.dx) in += p, ++nIn;
                if (r > radius + 2 * g.dx) out += p, ++nOut;
            }
    return in / std::max(nIn, 1L) - out / std::max(nOut, 1L);
}

StaticDropResult runStaticDrop(const StaticDropConfig& c) {
    Grid g;
    g.nx = g.ny = g.nz = c.cells;
    g.dx = c.box / c.cells;
    g.origin = {0, 0, 0};
    FluidOptions opt;
    opt.pressureSolver = c.pressureSolver;
    FluidSolver s(g, c.fluid, opt);
    const Vec3 centre(0.5 * c.box, 0.5 * c.box, 0.5 * c.box);
    s.setSphere(centre, c.radius);
    const double v0 = s.liquidVolume();
    StaticDropResult r;
    r.laplaceExact = 2 * c.fluid.surfaceTension / c.radius;
    const auto start = std::chrono::steady_clock::now();
    const double every = c.endTime / c.samples;
    double next = every;
    Progress progress(c.endTime);
    while (s.time() < c.endTime * (1 - 1e-12)) {
        const double dt = std::min(s.stableTimeStep(), c.endTime - s.time());
        s.step(dt);
        progress.update(s.time(), fmt::format("{}^3, step {}", c.cells, s.steps()));
        r.volumeDrift = std::max(r.volumeDrift, std::abs(s.liquidVolume() / v0 - 1));
        if (s.time() >= next * (1 - 1e-9) || s.time() >= c.endTime * (1 - 1e-12)) {
            r.time.push_back(s.time());
            r.capillaryNumber.push_back(c.fluid.liquidViscosity * s.maxSpeed() /
                                        c.fluid.surfaceTension);
            r.laplaceError.push_back(laplaceJump(s, centre, c.radius) / r.laplaceExact - 1);
            while (next <= s.time() * (1 + 1e-12)) next += every;
        }
        r.dt = dt;
    }
    progress.finish();
    r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.steps = s.steps();
    r.cellStepsPerSecond = double(g.cells()) * r.steps / r.wallSeconds;
    r.laplaceMeasured = laplaceJump(s, centre, c.radius);
    return r;
}

} // namespace granula
