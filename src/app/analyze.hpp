#pragma once
// `granula analyze RUN_DIR [--snapshot FILE] [-o DIR]`: measures the granule of one particle
// snapshot of a run, with the run's facts at that snapshot (its time from particles.pvd, the
// liquid left from history.csv, the box from case.toml).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace granula {

// The simulated time particles.pvd gives the snapshot: its entry for that very file (the same
// name in another run's vtk/ is another snapshot); none if absent.
std::optional<double> snapshotTime(const std::filesystem::path& pvd,
                                   const std::filesystem::path& snapshot);
// The value of `column` on the row of history.csv whose time is closest to t; none if the
// file or the column is absent.
std::optional<double> historyValueAt(const std::filesystem::path& csv, const std::string& column,
                                     double t);

// The rows a run wrote on its history's times (multiples of `every`): a row counts where it
// reaches the next such time, as the run's loop decides (a step cut no shorter than a tenth of
// the stable one may end just past it), and that time moves past it; rows written between them,
// for a snapshot or at the end, do not count. Times are read to the 10 digits they are written
// with: within 1e-9 of themselves. `every` <= 0: every row counts.
//
// The first such row whose time lies in [t0, t1]: its time, then the values of `columns`; none
// if there is no such row or a column is absent.
std::optional<std::vector<double>> historyRowIn(const std::filesystem::path& csv,
                                                const std::vector<std::string>& columns, double t0,
                                                double t1, double every = 0);

// The times and values of `column` on such rows whose time lies in (t0, t1], in order; empty if
// there is none or the column is absent.
struct HistoryColumn {
    std::vector<double> time, value;
};
HistoryColumn historyColumnIn(const std::filesystem::path& csv, const std::string& column,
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
