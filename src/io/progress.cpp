#include "io/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace granula {

Progress::Progress(double endTime, std::string countLabel)
    : endTime_(endTime), countLabel_(std::move(countLabel)), tty_(isatty(fileno(stdout))),
      start_(std::chrono::steady_clock::now()), last_(start_), interval_(tty_ ? 0.25 : 10.0) {}

double Progress::elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string formatDuration(double s) {
    if (!(s >= 0) || s > 1e7) return "--";
    int t = int(s + 0.5);
    if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, (t / 60) % 60);
    if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, t % 60);
    return fmt::format("{}s", t);
}

void Progress::update(double time, const std::string& fields, bool force) {
    update(time, endTime_ > 0 ? time / endTime_ : 0.0, fields, force);
}

void Progress::update(double time, double frac, const std::string& fields, bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (!force && std::chrono::duration<double>(now - last_).count() < interval_) return;
    last_ = now;
    const double el = elapsed();
    const double eta = frac > 0 ? el * (1.0 - frac) / frac : -1;
    const std::string where = countLabel_.empty()
                                  ? fmt::format("t = {:.4e} s", time)
                                  : fmt::format("{} {:.3g}/{:.0f}", countLabel_, time, endTime_);
    std::string line = fmt::format("{}  {:5.1f} %  {}  elapsed {}  ETA {}", where, 100.0 * frac,
                                   fields, formatDuration(el), formatDuration(eta));
    if (tty_)
        fmt::print("\r{:<110}", line);
    else
        fmt::print("{}\n", line);
    std::fflush(stdout);
    printed_ = true;
}

void Progress::finish() {
    if (tty_ && printed_) fmt::print("\n");
    std::fflush(stdout);
}

} // namespace granula
