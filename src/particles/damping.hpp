#pragma once
// Viscous normal damping, MODEL.md §1 eq. 5: F_v = -gamma sqrt(rbar delta) (v_ij . n) n,
// gamma in Pa s. (The printed eq. 5 has sqrt(rbar) h; only sqrt(rbar delta) gives a force.)
namespace granula {

inline double dampingForce(double gamma, double s, double normalVelocity) {
    return -gamma * s * normalVelocity;
}

} // namespace granula
