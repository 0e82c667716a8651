#pragma once
// Figures are drawn by small matplotlib scripts in scripts/, fed with the CSV files a run or a
// validation writes. A missing Python or matplotlib only skips the figure, with a warning:
// the numbers are in the CSV either way.
#include <filesystem>
#include <string>
#include <vector>

namespace granula {

// Runs scripts/<script> with the given arguments; returns false (after a warning) if the
// interpreter, matplotlib or the script is missing or the script fails.
bool plot(const std::string& script, const std::vector<std::string>& args);

// Where the plotting scripts live (GRANULA_SCRIPTS, next to the executable, or the source tree).
std::filesystem::path scriptsDirectory();

} // namespace granula
