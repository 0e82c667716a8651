#pragma once
// The case-file keys of the particle-surface coupling (MODEL.md §2), declared once so that
// every case type with a liquid surface (the fixed-surface cases, the drying drop) reads them
// the same way: [surface] selects the representation by name, [capillary], [drag] and
// [pressure_force] the forces.
#include "core/case_file.hpp"
#include "coupling/particle_surface_coupling.hpp"

namespace granula {

void declareCapillaryKeys(Schema& s);

SurfaceMode readSurfaceMode(const Case& c);
// The forces' parameters; cross-key checks (drag on without a viscosity) throw CaseError.
CouplingParams readCouplingParams(const Case& c);
// surface.shape with its keys, for surface.mode = "analytic" (and to build a fixed alpha field).
Surface readAnalyticSurface(const Case& c);
double readMinGradient(const Case& c);

} // namespace granula
