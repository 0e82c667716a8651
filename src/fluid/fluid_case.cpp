#include "fluid/fluid_case.hpp"

#include "evaporation/vapour.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace granula {

namespace {

const char* const kSides[6] = {"x_low", "x_high", "y_low", "y_high", "z_low", "z_high"};

BoundaryKind boundaryKind(const std::string& s) {
    if (s == "free-slip") return BoundaryKind::FreeSlip;
    if (s == "periodic") return BoundaryKind::Periodic;
    return BoundaryKind::NoSlip;
}

} // namespace

void declareFluidKeys(Schema& s) {
    s.vector("domain.min", "m", "lower corner of the box").defaultsTo(Vec3{});
    s.vector("domain.max", "m", "upper corner of the box");
    s.integer("grid.nx", "cells along x (cubic cells: the other counts follow the box)")
        .range(3, 4096);
    s.integer("grid.ny", "cells along y (unset: from the box and nx)").range(3, 4096).optional();
    s.integer("grid.nz", "cells along z (unset: from the box and nx)").range(3, 4096).optional();

    s.real("fluid.liquid_density", "kg/m^3", "rho_l").positive().defaultsTo(1000.0);
    s.real("fluid.gas_density", "kg/m^3", "rho_g (air at 150 °C)").positive().defaultsTo(0.83);
    s.real("fluid.liquid_viscosity", "Pa s", "eta_l (the paper: 0.1, raised 100x)")
        .nonNegative()
        .defaultsTo(0.1);
    s.real("fluid.gas_viscosity", "Pa s", "eta_g (air at 150 °C)").nonNegative().defaultsTo(2.4e-5);
    s.real("fluid.surface_tension", "N/m", "sigma").nonNegative().defaultsTo(7.07e-3);
    s.vector("fluid.gravity", "m/s^2", "gravitational acceleration").defaultsTo(Vec3{});

    s.vector("drop.centre", "m", "centre of the initial spherical drop (unset: box centre)")
        .optional();
    s.real("drop.diameter", "m", "diameter of the initial drop (0: no liquid)")
        .nonNegative()
        .defaultsTo(500e-6);

    for (const char* side : kSides)
        s.text(std::string("boundary.") + side, "no-slip, free-slip or periodic (pairs)")
            .oneOf({"no-slip", "free-slip", "periodic"})
            .defaultsTo(std::string("no-slip"));

    s.real("solver.cfl", "", "advective Courant number")
        .range(0.0, 0.5, true, false)
        .defaultsTo(0.3);
    s.real("solver.capillary_factor", "", "fraction of the capillary step limit used")
        .range(0.0, 1.0, true, false)
        .defaultsTo(1.0);
    s.real("solver.max_time_step", "s", "upper bound on the step (unset: none)")
        .positive()
        .optional();
    s.boolean("solver.conserve_surface_momentum",
              "remove the net force of the discrete surface tension (a closed surface has none)")
        .defaultsTo(true);
    s.real("solver.pressure_tolerance", "", "relative residual of the pressure solve")
        .range(1e-16, 1e-3)
        .defaultsTo(1e-10);
    s.text("solver.pressure_solver",
           "aggregation (granula's own multigrid CG, on all threads) or pfmg (hypre's "
           "PFMG-CG, on one thread, with the DEM sub-steps beside it); docs/BENCHMARKS.md")
        .oneOf({"pfmg", "aggregation"})
        .defaultsTo(std::string("aggregation"));
    s.real("solver.viscous_tolerance", "", "relative residual of the implicit viscous solves")
        .range(1e-16, 1e-2)
        .defaultsTo(1e-6);
    s.text("solver.viscous_solver",
           "red_black (CG on the black cells' Schur complement, about half the iterations) or "
           "jacobi (diagonally preconditioned CG on all cells); docs/BENCHMARKS.md")
        .oneOf({"red_black", "jacobi"})
        .defaultsTo(std::string("red_black"));
    s.boolean("solver.advect_momentum", "include u.grad(u)").defaultsTo(true);
    s.boolean("solver.conservative_momentum",
              "advect rho u with the VoF's mass fluxes (conserves momentum across the interface; "
              "false: u.grad(u), which lets a drying drop drift; docs/VALIDATION.md)")
        .defaultsTo(true);
    s.boolean("output.momentum_budget",
              "write momentum_budget.csv: where the momentum of fluid and particles changes, "
              "term by term (a diagnostic; docs/VALIDATION.md)")
        .defaultsTo(false);

    s.boolean("evaporation.enabled", "apply the evaporation sink of eq. 12").defaultsTo(false);
    s.real("evaporation.diffusion_coefficient", "m^2/s", "vapour diffusion coefficient D")
        .nonNegative()
        .defaultsTo(20.7e-6);
    s.real("evaporation.temperature", "K", "isothermal drop temperature (table 2: 150 °C)")
        .range(274.0, 647.0)
        .defaultsTo(423.15);
    s.real("evaporation.surface_vapour_density", "kg/m^3",
           "c_f (unset: saturated water vapour at the temperature, ideal gas)")
        .nonNegative()
        .optional();
    s.real("evaporation.ambient_vapour_density", "kg/m^3", "c_inf, far-field vapour density")
        .nonNegative()
        .defaultsTo(0.0);
}

