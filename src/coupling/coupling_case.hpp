#pragma once
// The case-file keys of the particle-surface coupling (MODEL.md §2), declared once so that
// every case type with a liquid surface (the fixed-surface cases, the drying drop) reads them
// the same way: [surface] selects the representation by name, [capillary], [drag] and
// [pressure_force] the forces.
#include "core/case_file.hpp"
#include "coupling/particle_surface_coupling.hpp"
#include "fluid/fluid_solver.hpp"

namespace granula {

// fromFluid: a coupled case, where surface tension and viscosities are the fluid's keys and
// the surface is the liquid field (no analytic shape keys).
void declareCapillaryKeys(Schema& s, bool fromFluid = false);

SurfaceMode readSurfaceMode(const Case& c);
// The forces' parameters; cross-key checks (drag on without a viscosity) throw CaseError.
// With `fluid`, sigma and the viscosities are taken from it.
CouplingParams readCouplingParams(const Case& c, const FluidProperties* fluid = nullptr);
// surface.shape with its keys, for surface.mode = "analytic" (and to build a fixed alpha field).
Surface readAnalyticSurface(const Case& c);
// The alpha_gradient surface with its surface.* settings (no field yet).
AlphaGradientSurface readAlphaGradientSurface(const Case& c);

} // namespace granula
