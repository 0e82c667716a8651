#include "app/busy_machine.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace granula {

std::optional<int> threadsForIdleCores(double load, int cores, int threads) {
    if (threads <= 1 || !(load >= 0) || cores < 1) return std::nullopt;
    // Half a process of slack: the load average lags and counts short jobs too.
    if (load + threads <= cores + 0.5) return std::nullopt;
    return std::max(1, int(std::floor(cores - load + 0.5)));
}

std::optional<std::string> busyMachineWarning(int threads) {
    // The 1-minute load average lags (a build that just ended still counts), and the processes
    // running now include short ones: the machine is busy where both say so. "running/total",
    // the fourth field, counts this process too.
    std::ifstream in("/proc/loadavg");
    double load1 = -1, load5 = 0, load15 = 0;
    int running = 0;
    char slash = 0;
    if (!(in >> load1 >> load5 >> load15 >> running >> slash) || slash != '/') return std::nullopt;
    const double load = std::min(load1, double(running - 1));
    const int cores = omp_get_num_procs();
    const auto fit = threadsForIdleCores(load, cores, threads);
    if (!fit) return std::nullopt;
    return fmt::format("warning: this machine is busy (load {:.1f} on {} cores): {} threads would "
                       "share cores with other work, and OpenMP's threads, which wait for one "
                       "another, can then slow the run down many times; --threads {} fits the "
                       "idle cores",
                       load, cores, threads, *fit);
}

void warnIfBusy(int threads) {
    if (const auto w = busyMachineWarning(threads)) fmt::print(stderr, "{}\n", *w);
}

} // namespace granula
