#pragma once
// Hertz elastic normal force, MODEL.md §1 eq. 4:  F_e = (2/3) Ebar sqrt(rbar) delta^{3/2} n.
// Written with s = sqrt(rbar delta), which the damping and Mindlin terms reuse:
// F_e = (2/3) Ebar s delta. Units: Pa, m -> N. Valid for delta > 0 (the model applies it far
// beyond Hertz's small-strain range on purpose, see MODEL.md "Scale of the overlaps").
namespace granula {

inline double hertzForce(double effectiveModulus, double s, double overlap) {
    return (2.0 / 3.0) * effectiveModulus * s * overlap;
}
// Stored elastic energy, the integral of the force: (4/15) Ebar sqrt(rbar) delta^{5/2}.
inline double hertzEnergy(double effectiveModulus, double s, double overlap) {
    return (4.0 / 15.0) * effectiveModulus * s * overlap * overlap;
}

} // namespace granula
