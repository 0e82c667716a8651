#pragma once
// The files every run leaves about its granule (MODEL.md §5): granule.json, radial_profile.csv,
// cross_section.csv and cross_section.png (a slab two particle diameters thick through the
// centre of mass, the paper's figure 6).
#include "analysis/granule.hpp"

#include <filesystem>
#include <optional>

namespace granula {

struct RunFacts {
    double simulatedTime = 0;
    double wallTime = 0;
    std::optional<double> liquidLeft; // fraction of the initial liquid volume
    std::optional<bool> dry;          // a drying run: did it end dry (or at its end time)?
};

GranuleMeasures writeGranuleReport(const std::filesystem::path& dir, const std::vector<Vec3>& x,
                                   const std::vector<double>& r, const RunFacts& facts);

} // namespace granula
