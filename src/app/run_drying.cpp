// `simulation.type = "drying"`: the coupled drying of one drop of suspension (MODEL.md §4),
// ending when the drop is dry; then its granule is measured (MODEL.md §5).
#include "analysis/granule_report.hpp"
#include "app/analyze.hpp"
#include "app/case_types.hpp"
#include "app/interrupt.hpp"
#include "coupling/coupling_case.hpp"
#include "coupling/drying_case.hpp"
#include "coupling/drying_stall.hpp"
#include "evaporation/vapour.hpp"
#include "fluid/blow_up_place.hpp"
#include "fluid/fluid_case.hpp"
#include "io/checkpoint.hpp"
#include "io/history.hpp"
#include "io/particle_output.hpp"
#include "io/plot.hpp"
#include "io/progress.hpp"
#include "io/vtk.hpp"
#include "particles/dem_case.hpp"
#include "particles/dem_checkpoint.hpp"
#include "particles/overlap_peak.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>

namespace granula {

void declareDryingCase(Schema& s) {
    declareDryingKeys(s);
}

void infoDryingCase(const Case& c) {
    infoFluidCase(c);
    const Material m = readMaterial(c);
    const double r = c.real("particles.radius");
    const auto sphere = dropSphere(c);

    const std::size_t n = caseParticleCount(c, sphere);
    const double dt = demTimeStep(c, m, r);
    const double tR = m.rayleighTime(r);
    EvaporationParams e = readEvaporation(c);
    const double speedup = c.real("evaporation.speedup");
    const double tDry = sphere.radius * sphere.radius / (-e.d2Slope() * speedup);
    fmt::print("  particles                {}  (solid fraction {:.4f} of the drop)\n", n,
               double(n) * std::pow(r / sphere.radius, 3));
    const double mass = m.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    fmt::print("  particle mass            {:.4e} kg each, {:.4e} kg in all\n", mass,
               mass * double(n));
    fmt::print("  Rayleigh time            {:.4e} s\n", tR);
    fmt::print("  DEM time step            {:.4e} s  ({:.3f} Rayleigh times)\n", dt, dt / tR);
    if (c.boolean("evaporation.enabled") && e.d2Slope() < 0)
        fmt::print("  drying time, speed-up {:g}  {:.4g} s, ~{:.3g} DEM steps\n", speedup, tDry,
                   tDry / dt);
}

// Cell-steps of the fluid plus particle-steps of the DEM, to the d²-law's drying time (or the
// end time), weighted by what each cost in the paper's study on one thread: 2.5 µs per cell
// and capillary-limited step (the run takes about twice those steps: the reaction's kick
// bound), 0.075 µs per particle-step with its coupling forces. Only the ratio matters: a run
// at 10 sigma0 weighs about 6 times one at sigma0/10.
double dryingWork(const Case& c) {
    const Material m = readMaterial(c);
    const double r = c.real("particles.radius");
    const auto sphere = dropSphere(c);
    const double particles = double(caseParticleCount(c, sphere));
    const double dtDem = demTimeStep(c, m, r);
    const EvaporationParams e = readEvaporation(c);
    double t = c.real("simulation.end_time");
    if (c.boolean("evaporation.enabled") && e.d2Slope() < 0)
        t = std::min(t, sphere.radius * sphere.radius /
                            (-e.d2Slope() * c.real("evaporation.speedup")));
    const Grid g = readFluidGrid(c);
    const FluidProperties p = readFluidProperties(c);
    const double dtFluid = p.surfaceTension > 0
                               ? c.real("solver.capillary_factor") * capillaryTimeStep(p, g.dx)
                               : 50 * dtDem;
    return 2.5 * double(g.cells()) * t / dtFluid + 0.075 * particles * t / dtDem;
}

int runDryingCase(const Case& c, const RunOptions& o) {
    DryingSetup b = buildDrying(c);
    DryingRun& run = *b.run;
    FluidSolver& fluid = run.fluid();
    Dem& dem = run.dem();
    const Grid& g = fluid.grid();
    const std::size_t n = dem.particles().size();
    fmt::print("drop: {:.4g} m in a {} x {} x {} grid; {} particles (solid fraction {:.4f}); DEM "
               "step {:.4e} s\n",
               2 * b.fluid.dropRadius, g.nx, g.ny, g.nz, n, b.dem.achievedSolidFraction, b.dem.dt);
    const double endTime = c.real("simulation.end_time");
    const double endLiquid = c.real("drying.end_liquid_fraction");
    const bool endWhenGranuleDry = c.boolean("drying.end_when_granule_dry");
    const bool endOnWalls = c.boolean("drying.end_when_liquid_on_walls");
    const double outEvery = c.real("output.interval");
    const double histEvery = c.real("output.history_interval");
    const bool vtk = c.boolean("output.vtk");
    // Stalled drying is judged over windows of the d²-law's drying time (none without it).
    DryingStallLimits stallLimits;
    double dryingTime = 0; // the d²-law's, the windows' unit
    {
        const EvaporationParams e = readEvaporation(c);
        const double speedup = c.real("evaporation.speedup");
        const double w = c.real("drying.stall_window"); // 0, or 0.01 to 10 (the schema)
        stallLimits.liquidLoss = c.real("drying.stall_liquid_loss");
        stallLimits.shrinkage = c.real("drying.stall_shrinkage");
        if (c.boolean("evaporation.enabled") && e.d2Slope() < 0 && w > 0) {
            const double r0 = b.fluid.dropRadius;
            dryingTime = r0 * r0 / (-e.d2Slope() * speedup);
            stallLimits.window = w * dryingTime;
            if (stallLimits.liquidLoss >= d2LawLeastLoss(w))
                fmt::print(stderr,
                           "warning: drying.stall_liquid_loss = {:g} is not below the {:.3g} of "
                           "its liquid that a drop drying by the d2-law loses over a window of "
                           "drying.stall_window = {:g} drying times at its start: a drying that "
                           "goes on may end as stalled\n",
                           stallLimits.liquidLoss, d2LawLeastLoss(w), w);
        }
    }
    DryingStall stall(stallLimits);
    // A dry granule (or one that only wall films still wet) is judged over shorter windows as
    // well. With no liquid on it only the flow still moves it, and the films a drop left on the
    // walls, flat as they are, dry slowly or not at all (MODEL.md eq. 12): the base case's
    // granule had dried at 0.37 s, its size settled by 0.41 s, and the stall window's end at
    // 0.62 s waited for 2 % of the liquid on a wall. The liquid is not judged there (a loss of
    // 0), only the granule.
    DryingStallLimits dryLimits;
    {
        const double w = c.real("drying.dry_granule_window"); // 0, or 0.01 to 10
        if (stall.enabled() && (endWhenGranuleDry || endOnWalls) && w > 0) {
            dryLimits.window = w * dryingTime;
            dryLimits.liquidLoss = 0;
            dryLimits.shrinkage = stallLimits.shrinkage;
            dryLimits.fitOnly = true;
        }
    }
    DryingStall dryCheck(dryLimits);
    auto stalled = [&] { return stall.stalled() || dryCheck.stalled(); };
    // Whether the granule is done (dry, or only wall films left) by the switches on now.
    auto granuleDone = [&](const DryingRun::Granule& g) {
        return granuleEnd(g.liquidAtGranule, g.share, run.liquidLeft(), run.liquidOnWalls(),
                          endLiquid, endWhenGranuleDry, endOnWalls);
    };

    ParticleSnapshots snaps(o.outputDir);
    PvdSeries fluidSeries(o.outputDir / "fluid.pvd");
    int fluidSnapshots = 0;
    const std::vector<std::string> columns = {"time",
                                              "liquid_left",
                                              "liquid_volume",
                                              "mean_distance",
                                              "particle_kinetic_energy",
                                              "contacts",
                                              "mean_coordination",
                                              "max_overlap_over_r",
                                              "fluid_dt",
                                              "substeps",
                                              "max_fluid_speed",
                                              "coupling_force_x",
                                              "coupling_force_y",
                                              "coupling_force_z",
                                              "liquid_centre_x",
                                              "liquid_centre_y",
                                              "liquid_centre_z",
                                              "particle_centre_x",
                                              "particle_centre_y",
                                              "particle_centre_z",
                                              "momentum_x",
                                              "momentum_y",
                                              "momentum_z",
                                              "fluid_steps",
                                              "dem_steps",
                                              "fluid_dt_stable",
                                              "granule_radius_of_gyration",
                                              "liquid_on_walls",
                                              "liquid_at_granule"};
    double nextOut = outEvery, nextHist = histEvery;
    const auto checkpointFile = o.outputDir / "checkpoint.bin";
    // Wall time of the whole run: a restart adds its own to what the checkpoint recorded.
    double wallBefore = 0;
    const auto sessionStart = std::chrono::steady_clock::now();
    auto wallSoFar = [&] {
        return wallBefore +
               std::chrono::duration<double>(std::chrono::steady_clock::now() - sessionStart)
                   .count();
    };
    if (o.restart) {
        const CheckpointReader r(checkpointFile);
        restoreDem(r, dem);
        fluid.alphaMutable() = r.read<double>("fluid.alpha");
        for (int d = 0; d < 3; ++d)
            fluid.faceVelocityMutable().c[d].data = r.read<double>("fluid.u" + std::to_string(d));
        fluid.volumeForce() = r.read<Vec3>("fluid.force");
        // Checkpoints written before the force carried its step length: none (as then).
        fluid.setVolumeForceDuration(
            r.has("fluid.force_duration") ? r.value<double>("fluid.force_duration") : 0.0);
        fluid.dragCoefficient() = r.read<double>("fluid.drag_coefficient");
        fluid.dragSource() = r.read<Vec3>("fluid.drag_source");
        // A checkpoint written without a lead holds none: the lead starts afresh there.
        if (r.has("coupling.lead_impulse"))
            run.leadImpulse() = r.read<Vec3>("coupling.lead_impulse");
        fluid.restoreState(r.value<double>("fluid.time"), r.value<long>("fluid.steps"),
                           r.read<double>("fluid.pressure"));
        fluid.interfaceChanged();
        // The last step's drag, settled in the next (absent from older checkpoints: then not).
        if (r.has("run.drag_duration"))
            run.restorePendingDrag(r.value<double>("run.drag_duration"),
                                   r.read<double>("run.drag_coefficient"),
                                   r.read<Vec3>("run.drag_felt"));
        run.setInitialLiquidVolume(r.value<double>("run.initial_volume"));
        nextOut = r.value<double>("run.next_output");
        nextHist = r.value<double>("run.next_history");
        // A restart that changes an interval takes the new schedule from here on: the next
        // multiple of the new interval, not the old schedule's next time. (Checkpoints that
        // did not record the intervals keep the old schedule.)
        const auto next = [&](double every) {
            return every * (std::floor(fluid.time() / every * (1 + 1e-12)) + 1);
        };
        if (r.has("run.output_interval") && r.value<double>("run.output_interval") != outEvery)
            nextOut = next(outEvery);
        // The history so far was written on the checkpoint's schedule: its rows are read by it.
        const double rowsEvery =
            r.has("run.history_interval") ? r.value<double>("run.history_interval") : histEvery;
        if (rowsEvery != histEvery) nextHist = next(histEvery);
        if (r.has("run.wall_seconds")) wallBefore = r.value<double>("run.wall_seconds");
        // Each check goes on from the state the checkpoint kept, or else from the history.
        auto restoreCheck = [&](DryingStall& judge, const char* key, const char* limitsNote) {
            const double t = fluid.time();
            const auto how =
                r.has(key) ? judge.restore(r.read<double>(key)) : DryingStall::Restored::No;
            if (how == DryingStall::Restored::No) {
                // An earlier version's checkpoint, the check off or another window: the last
                // check a run from the start made by now took the first history row at or after
                // its window's end. Where that row is not written yet, the check is still to
                // come, against the window before.
                const auto ends = judge.windowEndsUpTo(t);
                const double w = judge.limits().window;
                const auto file = o.outputDir / "history.csv";
                const bool pending = ends.size() > 1 && !historyRowIn(file, {"liquid_left"},
                                                                      ends.back(), t, rowsEvery);
                const auto row =
                    historyRowIn(file, {"liquid_left", "granule_radius_of_gyration"},
                                 pending ? ends[ends.size() - 2] : ends.back(), t, rowsEvery);
                // No history, or one of a version that did not record the granule's size (no
                // such column, or nan up to where a later version continued it): nothing to
                // go by. The first window end after the restart takes the reference.
                if (row && std::isfinite((*row)[1]) && std::isfinite((*row)[2]))
                    judge.restoreFromHistory(pending ? ends.back() : ends.back() + w, (*row)[0],
                                             (*row)[1], (*row)[2]);
                else
                    judge.restoreWithoutReference(ends.back() + w);
            } else if (how == DryingStall::Restored::NewLimits) {
                fmt::print("note: {}\n", limitsNote);
            }
            // A state without the window's fit (an earlier version's, or from the history):
            // the window's rows so far, from the history.
            if (!judge.hasFit()) {
                const auto rows =
                    historyColumnIn(o.outputDir / "history.csv", "granule_radius_of_gyration",
                                    judge.referenceTime(), t, rowsEvery);
                judge.restartFit(rows.time, rows.value);
            }
        };
        if (stall.enabled()) {
            restoreCheck(stall, "run.stall",
                         "the stall limits changed: the drying is judged by them at the next "
                         "check");
        }
        if (dryCheck.enabled())
            restoreCheck(dryCheck, "run.dry_check",
                         "drying.stall_shrinkage changed: the dry granule is judged by it at the "
                         "next short window's end");
        // A run that ended on its granule ends again at once only if the switches on now
        // still end it there (the state is the one it ended in).
        if (!granuleDone(run.granule()).any()) {
            stall.forgetGranuleEnd();
            dryCheck.forgetGranuleEnd();
        }
        fluidSnapshots = int(fluidSeries.resume(fluid.time()));
        snaps.resume(fluid.time());
        fmt::print("restarted from {} at t = {:.6e} s\n", checkpointFile.string(), fluid.time());
    }
    HistoryCsv history =
        o.restart ? HistoryCsv::resume(o.outputDir / "history.csv", columns, fluid.time())
                  : HistoryCsv(o.outputDir / "history.csv", columns);
    // The momentum budget, summed from the start of the run.
    std::optional<HistoryCsv> budget;
    if (fluid.options().momentumBudget) {
        std::vector<std::string> cols = {"time"};
        for (std::string& col : fluidBudgetColumns()) cols.push_back(std::move(col));
        for (const char* term :
             {"particles", "coupling", "centre_shift_evaporation", "centre_shift_flow"})
            appendBudgetColumns(cols, term);
        const auto file = o.outputDir / "momentum_budget.csv";
        budget.emplace(o.restart && std::filesystem::exists(file)
                           ? HistoryCsv::resume(file, cols, fluid.time())
                           : HistoryCsv(file, cols));
    }
    // The momentum budget's sums go on across a restart (kept in the checkpoint), as its rows do.
    Vec3 fluidMomentumAtStart = fluid.momentum();
    auto budgetTerms = [&] {
        const MomentumBudget& b = fluid.momentumBudget();
        const auto& pm = run.particleMomentum();
        return std::vector<Vec3>{fluidMomentumAtStart,
                                 b.outside,
                                 b.interface,
                                 b.advection,
                                 b.force,
                                 b.viscous,
                                 b.surface,
                                 b.pressure,
                                 pm.coupling,
                                 pm.change,
                                 pm.centreShiftEvaporation,
                                 pm.centreShiftFlow};
    };
    if (o.restart && budget) {
        const CheckpointReader r(checkpointFile);
        const auto v =
            r.has("budget.momentum") ? r.read<Vec3>("budget.momentum") : std::vector<Vec3>{};
        if (v.size() == 12) {
            fluidMomentumAtStart = v[0];
            fluid.restoreMomentumBudget({v[1], v[2], v[3], v[4], v[5], v[6], v[7]});
            run.restoreParticleMomentum({v[8], v[9], v[10], v[11]});
        } else {
            fmt::print("note: the checkpoint holds no momentum budget (it was off, or written by "
                       "an earlier version): the momentum budget starts at the restart\n");
        }
    }
    auto checkpoint = [&] {
        CheckpointWriter w(checkpointFile);
        saveDem(w, dem);
        w.write("fluid.alpha", fluid.alpha());
        for (int d = 0; d < 3; ++d)
            w.write("fluid.u" + std::to_string(d), fluid.faceVelocity().c[d].data);
        w.write("fluid.force", fluid.volumeForce());
        w.value("fluid.force_duration", fluid.volumeForceDuration());
        w.write("fluid.drag_coefficient", fluid.dragCoefficient());
        w.write("fluid.drag_source", fluid.dragSource());
        if (!run.leadImpulse().empty()) w.write("coupling.lead_impulse", run.leadImpulse());
        w.write("fluid.pressure", fluid.pressure());
        w.value("fluid.time", fluid.time());
        w.value("fluid.steps", fluid.steps());
        w.value("run.initial_volume", run.initialLiquidVolume());
        w.value("run.drag_duration", run.pendingDragDuration());
        w.write("run.drag_coefficient", run.pendingDragCoefficient());
        w.write("run.drag_felt", run.pendingDragFelt());
        w.value("run.next_output", nextOut);
        w.value("run.next_history", nextHist);
        w.value("run.output_interval", outEvery);
        w.value("run.history_interval", histEvery);
        w.value("run.wall_seconds", wallSoFar());
        if (stall.enabled()) w.write("run.stall", stall.state());
        if (dryCheck.enabled()) w.write("run.dry_check", dryCheck.state());
        if (budget) w.write("budget.momentum", budgetTerms());
        w.commit();
    };
    auto writeFluid = [&](const std::filesystem::path& file) {
        const std::vector<Vec3> u = fluid.cellVelocity();
        CellData d;
        d.scalars = {
            {"alpha", &fluid.alpha()}, {"p", &fluid.pressure()}, {"kappa", &fluid.curvature()}};
        d.vectors = {{"u", &u}, {"f_c", &fluid.volumeForce()}};
        writeGridVti(file, g, d);
    };
    DryingStepReport last;
    // `rowGranule`: the granule of this state, where the caller has it already.
    auto record = [&](bool snapshot, std::optional<DryingRun::Granule> rowGranule = {}) {
        const auto& d = dem.diagnostics();
        const Vec3 fc = run.lastCouplingForce();
        // Where the drop and its particles are, and the momentum of both together: a drop
        // with no outside force should stay put (docs/VALIDATION.md, "Coupled drying").
        const Particles& p = dem.particles();
        Vec3 pc, pm;
        for (std::size_t i = 0; i < p.size(); ++i)
            pc += p.position[i], pm += p.mass[i] * p.velocity[i];
        if (p.size()) pc = pc * (1.0 / double(p.size()));
        const Vec3 lc = fluid.liquidCentre(), m = fluid.momentum() + pm;
        const auto granule = rowGranule ? *rowGranule : run.granule();
        history.row({fluid.time(),
                     run.liquidLeft(),
                     fluid.liquidVolume(),
                     run.meanDistanceToCentre(),
                     dem.kineticEnergy(),
                     double(d.contacts),
                     n ? 2.0 * d.contacts / double(n) : 0.0,
                     d.maxOverlapOverRadius,
                     last.dt,
                     double(last.substeps),
                     fluid.maxSpeed(),
                     fc.x,
                     fc.y,
                     fc.z,
                     lc.x,
                     lc.y,
                     lc.z,
                     pc.x,
                     pc.y,
                     pc.z,
                     m.x,
                     m.y,
                     m.z,
                     double(fluid.steps()),
                     double(dem.steps()),
                     fluid.stableTimeStep(),
                     granule.radiusOfGyration,
                     run.liquidOnWalls(),
                     granule.liquidAtGranule});
        if (budget) {
            const auto& pb = run.particleMomentum();
            std::vector<double> row = {fluid.time()};
            appendFluidBudget(row, fluid.momentum() - fluidMomentumAtStart, fluid.momentumBudget());
            for (const Vec3& v :
                 {pb.change, pb.coupling, pb.centreShiftEvaporation, pb.centreShiftFlow})
                row.insert(row.end(), {v.x, v.y, v.z});
            budget->row(row);
        }
        if (snapshot && vtk) {
            snaps.write(dem, d);
            std::filesystem::create_directories(o.outputDir / "vtk"); // made by the particles' too
            const std::string name = fmt::format("vtk/fluid_{:05d}.vti", fluidSnapshots++);
            writeFluid(o.outputDir / name);
            fluidSeries.add(fluid.time(), name);
        }
    };
    // The last state that passed the checks, written if the run blows up.
    std::vector<Vec3> goodX = dem.particles().position, goodV = dem.particles().velocity;
    std::vector<double> goodAlpha = fluid.alpha();
    double goodTime = fluid.time();
    std::function<void(const std::string&)> blowUp;
    double speedAfterCheck = -1; // maxSpeed() after the last step, where check() ran
    auto check = [&]() {
        std::string what;
        const auto& p = dem.particles();
        for (std::size_t i = 0; i < n && what.empty(); ++i)
            if (!std::isfinite(norm2(p.position[i])) || !std::isfinite(norm2(p.velocity[i])))
                what = fmt::format("particle {} has a non-finite position or velocity", p.id[i]);
        if (what.empty() && dem.diagnostics().maxOverlapOverRadius > 1.0)
            what = describeOverlapBlowUp(dem.diagnostics().maxOverlapOverRadius,
                                         largestOverlap(p, dem.walls()), p, dem.walls());
        const double umax = fluid.maxSpeed();
        speedAfterCheck = umax;
        if (what.empty() && (!std::isfinite(umax) || umax * last.dt / g.dx > 1.0))
            what = fmt::format("fluid speed {:.3g} m/s (CFL {:.3g}) {}", umax,
                               umax * last.dt / g.dx, describeFastestFace(fluid));
        if (what.empty() && !std::isfinite(fluid.liquidVolume()))
            what = "liquid volume is not finite: alpha " + describeNonFiniteAlpha(fluid);
        if (what.empty()) {
            goodX = p.position, goodV = p.velocity, goodAlpha = fluid.alpha();
            goodTime = fluid.time();
            return;
        }
        blowUp(what);
    };
    blowUp = [&](const std::string& what) {
        // The failed step as it is, every field of it, then the last state that passed the
        // checks: the particles' positions and velocities, α and the curvature of that α (the
        // fluid's velocity and pressure are not kept from step to step, so not written).
        snaps.writeFile(o.outputDir / "blow_up.vtu", dem, dem.diagnostics());
        writeFluid(o.outputDir / "blow_up.vti");
        dem.particles().position = goodX, dem.particles().velocity = goodV;
        fluid.alphaMutable() = goodAlpha;
        fluid.interfaceChanged();
        snaps.writeFile(o.outputDir / "last_good.vtu", dem, ContactDiagnostics{});
        CellData good;
        good.scalars = {{"alpha", &fluid.alpha()}, {"kappa", &fluid.curvature()}};
        writeGridVti(o.outputDir / "last_good.vti", g, good);
        // A checkpoint is written every output.checkpoint_minutes: a run that blows up before
        // its first has none to go on from, and starts again.
        const bool checkpointed = std::filesystem::exists(o.outputDir / "checkpoint.bin");
        throw SimulationError(fmt::format(
            "blow-up at fluid step {} (t = {:.6e} s): {}; last good state (t = {:.6e} s) in "
            "{}/last_good.vtu and .vti, the failed step in blow_up.vtu and .vti; {} with a "
            "smaller step: granula run {}/case.toml {}--set solver.cfl=0.2 (or a smaller "
            "solver.capillary_factor, or dem.time_step for the particles)",
            fluid.steps(), fluid.time(), what, goodTime, o.outputDir.string(),
            checkpointed ? "go on from the last checkpoint"
                         : "no checkpoint was written yet: start again",
            o.outputDir.string(),
            checkpointed ? std::string("--restart ") : "-o " + o.outputDir.string() + " "));
    };

    if (!o.restart) {
        dem.recordNextForces();
        dem.computeForces();
        record(true);
        const double size = run.granule().radiusOfGyration;
        if (stall.enabled()) stall.check(0.0, run.liquidLeft(), size);
        if (dryCheck.enabled()) dryCheck.check(0.0, run.liquidLeft(), size);
    }
    installStopHandler();
    Progress progress(endTime);
    // How far the run is: to its end time or to dryness, whichever is nearer.
    auto doneFraction = [&] {
        return std::min(
            1.0, std::max(fluid.time() / endTime, (1.0 - run.liquidLeft()) / (1.0 - endLiquid)));
    };
    if (o.restart) progress.resumeAt(doneFraction());
    const double checkpointEvery = 60.0 * c.real("output.checkpoint_minutes");
    double lastCheckpoint = 0, lastWall = 0;
    long lastFluid = fluid.steps(), lastDem = dem.steps();
    const long demStepsBefore = dem.steps();
    auto dry = [&] { return run.liquidLeft() < endLiquid; };
    double lastLoss = 0.0; // liquid fraction the last step evaporated
    // A finished run that goes on (a later end time, the stall check off) is unfinished again
    // until it ends: its granule.json, which tells a sweep it is done, goes until then.
    if (o.restart && fluid.time() < endTime * (1 - 1e-12) && !dry() && !stalled() &&
        std::filesystem::remove(o.outputDir / "granule.json"))
        fmt::print("the run goes on: its granule.json is written again when it ends\n");
    while (fluid.time() < endTime * (1 - 1e-12) && !dry() && !stalled()) {
        const double toEvent = std::min({nextOut, nextHist, endTime}) - fluid.time();
        // Outputs land on their times; a step is never cut below a tenth of its stable size.
        // The fastest face is the one check() found after the last step (nothing moves the
        // fluid in between); the first step finds its own. A pass over the grid, once a step.
        const double umax = speedAfterCheck >= 0 ? speedAfterCheck : fluid.maxSpeed();
        const double stable = fluid.timeStepLimits(umax).stable(); // handed to the step too
        const double maxDt = std::max(toEvent, 0.1 * stable);
        const double tNext = fluid.time() + std::min(maxDt, stable);
        // The step that may end the run records too (its last row and snapshot): near the end
        // time, or when the liquid left is within two steps' evaporation of dry.
        const bool mayEnd =
            tNext >= endTime * (1 - 1e-9) || run.liquidLeft() - 2.0 * lastLoss < endLiquid;
        // A row on the history's own times, which every run that passes them writes; the
        // stall check runs only there, so that a run split at an end time between them checks
        // where the run in one piece does. (Not quite where the end time lies within the
        // shortest step, 0.1 of the stable one, before a history time: the restart's first step
        // then passes that time, and its row is where the check runs.)
        const bool onHistoryTime = tNext >= nextHist * (1 - 1e-9);
        const bool hist = onHistoryTime || mayEnd;
        if (hist) dem.recordNextForces();
        const double leftBefore = run.liquidLeft();
        // recordNextForces applies to the next force evaluation: the first sub-step. Diagnostics
        // of a step are those of its first sub-step, close enough for a history.
        try {
            last = run.step(maxDt, stable);
        } catch (const SimulationError&) {
            throw;
        } catch (const std::runtime_error& e) { // e.g. non-finite positions in the neighbour list
            blowUp(e.what());
        }
        lastLoss = std::max(0.0, leftBefore - run.liquidLeft());
        // On the history's rows: a step that ends the run so records its own forces' diagnostics.
        // Each of them gives the stall check the granule's size, and the window's last its end.
        std::optional<DryingRun::Granule> rowGranule;
        if (onHistoryTime && stall.enabled()) {
            rowGranule = run.granule();
            const bool finished = granuleDone(*rowGranule).any();
            for (DryingStall* judge : {&stall, &dryCheck}) {
                if (!judge->enabled()) continue;
                if (judge->due(fluid.time()))
                    judge->check(fluid.time(), run.liquidLeft(), rowGranule->radiusOfGyration,
                                 finished);
                else
                    judge->sample(fluid.time(), rowGranule->radiusOfGyration);
            }
        }
        const bool ended = fluid.time() >= endTime * (1 - 1e-12) || dry() || stalled();
        const bool out = fluid.time() >= nextOut * (1 - 1e-9) || ended;
        check(); // every step: cheap beside the fluid step, and no NaN reaches a checkpoint
        if (hist || out) {
            record(out, rowGranule);
            while (nextHist <= fluid.time() * (1 + 1e-12)) nextHist += histEvery;
            while (nextOut <= fluid.time() * (1 + 1e-12)) nextOut += outEvery;
        }
        const double wall = progress.elapsed();
        if (wall - lastWall > 1.0 || dry()) {
            progress.update(
                fluid.time(), doneFraction(),
                fmt::format("liquid {:5.1f} %  fluid steps/s {:.3g}  DEM steps/s {:.3g}",
                            100.0 * run.liquidLeft(),
                            (fluid.steps() - lastFluid) / (wall - lastWall),
                            (dem.steps() - lastDem) / (wall - lastWall)),
                dry());
            lastWall = wall, lastFluid = fluid.steps(), lastDem = dem.steps();
        }
        if (wall - lastCheckpoint > checkpointEvery) checkpoint(), lastCheckpoint = wall;
        if (stopRequested()) {
            checkpoint();
            progress.finish();
            fmt::print("stopped at t = {:.6e} s; continue with: granula run {} --restart\n",
                       fluid.time(), (o.outputDir / "case.toml").string());
            return 130;
        }
    }
    progress.finish();
    checkpoint();
    const double session = progress.elapsed(), wall = wallSoFar();
    // The granule as the run ends (a cluster search: once).
    const DryingRun::Granule granuleAtEnd = run.granule();
    const double atGranule = granuleAtEnd.liquidAtGranule;
    // How far the granule's size moved over the span: along the line fitted through the
    // window's history rows, with twice the fit's standard error below the shrinkage limit
    // (coupling/drying_stall.hpp); or between the span's ends.
    // The check that ended the run (the stall window's, where both did).
    const DryingStall& ender = stall.stalled() ? stall : dryCheck;
    // Ended on its granule: dry, or wet only by the films on the walls it met.
    const bool endedOnGranule = ender.endedOnGranule() && !dry();
    const GranuleEnd done = granuleDone(granuleAtEnd);
    const bool granuleWasDry = endedOnGranule && done.dry;
    const bool onWallFilms = endedOnGranule && !granuleWasDry; // only wall films were left
    auto movedText = [&] {
        const double limit = ender.limits().shrinkage;
        if (!(ender.fittedRows() > 0))
            return fmt::format("moved by {:.2g} of itself (below drying.stall_shrinkage = {:g})",
                               ender.shrinkageFraction(), limit);
        return fmt::format("moved by {:.2g} of itself along a line fitted through its {:.0f} "
                           "history rows, with a standard error of {:.2g} (that change and "
                           "twice its error below drying.stall_shrinkage = {:g})",
                           ender.shrinkageFraction(), ender.fittedRows(), ender.standardError(),
                           limit);
    };
    if (onWallFilms) {
        // A drop torn apart on the walls: its largest piece is what was judged, and measured.
        const double share = granuleAtEnd.share;
        const std::string torn =
            share < 0.5 ? fmt::format(" (the largest piece of a drop torn apart: {:.0f} % of the "
                                      "particles; the rest lie in smaller clusters and strays)",
                                      100 * share)
                        : std::string();
        fmt::print("only films on the walls are left and the granule{} has settled: over the last "
                   "{:.4g} s its radius of gyration {}, and less than drying.end_liquid_fraction "
                   "= {:g} of the drop's liquid lies outside the cells along the box's walls. "
                   "{:.2f} % of the drop's liquid is left, {:.2f} % of the drop's in those cells "
                   "and {:.2f} % within a cell of the granule; it lost {:.3g} of itself over that "
                   "span. Flat films dry slowly under the paper's evaporation (MODEL.md eq. 12). "
                   "The granule is measured as it stands; granula run {}/case.toml --restart "
                   "--set drying.end_when_liquid_on_walls=false goes on.\n",
                   torn, ender.span(), movedText(), endLiquid, 100 * run.liquidLeft(),
                   100 * run.liquidOnWalls(), 100 * atGranule, ender.lossFraction(),
                   o.outputDir.string());
    } else if (endedOnGranule) {
        const double onWalls = run.liquidLeft() > 0 ? run.liquidOnWalls() / run.liquidLeft() : 0.0;
        fmt::print("the granule is dry and settled: over the last {:.4g} s its radius of gyration "
                   "{}, and less "
                   "than drying.end_liquid_fraction = {:g} of the drop's liquid lies within a "
                   "cell of it. {:.2f} % of the drop's liquid is left, {:.0f} % of that in the "
                   "cells along the box's walls{}; it lost {:.3g} of itself over that span. The "
                   "granule is measured as it stands; granula run {}/case.toml --restart --set "
                   "drying.end_when_granule_dry=false{} goes on.\n",
                   ender.span(), movedText(), endLiquid, 100 * run.liquidLeft(), 100 * onWalls,
                   onWalls >= 0.5 ? ", films where the drop met them" : "", ender.lossFraction(),
                   o.outputDir.string(),
                   // Only wall films left too: that end holds the run as well.
                   done.onWalls ? " --set drying.end_when_liquid_on_walls=false" : "");
    } else if (ender.stalled() && !dry())
        fmt::print(
            "drying stalled: over the last {:.4g} s the liquid left ({:.2f} % of the "
            "drop's) fell by {:.3g} of itself (below drying.stall_liquid_loss = {:g}) and "
            "the granule's radius of gyration {}. {:.0f} % of the liquid left lies in the "
            "cells along the box's walls and {:.0f} % within a cell of the granule. The paper's "
            "evaporation removes liquid only where its "
            "surface is convex (MODEL.md eq. 12): a concave film, on a wall where the drop met "
            "it or in the particle network, does not dry. The granule is measured as it "
            "stands; granula run {}/case.toml --restart --set drying.stall_window=0 goes on to "
            "the end time.\n",
            ender.span(), 100 * run.liquidLeft(), ender.lossFraction(), ender.limits().liquidLoss,
            movedText(), run.liquidLeft() > 0 ? 100 * run.liquidOnWalls() / run.liquidLeft() : 0.0,
            run.liquidLeft() > 0 ? 100 * atGranule / run.liquidLeft() : 0.0, o.outputDir.string());
    fmt::print("{} at t = {:.4e} s: {} fluid steps, {} DEM steps in {}{} ({:.3g} DEM "
               "particle-steps/s)\n",
               dry()       ? "dry"
               : stalled() ? (granuleWasDry ? "stalled (the granule dry)"
                              : onWallFilms ? "stalled (only wall films left)"
                                            : "stalled")
                           : "end time reached",
               fluid.time(), fluid.steps(), dem.steps(), formatDuration(wall),
               o.restart ? fmt::format(", {} of them since the restart", formatDuration(session))
                         : std::string(),
               double(dem.steps() - demStepsBefore) * double(n) / session);
    const auto& tm = run.timing();
    // The coupling forces run inside the DEM sub-steps (the DEM's own share is the difference),
    // their reaction's spread after them.
    fmt::print("where the time went{}: fluid {:.1f} s, DEM {:.1f} s, coupling forces and their "
               "reaction {:.1f} s, surface update {:.1f} s, evaporation {:.1f} s, the rest "
               "(output, checks) {:.1f} s\n",
               o.restart ? " since the restart" : "", tm.fluid, tm.dem - tm.coupling,
               tm.coupling + tm.reaction, tm.transfer, tm.evaporation,
               session - tm.fluid - tm.dem - tm.reaction - tm.transfer - tm.evaporation);
    if (tm.steps > 0)
        fmt::print("  in the fluid: viscous solves {:.1f} s ({:.1f} iterations per step, three "
                   "components), pressure solve {:.1f} s ({:.1f} iterations per step){}\n",
                   tm.viscousSolves, double(tm.viscousIterations) / tm.steps, tm.pressureSolve,
                   double(tm.pressureIterations) / tm.steps,
                   run.demBesidePressure() ? " beside the DEM sub-steps" : "");
    const auto gm = writeGranuleReport(
        o.outputDir, dem.particles().position, dem.particles().radius,
        RunFacts{fluid.time(), wall, run.liquidLeft(), dry(), boxOf(c),
                 stall.enabled() ? std::optional<bool>(stalled() && !dry()) : std::nullopt,
                 run.liquidOnWalls(), atGranule,
                 stall.enabled() && endWhenGranuleDry ? std::optional<bool>(granuleWasDry)
                                                      : std::nullopt,
                 stall.enabled() && endOnWalls ? std::optional<bool>(onWallFilms) : std::nullopt});
    plot("plot_drying_curve.py",
         {(o.outputDir / "history.csv").string(), (o.outputDir / "drying_curve.png").string()});
    fmt::print("granule: {} particles ({} strays), packing density {:.4f} (hull), {:.4f} (sphere); "
               "outer radius {:.4g} m\n",
               gm.granule, gm.strays, gm.packingDensityHull, gm.packingDensityEquivalentSphere,
               gm.outerRadius);
    fmt::print("output: {}\n", o.outputDir.string());
    return 0;
}

} // namespace granula
