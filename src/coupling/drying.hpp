#pragma once
// The coupled drying of one drop (MODEL.md §4; DESIGN.md's step list): the fluid carries the
// drop and its evaporation, the DEM the particles, and the particle-surface coupling joins
// them both ways. One step() is one fluid step with the DEM sub-steps inside it:
//
//   1. the time step: the fluid's own limits (CFL, capillary), the DEM's for the sub-steps;
//   2. evaporation: the alpha sink at the interface (never adds liquid);
//   3. the fluid step: VoF advection, curvature and surface tension, momentum and projection,
//      with the particles' reaction force density of the previous step;
//   4. fluid -> particles: the surface representation takes the new alpha (and the velocity
//      field, for the drag);
//   5. DEM sub-steps; at each, the coupling forces are evaluated at the particles' current
//      positions (the engine's hook) and summed per particle;
//   6. particles -> fluid: each particle's force, averaged over the sub-steps, is spread onto
//      the grid from where the particle ended the step: the force density of the next fluid
//      step (eq. 13: it sums to minus the particles' coupling force). The drag goes as an
//      implicit linear drag; after the next fluid step (at 4.) each particle is handed the
//      difference between the velocity that drag acted on and the one the particle felt.
//      With coupling.reaction_lead = θ > 0 the explicit part goes θ of a step ahead
//      (leadReaction), lent and paid back so that it still sums to the particles' over the run.
//
// Steps 4 and 5 read the advected alpha (and its curvature), which the projection leaves
// alone, and the new velocity only for the drag. Without drag they therefore run beside the
// fluid's pressure solve, on a second thread, rather than after it: hypre's solve is serial
// and the second core would wait. The particles see the same fields either way.
//
// The alpha field carries the suspension (liquid and particles: alpha = 1 throughout the drop,
// MODEL.md §2), so "liquid left" is the alpha volume over its initial value.
#include "coupling/particle_surface_coupling.hpp"
#include "evaporation/evaporation.hpp"
#include "fluid/fluid_solver.hpp"
#include "particles/dem.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace granula {

struct DryingStepReport {
    double dt = 0;
    int substeps = 0;
    StepReport fluid;
    EvaporationStats evaporation;
};

class DryingRun {
  public:
    DryingRun(std::unique_ptr<FluidSolver> fluid, std::unique_ptr<Dem> dem,
              ParticleSurfaceCoupling coupling, bool evaporation, EvaporationParams evap,
              double demTimeStep, bool reactionToLiquid = true);

    DryingStepReport step(double maxDt);
    // The same with the fluid's stable step given, computed by the caller from this very state
    // (fluid().stableTimeStep(): a pass over every face and cell, not needed twice).
    DryingStepReport step(double maxDt, double stableDt);

    FluidSolver& fluid() { return *fluid_; }
    const FluidSolver& fluid() const { return *fluid_; }
    Dem& dem() { return *dem_; }
    const Dem& dem() const { return *dem_; }
    const ParticleSurfaceCoupling& coupling() const { return coupling_; }

