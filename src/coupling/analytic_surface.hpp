#pragma once
// Analytic surfaces given in the case file (MODEL.md §2, fixed-surface validations of §3):
// a plane, and a sphere with the liquid inside (a drop) or outside (a bubble).
// Exact h_c, normal and curvature; the liquid fraction at the centre is the immersed volume
// fraction of the particle, (1/2 + 3x/4 - x^3/4) with x = h_c/r clamped to [-1, 1], so the
// blended drag viscosity changes continuously as the particle crosses.
#include "coupling/surface_sample.hpp"

#include <algorithm>
#include <cmath>

namespace granula {

inline double immersedFraction(double h, double r) {
    const double x = std::clamp(h / r, -1.0, 1.0);
    return 0.5 + 0.75 * x - 0.25 * x * x * x;
}

// The plane through `point` with unit `normal` pointing into the liquid.
struct PlaneSurface {
    Vec3 point;
    Vec3 normal{0, 0, 1};

    SurfaceSample sample(const Vec3& x, double r, bool = true) const {
        SurfaceSample s;
        s.surface = true;
        s.h = dot(x - point, normal);
        s.normal = normal;
        s.liquidFraction = immersedFraction(s.h, r);
        return s;
    }
};

struct SphereSurface {
    Vec3 centre;
    double radius = 0.0;
    bool liquidInside = true;

    SurfaceSample sample(const Vec3& x, double r, bool = true) const {
        SurfaceSample s;
        const Vec3 d = x - centre;
        const double l = norm(d);
        const double sign = liquidInside ? 1.0 : -1.0;
        s.h = sign * (radius - l);
        s.surface = l > 0.0;
        s.normal = s.surface ? d * (-sign / l) : Vec3{};
        s.curvature = sign * 2.0 / radius;
        s.liquidFraction = immersedFraction(s.h, r);
        return s;
    }
};

} // namespace granula
