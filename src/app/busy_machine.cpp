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
    std::ifstream in("/proc/loadavg");
    double load = -1;
    if (!(in >> load)) return std::nullopt;
    const int cores = omp_get_num_procs();
    const auto fit = threadsForIdleCores(load, cores, threads);
    if (!fit) return std::nullopt;
    return fmt::format("warning: this machine is busy (load {:.1f} on {} cores): {} threads would "
                       "share cores with other work, and OpenMP's threads, which wait for one "
                       "another, can then slow the run down many times; --threads {} fits the "
                       "idle cores",
                       load, cores, threads, *fit);
}

} // namespace granula
