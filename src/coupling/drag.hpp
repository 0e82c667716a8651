#pragma once
// Stokes drag on a particle, MODEL.md §2 (paper eq. 14):
//
//     F_s = 6 pi eta r (u_f - v_p),
//
// eta the viscosity and u_f the fluid velocity at the particle centre. Units: Pa s, m, m/s, N.
// Validity: particle Reynolds number << 1 (at r = 10 um, v = 1 m/s in water Re ~ 0.01).
// Where the particle straddles the surface, eta blends the two phases with the liquid
// fraction at the centre: eta = eta_l alpha + eta_g (1 - alpha), as for the fluid (§3).
#include "core/vec3.hpp"

#include <numbers>

namespace granula {

inline double stokesDragCoefficient(double eta, double r) {
    return 6.0 * std::numbers::pi * eta * r; // kg/s
}

inline Vec3 stokesDrag(double eta, double r, const Vec3& fluidVelocity, const Vec3& v) {
    return stokesDragCoefficient(eta, r) * (fluidVelocity - v);
}

inline double blendedViscosity(double liquid, double gas, double alpha) {
    return liquid * alpha + gas * (1.0 - alpha);
}

} // namespace granula
