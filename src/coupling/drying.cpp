#include "coupling/drying.hpp"

#include "analysis/granule.hpp"
#include "coupling/grid_transfer.hpp"
#include "coupling/reaction_lead.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

namespace granula {

DryingRun::DryingRun(std::unique_ptr<FluidSolver> fluid, std::unique_ptr<Dem> dem,
                     ParticleSurfaceCoupling coupling, bool evaporation, EvaporationParams evap,
                     double demTimeStep, bool reactionToLiquid)
    : fluid_(std::move(fluid)), dem_(std::move(dem)), coupling_(std::move(coupling)),
      evaporation_(evaporation), evap_(evap), demDt_(demTimeStep),
      reactionToLiquid_(reactionToLiquid), initialVolume_(fluid_->liquidVolume()) {
    updateSurface();
    // Contacts that exist before the liquid is known were classified dry by the engine's
    // first evaluation: classify them again by the liquid fraction at their contact points.
    std::fill(dem_->neighbors().flags.begin(), dem_->neighbors().flags.end(), 0);
    for (auto& w : dem_->walls()) std::fill(w.flags.begin(), w.flags.end(), 0);
    dem_->couplingForces = [this](double, Particles& p) { couplingForces(p); };
    // The first half kick of the first step needs the coupling forces of the initial state.
    dem_->computeForces();
}

void DryingRun::updateSurface() {
    const Grid& g = fluid_->grid();
    std::visit(
        [&](auto& s) {
            using S = std::decay_t<decltype(s)>;
            if constexpr (std::is_same_v<S, AlphaGradientSurface> || std::is_same_v<S, PlicSurface>)
                // The curvature is for the pressure force only: not interpolated without it.
                s.update(g, fluid_->alpha(),
                         coupling_.params().pressure ? &fluid_->curvature() : nullptr);
        },
        coupling_.surface());
    if (coupling_.params().drag) {
        fluid_->cellVelocity(cellVelocity_);
        coupling_.setFluidVelocity(g, cellVelocity_,
                                   reactionToLiquid_ ? &fluid_->alpha() : nullptr);
    }
    dem_->setLiquidFraction({&fluid_->grid(), &fluid_->alpha()});
}

namespace {
double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}
} // namespace

void DryingRun::couplingForces(Particles& p) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t n = p.size();
    externalSum_.resize(n);
    if (coupling_.params().drag) {
        // The drag's reaction goes to the fluid as an implicit linear drag: its coefficient
        // and the particle velocity it pulls towards are summed apart from the rest.
        coupling_.apply(p, &split_);
        dragSum_.resize(n), dragVelocitySum_.resize(n), dragFluidSum_.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            externalSum_[i] += split_.explicitPart[i];
            dragSum_[i] += split_.coefficient[i];
            dragVelocitySum_[i] += split_.coefficient[i] * p.velocity[i];
            dragFluidSum_[i] += split_.coefficient[i] * split_.fluidVelocity[i];
        }
    } else {
        coupling_.apply(p);
        for (std::size_t i = 0; i < n; ++i) externalSum_[i] += p.external[i];
    }
    timing_.coupling += seconds(t0);
}

DryingStepReport DryingRun::step(double maxDt) {
    return step(maxDt, fluid_->stableTimeStep());
}

