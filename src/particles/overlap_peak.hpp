#pragma once
// Where the largest overlap of a blow-up is, so that its message can name the place: the
// pairs of a neighbour list built afresh, and the walls; it runs once, when a run already
// stops. The measure is the DEM diagnostics' own, overlap / min(r_i, r_j) (a wall:
// overlap / r_i).
#include "particles/particles.hpp"
#include "particles/walls.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace granula {

struct OverlapPeak {
    double overRadius = 0;
    std::size_t i = 0, j = 0; // the particles (indices); j unused for a wall
    int wall = -1;            // the wall's index, or -1 for a pair
    Vec3 position;            // the contact point, m
};

OverlapPeak largestOverlap(const Particles& p, const std::vector<Wall>& walls);

// "between particles 12 and 40 at (x, y, z) m" / "of particle 12 with the wall at z = 0 m
// (normal (0, 0, 1)), at (x, y, z) m", with the particles' ids.
std::string describeOverlap(const OverlapPeak& peak, const Particles& p,
                            const std::vector<Wall>& walls);

// A blow-up's whole overlap clause. `reported` is the figure of the last force evaluation; the
// place comes from `peak`, searched in the current positions, which the step that blew up may
// have moved on. Where the two differ the clause gives both, so it never reads as a contradiction:
// "an overlap reached 1.3 radii, between particles …", or "… at the last force evaluation; in
// the current positions the largest is 0.8 radii, between …", or "…; in the current positions
// no particles overlap".
std::string describeOverlapBlowUp(double reported, const OverlapPeak& peak, const Particles& p,
                                  const std::vector<Wall>& walls);

// "particle 12 (position (…) m, velocity (…) m/s)" for the first particle with a non-finite
// position or velocity; "" where all are finite.
std::string describeNonFiniteParticle(const Particles& p);

} // namespace granula
