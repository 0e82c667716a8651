#pragma once
// Cell list + Verlet list with a skin (half list: each pair once, j > i), and the per-contact
// state (friction history, wet/dry) stored alongside each pair. Contact state is carried over
// from the old list to the new one so that a rebuild is invisible to the physics.
//
// When to rebuild. The list holds every pair closer than r_i + r_j + skin at the build, so a pair
// it lacks can touch only once d_i + d_j >= skin, d being how far each particle has moved since.
// The usual test, some d > skin/2, is sufficient but not needed: a few particles rattling in
// place at a wall (undamped tangential springs do that) trip it every few steps, and rebuilding
// all particles for them cost half of a late drying run. So a particle beyond skin/2 only
// calls for the exact test, which the force evaluation of this very step needs: rebuild if a
// pair that touches now is not listed. Such a pair holds a particle beyond skin/2 (a mover),
// and the cells of the build around it hold the other. (A mover beyond the full skin may also
// have reached a wall it was not near at the build; Dem checks that.)
#include "core/vec3.hpp"

#include <cstdint>
#include <vector>

namespace granula {

struct Particles;

class NeighborList {
  public:
    void setSkin(double skin) { skin_ = skin; }
    double skin() const { return skin_; }

    // The exact test above; a particle farther than skin/2 from its position at the build is
    // what calls for it (Dem checks that inside its drift loop, then calls mustRebuild).
    bool needsRebuild(const Particles& p) const;
    bool mustRebuild(const Particles& p) const;
    const std::vector<Vec3>& positionsAtBuild() const { return positionAtBuild_; }
    // Whether j (> i) is listed as i's neighbour.
    bool listed(std::uint32_t i, std::uint32_t j) const;
    // The particles beyond skin/2 that the last mustRebuild found (when it returned false).
    const std::vector<std::uint32_t>& movers() const { return movers_; }
    void build(const Particles& p);

    // CSR layout: neighbours of i are neighbor[offset[i] .. offset[i+1]).
    std::vector<std::uint32_t> offset;
    std::vector<std::uint32_t> neighbor;
    std::vector<Vec3> shear;         // friction history xi of each pair
    std::vector<std::uint8_t> flags; // ContactFlags of each pair

    std::size_t pairs() const { return neighbor.size(); }
    long builds() const { return builds_; }

  private:
    double skin_ = 0.0;
    long builds_ = 0;
    std::vector<Vec3> positionAtBuild_;
    // Scratch reused between builds, so a rebuild allocates nothing once sizes settle.
    std::vector<std::uint32_t> cellStart_, cellOf_, sorted_, count_;
    std::vector<Vec3> cellX_;                             // positions in cell order
    std::vector<double> cellR_;                           // radii in cell order
    std::vector<std::vector<std::uint32_t>> threadPairs_; // each thread's part of the list
    std::vector<std::uint32_t> oldOffset_, oldNeighbor_;
    std::vector<Vec3> oldShear_;
    std::vector<std::uint8_t> oldFlags_;
    // The build's cells, which mustRebuild searches: origin, 1/edge, counts.
    Vec3 cellOrigin_;
    double cellInverse_ = 0, twoMaxRadius_ = 0;
    int cellCount_[3] = {1, 1, 1};
    mutable std::vector<std::uint32_t> movers_; // particles beyond skin/2, for mustRebuild
};

// Every pair within r_i + r_j + skin by brute force (for tests).
std::vector<std::pair<std::uint32_t, std::uint32_t>> bruteForcePairs(const Particles& p,
                                                                     double skin);

} // namespace granula
