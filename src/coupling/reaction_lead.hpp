#pragma once
// One particle's reaction, θ of a step ahead (coupling.reaction_lead; DryingRun::leadReaction).
// F is the particle's coupling force of the step, `lent` what it still has lent to the fluid
// (F s of its last step with a force, s that step's stable length). The fluid gets
//
//     F + θ (F s - lent) / dt,
//
// and F s becomes the loan: what one step lends, the next pays back, so the fluid's running
// total is the particles' plus θ times the loans, whatever the steps. A particle with no
// force and no liquid about it (it left the drop) keeps its loan: paid back onto gas, the
// impulse would kick cells that hold almost no mass.
#include "core/vec3.hpp"

namespace granula {

inline Vec3 leadParticleReaction(const Vec3& F, Vec3& lent, double theta, double stableDt,
                                 double dt, bool liquidAbout) {
    if (isZero(F) && (isZero(lent) || !liquidAbout)) return Vec3{};
    const Vec3 now = F * stableDt;
    const Vec3 led = F + theta * (now - lent) * (1.0 / dt);
    lent = now;
    return led;
}

} // namespace granula
