#pragma once
// One progress line for long runs: simulated time, % done, rates and ETA. On a terminal it is
// redrawn in place; in a log (CI, batch jobs) a new line is printed every few seconds instead.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>

namespace granula {

class Progress {
  public:
    // `countLabel` empty: progress in simulated time; otherwise a count, fractions of it for
    // what is under way ("runs 3.45/20").
    explicit Progress(double endTime, std::string countLabel = "");
    // `fields` is extra text (e.g. "steps/s 1.2e5"); printed at most every `interval` s.
    void update(double time, const std::string& fields, bool force = false);
    // With the fraction done given (when the end is not a time, e.g. "until the drop is dry").
    void update(double time, double fraction, const std::string& fields, bool force = false);
    void finish();
    double elapsed() const;
    // A run restarted from a checkpoint starts at this fraction: the ETA extrapolates what this
    // process did, not what the run as a whole did (which credits it with the earlier
    // processes' hours: "71 %, elapsed 3m, ETA 1m" for a run with hours to go).
    void resumeAt(double fraction) { startFraction_ = fraction; }

  private:
    double endTime_;
    std::string countLabel_;
    bool tty_;
    std::chrono::steady_clock::time_point start_, last_;
    double interval_;
    double startFraction_ = 0;
    bool printed_ = false;
};

std::string formatDuration(double seconds);

// The time left when `fraction` is done after `elapsed` s of a process that started at
// `startFraction`; negative (printed "--") while it has done nothing yet.
double progressEta(double elapsed, double fraction, double startFraction = 0);

// The line Progress prints: "WHERE  62.7 %  FIELDS  elapsed 11m54s  ETA 7m04s".
std::string progressLine(const std::string& where, double fraction, const std::string& fields,
                         double elapsed, double eta);
// The fraction (0..1) such a line reports; negative for any other line.
double progressFractionOf(const std::string& line);
// The fraction the last progress line of a log reports (its last 4 KiB, carriage returns
// taken as line ends, as a terminal's redrawn line leaves them), 0 where it has printed none
// yet or there is no log: the sweep counts its runs in flight by it. `after`: only what was
// written past that offset counts (a run that appends to the log of an earlier try has printed
// nothing of its own until its first line there).
double lastProgressFraction(const std::filesystem::path& log, std::uintmax_t after = 0);

} // namespace granula
