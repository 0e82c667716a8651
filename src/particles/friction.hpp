#pragma once
// Cundall-Strack friction with per-contact history, MODEL.md §1 eq. 7:
//   F_t = -min(k sqrt(delta/rbar) |xi|, mu |F_e + F_v|) xi/|xi|.
// xi accumulates the tangential relative displacement. Before each update it is turned into
// the current tangent plane (its length kept), so a rotating contact keeps its stored spring
// instead of leaking a normal component. When sliding, xi is cut back to the Coulomb limit so
// that the spring never stores more than it can release (cohesion does not enter the limit).
#include "core/vec3.hpp"

#include <cmath>

namespace granula {

// kt = k sqrt(delta/rbar); with the Mindlin default k = 8 G* rbar this is 8 G* sqrt(rbar delta).
inline Vec3 frictionForce(Vec3& xi, const Vec3& n, const Vec3& tangentialVelocity, double dt,
                          double kt, double coulombLimit) {
    const double xn = dot(xi, n);
    if (xn != 0.0) {
        const double len2 = norm2(xi), invLen2 = 1.0 / len2;
        xi -= xn * n;
        // Projection shortens xi^2 by xn^2: the length comes back with 1/sqrt(1 - e),
        // e = xn^2/xi^2. Normals turn little per step, and for e < 1e-3 the series to e^4 is
        // exact to 3e-16 and keeps a square root and a division off the contact's critical
        // path (1/len2 only needs the stored history).
        const double e = xn * xn * invLen2;
        if (e < 1e-3) {
            xi *= 1.0 + e * (0.5 + e * (0.375 + e * (0.3125 + e * 0.2734375)));
        } else {
            const double l2 = norm2(xi);
            if (l2 > 0.0) xi *= std::sqrt(len2 / l2);
        }
    }
    xi += tangentialVelocity * dt;
    Vec3 ft = -kt * xi;
    const double ft2 = norm2(ft);
    if (ft2 > coulombLimit * coulombLimit) {
        const double scale = coulombLimit / std::sqrt(ft2);
        xi *= scale;
        ft *= scale;
    }
    return ft;
}

} // namespace granula
