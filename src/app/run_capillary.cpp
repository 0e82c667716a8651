// `simulation.type = "capillary"`: one particle at a fixed liquid surface (MODEL.md §2), the
// set-up of the paper's §3 validations as a case file. The surface is given analytically
// ([surface] shape, point/normal or centre/radius) and seen through `surface.mode`: directly,
// or through the liquid-fraction field of that shape on a grid ([grid]), by the paper's
// alpha-gradient estimator or by PLIC planes.
#include "app/case_types.hpp"
#include "coupling/coupling_case.hpp"
#include "fluid/plic.hpp"
#include "io/history.hpp"
#include "io/particle_output.hpp"
#include "particles/dem.hpp"
#include "validation/dem_scenarios.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <memory>
#include <numbers>

namespace granula {

void declareCapillaryCase(Schema& s) {
    declareCapillaryKeys(s);
    s.vector("particle.position", "m", "initial centre");
    s.vector("particle.velocity", "m/s", "initial velocity").defaultsTo(Vec3(0, 0, 0));
    s.real("particle.radius", "m", "radius").positive();
    s.real("particle.density", "kg/m^3", "density").positive();
    s.real("dem.time_step", "s", "time step (default: capillary time / 200)").positive().optional();
    s.real("grid.spacing", "m", "cell edge of the alpha field (alpha_gradient, plic)")
        .positive()
        .optional();
    s.vector("grid.min", "m", "lower corner of the alpha field").optional();
    s.vector("grid.max", "m", "upper corner of the alpha field").optional();
}

namespace {

double particleMass(const Case& c) {
    const double r = c.real("particle.radius");
    return c.real("particle.density") * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

// sqrt(m / (2 pi sigma)): 1/omega_0 of the capillary spring at equilibrium.
double capillaryTime(const Case& c) {
    return std::sqrt(particleMass(c) /
                     (2.0 * std::numbers::pi * c.real("capillary.surface_tension")));
}

double timeStep(const Case& c) {
    const double t0 = capillaryTime(c);
    if (!c.given("dem.time_step")) return t0 / 200.0;
    const double dt = c.real("dem.time_step");
    if (dt > 0.1 * t0)
        c.fail("dem.time_step", fmt::format("must resolve the capillary time sqrt(m/(2 pi "
                                            "sigma)) = {:.3e} s: at most a tenth of it",
                                            t0));
    return dt;
}

// Liquid fraction of a cell for the analytic shape: exact for a plane (PLIC cut volume),
// 8^3 sub-samples for a sphere.
double cellFraction(const Surface& shape, const Vec3& lo, double dx) {
    if (const auto* p = std::get_if<PlaneSurface>(&shape))
        return cutVolumeFraction({p->normal, dot(p->normal, p->point)}, lo, dx);
    const auto& s = std::get<SphereSurface>(shape);
    constexpr int n = 8;
    int inside = 0;
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                inside += s.sample(lo + (dx / n) * Vec3(i + 0.5, j + 0.5, k + 0.5), 1.0).h > 0;
    return double(inside) / (n * n * n);
}

struct FieldSurface {
    Grid grid;
    std::shared_ptr<std::vector<double>> alpha;
};

// The grid of a field mode's α.
Grid fieldGrid(const Case& c) {
    for (const char* k : {"grid.spacing", "grid.min", "grid.max"})
        if (!c.has(k)) c.fail(k, "needed when surface.mode is a field mode");
    Grid g;
    g.dx = c.real("grid.spacing");
    g.origin = c.vector("grid.min");
    const Vec3 ext = c.vector("grid.max") - g.origin;
    if (!(ext.x > 0 && ext.y > 0 && ext.z > 0)) c.fail("grid.max", "must lie above grid.min");
    g.nx = std::max(2, int(std::ceil(ext.x / g.dx)));
    g.ny = std::max(2, int(std::ceil(ext.y / g.dx)));
    g.nz = std::max(2, int(std::ceil(ext.z / g.dx)));
    if (g.cells() > 50000000) c.fail("grid.spacing", "gives more than 5e7 cells");
    return g;
}

FieldSurface fieldFromShape(const Case& c, const Surface& shape) {
    FieldSurface f;
    f.grid = fieldGrid(c);
    f.alpha = std::make_shared<std::vector<double>>(f.grid.cells());
    for (int k = 0; k < f.grid.nz; ++k)
        for (int j = 0; j < f.grid.ny; ++j)
            for (int i = 0; i < f.grid.nx; ++i)
                (*f.alpha)[f.grid.index(i, j, k)] =
                    cellFraction(shape, f.grid.origin + f.grid.dx * Vec3(i, j, k), f.grid.dx);
    return f;
}

} // namespace

void checkCapillaryCase(const Case& c) {
    timeStep(c);
    readAnalyticSurface(c);
    if (readSurfaceMode(c) != SurfaceMode::Analytic) fieldGrid(c);
}

void infoCapillaryCase(const Case& c) {
    const CouplingParams p = readCouplingParams(c);
    const double r = c.real("particle.radius"), m = particleMass(c);
    const double w = passageWork(p.law, r);
    fmt::print("\nderived:\n");
    fmt::print("  surface mode             {}\n", c.text("surface.mode"));
    fmt::print("  particle mass            {:.4e} kg\n", m);
    fmt::print("  capillary time           {:.4e} s  (sqrt(m / 2 pi sigma))\n", capillaryTime(c));
    fmt::print("  time step                {:.4e} s\n", timeStep(c));
    fmt::print("  equilibrium h_eq         {:.4e} m  (r cos Theta)\n", r * p.law.cosTheta);
    fmt::print("  passage work W           {:.4e} J  (integral of eq. 18; printed eq. 20: "
               "{:.4e} J)\n",
               w, paperPrintedPassageWork(p.law.surfaceTension, r, p.law.cosTheta));
    if (w < 0)
        fmt::print("  speed to cross           {:.4g} m/s  (slower particles are turned back)\n",
                   std::sqrt(-2.0 * w / m));
    fmt::print("  steps to end time        {:.0f}\n",
               std::ceil(c.real("simulation.end_time") / timeStep(c)));
}

int runCapillaryCase(const Case& c, const RunOptions& o) {
    // One particle: a parallel region would cost more than the whole step.
    omp_set_num_threads(1);
    const CouplingParams params = readCouplingParams(c);
    const SurfaceMode mode = readSurfaceMode(c);
    const Surface shape = readAnalyticSurface(c);
    FieldSurface field;
    Surface surface = shape;
    if (mode != SurfaceMode::Analytic) {
        field = fieldFromShape(c, shape);
        if (mode == SurfaceMode::AlphaGradient) {
            AlphaGradientSurface a = readAlphaGradientSurface(c);
            a.update(field.grid, *field.alpha);
            surface = std::move(a);
        } else {
            PlicSurface pl;
            pl.update(field.grid, *field.alpha);
            surface = std::move(pl);
        }
    }
    ParticleSurfaceCoupling coupling(params, std::move(surface));
    const double r = c.real("particle.radius"), dt = timeStep(c);
    Particles p;
    p.add(c.vector("particle.position"), c.vector("particle.velocity"), r,
          c.real("particle.density"));
    Material m = tableTwoMaterial();
    m.density = c.real("particle.density");
    Dem dem(std::move(p), m, {}, dt, r);
    dem.couplingForces = [&](double, Particles& q) { coupling.apply(q); };
    dem.computeForces();

    std::filesystem::create_directories(o.outputDir);
    HistoryCsv history(o.outputDir / "history.csv",
                       {"time", "x", "y", "z", "vx", "vy", "vz", "h_true", "h_c", "force_normal"});
    auto record = [&] {
        const Vec3 x = dem.particles().position[0], v = dem.particles().velocity[0];
        const SurfaceSample truth =
            std::visit([&](const auto& s) { return s.sample(x, r); }, shape);
        const SurfaceSample seen = coupling.sample(x, r);
        const Vec3 f = dem.particles().external[0];
        history.row({dem.time(), x.x, x.y, x.z, v.x, v.y, v.z, truth.h, seen.surface ? seen.h : NAN,
                     seen.surface ? dot(f, seen.normal) : 0.0});
    };
    record();
    ParticleSnapshots snaps(o.outputDir);
    const bool vtk = c.boolean("output.vtk");
    if (vtk) {
        dem.recordNextForces();
        dem.computeForces();
        snaps.write(dem, dem.diagnostics());
    }
    const double endTime = c.real("simulation.end_time"), every = c.real("output.history_interval");
    const double outEvery = c.real("output.interval");
    double next = every, nextOut = outEvery;
    const long steps = long(std::ceil(endTime / dt - 1e-9));
    while (dem.steps() < steps) {
        const bool out =
            vtk && ((dem.steps() + 1) * dt >= nextOut * (1 - 1e-12) || dem.steps() + 1 == steps);
        if (out) dem.recordNextForces();
        dem.step();
        if (out) {
            snaps.write(dem, dem.diagnostics());
            while (nextOut <= dem.time() * (1 + 1e-12)) nextOut += outEvery;
        }
        if (!std::isfinite(norm(dem.particles().position[0])))
            throw SimulationError(
                fmt::format("the particle position is not finite at step {}", dem.steps()));
        if (dem.time() >= next * (1 - 1e-12) || dem.steps() == steps) {
            record();
            while (next <= dem.time() * (1 + 1e-12)) next += every;
        }
    }
    const Vec3 x = dem.particles().position[0];
    const SurfaceSample truth = std::visit([&](const auto& s) { return s.sample(x, r); }, shape);
    fmt::print("done: {} steps; final h = {:.6e} m = {:.5f} r (h_eq = r cos Theta = {:.5f} r), "
               "speed {:.6g} m/s\n",
               dem.steps(), truth.h, truth.h / r, params.law.cosTheta,
               norm(dem.particles().velocity[0]));
    fmt::print("output: {}\n", (o.outputDir / "history.csv").string());
    return 0;
}

} // namespace granula
