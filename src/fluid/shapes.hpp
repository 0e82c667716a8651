#pragma once
// Initial liquid fractions: the volume fraction of each cell inside a sphere, from sub-cells
// each cut exactly by the sphere's tangent plane at the sub-cell centre (error ~ (h/R)² per
// cut sub-cell, h = dx/subSamples); cells wholly inside or outside are exact.
#include "core/grid.hpp"

#include <vector>

namespace granula {

void fillSphere(const Grid& g, const Vec3& centre, double radius, std::vector<double>& alpha,
                int subSamples = 8);

} // namespace granula
