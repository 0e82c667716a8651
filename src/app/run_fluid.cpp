// `simulation.type = "fluid"`: the two-phase flow alone (MODEL.md §3), a drop in a box, with
// the evaporation sink of eq. 12 optional.
#include "app/case_types.hpp"
#include "core/error.hpp"
#include "evaporation/vapour.hpp"
#include "fluid/blow_up_place.hpp"
#include "fluid/fluid_case.hpp"
#include "io/history.hpp"
#include "io/progress.hpp"
#include "io/vtk.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace granula {

void declareFluidCase(Schema& s) {
    declareFluidKeys(s);
}

void infoFluidCase(const Case& c) {
    const Grid g = readFluidGrid(c);
    const FluidProperties p = readFluidProperties(c);
    double T = 0;
    const EvaporationParams e = readEvaporation(c, &T);
    const double R = 0.5 * c.real("drop.diameter");
    const double dtCap = c.real("solver.capillary_factor") * capillaryTimeStep(p, g.dx);
    fmt::print("\nderived:\n");
    fmt::print("  grid                     {} x {} x {} cells of {:.4g} m ({} cells)\n", g.nx, g.ny,
               g.nz, g.dx, g.cells());
    fmt::print("  drop radius              {:.4g} m = {:.2f} cells\n", R, R / g.dx);
    fmt::print("  capillary time step      {:.4e} s  (sqrt(rho_bar dx^3 / (2 pi sigma)))\n", dtCap);
    if (p.surfaceTension > 0 && R > 0) {
        fmt::print("  visco-capillary time     {:.4e} s  (eta_l R / sigma)\n",
                   p.liquidViscosity * R / p.surfaceTension);
        fmt::print("  Laplace jump 2 sigma/R   {:.4g} Pa\n", 2 * p.surfaceTension / R);
    }
    fmt::print("  steps to end time        ~{:.0f} (capillary limit)\n",
               std::ceil(c.real("simulation.end_time") / dtCap));
    fmt::print("  c_f                      {:.4g} kg/m^3{}\n", e.surfaceVapour,
               c.has("evaporation.surface_vapour_density")
                   ? " (given)"
                   : fmt::format(" (saturated water vapour at {:.2f} K, {:.4g} Pa, ideal gas)", T,
                                 waterSaturationPressure(T)));
    if (e.surfaceVapour > e.ambientVapour && R > 0)
        fmt::print("  drying time (d2-law)     {:.4g} s  (R0^2 rho_l / (2 D (c_f - c_inf))){}\n",
                   R * R / -e.d2Slope(),
                   c.boolean("evaporation.enabled") ? "" : ", evaporation off");
    fmt::print("  memory                   ~{:.1f} MiB\n", double(g.cells()) * 8 * 40 / 1048576.0);
}

