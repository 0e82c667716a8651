#pragma once
// The paper's contact law (MODEL.md §1) assembled from its four terms. The same kernel serves
// particle-particle and particle-wall contacts: a wall is a sphere of infinite radius, so only
// the geometry (rbar, a^2) differs.
#include "particles/cohesion.hpp"
#include "particles/damping.hpp"
#include "particles/friction.hpp"
#include "particles/hertz.hpp"
#include "particles/material.hpp"

#include <cmath>
#include <cstdint>

namespace granula {

// Per-contact state bits, kept with the friction history.
enum ContactFlags : std::uint8_t {
    kTouching = 1, // the contact existed at the previous step
    kDry = 2,      // the bond has dried: it uses omega_dry and never re-wets
};

// Parameters of the law in the form the kernel needs, derived once from the material.
struct ContactLaw {
    double effectiveModulus = 0;   // Ebar
    double gamma = 0;              // damping, Pa s
    double mu = 0;                 // friction coefficient
    double mindlinCoefficient = 0; // 8 G*: kt = 8 G* sqrt(rbar delta)
    double fixedStiffness = -1;    // k of eq. 7 if the case gives one (kt = k sqrt(delta/rbar))
    double cohesionDry = 0, cohesionWet = 0;
    bool friction = true, cohesion = true;

    static ContactLaw from(const Material& m) {
        ContactLaw law;
        law.effectiveModulus = m.effectiveModulus();
        law.gamma = m.damping;
        law.mu = m.friction;
        law.mindlinCoefficient = 8.0 * m.effectiveShearModulus();
        law.fixedStiffness = m.tangentialStiffness ? *m.tangentialStiffness : -1.0;
        law.cohesionDry = m.cohesionDry;
        law.cohesionWet = m.cohesionWet;
        law.friction = m.friction > 0.0;
        return law;
    }

    double tangentialStiffness(double s, double rbar) const {
        return fixedStiffness >= 0.0 ? fixedStiffness * s / rbar : mindlinCoefficient * s;
    }
};

// One contact, given its geometry: n from j to i, overlap delta > 0, rbar, the intersection
// radius squared a2 and the relative velocity v_i - v_j. Returns the force on i and updates the
// history xi. `elastic` receives the stored normal elastic energy. FixedStiffness: the law has
// a fixed k (callers choose the instantiation from law.fixedStiffness >= 0, so the Mindlin path
// carries no division).
template <bool FixedStiffness>
inline Vec3 contactForce(const ContactLaw& law, const Vec3& n, double overlap, double rbar,
                         double a2, const Vec3& vij, double dt, Vec3& xi, bool dry,
                         double& elastic) {
    const double s = std::sqrt(rbar * overlap);
    const double vn = dot(vij, n);
    const double fe = hertzForce(law.effectiveModulus, s, overlap);
    const double fv = dampingForce(law.gamma, s, vn);
    double fn = fe + fv;
    if (law.cohesion) fn -= cohesionForce(dry ? law.cohesionDry : law.cohesionWet, a2);
    Vec3 f = fn * n;
    if (law.friction) {
        const Vec3 vt = vij - vn * n;
        const double kt =
            FixedStiffness ? law.fixedStiffness * s / rbar : law.mindlinCoefficient * s;
        f += frictionForce(xi, n, vt, dt, kt, law.mu * std::abs(fe + fv));
    }
    elastic = hertzEnergy(law.effectiveModulus, s, overlap);
    return f;
}

// The law as given (either stiffness), for callers outside the hot loop.
inline Vec3 contactForce(const ContactLaw& law, const Vec3& n, double overlap, double rbar,
                         double a2, const Vec3& vij, double dt, Vec3& xi, bool dry,
                         double& elastic) {
    return law.fixedStiffness >= 0.0
               ? contactForce<true>(law, n, overlap, rbar, a2, vij, dt, xi, dry, elastic)
               : contactForce<false>(law, n, overlap, rbar, a2, vij, dt, xi, dry, elastic);
}

} // namespace granula
