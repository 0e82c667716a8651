#pragma once
// A run on more threads than the machine has idle cores: OpenMP's threads wait for one another
// at every parallel loop, and one that the kernel has put aside holds up the rest for a time
// slice. A drying run on 2 threads beside two other busy processes on 2 cores went from ~90 to
// ~0.6 fluid steps a second (docs/BENCHMARKS.md). The run warns before it starts.
#include <optional>
#include <string>

namespace granula {

// The threads that fit the idle cores, where `threads` (more than one) would share cores with
// a load of `load` runnable processes on `cores` (none where they fit, or where threads is 1).
std::optional<int> threadsForIdleCores(double load, int cores, int threads);

// The warning for this machine now, or none: the load is the lesser of /proc/loadavg's
// 1-minute average and the other processes running now.
std::optional<std::string> busyMachineWarning(int threads);
// That warning on stderr, where there is one.
void warnIfBusy(int threads);

} // namespace granula
