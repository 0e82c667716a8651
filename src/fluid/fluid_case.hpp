#pragma once
// Case-file keys of the two-phase flow and the evaporation (MODEL.md §3, table 2), and the
// solver they build. Shared by `simulation.type = "fluid"` and the coupled run.
#include "core/case_file.hpp"
#include "evaporation/evaporation.hpp"
#include "fluid/fluid_solver.hpp"

#include <memory>

namespace granula {

void declareFluidKeys(Schema& s);

struct FluidSetup {
    std::unique_ptr<FluidSolver> solver;
    bool evaporation = false;
    EvaporationParams evap;
    double temperature = 0; // K
    Vec3 dropCentre;
    double dropRadius = 0;
};

Grid readFluidGrid(const Case& c);
FluidProperties readFluidProperties(const Case& c);
FluidOptions readFluidOptions(const Case& c);
EvaporationParams readEvaporation(const Case& c, double* temperature = nullptr);
// The cross-key checks of buildFluid without building anything (the drop inside the box, the
// boundaries in pairs, ...), for `granula info` and a study's check before its runs start.
// Throws CaseError naming the key.
void checkFluidCase(const Case& c);
FluidSetup buildFluid(const Case& c);

} // namespace granula
