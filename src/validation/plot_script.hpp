#pragma once
// Figures of the validations are drawn by matplotlib scripts in scripts/, given the CSV paths.
// A missing Python or matplotlib only skips the PNG, with a warning: never a failed run.
#include <string>
#include <vector>

namespace granula {

// Runs scripts/<script> with the arguments (each quoted); true if the figure was written.
// The interpreter is $GRANULA_PYTHON if set, else /usr/bin/python3 if present, else python3.
bool runPlotScript(const std::string& script, const std::vector<std::string>& args);

} // namespace granula
