#pragma once
// The fluid validations as plain functions (MODEL.md §3), shared by `granula validate` (full
// size) and the test suite (reduced size).
#include "fluid/fluid_solver.hpp"

#include <string>
#include <vector>

namespace granula {

// A drop at rest in a closed box: surface tension must balance the pressure jump 2σ/R exactly
// in the discrete equations, leaving only decaying parasitic currents.
struct StaticDropConfig {
    int cells = 30;
    double box = 1e-3;      // m
    double radius = 2.5e-4; // m
    FluidProperties fluid;
    double endTime = 2e-3;                                       // s
    int samples = 100;                                           // rows of the Ca(t) history
    PressureSolver pressureSolver = PressureSolver::Aggregation; // as a case's default
};

struct StaticDropResult {
    std::vector<double> time, capillaryNumber, laplaceError;
    double laplaceMeasured = 0, laplaceExact = 0; // Pa, at the end
    double volumeDrift = 0;                       // max |V/V0 − 1|
    double wallSeconds = 0;
    long steps = 0;
    double dt = 0;
    double cellStepsPerSecond = 0;
};

StaticDropResult runStaticDrop(const StaticDropConfig& c);
// Mean pressure inside (r < R − 2Δx) minus outside (r > R + 2Δx).
double laplaceJump(const FluidSolver& s, const Vec3& centre, double radius);

} // namespace granula
