#pragma once
// Cohesion on the exact intersection area, MODEL.md §1 eq. 6: F_c = -omega_A pi a^2 n, with a
// the radius of the circle where the two spheres intersect. omega_A in N/m^2.
#include <numbers>

namespace granula {

// a^2 = ((ri+rj)^2 - d^2)(d^2 - (ri-rj)^2) / (4 d^2), for two spheres at centre distance d.
inline double intersectionRadius2(double ri, double rj, double d2) {
    const double s = ri + rj, t = ri - rj;
    return (s * s - d2) * (d2 - t * t) / (4.0 * d2);
}
// The same with 1/d^2 given (the hot loop has it from the division that gives the normal).
inline double intersectionRadius2(double ri, double rj, double d2, double invD2) {
    const double s = ri + rj, t = ri - rj;
    return 0.25 * (s * s - d2) * (d2 - t * t) * invD2;
}
// A sphere on a plane (infinite radius): a^2 = delta (2 r - delta).
inline double wallIntersectionRadius2(double r, double overlap) {
    return overlap * (2.0 * r - overlap);
}
// Magnitude along -n (attractive).
inline double cohesionForce(double omega, double a2) {
    return omega * std::numbers::pi * a2;
}

} // namespace granula
