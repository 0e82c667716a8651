#pragma once
// Initial state: random non-overlapping spheres inside a sphere (the drop) at a target solid
// volume fraction. Seeded and reproducible.
#include "core/vec3.hpp"

#include <cstdint>
#include <vector>

namespace granula {

struct InsertionResult {
    std::vector<Vec3> centres;
    double solidFraction = 0.0; // achieved, of the container sphere
    long attempts = 0;
};

// Random sequential addition of equal spheres of radius r, wholly inside the sphere
// (centre, containerRadius), until `count` are placed. Throws if it cannot get there.
// The result is ordered along a space-filling curve so neighbours sit close in memory.
// With centresOnly, only the centres must lie inside (spheres may stick out by up to r): small
// drops, a few particles across, cannot hold 30 vol% of whole spheres by random insertion.
InsertionResult insertInSphere(const Vec3& centre, double containerRadius, double r,
                               std::size_t count, std::uint64_t seed, bool centresOnly = false);

// The permutation that orders points along a Morton curve over the cube [lo, lo + extent]^3
// (points outside are clamped to its faces): order[k] is the index of the k-th point.
std::vector<std::size_t> spaceFillingOrder(const std::vector<Vec3>& x, const Vec3& lo,
                                           double extent);

// Number of spheres of radius r that fill `solidFraction` of a sphere of radius R.
std::size_t particleCountFor(double containerRadius, double r, double solidFraction);

} // namespace granula
