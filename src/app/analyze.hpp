#pragma once
// `granula analyze RUN_DIR [--snapshot FILE] [-o DIR]`: measures the granule of one particle
// snapshot of a run, with the run's facts at that snapshot (its time from particles.pvd, the
// liquid left from history.csv, the box from case.toml).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace granula {

// The simulated time particles.pvd gives the snapshot (matched by file name); none if absent.
std::optional<double> snapshotTime(const std::filesystem::path& pvd,
                                   const std::filesystem::path& snapshot);
// The value of `column` on the row of history.csv whose time is closest to t; none if the
// file or the column is absent.
std::optional<double> historyValueAt(const std::filesystem::path& csv, const std::string& column,
                                     double t);

// The first row of history.csv whose time lies in [t0, t1] (within 1e-12 of either end), and,
// where `every` > 0, on a multiple of it (the history's own times, not a row a run wrote at its
// end time): its time, then the values of `columns`; none if there is no such row or a column
// is absent.
std::optional<std::vector<double>> historyRowIn(const std::filesystem::path& csv,
                                                const std::vector<std::string>& columns, double t0,
                                                double t1, double every = 0);

// The values of `column` on the rows of history.csv whose time lies in (t0, t1] (within 1e-12)
// and on a multiple of `every`, in order; empty if there is none or the column is absent.
std::vector<double> historyColumnIn(const std::filesystem::path& csv, const std::string& column,
                                    double t0, double t1, double every);

struct AnalyzeOptions {
    std::filesystem::path runDir;
    std::filesystem::path snapshot;  // empty: the run's last one
    std::filesystem::path outputDir; // empty: the run's directory for its last snapshot,
                                     // RUN_DIR/analysis/STEM for an earlier one
};

// Returns the directory the files went to.
std::filesystem::path analyzeRun(const AnalyzeOptions& o);

} // namespace granula
