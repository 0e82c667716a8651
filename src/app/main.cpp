// granula: the command line. Each subcommand is a thin layer over the library.
#include "app/analyze.hpp"
#include "app/busy_machine.hpp"
#include "app/case_types.hpp"
#include "app/sweep.hpp"
#include "core/error.hpp"
#include "validation/validation.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

using namespace granula;

// The resolved case, written where the run starts. A data file named relative to the case
// (insertion.positions_file) is named relative to the run's directory in it, so that a restart
// from this file finds it.
static void writeResolvedCase(const std::filesystem::path& dir, const std::string& caseFile,
                              const Case& c, const Schema& caseSchema,
                              std::vector<std::string> overrides) {
    Schema schema;
    std::optional<Case> moved;
    if (caseSchema.find("insertion.positions_file") && c.has("insertion.positions_file")) {
        const std::filesystem::path data = c.text("insertion.positions_file");
        if (data.is_relative()) {
            const auto from = std::filesystem::absolute(caseFile).parent_path() / data;
            overrides.push_back(
                "insertion.positions_file=" +
                std::filesystem::relative(from, std::filesystem::absolute(dir)).string());
            moved = readCaseFile(caseFile, overrides, schema).second;
        }
    }
    std::ofstream resolved(dir / "case.toml");
    resolved << "# resolved from " << caseFile << "\n" << (moved ? *moved : c).toToml();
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
    validate->add_option("-o,--output", outDir,
                         "each validation writes into DIR/NAME (default: runs/validate_NAME)");
    validate->add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 1024));

    auto* analyze = app.add_subcommand("analyze", "measure the granule of a run's snapshot");
    std::string runDir, snapshot, analyzeOut;
    analyze->add_option("RUN_DIR", runDir, "a run's output directory")
        ->required()
        ->check(CLI::ExistingDirectory);
    analyze
        ->add_option("--snapshot", snapshot, "a particle .vtu (default: the run's last snapshot)")
        ->check(CLI::ExistingFile);
    analyze->add_option("-o,--output", analyzeOut,
                        "where the files go (default: RUN_DIR for its last snapshot, "
                        "RUN_DIR/analysis/SNAPSHOT for an earlier one)");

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
    sweep
        ->add_option("--threads", threads,
                     "threads in all, divided between the -j runs, at least one each (default: "
                     "all cores); with --emit slurm, each task's cores (default: 2)")
        ->check(CLI::Range(1, 1024));
    std::string emit;
    sweep->add_option("--emit", emit, "write a job script instead of running: slurm")
        ->check(CLI::IsMember({"slurm"}));
    sweep->add_flag("--collect", collect,
                    "only gather finished runs into results.csv, figures, REPORT.md");
    bool noRetry = false;
    sweep->add_flag("--no-retry", noRetry,
                    "do not try a run that blew up once more with a smaller step (solver.cfl)");
    std::vector<std::string> sweepSet;
    sweep->add_option("--set", sweepSet,
                      "set a case key in every run: --set key=value (repeatable; not an axis)");

    CLI11_PARSE(app, argc, argv);
    emitSlurm = emit == "slurm";
    if (threads > 0) omp_set_num_threads(threads);

    try {
        if (*info) {
            Schema schema;
            const auto [type, c] = readCaseFile(caseFile, overrides, schema);
            fmt::print("# {} (type \"{}\": {})\n{}", caseFile, type->name, type->doc, c.toToml());
            type->info(c);
            return 0;
        }
        if (*run) {
            RunOptions o;
            // A restart continues in the run's own directory: -o, or the folder of its case.toml.
            o.outputDir = !outDir.empty() ? std::filesystem::path(outDir)
                          : restart       ? std::filesystem::path(caseFile).parent_path()
                                          : defaultOutput(caseFile);
            o.threads = threads;
            o.overrides = overrides;
            o.restart = restart;
            if (!restart) {
                Schema schema;
                const auto [type, c] = readCaseFile(caseFile, overrides, schema);
                std::filesystem::create_directories(o.outputDir);
                writeResolvedCase(o.outputDir, caseFile, c, schema, overrides);
                fmt::print("granula {}: {} -> {} ({} threads)\n", GRANULA_VERSION, caseFile,
                           o.outputDir.string(), omp_get_max_threads());
                warnIfBusy(omp_get_max_threads());
                return type->run(c, o);
            }
            if (!std::filesystem::exists(o.outputDir / "checkpoint.bin"))
                throw CaseError("",
                                fmt::format("--restart: no checkpoint.bin in {} (give the run's "
                                            "directory with -o, or its case.toml)",
                                            o.outputDir.string()));
            // A restart goes on with the case the run started with (its case.toml), changed
            // only by this call's --set values, whatever CASE says now (a sweep passes its base
            // case, which may have been edited since, or may no longer read).
            const auto file = o.outputDir / "case.toml";
            Schema storedSchema, resumedSchema, namedSchema;
            const Case was = readCaseFile(file, {}, storedSchema).second;
            const auto [type, resumed] = readCaseFile(file, overrides, resumedSchema);
            const auto changes = changedKeys(was, resumed);
            for (const auto& k : changes) fmt::print("restart changes {}\n", k);
            // The run's case.toml says what the run goes on with, so that a later restart (a
            // sweep resumed without this call's --set) keeps the change. Its first line still
            // names the case the run started from.
            if (!changes.empty()) {
                std::string header;
                std::getline(std::ifstream(file) >> std::ws, header);
                if (header.rfind("# resolved from", 0) != 0)
                    header = "# resolved from " + file.string();
                std::string list;
                for (const auto& k : changes) list += (list.empty() ? "" : "; ") + k;
                std::ofstream(file) << header << "\n# restarted with changes: " << list << "\n"
                                    << resumed.toToml();
            }
            if (!std::filesystem::exists(caseFile)) {
                fmt::print("note: {} is gone; the restart keeps the run's case.toml\n", caseFile);
            } else if (!std::filesystem::equivalent(caseFile, file)) {
                try {
                    const auto [namedType, named] = readCaseFile(caseFile, overrides, namedSchema);
                    if (namedType != type)
                        throw CaseError("", fmt::format("--restart: {} is a \"{}\" case, the run "
                                                        "in {} a \"{}\" one",
                                                        caseFile, namedType->name,
                                                        o.outputDir.string(), type->name));
                    for (const auto& k : changedKeys(resumed, named))
                        fmt::print("note: {} now differs from the run's case.toml in {} (run's "
                                   "-> {}'s); the restart keeps the run's\n",
                                   caseFile, k, caseFile);
                } catch (const CaseError& e) {
                    if (std::string(e.what()).find("--restart:") != std::string::npos) throw;
                    fmt::print("note: {} does not read ({}); the restart keeps the run's "
                               "case.toml\n",
                               caseFile, e.what());
                }
            }
            fmt::print("granula {}: {} -> {} ({} threads)\n", GRANULA_VERSION, caseFile,
                       o.outputDir.string(), omp_get_max_threads());
            warnIfBusy(omp_get_max_threads());
            return type->run(resumed, o);
        }
        if (*analyze) {
            analyzeRun({runDir, snapshot, analyzeOut});
            return 0;
        }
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
            so.retryBlowUps = !noRetry;
            // Runs of one thread each do not wait on one another's threads: only where a run
            // has several can a busy machine slow it down many times.
            const int total = threads > 0 ? threads : omp_get_num_procs();
            if (!emitSlurm && !collect && total / std::max(1, jobs) > 1) warnIfBusy(total);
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
