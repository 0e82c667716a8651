#pragma once
// The DEM part of a case file: the keys it declares and the engine it builds from them.
#include "core/case_file.hpp"
#include "particles/dem.hpp"

#include <memory>

namespace granula {

void declareDemKeys(Schema& s);

struct DemSetup {
    Material material;
    double radius = 0;
    double dt = 0;
    double rayleighTime = 0;
    std::size_t count = 0;
    double achievedSolidFraction = 0;
    double insertionSeconds = 0;
    long insertionAttempts = 0;
    std::unique_ptr<Dem> dem;
};

// Checks cross-key consistency (time step against the stability limit, walls, ...) and
// inserts the particles. Throws CaseError naming the key.
DemSetup buildDem(const Case& c);
Material readMaterial(const Case& c);
// Particles the case will have: from the positions file, the count or the solid fraction.
std::size_t caseParticleCount(const Case& c);
double demTimeStep(const Case& c, const Material& m, double radius);

} // namespace granula
