#pragma once
// The keys of a drying case and the coupled run they build: the fluid's keys (box, grid,
// fluids, drop, evaporation), the DEM's (particles; the insertion sphere is the drop), the
// coupling's (surface mode, contact angle, drag; sigma and viscosities are the fluid's).
#include "coupling/drying.hpp"
#include "fluid/fluid_case.hpp"
#include "particles/dem_case.hpp"

namespace granula {

void declareDryingKeys(Schema& s);

struct DryingSetup {
    FluidSetup fluid; // its solver moved into the run
    DemSetup dem;     // its engine moved into the run
    std::unique_ptr<DryingRun> run;
};

InsertionSphere dropSphere(const Case& c);
// The fluid's and the DEM's cross-key checks, the drop's and the surface mode's, without
// building anything. Throws CaseError naming the key.
void checkDryingCase(const Case& c);
DryingSetup buildDrying(const Case& c);

} // namespace granula
