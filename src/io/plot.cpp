#include "io/plot.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>

namespace granula {

static std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::filesystem::path scriptsDirectory() {
    if (const char* env = std::getenv("GRANULA_SCRIPTS")) return env;
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n > 0) {
        buf[n] = 0;
        const auto beside = std::filesystem::path(buf).parent_path().parent_path() / "scripts";
        if (std::filesystem::exists(beside / "plot_common.py")) return beside;
    }
    return std::filesystem::path(GRANULA_SOURCE_DIR) / "scripts";
}

static std::string python() {
    // Debian's interpreter carries python3-matplotlib; another python3 on PATH may not.
    if (std::filesystem::exists("/usr/bin/python3")) return "/usr/bin/python3";
    return "python3";
}

bool plot(const std::string& script, const std::vector<std::string>& args) {
    const auto path = scriptsDirectory() / script;
    if (!std::filesystem::exists(path)) {
        fmt::print(stderr, "warning: plotting script {} not found; figure skipped\n",
                   path.string());
        return false;
    }
    std::string cmd = "MPLBACKEND=Agg " + python() + " " + quote(path.string());
    for (const auto& a : args) cmd += " " + quote(a);
    const int rc = std::system(cmd.c_str());
    if (rc != 0) {
        fmt::print(stderr,
                   "warning: {} failed (is python3-matplotlib installed?); figure skipped\n",
                   script);
        return false;
    }
    return true;
}

} // namespace granula
