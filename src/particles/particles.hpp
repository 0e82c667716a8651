#pragma once
// Particle state as structure of arrays: each property is one contiguous array, so the hot
// loops (kick, drift, contact forces) stream through exactly the data they need.
#include "core/vec3.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace granula {

struct Particles {
    std::vector<Vec3> position;
    std::vector<Vec3> velocity;
    std::vector<Vec3> force;    // total force of the current step
    std::vector<Vec3> external; // coupling forces, held by the caller across DEM sub-steps
    std::vector<double> radius;
    std::vector<double> mass;
    std::vector<double> invMass;
    std::vector<std::int64_t> id; // stable identity for output

    std::size_t size() const { return position.size(); }
    void add(const Vec3& x, const Vec3& v, double r, double density);
    void reserve(std::size_t n);
    double maxRadius() const;
};

} // namespace granula
