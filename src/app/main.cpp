// granula: the command line. Each subcommand is a thin layer over the library.
#include "analysis/granule_report.hpp"
#include "app/case_types.hpp"
#include "app/sweep.hpp"
#include "core/error.hpp"
#include "io/vtu_reader.hpp"
#include "validation/validation.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <omp.h>

#include <filesystem>
#include <fstream>

using namespace granula;

// Measures the granule of a snapshot (the run's last one by default) into the run directory.
static int analyzeRun(const std::filesystem::path& dir, std::filesystem::path snapshot) {
    if (snapshot.empty()) {
        for (const auto& e : std::filesystem::directory_iterator(dir / "vtk"))
            if (e.path().extension() == ".vtu" &&
                e.path().filename().string().rfind("particles_", 0) == 0 &&
                (snapshot.empty() || e.path().filename() > snapshot.filename()))
                snapshot = e.path();
        if (snapshot.empty())
            throw std::runtime_error("no particle snapshot in " + (dir / "vtk").string());
    }
    const auto s = readParticlesVtu(snapshot);
    RunFacts facts;
    if (std::filesystem::exists(dir / "case.toml")) { // the run's resolved case: its box
        try {
            Schema schema;
            facts.box = boxOf(readCaseFile(dir / "case.toml", {}, schema).second);
        } catch (const std::exception& e) { // the box is optional: measure without it
            fmt::print(stderr, "note: {}: {}; the granule's distance to the box is not measured\n",
                       (dir / "case.toml").string(), e.what());
        }
    }
    const auto m = writeGranuleReport(dir, s.position, s.radius, facts);
    fmt::print("{}: {} particles, granule of {} ({} strays)\n", snapshot.string(), m.particles,
               m.granule, m.strays);
    fmt::print("packing density {:.4f} in the hull, {:.4f} in the sphere of the hull's volume; "
               "outer radius {:.4g} m, radius of gyration {:.4g} m, mean coordination {:.3f}\n",
               m.packingDensityHull, m.packingDensityEquivalentSphere, m.outerRadius,
               m.radiusOfGyration, m.meanCoordination);
    fmt::print("wrote granule.json, radial_profile.csv, cross_section.png in {}\n", dir.string());
    return 0;
}

static std::filesystem::path defaultOutput(const std::filesystem::path& caseFile) {
    return std::filesystem::path("runs") / caseFile.stem();
}

