#pragma once
// PNG figures of validation CSVs through scripts/plot_series.py; a missing interpreter or
// matplotlib only skips the figure with a warning.
#include <filesystem>
#include <string>

namespace granula {

// args: the options of plot_series.py after CSV and PNG, e.g. "--x time --y ca --logy".
void plotSeries(const std::filesystem::path& csv, const std::filesystem::path& png,
                const std::string& args);

} // namespace granula
