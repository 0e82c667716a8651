#pragma once
// Convex hulls through qhull: the hull of a point set, and the hull of a set of equal spheres
// from Steiner's formula (exact for equal spheres, MODEL.md §5):
//   V(r) = V + S r + M r^2 + (4/3) pi r^3,  M = (1/2) sum over edges of length x exterior angle.
#include "core/vec3.hpp"

#include <vector>

namespace granula {

struct HullMeasures {
    double volume = 0;          // V of the hull of the points
    double area = 0;            // S
    double meanBreadthTerm = 0; // M (integral of mean curvature over the edges)
    int facets = 0;
};

// Throws std::runtime_error if the points are degenerate (fewer than 4, or coplanar).
HullMeasures convexHull(const std::vector<Vec3>& points);

// Volume of the convex hull of equal spheres of radius r centred at `centres`.
double sphereHullVolume(const std::vector<Vec3>& centres, double r);

} // namespace granula