DryingStepReport DryingRun::step(double maxDt, double stableDt) {
    DryingStepReport r;
    // 1. time step
    r.dt = std::min(stableDt, maxDt);
    r.substeps = std::max(1, int(std::ceil(r.dt / demDt_ * (1 - 1e-12))));
    auto t0 = std::chrono::steady_clock::now();
    const bool budget = fluid_->options().momentumBudget;
    Vec3 centre = budget ? fluid_->liquidCentre() : Vec3{};
    // 2. evaporation
    if (evaporation_) {
        // Where a cell has no curvature estimate, the curvature of the equivalent sphere; and
        // once the rest of the drop is smaller than two cells in radius, there everywhere:
        // its local curvature is no longer resolved (and, left to it, the last drops of a
        // few cells never dry).
        const double v = fluid_->liquidVolume();
        const double rEq = std::cbrt(3.0 * v / (4.0 * std::numbers::pi));
        const double fallback = v > 0 ? 2.0 / rEq : 0.0;
        const Grid& g = fluid_->grid();
        if (rEq < 2.0 * g.dx) {
            sphereKappa_.assign(g.cells(), fallback); // kept: no allocation per step
            sphereHas_.assign(g.cells(), 1);
            r.evaporation = applyEvaporation(g, fluid_->alphaMutable(), sphereKappa_, sphereHas_,
                                             evap_, r.dt, 0.0, evapWork_);
        } else {
            r.evaporation =
                applyEvaporation(g, fluid_->alphaMutable(), fluid_->curvature(),
                                 fluid_->hasCurvature(), evap_, r.dt, fallback, evapWork_);
        }
        fluid_->alphaChangedBeforeStep();
        if (budget) {
            const Vec3 m = fluid_->liquidCentre();
            particleMomentum_.centreShiftEvaporation += m - centre;
            centre = m;
        }
    }
    timing_.evaporation += seconds(t0);
    t0 = std::chrono::steady_clock::now();
    // 4.-5. fluid -> particles, then the DEM sub-steps with the coupling forces at every one.
    // They read the interface, which the fluid step has advected before its projection, and
    // the new velocity only through the drag: without drag and with a serial pressure solve
    // they run beside it (on the second thread), otherwise after the fluid step. Either way
    // the particles see the same fields.
    double particleSeconds = 0;
    auto particleSteps = [&] {
        const auto s0 = std::chrono::steady_clock::now();
        updateSurface();
        if (coupling_.params().drag) settleDrag();
        timing_.transfer += seconds(s0);
        const auto s1 = std::chrono::steady_clock::now();
        std::fill(externalSum_.begin(), externalSum_.end(), Vec3{});
        std::fill(dragSum_.begin(), dragSum_.end(), 0.0);
        std::fill(dragVelocitySum_.begin(), dragVelocitySum_.end(), Vec3{});
        std::fill(dragFluidSum_.begin(), dragFluidSum_.end(), Vec3{});
        dem_->setDt(r.dt / r.substeps);
        const Vec3 before = particlesMomentum();
        for (int s = 0; s < r.substeps; ++s) dem_->step();
        particleMomentum_.change += particlesMomentum() - before;
        timing_.dem += seconds(s1);
        particleSeconds = seconds(s0);
    };
    // 3. the fluid step, with the reaction of the previous step's coupling forces
    const bool beside = demBesidePressure();
    r.fluid = beside ? fluid_->step(r.dt, particleSteps) : fluid_->step(r.dt);
    if (budget) particleMomentum_.centreShiftFlow += fluid_->liquidCentre() - centre;
    timing_.fluid += seconds(t0) - (beside ? particleSeconds : 0.0);
    ++timing_.steps;
    timing_.viscousSolves += r.fluid.viscousSeconds;
    timing_.pressureSolve += r.fluid.pressureSeconds;
    timing_.viscousIterations += r.fluid.viscousIterations;
    timing_.pressureIterations += r.fluid.pressureIterations;
    if (!beside) particleSteps();
    // 6. particles -> fluid: the mean over the sub-steps of each particle's force, spread
    // from where the particle ended the step. Within one fluid step a particle moves a tiny
    // fraction of a cell (~1e-4 Δx), so this is the sub-steps' own spreading to that
    // fraction, at a seventeenth to a fiftieth of the cost; the sum is exact either way.
    t0 = std::chrono::steady_clock::now();
    const double w = 1.0 / r.substeps;
    couplingForce_ = Vec3{};
    for (auto& f : externalSum_) {
        f *= w;
        couplingForce_ += f;
    }
    particleMomentum_.coupling += couplingForce_ * r.dt;
    lastCouplingImpulse_ = couplingForce_ * r.dt;
    auto& f = fluid_->volumeForce();
    f.assign(fluid_->grid().cells(), Vec3{});
    const std::vector<double>* liquid = reactionToLiquid_ ? &fluid_->alpha() : nullptr;
    if (reactionLead_ > 0) leadReaction(r.dt, stableDt, liquid);
    spreadReaction(fluid_->grid(), dem_->particles().position,
                   reactionLead_ > 0 ? ledForce_ : externalSum_, f, liquid);
    fluid_->setVolumeForceDuration(r.dt);
    if (coupling_.params().drag) {
        // Each particle's mean coefficient γ̄ over the sub-steps and the velocity it pulls
        // towards, v̄ = Σγv / Σγ.
        std::vector<double>& K = fluid_->dragCoefficient();
        std::vector<Vec3>& b = fluid_->dragSource();
        K.assign(fluid_->grid().cells(), 0.0);
        b.assign(fluid_->grid().cells(), Vec3{});
        const auto& x = dem_->particles().position;
        pendingDrag_.duration = r.dt;
        pendingDrag_.stencil.resize(dragSum_.size());
        pendingDrag_.coefficient.resize(dragSum_.size());
        pendingDrag_.felt.resize(dragSum_.size());
        for (std::size_t i = 0; i < dragSum_.size(); ++i) {
            // The particles' drag impulse this step: Δt (mean γu − mean γv).
            lastCouplingImpulse_ += r.dt * w * (dragFluidSum_[i] - dragVelocitySum_[i]);
            pendingDrag_.stencil[i] = transferStencil(fluid_->grid(), x[i], liquid);
            pendingDrag_.coefficient[i] = w * dragSum_[i];
            pendingDrag_.felt[i] = w * dragFluidSum_[i];
            if (dragSum_[i] > 0) dragVelocitySum_[i] *= 1.0 / dragSum_[i];
            dragSum_[i] *= w;
        }
        particleMomentum_.coupling += lastCouplingImpulse_ - couplingForce_ * r.dt;
        spreadDrag(fluid_->grid(), x, dragSum_, dragVelocitySum_, K, b, liquid);
    }
    timing_.reaction += seconds(t0);
    return r;
}

