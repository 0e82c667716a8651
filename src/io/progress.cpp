#include "io/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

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

double progressEta(double elapsed, double fraction, double startFraction) {
    const double did = fraction - startFraction;
    return did > 0 ? elapsed * (1.0 - fraction) / did : -1;
}

std::string progressLine(const std::string& where, double fraction, const std::string& fields,
                         double elapsed, double eta) {
    return fmt::format("{}  {:5.1f} %  {}  elapsed {}  ETA {}", where, 100.0 * fraction, fields,
                       formatDuration(elapsed), formatDuration(eta));
}

double progressFractionOf(const std::string& line) {
    // The percentage is the first " %" of the line, the number before it.
    const auto pct = line.find(" %");
    if (pct == std::string::npos || pct == 0 || line.find("  elapsed ", pct) == std::string::npos)
        return -1.0;
    const auto start = line.find_last_of(' ', pct - 1);
    if (start == std::string::npos) return -1.0;
    try {
        return std::clamp(std::stod(line.substr(start + 1, pct - start - 1)) / 100.0, 0.0, 1.0);
    } catch (const std::exception&) {
        return -1.0;
    }
}

double lastProgressFraction(const std::filesystem::path& log, std::uintmax_t after) {
    std::ifstream in(log, std::ios::binary);
    if (!in) return 0.0;
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    if (std::streamoff(after) >= size) return 0.0;
    const std::streamoff last4k = std::max<std::streamoff>(0, size - 4096); // lines ~120 chars
    const std::streamoff from = std::max(last4k, std::streamoff(after));
    in.seekg(from);
    std::string tail((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::replace(tail.begin(), tail.end(), '\r', '\n');
    // Read from inside the file, the first line is a fragment: its "liquid 37.3 %" could pass
    // for the fraction. (Not from `after`: there the new try's first line starts.)
    if (from > 0 && from != std::streamoff(after))
        tail.erase(0, std::min(tail.size(), tail.find('\n')));
    double frac = 0.0;
    std::istringstream lines(tail);
    std::string line;
    while (std::getline(lines, line))
        if (const double f = progressFractionOf(line); f >= 0) frac = f;
    return frac;
}

void Progress::update(double time, const std::string& fields, bool force) {
    update(time, endTime_ > 0 ? time / endTime_ : 0.0, fields, force);
}

void Progress::update(double time, double frac, const std::string& fields, bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (!force && std::chrono::duration<double>(now - last_).count() < interval_) return;
    last_ = now;
    const double el = elapsed();
    const double eta = progressEta(el, frac, startFraction_);
    const std::string where = countLabel_.empty()
                                  ? fmt::format("t = {:.4e} s", time)
                                  : fmt::format("{} {:.3g}/{:.0f}", countLabel_, time, endTime_);
    const std::string line = progressLine(where, frac, fields, el, eta);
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
