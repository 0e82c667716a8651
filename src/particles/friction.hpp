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
        const double len2 = norm2(xi);
        xi -= xn * n;
        const double l2 = norm2(xi);
        if (l2 > 0.0) xi *= std::sqrt(len2 / l2);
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
