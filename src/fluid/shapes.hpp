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

#include <functional>

namespace granula {

// The same for any shape given as a level set phi (phi < 0 inside the liquid, |∇phi| ~ 1 near
// the surface): each sub-cell is cut by the plane phi + ∇phi·(x − x_sub) = 0.
void fillLevelSet(const Grid& g, const std::function<double(const Vec3&)>& phi,
                  std::vector<double>& alpha, int subSamples = 8);

} // namespace granula
