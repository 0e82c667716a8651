#pragma once
// What a particle needs to know about the liquid surface near it (MODEL.md §2): the signed
// distance h_c of its centre (positive in the liquid), the unit normal into the liquid, the
// total curvature (for the pressure force) and the liquid fraction at the centre (for the
// viscosity of the drag). Every surface representation answers the same question, with
// sample(x, r, wantLiquidFraction): the fraction is left 0 where it is not wanted and costs a
// separate interpolation (PLIC).
#include "core/vec3.hpp"

namespace granula {

struct SurfaceSample {
    bool surface = false;        // a surface is defined near the point (h_c and normal valid)
    double h = 0.0;              // m
    Vec3 normal;                 // unit, into the liquid
    double curvature = 0.0;      // 1/m, total (2/R for a drop)
    double liquidFraction = 0.0; // at the centre, 0..1
};

} // namespace granula
