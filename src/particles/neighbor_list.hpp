#pragma once
// Cell list + Verlet list with a skin (half list: each pair once, j > i), and the per-contact
// state (friction history, wet/dry) stored alongside each pair. The list is rebuilt when some
// particle has moved more than half the skin since the last build; contact state is carried
// over from the old list to the new one so that a rebuild is invisible to the physics.
#include "core/vec3.hpp"

#include <cstdint>
#include <vector>

namespace granula {

struct Particles;

class NeighborList {
  public:
    void setSkin(double skin) { skin_ = skin; }
    double skin() const { return skin_; }

    bool needsRebuild(const Particles& p) const;
    // Positions at the last build: a particle farther than skin/2 from its entry calls for a
    // rebuild (Dem checks it inside its drift loop instead of calling needsRebuild).
    const std::vector<Vec3>& positionsAtBuild() const { return positionAtBuild_; }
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
    std::vector<std::uint32_t> oldOffset_, oldNeighbor_;
    std::vector<Vec3> oldShear_;
    std::vector<std::uint8_t> oldFlags_;
};

// Every pair within r_i + r_j + skin by brute force (for tests).
std::vector<std::pair<std::uint32_t, std::uint32_t>> bruteForcePairs(const Particles& p,
                                                                     double skin);

} // namespace granula