int runFluidCase(const Case& c, const RunOptions& o) {
    FluidSetup setup = buildFluid(c);
    FluidSolver& s = *setup.solver;
    const Grid& g = s.grid();
    const double endTime = c.real("simulation.end_time");
    const double outEvery = c.real("output.interval");
    const double histEvery = c.real("output.history_interval");
    const bool vtk = c.boolean("output.vtk");
    const double maxDt = c.has("solver.max_time_step") ? c.real("solver.max_time_step") : INFINITY;
    std::filesystem::create_directories(o.outputDir);
    HistoryCsv history(o.outputDir / "history.csv",
                       {"time", "liquid_volume", "kinetic_energy", "max_speed", "interface_area",
                        "dt", "pressure_iterations", "evaporated_volume"});
    // The momentum budget (output.momentum_budget): the fluid's terms of a drying run's budget,
    // summed from the start, one row per history row.
    std::optional<HistoryCsv> budget;
    if (s.options().momentumBudget) {
        std::vector<std::string> cols = {"time"};
        for (std::string& col : fluidBudgetColumns()) cols.push_back(std::move(col));
        budget.emplace(o.outputDir / "momentum_budget.csv", cols);
    }
    const Vec3 momentumAtStart = s.momentum();
    PvdSeries pvd(o.outputDir / "fluid.pvd");
    int snapshot = 0;
    auto writeFields = [&](const std::filesystem::path& file) {
        const std::vector<Vec3> u = s.cellVelocity();
        CellData d;
        d.scalars = {{"alpha", &s.alpha()}, {"p", &s.pressure()}, {"kappa", &s.curvature()}};
        d.vectors = {{"u", &u}};
        writeGridVti(file, g, d);
    };
    auto snap = [&]() {
        if (!vtk) return;
        // In vtk/ beside the run's other files, as the drying run keeps its snapshots.
        std::filesystem::create_directories(o.outputDir / "vtk");
        const std::string name = fmt::format("vtk/fluid_{:05d}.vti", snapshot++);
        writeFields(o.outputDir / name);
        pvd.add(s.time(), name);
    };
    fmt::print("fluid: {} x {} x {} cells, dx = {:.4g} m, liquid volume {:.6e} m^3\n", g.nx, g.ny,
               g.nz, g.dx, s.liquidVolume());
    if (setup.evaporation)
        fmt::print("evaporation: D = {:.4g} m^2/s, c_f = {:.4g} kg/m^3, c_inf = {:.4g} kg/m^3, "
                   "dR^2/dt = {:.4e} m^2/s\n",
                   setup.evap.diffusion, setup.evap.surfaceVapour, setup.evap.ambientVapour,
                   setup.evap.d2Slope());
    {
        const TimeStepLimits l = s.timeStepLimits();
        fmt::print("time step limits: capillary {:.4e} s, advective {:.4e} s (CFL {}), viscous: "
                   "implicit, none\n",
                   l.capillary, l.advective, s.options().cfl);
    }
    const double v0 = s.liquidVolume();
    double evaporated = 0;
    StepReport last;
    double lastDt = 0;
    auto record = [&]() {
        history.row({s.time(), s.liquidVolume(), s.kineticEnergy(), s.maxSpeed(), s.interfaceArea(),
                     lastDt, double(last.pressureIterations), evaporated});
        if (budget) {
            std::vector<double> row = {s.time()};
            appendFluidBudget(row, s.momentum() - momentumAtStart, s.momentumBudget());
            budget->row(row);
        }
    };
    record();
    snap();
    // The last state that passed the checks, written if the run blows up.
    std::vector<double> goodAlpha = s.alpha(), goodP = s.pressure();
    FaceVelocity goodU = s.faceVelocity();
    double goodTime = 0;
    long goodSteps = 0;
    Progress progress(endTime);
    double nextOut = outEvery, nextHist = histEvery;
    while (s.time() < endTime * (1 - 1e-12)) {
        const TimeStepLimits lim = s.timeStepLimits();
        double dt = std::min({lim.stable(), maxDt, endTime - s.time()});
        if (setup.evaporation) {
            const auto ev = applyEvaporation(g, s.alphaMutable(), s.curvature(), s.hasCurvature(),
                                             setup.evap, dt);
            evaporated += ev.volumeRemoved;
            s.alphaChangedBeforeStep();
        }
        last = s.step(dt);
        lastDt = dt;
        const double umax = s.maxSpeed();
        // A step far beyond its stable limit shows as a non-finite or CFL > 1 velocity.
        if (!std::isfinite(umax) || umax * dt / g.dx > 1.0 || !std::isfinite(s.liquidVolume())) {
            // Where, from the state that blew up, before the last good one replaces it.
            const std::string place =
                !std::isfinite(umax) || umax * dt / g.dx > 1.0
                    ? fmt::format("max |u| = {:.3g} m/s (CFL {:.3g}) {}", umax, umax * dt / g.dx,
                                  describeFastestFace(s))
                    : "liquid volume is not finite: alpha " + describeNonFiniteAlpha(s);
            const std::filesystem::path file = o.outputDir / "last_good.vti";
            const long steps = s.steps();
            const double t = s.time();
            s.alphaMutable() = goodAlpha;
            s.faceVelocityMutable() = goodU;
            s.restoreState(goodTime, goodSteps, goodP);
            s.interfaceChanged();
            writeFields(file);
            throw SimulationError(fmt::format(
                "blow-up at step {} (t = {:.6e} s): {}; the state at the last good record (t "
                "= {:.6e} s) is in {}; try a smaller solver.capillary_factor or solver.cfl",
                steps, t, place, goodTime, file.string()));
        }
        const bool done = s.time() >= endTime * (1 - 1e-12);
        if (s.time() >= nextHist * (1 - 1e-9) || done) {
            record();
            goodAlpha = s.alpha(), goodP = s.pressure(), goodU = s.faceVelocity();
            goodTime = s.time(), goodSteps = s.steps();
            while (nextHist <= s.time() * (1 + 1e-12)) nextHist += histEvery;
        }
        if (s.time() >= nextOut * (1 - 1e-9) || done) {
            snap();
            while (nextOut <= s.time() * (1 + 1e-12)) nextOut += outEvery;
        }
        progress.update(
            s.time(),
            fmt::format("dt {:.3e} s ({})  Ca {:.2e}  p-its {}  V/V0-1 {:+.1e}", dt,
                        dt == lim.stable() ? lim.limitedBy() : "end/max",
                        s.properties().surfaceTension > 0
                            ? s.properties().liquidViscosity * umax / s.properties().surfaceTension
                            : 0.0,
                        last.pressureIterations, (s.liquidVolume() + evaporated) / v0 - 1),
            done);
    }
    progress.finish();
    const double wall = progress.elapsed();
    fmt::print("done: {} steps of {} cells in {} ({:.3g} cell-steps/s)\n", s.steps(), g.cells(),
               formatDuration(wall), double(s.steps()) * g.cells() / wall);
    fmt::print("final: liquid volume {:.6e} m^3 (V/V0 = {:.6f}), max |u| {:.3e} m/s, kinetic "
               "energy {:.3e} J\n",
               s.liquidVolume(), s.liquidVolume() / v0, s.maxSpeed(), s.kineticEnergy());
    fmt::print("output: {}\n", o.outputDir.string());
    return 0;
}

} // namespace granula
