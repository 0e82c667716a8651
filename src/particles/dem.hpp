#pragma once
// The DEM engine (MODEL.md §1): velocity Verlet over the particle arrays, contact forces from
// the Verlet list, plane walls, body forces and a per-particle external force that the
// coupling fills. One call to step() is one DEM time step.
#include "core/grid.hpp"
#include "particles/contact_law.hpp"
#include "particles/liquid_blocks.hpp"
#include "particles/neighbor_list.hpp"
#include "particles/particles.hpp"
#include "particles/walls.hpp"

#include <functional>
#include <limits>
#include <vector>

namespace granula {

// Forces that act on every particle alone (not contacts).
struct BodyForces {
    Vec3 gravity;                     // m/s^2
    double centralAcceleration = 0.0; // m/s^2 towards `centre`, a uniform pull
    Vec3 centre;
    double centralPullEnd = std::numeric_limits<double>::infinity(); // s
    double viscousDrag = 0.0; // N s/m: F = -c v (a stand-in for a liquid)
};

// Quantities recorded during a force evaluation on request (output steps only).
struct ContactDiagnostics {
    double elasticEnergy = 0.0; // J, normal Hertz energy of all contacts (pairs and walls)
    long contacts = 0;          // particle-particle contacts
    long wallContacts = 0;
    double maxOverlapOverRadius = 0.0;
    std::vector<int> coordination;             // per particle, particle-particle contacts
    std::vector<double> contactForceMagnitude; // per particle, sum of |F_ij| over its contacts
};

class Dem {
  public:
    Dem(Particles particles, const Material& material, std::vector<Wall> walls, double dt,
        double skin);

    void step();
    // Evaluate forces again at the current state, recording diagnostics. Does not advance
    // anything, but it does update the contact history exactly as a step would, so call it
    // only where a step would evaluate forces anyway (this is what record() arranges).
    void recordNextForces() { recordNext_ = true; }
    const ContactDiagnostics& diagnostics() const { return diag_; }

    // Liquid fraction seen by the wet/dry cohesion rule; none: every contact is dry. The view
    // is read as it is at this call: call it again whenever α changes.
    void setLiquidFraction(LiquidFractionView view) {
        liquid_ = view;
        blocks_.classify(view);
    }

    double kineticEnergy() const;
    double time() const { return time_; }
    long steps() const { return steps_; }
    double dt() const { return dt_; }
    void setDt(double dt) { dt_ = dt; }
    // Restart: set the clock of a state read back from a checkpoint.
    void restoreClock(double time, long steps) { time_ = time, steps_ = steps; }

    Particles& particles() { return p_; }
    const Particles& particles() const { return p_; }
    NeighborList& neighbors() { return list_; }
    const NeighborList& neighbors() const { return list_; }
    std::vector<Wall>& walls() { return walls_; }
    ContactLaw& law() { return law_; }
    const Material& material() const { return material_; }
    BodyForces body;
    // The coupling's hook: called once at the start of every force evaluation, with the
    // positions already advanced, to fill particles.external (e.g. capillary force and drag
    // from the current fluid fields). One call per evaluation, not per particle. Unset: the
    // external forces are whatever the caller left in the array.
    std::function<void(double time, Particles&)> couplingForces;

    // Forces at the current positions and (half-step) velocities; step() calls it.
    void computeForces() { forces(false); }

  private:
    template <bool Record, bool Liquid, bool FixedStiffness>
    void pairForces(std::size_t begin, std::size_t end, Vec3* f, ContactDiagnostics* d, int* coord,
                    double* fmag);
    template <bool Record>
    void finishForces(std::size_t begin, std::size_t end, int nt, ContactDiagnostics* d,
                      double* fmag, bool kick);
    template <bool Record> Vec3 wallForces(std::size_t i, ContactDiagnostics* d, double* fmag);
    struct ForcePass {
        bool record = false;
    };
    void forces(bool kick);
    ForcePass prepareForces();
    void threadForces(const ForcePass& pass, int t, int nt, bool kick);
    void finishDiagnostics(const ForcePass& pass);
    bool drift(std::size_t begin, std::size_t end); // true: some particle beyond skin/2
    bool mustRebuild() const; // the exact test: NeighborList::mustRebuild, and the walls
    void refreshWallCandidates();

    Particles p_;
    Material material_;
    ContactLaw law_;
    std::vector<ContactLaw> wallLaw_;
    std::vector<Wall> walls_;
    NeighborList list_;
    LiquidFractionView liquid_;
    LiquidBlocks blocks_; // where liquid_ decides the rule without interpolation
    double dt_;
    double time_ = 0.0;
    long steps_ = 0;
    bool recordNext_ = false;
    ContactDiagnostics diag_;
    std::vector<std::vector<Vec3>> threadForce_;
    std::vector<std::vector<int>> threadCoord_;
    std::vector<std::vector<double>> threadForceMag_;
    std::vector<ContactDiagnostics> partial_; // per thread, during a recorded evaluation
    std::vector<const Vec3*> otherBuffer_;    // force buffers of threads 1.., and where they start
    std::vector<std::size_t> otherStart_;
    // Particles that can touch a wall before the next neighbour-list build (those within
    // r + skin of one at the build): the others skip the wall loop. Refreshed whenever the list
    // was rebuilt (by anyone) or a wall moved.
    std::vector<std::uint8_t> nearWall_;
    long wallCandidatesBuild_ = -1;
    std::vector<std::pair<Vec3, Vec3>> wallsAtRefresh_;
};

} // namespace granula
