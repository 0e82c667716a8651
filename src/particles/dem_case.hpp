#pragma once
// The DEM part of a case file: the keys it declares and the engine it builds from them.
#include "core/case_file.hpp"
#include "particles/dem.hpp"

#include <memory>
#include <optional>
#include <string>

namespace granula {

// What the DEM declares. A coupled case takes the box from the fluid's keys (same names) and
// the insertion sphere from the drop, so it leaves those out.
struct DemKeyOptions {
    bool box = true;             // domain.min, domain.max
    bool insertionSphere = true; // insertion.centre, insertion.diameter
};
void declareDemKeys(Schema& s, DemKeyOptions o = {});

// The sphere the particles are inserted in, where it does not come from insertion.* keys.
struct InsertionSphere {
    Vec3 centre;
    double radius = 0;
    std::string key; // the case key that sets it, named in errors
};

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

// Cross-key consistency without inserting anything: the time step against the stability
// limit, the insertion sphere inside the box and larger than a particle, one way to say how
// many particles. Throws CaseError naming the key.
void checkDemCase(const Case& c, std::optional<InsertionSphere> sphere = std::nullopt);
// Checks as checkDemCase does and inserts the particles.
DemSetup buildDem(const Case& c, std::optional<InsertionSphere> sphere = std::nullopt);
Material readMaterial(const Case& c);
// Particles the case will have: from the positions file, the count or the solid fraction.
std::size_t caseParticleCount(const Case& c, std::optional<InsertionSphere> sphere = std::nullopt);
double demTimeStep(const Case& c, const Material& m, double radius);

} // namespace granula