int main(int argc, char** argv) {
    CLI::App app{"granula: drying of suspension drops into granules (DEM + VoF + capillary "
                 "coupling)"};
    app.set_version_flag("--version", std::string("granula ") + GRANULA_VERSION);
    app.require_subcommand(1);

    std::string caseFile, outDir, validationName;
    int threads = 0;
    std::vector<std::string> overrides;

    auto* run = app.add_subcommand("run", "run a case");
    run->add_option("CASE", caseFile, "case file (TOML)")->required()->check(CLI::ExistingFile);
    run->add_option("-o,--output", outDir, "output directory (default: runs/CASE_NAME)");
    run->add_option("--threads", threads, "OpenMP threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    run->add_option("--set", overrides, "override a case key: --set key=value (repeatable)");

    bool restart = false;
    run->add_flag("--restart", restart,
                  "continue the run in the output directory from its checkpoint (CASE may be the "
                  "directory's case.toml)");

    auto* info = app.add_subcommand("info", "print the resolved case and derived quantities");
    info->add_option("CASE", caseFile, "case file (TOML)")->required()->check(CLI::ExistingFile);
    info->add_option("--set", overrides, "override a case key: --set key=value (repeatable)");

    auto* validate = app.add_subcommand("validate", "run a built-in validation");
    std::string names;
    for (const auto& v : validations()) names += (names.empty() ? "" : ", ") + v.name;
    validate->add_option("NAME", validationName, "one of: " + names + ", or all")->required();
    validate->add_option("-o,--output", outDir, "output directory (default: runs/validate_NAME)");
    validate->add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 1024));

    auto* analyze = app.add_subcommand("analyze", "measure the granule of a run's snapshot");
    std::string runDir, snapshot;
    analyze->add_option("RUN_DIR", runDir, "a run's output directory")
        ->required()
        ->check(CLI::ExistingDirectory);
    analyze
        ->add_option("--snapshot", snapshot, "a particle .vtu (default: the run's last snapshot)")
        ->check(CLI::ExistingFile);

    auto* sweep = app.add_subcommand("sweep", "run a parameter study");
    std::string studyFile;
    int jobs = 1;
    bool emitSlurm = false, collect = false;
    sweep->add_option("STUDY", studyFile, "study file (TOML)")
        ->required()
        ->check(CLI::ExistingFile);
    sweep->add_option("-o,--output", outDir, "output directory (default: runs/STUDY_NAME)");
    sweep->add_option("-j,--jobs", jobs, "runs at once on this machine (threads are divided)")
        ->check(CLI::Range(1, 256));
    sweep->add_option("--threads", threads, "threads in all (default: all cores)")
        ->check(CLI::Range(1, 1024));
    std::string emit;
    sweep->add_option("--emit", emit, "write a job script instead of running: slurm")
        ->check(CLI::IsMember({"slurm"}));
    sweep->add_flag("--collect", collect,
                    "only gather finished runs into results.csv, figures, REPORT.md");
    std::vector<std::string> sweepSet;
    sweep->add_option("--set", sweepSet,
                      "set a case key in every run: --set key=value (repeatable; not an axis)");

    CLI11_PARSE(app, argc, argv);
    emitSlurm = emit == "slurm";
    if (threads > 0) omp_set_num_threads(threads);

    try {
        if (*run || *info) {
            Schema schema;
            auto [type, c] = readCaseFile(caseFile, overrides, schema);
            if (*info) {
                fmt::print("# {} (type \"{}\": {})\n{}", caseFile, type->name, type->doc,
                           c.toToml());
                type->info(c);
                return 0;
            }
            RunOptions o;
            // A restart continues in the run's own directory: -o, or the folder of its case.toml.
            o.outputDir = !outDir.empty() ? std::filesystem::path(outDir)
                          : restart       ? std::filesystem::path(caseFile).parent_path()
                                          : defaultOutput(caseFile);
            o.threads = threads;
            o.overrides = overrides;
            o.restart = restart;
            if (restart && !std::filesystem::exists(o.outputDir / "checkpoint.bin"))
                throw CaseError("",
                                fmt::format("--restart: no checkpoint.bin in {} (give the run's "
                                            "directory with -o, or its case.toml)",
                                            o.outputDir.string()));
            std::filesystem::create_directories(o.outputDir);
            // A restart keeps the case the run started with; --set changes are printed.
            if (!restart) {
                std::ofstream resolved(o.outputDir / "case.toml");
                resolved << "# resolved from " << caseFile << "\n" << c.toToml();
            } else if (!overrides.empty()) {
                std::string list;
                for (const auto& v : overrides) list += " " + v;
                fmt::print("restart with changed keys:{}\n", list);
            }
            fmt::print("granula {}: {} -> {} ({} threads)\n", GRANULA_VERSION, caseFile,
                       o.outputDir.string(), omp_get_max_threads());
            return type->run(c, o);
        }
        if (*analyze) return analyzeRun(runDir, snapshot);
        if (*sweep) {
            const Study st = readStudy(studyFile, sweepSet);
            SweepOptions so;
            so.outputDir = outDir.empty() ? std::filesystem::path("runs") /
                                                std::filesystem::path(studyFile).stem()
                                          : std::filesystem::path(outDir);
            so.jobs = jobs;
            so.threads = threads;
            so.emitSlurm = emitSlurm;
            so.collectOnly = collect;
            return runSweep(st, so);
        }
        if (*validate) {
            std::vector<const Validation*> todo;
            for (const auto& v : validations())
                if (validationName == "all" || v.name == validationName) todo.push_back(&v);
            if (todo.empty()) {
                fmt::print(stderr, "error: unknown validation '{}'; valid: {}, all\n",
                           validationName, names);
                return 2;
            }
            bool ok = true;
            for (const auto* v : todo) {
                ValidationOptions o;
                o.outputDir = outDir.empty()
                                  ? std::filesystem::path("runs") / ("validate_" + v->name)
                                  : std::filesystem::path(outDir) / v->name;
                std::filesystem::create_directories(o.outputDir);
                ok = reportChecks(fmt::format("validate {}: {} (output in {})", v->name, v->doc,
                                              o.outputDir.string()),
                                  v->run(o)) &&
                     ok;
            }
            fmt::print("{}\n", ok ? "all checks passed" : "SOME CHECKS FAILED");
            return ok ? 0 : 1;
        }
    } catch (const CaseError& e) {
        fmt::print(stderr, "error: {}\n", e.what());
        return 2;
    } catch (const SimulationError& e) {
        fmt::print(stderr, "\nsimulation stopped: {}\n", e.what());
        return 3;
    } catch (const std::exception& e) {
        fmt::print(stderr, "error: {}\n", e.what());
        return 1;
    }
    return 0;
}