Grid readFluidGrid(const Case& c) {
    const Vec3 lo = c.vector("domain.min"), hi = c.vector("domain.max");
    const Vec3 L = hi - lo;
    for (int d = 0; d < 3; ++d)
        if (!(L[d] > 0)) c.fail("domain.max", "must exceed domain.min on every axis");
    Grid g;
    g.origin = lo;
    g.nx = int(c.integer("grid.nx"));
    g.dx = L.x / g.nx;
    auto count = [&](const char* key, double len) {
        const int n = c.has(key) ? int(c.integer(key)) : int(std::lround(len / g.dx));
        if (std::abs(n * g.dx - len) > 1e-9 * len)
            c.fail(c.has(key) ? key : "grid.nx",
                   fmt::format("cells must be cubic: the box edge {:.6g} m is not a whole number "
                               "of cells of {:.6g} m",
                               len, g.dx));
        if (n < 3) c.fail(key, "at least 3 cells per axis");
        return n;
    };
    g.ny = count("grid.ny", L.y);
    g.nz = count("grid.nz", L.z);
    return g;
}

FluidProperties readFluidProperties(const Case& c) {
    FluidProperties p;
    p.liquidDensity = c.real("fluid.liquid_density");
    p.gasDensity = c.real("fluid.gas_density");
    p.liquidViscosity = c.real("fluid.liquid_viscosity");
    p.gasViscosity = c.real("fluid.gas_viscosity");
    p.surfaceTension = c.real("fluid.surface_tension");
    p.gravity = c.vector("fluid.gravity");
    return p;
}

FluidOptions readFluidOptions(const Case& c) {
    FluidOptions o;
    for (int s = 0; s < 6; ++s)
        o.boundaries[s] = boundaryKind(c.text(std::string("boundary.") + kSides[s]));
    for (int d = 0; d < 3; ++d)
        if ((o.boundaries[2 * d] == BoundaryKind::Periodic) !=
            (o.boundaries[2 * d + 1] == BoundaryKind::Periodic))
            c.fail(std::string("boundary.") + kSides[2 * d],
                   fmt::format("periodic only in pairs: set boundary.{} to periodic too",
                               kSides[2 * d + 1]));
    o.cfl = c.real("solver.cfl");
    o.capillaryFactor = c.real("solver.capillary_factor");
    o.pressureTolerance = c.real("solver.pressure_tolerance");
    o.pressureSolver = c.text("solver.pressure_solver") == "aggregation"
                           ? PressureSolver::Aggregation
                           : PressureSolver::Pfmg;
    o.viscousTolerance = c.real("solver.viscous_tolerance");
    o.viscousSolver = c.text("solver.viscous_solver") == "jacobi" ? ViscousSolver::Jacobi
                                                                  : ViscousSolver::RedBlack;
    o.conserveSurfaceMomentum = c.boolean("solver.conserve_surface_momentum");
    o.conservativeMomentum = c.boolean("solver.conservative_momentum");
    o.advectMomentum = c.boolean("solver.advect_momentum");
    o.momentumBudget = c.boolean("output.momentum_budget");
    return o;
}

EvaporationParams readEvaporation(const Case& c, double* temperature) {
    EvaporationParams e;
    const double T = c.real("evaporation.temperature");
    if (temperature) *temperature = T;
    e.diffusion = c.real("evaporation.diffusion_coefficient");
    e.surfaceVapour = c.has("evaporation.surface_vapour_density")
                          ? c.real("evaporation.surface_vapour_density")
                          : saturatedVapourDensity(T);
    e.ambientVapour = c.real("evaporation.ambient_vapour_density");
    e.liquidDensity = c.real("fluid.liquid_density");
    return e;
}

namespace {

// The drop's centre (drop.centre, or the box's centre) and radius; a drop must fit in the box.
std::pair<Vec3, double> dropInBox(const Case& c, const Grid& g) {
    const Vec3 centre =
        c.has("drop.centre") ? c.vector("drop.centre") : g.origin + 0.5 * g.extent();
    const double radius = 0.5 * c.real("drop.diameter");
    const Vec3 lo = g.origin, hi = g.origin + g.extent();
    double room = std::numeric_limits<double>::infinity(); // the largest radius that fits
    for (int d = 0; d < 3; ++d) room = std::min({room, centre[d] - lo[d], hi[d] - centre[d]});
    if (radius > 0 && c.given("drop.centre") && !(room > 0))
        c.fail("drop.centre", fmt::format("the drop's centre is not inside the box: allowed "
                                          "[{:g}, {:g}] x [{:g}, {:g}] x [{:g}, {:g}] m",
                                          lo.x, hi.x, lo.y, hi.y, lo.z, hi.z));
    if (radius > room)
        c.fail("drop.diameter",
               c.given("drop.centre")
                   ? fmt::format("the drop does not fit in the box about its centre drop.centre "
                                 "= [{:g}, {:g}, {:g}] ({}): allowed (0, {:g}] m",
                                 centre.x, centre.y, centre.z, c.where("drop.centre"), 2 * room)
                   : fmt::format("the drop does not fit in the box about its centre: allowed "
                                 "(0, {:g}] m",
                                 2 * room));
    return {centre, radius};
}

} // namespace

void checkFluidCase(const Case& c) {
    dropInBox(c, readFluidGrid(c));
    readFluidProperties(c);
    readFluidOptions(c);
    readEvaporation(c);
}

FluidSetup buildFluid(const Case& c) {
    FluidSetup s;
    const Grid g = readFluidGrid(c);
    const auto [centre, radius] = dropInBox(c, g);
    s.solver = std::make_unique<FluidSolver>(g, readFluidProperties(c), readFluidOptions(c));
    s.dropCentre = centre, s.dropRadius = radius;
    if (s.dropRadius > 0) s.solver->setSphere(s.dropCentre, s.dropRadius);
    s.evaporation = c.boolean("evaporation.enabled");
    s.evap = readEvaporation(c, &s.temperature);
    return s;
}

} // namespace granula