// The fluid took the drag's reaction implicitly, at the velocity its predictor solved for;
// the particles felt the fluid velocity of the step before. Each particle is handed the
// difference, τ (γ̄ u* − mean γu), with the weights its reaction was spread with: the
// exchange then conserves momentum exactly, and each particle has felt, over the step, the
// drag of the velocity the fluid settled on. (A particle moves ~1e-4 Δx in a step: the
// difference is a small fraction of its drag.)
void DryingRun::settleDrag() {
    const std::vector<Vec3>& u = fluid_->dragCellVelocity();
    Particles& p = dem_->particles();
    if (u.size() != fluid_->grid().cells() || pendingDrag_.stencil.size() != p.size()) return;
    Vec3 total;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (pendingDrag_.coefficient[i] == 0.0) continue;
        const Vec3 impulse =
            pendingDrag_.duration *
            (pendingDrag_.coefficient[i] * interpolateVector(u, pendingDrag_.stencil[i]) -
             pendingDrag_.felt[i]);
        p.velocity[i] += p.invMass[i] * impulse;
        total += impulse;
    }
    particleMomentum_.coupling += total;
    particleMomentum_.change += total;
    pendingDrag_.stencil.clear();
}

void DryingRun::restorePendingDrag(double duration, std::vector<double> coefficient,
                                   std::vector<Vec3> felt) {
    const auto& x = dem_->particles().position;
    if (coefficient.size() != x.size() || felt.size() != x.size()) return;
    const std::vector<double>* liquid = reactionToLiquid_ ? &fluid_->alpha() : nullptr;
    pendingDrag_.duration = duration;
    pendingDrag_.coefficient = std::move(coefficient);
    pendingDrag_.felt = std::move(felt);
    pendingDrag_.stencil.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i)
        pendingDrag_.stencil[i] = transferStencil(fluid_->grid(), x[i], liquid);
}

// The reaction reaches the fluid a step after the particles felt it, and that lag pumps a
// cohesive granule which the surface holds like a spring (docs/RESULTS.md). Each particle's
// reaction F is handed on with θ times its change since the step before, over a time of the
// stable step: F + θ (F s − F_prev s_prev)/Δt, with s the step's stable length. What one step
// lends, θ F s, the next pays back, so the fluid's running total is the particles' plus θ F s
// of the last step: momentum is exchanged exactly. Per particle and spread from where the
// particle is now, so that the payback goes onto the liquid the particle pulls on now, not
// onto cells that have emptied since. A particle with no force and no liquid about it (it left
// the drop) keeps what it was lent until it meets liquid again. The stable length, not the step
// itself, so that a step cut short (to an output time) lends no jump.
void DryingRun::leadReaction(double dt, double stableDt, const std::vector<double>* liquid) {
    const std::size_t n = externalSum_.size();
    if (leadImpulse_.size() != n) leadImpulse_.assign(n, Vec3{});
    ledForce_.resize(n);
    const double theta = reactionLead_;
    const auto& x = dem_->particles().position;
    const Grid& g = fluid_->grid();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 F = externalSum_[i];
        // Asked only where it decides: no force, and a loan to pay back.
        const bool liquidAbout =
            !isZero(F) || isZero(leadImpulse_[i]) || !liquid || hasLiquidAbout(g, x[i], *liquid);
        ledForce_[i] = leadParticleReaction(F, leadImpulse_[i], theta, stableDt, dt, liquidAbout);
    }
}

Vec3 DryingRun::lentImpulse() const {
    Vec3 sum;
    for (const auto& l : leadImpulse_) sum += l;
    return -reactionLead_ * sum; // the fluid's share: minus the particles'
}

Vec3 DryingRun::particlesMomentum() const {
    const Particles& p = dem_->particles();
    Vec3 m;
    for (std::size_t i = 0; i < p.size(); ++i) m += p.mass[i] * p.velocity[i];
    return m;
}

Vec3 DryingRun::lastReactionForce() const {
    Vec3 s;
    for (const auto& f : fluid_->volumeForce()) s += f;
    return s * fluid_->grid().cellVolume();
}

double DryingRun::meanDistanceToCentre() const {
    // About the particles' own centre of mass: the drop may move as a whole.
    const auto& x = dem_->particles().position;
    Vec3 centre;
    for (const auto& p : x) centre += p / double(x.size());
    double d = 0;
    for (const auto& p : x) d += norm(p - centre);
    return x.empty() ? 0.0 : d / double(x.size());
}

DryingRun::Granule DryingRun::granule() const {
    const auto& p = dem_->particles();
    std::vector<Vec3> x;
    std::vector<double> r;
    for (auto i : largestCluster(p.position, p.radius))
        x.push_back(p.position[i]), r.push_back(p.radius[i]);
    Granule g;
    g.radiusOfGyration = clusterRadiusOfGyration(x, r);
    g.liquidAtGranule = fluid_->liquidVolumeNear(x, r) / initialVolume_;
    g.share = p.size() ? double(x.size()) / double(p.size()) : 0.0;
    return g;
}

} // namespace granula
