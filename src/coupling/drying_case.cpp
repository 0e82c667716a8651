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
    s.boolean("drying.end_when_granule_dry",
              "with the stall check on, the run also ends at a window's end where the granule "
              "is dry (below drying.end_liquid_fraction of the liquid within a cell of it, the "
              "granule holding half of the particles) and its size settled, though films on the "
              "walls still dry")
        .defaultsTo(true);
    s.boolean("drying.end_when_liquid_on_walls",
              "with the stall check on, the run also ends at a window's end where all the liquid "
              "left lies in the cells along the box's walls (less than "
              "drying.end_liquid_fraction of the drop's liquid elsewhere) and the granule's "
              "size settled (of a drop torn apart, its largest piece's), though those films "
              "still dry slowly")
        .defaultsTo(true);
    s.real("drying.dry_granule_window", "",
           "with drying.end_when_granule_dry or drying.end_when_liquid_on_walls, the "
           "granule's size is also judged over "
           "windows of this fraction of the d2-law drying time, shorter than the stall "
           "window's (0: only at the stall window's ends; a shorter window judges nothing)")
        .range(0.01, 10.0)
        .orZero("only at the stall window's ends")
        .defaultsTo(0.05);
    // A stalled drying (coupling/drying_stall.hpp): compared over windows of simulated time.
    s.real("drying.stall_window", "",
           "the run ends as stalled when, over a window of this fraction of the d2-law drying "
           "time, the liquid left fell by less than drying.stall_liquid_loss of itself and the "
           "granule's radius of gyration (its largest contact cluster's) moved by less than "
           "drying.stall_shrinkage of itself (0: run on to the end time; a window shorter "
           "than 0.01 judges nothing)")
        .range(0.01, 10.0)
        .orZero("no check")
        .defaultsTo(0.2);
    s.real("drying.stall_liquid_loss", "",
           "a window that dries less than this fraction of the liquid left may be stalled "
           "(the d2-law dries at least 0.28 of it in a window of 0.2 of its drying time)")
        .range(0.0, 1.0, true, false)
        .defaultsTo(0.1);
    s.real("drying.stall_shrinkage", "",
           "a window in which the granule's radius of gyration moves by less than this "
           "fraction of itself may be stalled: the change of a line fitted through its history "
           "rows over the window, with twice the fit's standard error")
        .range(0.0, 1.0, true, false)
        .defaultsTo(1e-4);
    s.text("coupling.reaction_weights",
           "how the particles' reaction is spread on the grid: liquid (the interpolation "
           "weights times alpha: onto the liquid the particle pulls on) or trilinear (MODEL.md "
           "eq. 13 literally, half of it onto the gas; see docs/VALIDATION.md)")
        .oneOf({"liquid", "trilinear"})
        .defaultsTo(std::string("liquid"));
    s.real("coupling.reaction_lead", "",
           "how far ahead of the particles, in steps, the reaction is handed to the fluid: 0 is "
           "the paper's explicit exchange, one step late; 0.5 damps the lag's oscillation of a "
           "cohesive granule (docs/RESULTS.md); momentum is exchanged exactly either way")
        .range(0.0, 1.0)
        .defaultsTo(0.0);
    s.real("evaporation.speedup", "", "factor on the evaporation rate (saves time; see docs)")
        .range(1.0, 100.0)
        .defaultsTo(1.0);
}

InsertionSphere dropSphere(const Case& c) {
    const Grid g = readFluidGrid(c);
    return {c.has("drop.centre") ? c.vector("drop.centre") : g.origin + 0.5 * g.extent(),
            0.5 * c.real("drop.diameter"), "drop.diameter"};
}

void checkDryingCase(const Case& c) {
    checkFluidCase(c);
    if (!(c.real("drop.diameter") > 0)) c.fail("drop.diameter", "a drying case needs a drop");
    if (readSurfaceMode(c) == SurfaceMode::Analytic)
        c.fail("surface.mode", "a drying case takes the surface from the liquid field: allowed "
                               "\"alpha_gradient\" or \"plic\"");
    checkDemCase(c, dropSphere(c));
    const FluidProperties props = readFluidProperties(c);
    readCouplingParams(c, &props);
}

DryingSetup buildDrying(const Case& c) {
    checkDryingCase(c);
    DryingSetup b;
    b.fluid = buildFluid(c);
    const SurfaceMode mode = readSurfaceMode(c);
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
    b.run->setReactionLead(c.real("coupling.reaction_lead"));
    return b;
}

} // namespace granula
