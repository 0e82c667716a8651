#include "validation/fluid_plot.hpp"

#include <fmt/format.h>

#include <cstdlib>

namespace granula {

void plotSeries(const std::filesystem::path& csv, const std::filesystem::path& png,
                const std::string& args) {
    const std::filesystem::path script =
        std::filesystem::path(GRANULA_SOURCE_DIR) / "scripts" / "plot_series.py";
    const char* python = "/usr/bin/python3";
    if (!std::filesystem::exists(python) || !std::filesystem::exists(script)) {
        fmt::print("warning: no Python interpreter or plot script, {} not drawn\n", png.string());
        return;
    }
    const std::string cmd = fmt::format("{} '{}' '{}' '{}' {} > /dev/null 2>&1", python,
                                        script.string(), csv.string(), png.string(), args);
    if (std::system(cmd.c_str()) != 0)
        fmt::print("warning: plotting failed (matplotlib missing?), {} not drawn\n", png.string());
}

} // namespace granula
