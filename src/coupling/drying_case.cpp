#include "coupling/drying_case.hpp"

#include "coupling/coupling_case.hpp"

namespace granula {

void declareDryingKeys(Schema& s) {
    declareFluidKeys(s);
    declareDemKeys(s, DemKeyOptions{false, false});
    declareCapillaryKeys(s, true);
    s.real("drying.end_liquid_fraction", "", "the drop is dry below this fraction of its liquid")
        .range(0.0, 1.0, true, true)
        .defaultsTo(1e-3);
    s.text("coupling.reaction_weights",
           "how the particles' reaction is spread on the grid: liquid (the interpolation "
           "weights times alpha: onto the liquid the particle pulls on) or trilinear (MODEL.md "
           "eq. 13 literally, half of it onto the gas; see docs/VALIDATION.md)")
        .oneOf({"liquid", "trilinear"})
        .defaultsTo(std::string("liquid"));
    s.real("evaporation.speedup", "", "factor on the evaporation rate (saves time; see docs)")
        .range(1.0, 100.0)
        .defaultsTo(1.0);
}

InsertionSphere dropSphere(const Case& c) {
    const Grid g = readFluidGrid(c);
    return {c.has("drop.centre") ? c.vector("drop.centre") : g.origin + 0.5 * g.extent(),
            0.5 * c.real("drop.diameter"), "drop.diameter"};
}

DryingSetup buildDrying(const Case& c) {
    DryingSetup b;
    b.fluid = buildFluid(c);
    if (b.fluid.dropRadius <= 0) c.fail("drop.diameter", "a drying case needs a drop");
    const SurfaceMode mode = readSurfaceMode(c);
    if (mode == SurfaceMode::Analytic)
        c.fail("surface.mode", "a drying case takes the surface from the liquid field: allowed "
                               "\"alpha_gradient\" or \"plic\"");
    b.dem = buildDem(c, dropSphere(c));
    const FluidProperties props = b.fluid.solver->properties();
    const CouplingParams params = readCouplingParams(c, &props);
    Surface surface;
    if (mode == SurfaceMode::Plic)
        surface = PlicSurface{};
    else
        surface = readAlphaGradientSurface(c);
    EvaporationParams evap = b.fluid.evap;
    evap.diffusion *= c.real("evaporation.speedup");
    b.run = std::make_unique<DryingRun>(
        std::move(b.fluid.solver), std::move(b.dem.dem), ParticleSurfaceCoupling(params, surface),
        b.fluid.evaporation, evap, b.dem.dt, c.text("coupling.reaction_weights") == "liquid");
    return b;
}

} // namespace granula
