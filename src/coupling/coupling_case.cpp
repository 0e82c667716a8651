#include "coupling/coupling_case.hpp"

#include <numbers>

namespace granula {

void declareCapillaryKeys(Schema& s, bool fromFluid) {
    s.text("surface.mode", "how particles see the liquid surface")
        .oneOf(surfaceModeNames())
        .defaultsTo(std::string("alpha_gradient"));
    if (!fromFluid) {
        s.text("surface.shape", "analytic surface: a plane or a sphere")
            .oneOf({"plane", "sphere"})
            .defaultsTo(std::string("plane"));
        s.vector("surface.point", "m", "plane: a point on it").optional();
        s.vector("surface.normal", "", "plane: normal pointing into the liquid")
            .defaultsTo(Vec3(0, 0, 1));
        s.vector("surface.centre", "m", "sphere: its centre").optional();
        s.real("surface.radius", "m", "sphere: its radius").positive().optional();
        s.boolean("surface.liquid_inside", "sphere: the liquid is inside (a drop)")
            .defaultsTo(true);
    }
    s.real("surface.min_gradient", "", "alpha_gradient: no surface where |grad alpha| dx is below")
        .range(0.0, 1.0, true, false)
        .defaultsTo(1e-3);
    s.boolean("surface.alpha_smoothing",
              "alpha_gradient: read alpha averaged over three cells (exact on grid-aligned "
              "planes); false: the raw field, as printed")
        .defaultsTo(true);

    s.boolean("capillary.enabled", "capillary force of eq. 18").defaultsTo(true);
    if (!fromFluid) s.real("capillary.surface_tension", "N/m", "surface tension sigma").positive();
    s.real("capillary.contact_angle", "deg", "contact angle Theta, through the liquid")
        .range(0.0, 180.0);
    s.text("capillary.law", "line_tension: eq. 18 (the paper); surface_energy: "
                            "2 pi r sigma (cos Theta + cos omega)")
        .oneOf({"line_tension", "surface_energy"})
        .defaultsTo(std::string("line_tension"));

    s.boolean("drag.enabled", "Stokes drag of eq. 14").defaultsTo(false);
    if (!fromFluid) {
        s.real("drag.liquid_viscosity", "Pa s", "viscosity of the liquid").nonNegative().optional();
        s.real("drag.gas_viscosity", "Pa s", "viscosity of the gas").nonNegative().optional();
        s.vector("drag.fluid_velocity", "m/s", "fluid velocity where no flow field is computed")
            .defaultsTo(Vec3(0, 0, 0));
    }

    s.boolean("pressure_force.enabled", "pressure force of eq. 16 (off in the paper)")
        .defaultsTo(false);
}

SurfaceMode readSurfaceMode(const Case& c) {
    return surfaceModeFromName(c.text("surface.mode"));
}

AlphaGradientSurface readAlphaGradientSurface(const Case& c) {
    AlphaGradientSurface a;
    a.minGradientDx = c.real("surface.min_gradient");
    a.smoothAlpha = c.boolean("surface.alpha_smoothing");
    return a;
}

CouplingParams readCouplingParams(const Case& c, const FluidProperties* fluid) {
    CouplingParams p;
    p.capillary = c.boolean("capillary.enabled");
    const CapillaryLaw law = c.text("capillary.law") == "surface_energy"
                                 ? CapillaryLaw::SurfaceEnergy
                                 : CapillaryLaw::LineTension;
    p.law = CapillaryLawParams::from(
        fluid ? fluid->surfaceTension : c.real("capillary.surface_tension"),
        c.real("capillary.contact_angle") * std::numbers::pi / 180.0, law);
    p.drag = c.boolean("drag.enabled");
    if (fluid) {
        p.liquidViscosity = fluid->liquidViscosity;
        p.gasViscosity = fluid->gasViscosity;
        p.pressure = c.boolean("pressure_force.enabled");
        return p;
    }
    if (p.drag) {
        for (const char* k : {"drag.liquid_viscosity", "drag.gas_viscosity"})
            if (!c.has(k)) c.fail(k, "needed when drag.enabled = true");
        p.liquidViscosity = c.real("drag.liquid_viscosity");
        p.gasViscosity = c.real("drag.gas_viscosity");
    }
    p.fluidVelocity = c.vector("drag.fluid_velocity");
    p.pressure = c.boolean("pressure_force.enabled");
    return p;
}

Surface readAnalyticSurface(const Case& c) {
    if (c.text("surface.shape") == "sphere") {
        for (const char* k : {"surface.centre", "surface.radius"})
            if (!c.has(k)) c.fail(k, "needed when surface.shape = \"sphere\"");
        return SphereSurface{c.vector("surface.centre"), c.real("surface.radius"),
                             c.boolean("surface.liquid_inside")};
    }
    if (!c.has("surface.point")) c.fail("surface.point", "needed when surface.shape = \"plane\"");
    const Vec3 n = c.vector("surface.normal");
    if (!(norm(n) > 0.0)) c.fail("surface.normal", "must not be zero");
    return PlaneSurface{c.vector("surface.point"), n / norm(n)};
}

} // namespace granula
