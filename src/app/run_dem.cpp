// `simulation.type = "dem"`: particles only, as in the default cluster-collapse case.
#include "analysis/granule_report.hpp"
#include "app/case_types.hpp"
#include "app/interrupt.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/history.hpp"
#include "io/particle_output.hpp"
#include "io/progress.hpp"
#include "particles/dem_case.hpp"
#include "particles/dem_checkpoint.hpp"
#include "particles/insertion.hpp"
#include "particles/overlap_peak.hpp"

#include <fmt/format.h>

#include <chrono>

#include <cmath>
#include <fstream>
#include <numbers>

namespace granula {

void declareDemCase(Schema& s) {
    declareDemKeys(s);
}

static double meanCoordination(const ContactDiagnostics& d, std::size_t n) {
    return n ? 2.0 * double(d.contacts) / double(n) : 0.0;
}

void infoDemCase(const Case& c) {
    const Material m = readMaterial(c);
    const double r = c.real("particles.radius");
    const double R = 0.5 * c.real("insertion.diameter");
    const std::size_t n = caseParticleCount(c);
    const double mass = m.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const double tR = m.rayleighTime(r);
    const double dt = demTimeStep(c, m, r);
    const double steps = std::ceil(c.real("simulation.end_time") / dt);
    // Per particle: state arrays, ~16 list entries (index, history, flags), walls' history.
    const double bytes = double(n) * (4 * 24 + 4 * 8 + 16 * 29 + 6 * 25);
    fmt::print("\nderived:\n");
    fmt::print("  particles                {}  (solid fraction {:.4f} of the insertion sphere)\n",
               n, double(n) * std::pow(r / R, 3));
    fmt::print("  particle mass            {:.4e} kg each, {:.4e} kg in all\n", mass, mass * n);
    fmt::print("  Rayleigh time            {:.4e} s\n", tR);
    fmt::print("  DEM time step            {:.4e} s  ({:.3f} Rayleigh times{})\n", dt, dt / tR,
               c.given("dem.time_step") ? ", given" : "");
    fmt::print("  tangential stiffness k   {:.4g} N/m{}\n",
               m.tangentialStiffness ? *m.tangentialStiffness
                                     : 8.0 * m.effectiveShearModulus() * r / 2,
               m.tangentialStiffness ? "" : " (Mindlin 8 G* rbar, equal particles)");
    fmt::print("  steps to end time        {:.0f}\n", steps);
    fmt::print("  estimated memory         {:.1f} MiB\n", bytes / (1024.0 * 1024.0));
}

int runDemCase(const Case& c, const RunOptions& o) {
    DemSetup s = buildDem(c);
    Dem& dem = *s.dem;
    const std::size_t n = dem.particles().size();
    fmt::print("inserted {} particles in {:.3f} s ({} attempts): solid fraction {:.4f}\n", n,
               s.insertionSeconds, s.insertionAttempts, s.achievedSolidFraction);
    fmt::print("time step {:.4e} s = {:.3f} Rayleigh times\n", s.dt, s.dt / s.rayleighTime);

    const double endTime = c.real("simulation.end_time");
    const double outEvery = c.real("output.interval");
    const double histEvery = c.real("output.history_interval");
    const bool vtk = c.boolean("output.vtk");
    std::filesystem::create_directories(o.outputDir);
    ParticleSnapshots snaps(o.outputDir);
    const std::vector<std::string> columns = {
        "time",     "kinetic_energy",    "elastic_energy",
        "contacts", "mean_coordination", "max_overlap_over_r"};
    double nextOut = outEvery, nextHist = histEvery;
    const auto checkpointFile = o.outputDir / "checkpoint.bin";
    double wallBefore = 0; // a restart adds its own wall time to what the checkpoint recorded
    // The steps count from an origin: t = 0, as a run from the start counts them (so that a
    // restart ends on the same step, bit for bit), or the restart that changed the DEM step.
    long originSteps = 0;
    double originTime = 0.0;
    if (o.restart) {
        const CheckpointReader r(checkpointFile);
        restoreDem(r, dem);
        nextOut = r.value<double>("run.next_output");
        nextHist = r.value<double>("run.next_history");
        if (r.has("run.wall_seconds")) wallBefore = r.value<double>("run.wall_seconds");
        if (r.has("run.origin_steps"))
            originSteps = r.value<long>("run.origin_steps"),
            originTime = r.value<double>("run.origin_time");
        if (dem.dt() != s.dt) { // the case's step (dem.time_step, or the Rayleigh fraction)
            fmt::print("note: the DEM step changes at the restart from {:.6e} s to {:.6e} s: the "
                       "run goes on with the new one from t = {:.6e} s\n",
                       dem.dt(), s.dt, dem.time());
            originSteps = dem.steps(), originTime = dem.time();
            dem.setDt(s.dt);
        }
        snaps.resume(dem.time());
        fmt::print("restarted from {} at t = {:.6e} s, step {}\n", checkpointFile.string(),
                   dem.time(), dem.steps());
    }
    HistoryCsv history = o.restart
                             ? HistoryCsv::resume(o.outputDir / "history.csv", columns, dem.time())
                             : HistoryCsv(o.outputDir / "history.csv", columns);
    const long stepsBefore = dem.steps();
    const auto sessionStart = std::chrono::steady_clock::now();
    auto sessionWall = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - sessionStart)
            .count();
    };
    auto checkpoint = [&] {
        CheckpointWriter w(checkpointFile);
        saveDem(w, dem);
        w.value("run.next_output", nextOut);
        w.value("run.next_history", nextHist);
        w.value("run.wall_seconds", wallBefore + sessionWall());
        w.value("run.origin_steps", originSteps);
        w.value("run.origin_time", originTime);
        w.commit();
    };

    // The state at the last record that passed the checks: written if the run blows up.
    std::vector<Vec3> goodX = dem.particles().position, goodV = dem.particles().velocity;
    double goodTime = 0.0;
    ContactDiagnostics goodDiag;

    auto record = [&](bool snapshot) {
        const auto& d = dem.diagnostics();
        const double ke = dem.kineticEnergy();
        const double mc = meanCoordination(d, n);
        history.row(
            {dem.time(), ke, d.elasticEnergy, double(d.contacts), mc, d.maxOverlapOverRadius});
        // A step far too long or a wrong parameter shows as overlaps beyond the radius or a
        // non-finite energy: stop with the last good state on disk.
        if (!std::isfinite(ke) || !std::isfinite(d.elasticEnergy) || d.maxOverlapOverRadius > 1.0) {
            const Particles& p = dem.particles();
            const std::string first = describeNonFiniteParticle(p);
            const std::string at = first.empty() ? "" : ", first at " + first;
            std::string what =
                !std::isfinite(ke) ? "kinetic energy is not finite" + at
                : !std::isfinite(d.elasticEnergy)
                    ? "elastic energy is not finite" + at
                    : describeOverlapBlowUp(d.maxOverlapOverRadius, largestOverlap(p, dem.walls()),
                                            p, dem.walls());
            dem.particles().position = goodX;
            dem.particles().velocity = goodV;
            snaps.writeFile(o.outputDir / "last_good.vtu", dem, goodDiag);
            throw SimulationError(fmt::format(
                "blow-up at step {} (t = {:.6e} s): {}; last good state (t = {:.6e} s) written "
                "to {}; try a smaller dem.time_step",
                dem.steps(), dem.time(), what, goodTime, (o.outputDir / "last_good.vtu").string()));
        }
        goodX = dem.particles().position, goodV = dem.particles().velocity, goodTime = dem.time();
        goodDiag = d;
        if (snapshot && vtk) snaps.write(dem, d);
    };

    if (!o.restart) { // record the initial state
        dem.recordNextForces();
        dem.computeForces();
        record(true);
    }

    Progress progress(endTime);
    if (o.restart) progress.resumeAt(dem.time() / endTime);
    const double checkpointEvery = 60.0 * c.real("output.checkpoint_minutes");
    double lastCheckpoint = 0.0;
    installStopHandler();
    const long totalSteps = originSteps + long(std::ceil((endTime - originTime) / s.dt - 1e-9));
    long lastSteps = dem.steps();
    double lastWall = 0.0;
    // Where a central pull stops inside the run, the two phases are timed apart (the benchmark
    // against LIGGGHTS times the phase after the pull).
    const double pullEnd = dem.body.centralPullEnd;
    const bool timePhases = dem.body.centralAcceleration != 0.0 && pullEnd < endTime;
    long pullSteps = -1;
    double pullWall = 0.0;
    // A finished run that goes on (a later end time) is unfinished again until it ends: its
    // granule.json, which tells a sweep it is done, goes until then.
    if (o.restart && dem.steps() < totalSteps && dem.time() < endTime * (1 - 1e-12) &&
        std::filesystem::remove(o.outputDir / "granule.json"))
        fmt::print("the run goes on: its granule.json is written again when it ends\n");
    while (dem.steps() < totalSteps) {
        const double tEnd = originTime + double(dem.steps() - originSteps + 1) * s.dt;
        const bool last = dem.steps() + 1 == totalSteps;
        const bool out = tEnd >= nextOut * (1 - 1e-12) || last;
        const bool hist = tEnd >= nextHist * (1 - 1e-12) || out;
        if (hist) dem.recordNextForces();
        dem.step();
        if (timePhases && pullSteps < 0 && dem.time() >= pullEnd * (1 - 1e-12))
            pullSteps = dem.steps(), pullWall = progress.elapsed();
        if (hist) {
            record(out);
            while (nextHist <= dem.time() * (1 + 1e-12)) nextHist += histEvery;
            while (out && nextOut <= dem.time() * (1 + 1e-12)) nextOut += outEvery;
            const double wall = progress.elapsed();
            if (wall - lastWall > 0.0) {
                const double rate = double(dem.steps() - lastSteps) / (wall - lastWall);
                progress.update(dem.time(),
                                fmt::format("steps/s {:.3g}  contacts/particle {:.2f}", rate,
                                            meanCoordination(dem.diagnostics(), n)),
                                last);
            }
            lastSteps = dem.steps(), lastWall = wall;
            if (wall - lastCheckpoint > checkpointEvery) checkpoint(), lastCheckpoint = wall;
        }
        if (stopRequested()) {
            checkpoint();
            progress.finish();
            fmt::print("stopped at t = {:.6e} s; continue with: granula run {} --restart\n",
                       dem.time(), (o.outputDir / "case.toml").string());
            return 130;
        }
    }
    progress.finish();
    checkpoint();
    const double wall = progress.elapsed();
    const auto& d = dem.diagnostics();
    // Rates over this session's steps; the granule's wall time is the whole run's.
    const double sessionSteps = double(dem.steps() - stepsBefore);
    fmt::print("done: {} steps of {} particles in {}{} ({:.3g} steps/s, {:.3g} particle-steps/s)\n",
               dem.steps(), n, formatDuration(wallBefore + wall),
               o.restart ? fmt::format(", {} steps in {} since the restart", sessionSteps,
                                       formatDuration(wall))
                         : std::string(),
               sessionSteps / wall, sessionSteps * double(n) / wall);
    if (!o.restart && pullSteps > 0 && dem.steps() > pullSteps && wall > pullWall)
        fmt::print("phases: pull {} steps {:.4g} particle-steps/s; after the pull {} steps in "
                   "{:.3f} s, {:.4g} particle-steps/s\n",
                   pullSteps, pullSteps * double(n) / pullWall, dem.steps() - pullSteps,
                   wall - pullWall, (dem.steps() - pullSteps) * double(n) / (wall - pullWall));
    fmt::print("final state: {} contacts, mean coordination {:.3f}, max overlap {:.3f} r, "
               "kinetic energy {:.3e} J, {} neighbour-list builds\n",
               d.contacts, meanCoordination(d, n), d.maxOverlapOverRadius, dem.kineticEnergy(),
               dem.neighbors().builds());
    const auto g = writeGranuleReport(o.outputDir, dem.particles().position, dem.particles().radius,
                                      RunFacts{dem.time(), wallBefore + wall, std::nullopt,
                                               std::nullopt, boxOf(c), std::nullopt, std::nullopt,
                                               std::nullopt, std::nullopt, std::nullopt});
    fmt::print("granule: {} particles ({} strays), packing density {:.4f} (hull), outer radius "
               "{:.4g} m\n",
               g.granule, g.strays, g.packingDensityHull, g.outerRadius);
    fmt::print("output: {}\n", o.outputDir.string());
    return 0;
}

} // namespace granula
