#pragma once
// Parameter studies (`granula sweep`): a study file names a base case and the axes to vary,
// either as a grid (every combination of each key's list of values) or as explicit rows. Every
// run is checked against the base case's schema before any of them starts, so a misspelt key
// or a value out of range stops the study at once, naming the key.
#include <filesystem>
#include <string>
#include <vector>

namespace granula {

struct StudyRun {
    std::string name; // directory name, from the parameter values
    std::vector<std::pair<std::string, std::string>> values; // key, TOML value text
    std::vector<std::string> origins; // where each value was given: "study.toml:8", "--set"
    std::vector<std::string> overrides() const; // "key=value" for --set
    double work = 1.0; // relative, from its case type (CaseType::work): weighs its progress
};

struct StudyPlot {
    std::string x;           // case key on the x axis (log scale)
    double xReference = 1.0; // x is shown divided by this (e.g. sigma0)
    std::string xLabel;
    std::string lines; // case key whose values give one line each
    double linesReference = 1.0;
    std::string linesLabel;
    std::string y = "packing_density_hull"; // a granule.json figure
};

struct Study {
    std::filesystem::path file;
    std::filesystem::path baseCase;
    std::string title;
    std::vector<std::string> keys;           // the varied keys (sorted by name)
    std::vector<std::string> fixed;          // keys set alike in every run ([fixed] and --set)
    std::vector<std::string> commandLineSet; // the --set key=value of the sweep command
    std::vector<StudyRun> runs;
    bool hasPlot = false;
    StudyPlot plot;
};

// Reads and checks the study (every run's case is parsed with its overrides), with `set`
// ("key=value", not an axis) applied to every run. Throws CaseError naming the study key or
// the case key at fault.
Study readStudy(const std::filesystem::path& file, const std::vector<std::string>& set = {});

} // namespace granula
