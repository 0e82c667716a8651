#pragma once
// `granula sweep STUDY`: runs every case of a study (N at once on this machine, or as a SLURM
// array job), skips finished runs, restarts interrupted ones from their checkpoint, and
// collects results.csv, the figures and REPORT.md.
#include "app/study.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace granula {

struct SweepOptions {
    std::filesystem::path outputDir;
    int jobs = 1;
    int threads = 0; // total threads to divide among the jobs (0: all cores)
    bool emitSlurm = false;
    bool collectOnly = false;
    // A run that stops on the fluid's CFL blow-up check is tried once more from its last
    // checkpoint with solver.cfl at 2/3 of its value, where the study does not set that key.
    bool retryBlowUps = true;
};

int runSweep(const Study& study, const SweepOptions& o);
// Writes results.csv, the figures and REPORT.md from whatever runs have finished.
int collectStudy(const Study& study, const std::filesystem::path& dir);
// The SLURM array job script (one task per run), returned and written to dir/sweep.slurm; each
// task asks for `threadsPerRun` cores and runs on them.
std::string slurmScript(const Study& study, const std::filesystem::path& dir,
                        const std::filesystem::path& granula, int threadsPerRun = 2);

bool runFinished(const std::filesystem::path& runDir);
// A flat JSON file's scalar values as written ("key": value lines; vectors left out), e.g.
// granule.json.
std::map<std::string, std::string> readFlatJson(const std::filesystem::path& file);

// One run's share in a sweep's progress: its work (StudyRun::work), how far it had come when the
// sweep started (a run resumed from its checkpoint; 0 for a fresh one) and how far it is now.
struct SweepShare {
    double work = 1, before = 0, now = 0;
    // A run that failed: it will do no more than it did (before to now), so that much is all
    // that was left of it. Counted as finished, it would credit the sweep with work it never
    // did: a run at 10 sigma0 failing in its first minute made the ETA 12 minutes, not 6 hours.
    bool failed = false;
};
// The fraction of the sweep's work done since it started: each run counts with its work times
// what it did since then, over the work that was left. 0 when nothing was left.
double sweepFraction(const std::vector<SweepShare>& shares);

} // namespace granula
