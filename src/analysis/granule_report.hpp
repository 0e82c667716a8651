#pragma once
// The files every run leaves about its granule (MODEL.md §5): granule.json, radial_profile.csv,
// cross_section.csv and cross_section.png (a slab two particle diameters thick through the
// centre of mass, the paper's figure 6).
#include "analysis/granule.hpp"

#include <filesystem>
#include <optional>
#include <utility>

namespace granula {

struct RunFacts {
    double simulatedTime = 0;
    double wallTime = 0;
    std::optional<double> liquidLeft;         // fraction of the initial liquid volume
    std::optional<bool> dry;                  // a drying run: did it end dry (or at its end time)?
    std::optional<std::pair<Vec3, Vec3>> box; // the box's corners, where known
    std::optional<bool> stalled;           // a drying run with the check on: did it end as stalled?
    std::optional<double> liquidOnWalls;   // of liquidLeft, the part in the cells along the walls
    std::optional<double> liquidAtGranule; // of liquidLeft, the part still wetting the granule
    // Stalled because the granule was dry and settled, with liquid still drying elsewhere.
    std::optional<bool> granuleDry;
    // Stalled because only films on the walls were left and the granule had settled.
    std::optional<bool> wallFilmsLeft;
};

// A granule within a tenth of a particle radius of a side of its box has met it: its shape may
// be the wall's, not the drying's.
constexpr double kTouchingGapOverRadius = 0.1;

// Writes the files; where the box is known, granule.json also says how close the granule came
// to its sides, and a granule that touches one is reported on stderr.
GranuleMeasures writeGranuleReport(const std::filesystem::path& dir, const std::vector<Vec3>& x,
                                   const std::vector<double>& r, const RunFacts& facts);

} // namespace granula
