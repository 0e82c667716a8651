#pragma once
// Plane walls, MODEL.md §1: a rigid body of the particles' material with infinite radius,
// so r̄ = r_i, m* = m_i, a^2 = delta (2 r_i - delta), k = 8 G* r_i. Cohesion and friction are
// switchable per wall. The normal points into the region where the particles live.
#include "core/vec3.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace granula {

struct Wall {
    Vec3 point;
    Vec3 normal; // unit
    bool cohesion = true;
    bool friction = true;
    // Per-particle contact state with this wall (same meaning as for pairs).
    std::vector<Vec3> shear;
    std::vector<std::uint8_t> flags;
};

// The six walls of an axis-aligned box, normals pointing inwards.
std::vector<Wall> boxWalls(const Vec3& lo, const Vec3& hi, bool cohesion, bool friction);

} // namespace granula