    double time() const { return fluid_->time(); }
    double initialLiquidVolume() const { return initialVolume_; }
    double liquidLeft() const { return fluid_->liquidVolume() / initialVolume_; }
    // The part of it in the cells along the box's walls (FluidSolver::liquidVolumeOnWalls).
    double liquidOnWalls() const { return fluid_->liquidVolumeOnWalls() / initialVolume_; }
    double meanDistanceToCentre() const;
    // The granule (the largest contact cluster, MODEL.md §5) now, its cluster found once:
    // - its radius of gyration, the granule's size, which neither the strays nor the granule's
    //   travel through the box change;
    // - the part of the liquid left that still wets it, in the cells within a particle radius
    //   and a cell of its particles (of the initial volume). Where a drop met a wall it falls
    //   to nothing while films stay there: when the granule itself dried;
    // - its share of the particles: early in a drying, before the network forms, the largest
    //   cluster is a few particles.
    struct Granule {
        double radiusOfGyration = 0, liquidAtGranule = 0, share = 0;
    };
    Granule granule() const;
    // Momentum balance of the last step: the particles' coupling force summed over particles
    // and averaged over the sub-steps, and the force density handed to the fluid summed over
    // the grid (times the cell volume). They are equal and opposite. With the drag on, both
    // leave the drag out: its reaction is the fluid's implicit linear drag, which acts on the
    // fluid's new velocity while the particles felt the old one; the next step hands each
    // particle the difference (settleDrag), so that the exchange conserves momentum
    // (lastCouplingImpulse counts the drag).
    Vec3 lastCouplingForce() const { return couplingForce_; }
    // The particles' coupling impulse of the last step, the drag's included (N s); the fluid
    // receives its minus in the next step.
    Vec3 lastCouplingImpulse() const { return lastCouplingImpulse_; }
    // With the drag on, what the next step settles (settleDrag), for the checkpoint: the
    // duration, each particle's mean drag coefficient γ̄ and mean γu over the sub-steps.
    double pendingDragDuration() const { return pendingDrag_.duration; }
    const std::vector<double>& pendingDragCoefficient() const { return pendingDrag_.coefficient; }
    const std::vector<Vec3>& pendingDragFelt() const { return pendingDrag_.felt; }
    // Restart: the stencils are rebuilt from the particles' positions and α, as they were.
    void restorePendingDrag(double duration, std::vector<double> coefficient,
                            std::vector<Vec3> felt);
    Vec3 lastReactionForce() const;
    double demTimeStep() const { return demDt_; }
    // The particles' share of the momentum budget (FluidSolver::momentumBudget), summed over
    // the steps, kg m/s: the impulse of the coupling forces handed to the fluid (its minus
    // reaches the fluid one step later) and the change of Σ m v over the DEM sub-steps; their
    // difference is the walls' push (the sub-steps' half kicks shift the impulse a little).
    // With the budget on, also how far the liquid's centroid moved (m), summed over the steps:
    // in the evaporation sink (which moves it without any momentum) and in the fluid step.
    struct ParticleMomentum {
        Vec3 coupling, change;
        Vec3 centreShiftEvaporation, centreShiftFlow;
    };
    const ParticleMomentum& particleMomentum() const { return particleMomentum_; }
    void restoreParticleMomentum(const ParticleMomentum& m) { particleMomentum_ = m; }
    // Wall seconds spent so far in each part of the step (the coupling is inside the DEM).
    struct Timing {
        // coupling: the forces at every DEM sub-step, inside `dem`; reaction: their mean spread
        // onto the grid (and the drag's) once per fluid step, after the sub-steps.
        double evaporation = 0, fluid = 0, dem = 0, coupling = 0, reaction = 0, transfer = 0;
        double viscousSolves = 0, pressureSolve = 0; // inside `fluid`
        long long steps = 0, viscousIterations = 0, pressureIterations = 0;
    };
    const Timing& timing() const { return timing_; }
    void setInitialLiquidVolume(double v) { initialVolume_ = v; } // restart
    // Without drag the DEM sub-steps run beside the fluid's pressure solve (step()); false
    // runs them after the fluid step, for comparison: the results are the same wherever the
    // DEM's loops are serial either way (below its threading threshold).
    void setDemBesidePressure(bool on) { demBesidePressure_ = on; }
    // coupling.reaction_lead, θ in [0, 1]: how far ahead of the particles the reaction is
    // handed to the fluid, in steps (leadReaction). 0 is the paper's explicit exchange.
    void setReactionLead(double theta) { reactionLead_ = theta; }
    // The impulse lent to the fluid ahead of the particles, θ times the reaction's F s still
    // lent (zero without a lead): the fluid's force total, with the impulse it holds for its
    // next step, less the particles' reaction total.
    Vec3 lentImpulse() const;
    // Per particle, its coupling force F s still lent (for the checkpoint; empty without a lead).
    std::vector<Vec3>& leadImpulse() { return leadImpulse_; }
    // Beside only a serial solve: with the threaded aggregation solver the solve and then the
    // DEM, each on all threads, take less time than the DEM alone on the second thread.
    bool demBesidePressure() const {
        return demBesidePressure_ && !coupling_.params().drag && fluid_->serialPressureSolve();
    }

  private:
    void couplingForces(Particles& p);
    void updateSurface();
    void settleDrag();
    Vec3 particlesMomentum() const;

    std::unique_ptr<FluidSolver> fluid_;
    std::unique_ptr<Dem> dem_;
    ParticleSurfaceCoupling coupling_;
    bool evaporation_;
    EvaporationParams evap_;
    EvaporationWorkspace evapWork_;
    // The equivalent sphere's curvature in every cell, for the last few cells of liquid (step()).
    std::vector<double> sphereKappa_;
    std::vector<std::uint8_t> sphereHas_;
    double demDt_;
    bool reactionToLiquid_;
    bool demBesidePressure_ = true;
    double reactionLead_ = 0;
    std::vector<Vec3> leadImpulse_, ledForce_;
    void leadReaction(double dt, double stableDt, const std::vector<double>* liquid);
    double initialVolume_;
    std::vector<Vec3> cellVelocity_;
    // Each particle's coupling force summed over the sub-steps (without the drag, where the
    // drag is on), and its drag coefficient γ and γ v.
    std::vector<Vec3> externalSum_;
    std::vector<double> dragSum_;
    std::vector<Vec3> dragVelocitySum_;
    std::vector<Vec3> dragFluidSum_; // Σ γ u_f over the sub-steps
    DragSplit split_;
    Vec3 couplingForce_, lastCouplingImpulse_;
    // The last step's drag, to be settled against the velocity the fluid's implicit drag
    // will act on (settleDrag): per particle its spreading stencil, γ̄ and mean γu.
    struct PendingDrag {
        double duration = 0;
        std::vector<TrilinearStencil> stencil;
        std::vector<double> coefficient;
        std::vector<Vec3> felt;
    };
    PendingDrag pendingDrag_;
    ParticleMomentum particleMomentum_;
    Timing timing_;
};

} // namespace granula
