// The coupled drying run on a tiny drop, to dryness: momentum handed between the phases at
// every step, liquid gone, particles kept in the box, a physical packing, threads agreeing.
#include "analysis/granule.hpp"
#include "app/case_types.hpp"
#include "coupling/drag.hpp"
#include "coupling/drying_case.hpp"
#include "coupling/reaction_lead.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <tuple>

using namespace granula;

namespace {

// tests/cases/tiny_drop.toml: R = 3 cells, ~19 particles, evaporation sped up 8x, dry in
// ~2 ms of simulated time (the CLI test runs the same file).
std::string tinyDrop() {
    std::ifstream in(std::string(GRANULA_SOURCE_DIR) + "/tests/cases/tiny_drop.toml");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// The tiny drop's case text with one of its named settings (key = "from") changed to "to";
// withSolver: another pressure solver (its file names PFMG).
std::string withSetting(std::string text, const std::string& key, const std::string& from,
                        const std::string& to) {
    const std::string line = key + " = \"" + from + "\"";
    const auto at = text.find(line);
    EXPECT_NE(at, std::string::npos) << "tiny_drop.toml no longer names its " << key;
    if (at != std::string::npos) text.replace(at, line.size(), key + " = \"" + to + "\"");
    return text;
}
std::string withSolver(std::string text, const std::string& solver) {
    return withSetting(std::move(text), "pressure_solver", "pfmg", solver);
}

// A drying run of the case text (the tiny drop, or a variant of it).
DryingSetup buildFromText(const std::string& text) {
    Schema s;
    declareCommonKeys(s);
    declareDryingKeys(s);
    return buildDrying(parseCase(text, "tiny_drop.toml", s));
}

struct Outcome {
    double liquidLeft, packing, time;
    std::size_t strays;
    double worstMomentumError;
    bool inside;
};

Outcome dryTinyDrop(int threads, const std::string& text = tinyDrop()) {
    omp_set_num_threads(threads);
    DryingSetup setup = buildFromText(text);
    DryingRun& run = *setup.run;
    Outcome o{};
    double scale = 0;
    while (run.liquidLeft() >= 1e-3 && run.time() < 0.02) {
        run.step(1e9);
        const Vec3 fp = run.lastCouplingForce(), ff = run.lastReactionForce();
        double magnitude = 0;
        for (const auto& f : run.dem().particles().external) magnitude += norm(f);
        scale = std::max(scale, magnitude);
        o.worstMomentumError = std::max(o.worstMomentumError, norm(fp + ff));
    }
    // Relative to the largest total coupling force |F| summed over the particles.
    o.worstMomentumError /= scale;
    EXPECT_GT(scale, 0.0) << "the capillary force never acted";
    o.liquidLeft = run.liquidLeft();
    o.time = run.time();
    o.inside = true;
    for (const auto& x : run.dem().particles().position)
        for (int k = 0; k < 3; ++k) o.inside = o.inside && x[k] > 0 && x[k] < 160e-6;
    // Packing from the granule measures of the final state.
    const auto m = measureGranule(run.dem().particles().position, run.dem().particles().radius);
    o.packing = m.packingDensityHull;
    o.strays = m.strays;
    omp_set_num_threads(1);
    return o;
}

} // namespace

TEST(Drying, TinyDropDriesWithMomentumBalancedAtEveryStep) {
    const Outcome a = dryTinyDrop(1);
    EXPECT_LT(a.liquidLeft, 1e-3);
    // d2-law: R0^2 / (2 D c_f / rho_l x 8) = 2.0 ms for the drop without particles. With them
    // it dries at 2.03 to 2.16 ms with the solver variants and tolerances (the tests below).
    EXPECT_GT(a.time, 1.95e-3);
    EXPECT_LT(a.time, 2.25e-3);
    EXPECT_TRUE(a.inside);
    EXPECT_LT(a.worstMomentumError, 1e-12);
    EXPECT_GT(a.packing, 0.1);
    EXPECT_LT(a.packing, 0.74); // below the densest packing of spheres
    const Outcome b = dryTinyDrop(2);
    EXPECT_NEAR(b.time, a.time, 0.02 * a.time);
    EXPECT_NEAR(b.packing, a.packing, 0.05 * a.packing);
}

// The pressure solved by granula's own multigrid CG instead of hypre's PFMG-CG: the same
// balance at every step, and the same drying within what separates two thread counts.
TEST(Drying, TinyDropDriesAlikeWithEitherPressureSolver) {
    const Outcome pfmg = dryTinyDrop(1);
    const Outcome aggregation = dryTinyDrop(1, withSolver(tinyDrop(), "aggregation"));
    EXPECT_LT(aggregation.liquidLeft, 1e-3);
    EXPECT_TRUE(aggregation.inside);
    EXPECT_LT(aggregation.worstMomentumError, 1e-12);
    EXPECT_NEAR(aggregation.time, pfmg.time, 0.02 * pfmg.time);
    EXPECT_NEAR(aggregation.packing, pfmg.packing, 0.05 * pfmg.packing);
}

// The viscous solves by CG on the black cells' Schur complement (the default) instead of the
// Jacobi CG: each solve reaches the same tolerance, and the drop's drying and its granule come
// out within the scatter that the solves' round-off alone gives this drop (with either
// solver at viscous tolerances from 1e-4 to 1e-9 it dries between 2.105 and 2.157 ms; here
// 2.031 against 2.100 ms). With granula run's checks its granule is dry and settled at 2.0 ms
// while 0.7 % of the liquid dries away from it, and the run ends there.
TEST(Drying, TinyDropDriesAlikeWithEitherViscousSolver) {
    const Outcome jacobi = dryTinyDrop(1);
    const Outcome redBlack =
        dryTinyDrop(1, withSetting(tinyDrop(), "viscous_solver", "jacobi", "red_black"));
    EXPECT_LT(redBlack.liquidLeft, 1e-3);
    EXPECT_TRUE(redBlack.inside);
    EXPECT_LT(redBlack.worstMomentumError, 1e-12);
    EXPECT_NEAR(redBlack.time, jacobi.time, 0.05 * jacobi.time);
    EXPECT_NEAR(redBlack.packing, jacobi.packing, 0.05 * jacobi.packing);
}

// Without drag the DEM sub-steps run beside the pressure solve, on the second thread: they
// read the advected interface and not the velocity the projection writes. The tiny drop is
// below every threading threshold, so run after the fluid step on two threads everything is
// serial and the history must be the same to the bit; a sub-step reading a field the
// projection changes would make it differ.
TEST(Drying, DemBesideThePressureSolveGivesTheSequentialHistory) {
    omp_set_num_threads(2);
    auto history = [](bool beside) {
        DryingSetup setup = buildFromText(tinyDrop());
        DryingRun& run = *setup.run;
        run.setDemBesidePressure(beside);
        for (int n = 0; n < 120; ++n) run.step(1e9);
        std::vector<double> h;
        const Particles& p = run.dem().particles();
        for (std::size_t i = 0; i < p.size(); ++i)
            for (int k = 0; k < 3; ++k)
                h.push_back(p.position[i][k]), h.push_back(p.velocity[i][k]);
        for (const Vec3& f : run.fluid().volumeForce())
            for (int k = 0; k < 3; ++k) h.push_back(f[k]);
        h.push_back(run.fluid().kineticEnergy());
        h.push_back(run.liquidLeft());
        return h;
    };
    const std::vector<double> beside = history(true), after = history(false);
    omp_set_num_threads(1);
    ASSERT_EQ(beside.size(), after.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < beside.size(); ++i) differ += beside[i] != after[i];
    EXPECT_EQ(differ, 0u) << "of " << beside.size() << " values";
}

// Beside a serial solve only: the aggregation solver threads its own loops, so the DEM then
// runs after it on all threads; drag needs the new velocity, so the DEM runs after the step.
TEST(Drying, DemRunsBesideOnlyASerialPressureSolveWithoutDrag) {
    EXPECT_TRUE(buildFromText(tinyDrop()).run->demBesidePressure());
    EXPECT_FALSE(buildFromText(withSolver(tinyDrop(), "aggregation")).run->demBesidePressure());
    EXPECT_FALSE(buildFromText(tinyDrop() + "\n[drag]\nenabled = true\n").run->demBesidePressure());
}

// Where the time went: the parts `granula run` prints are disjoint. The coupling forces of the
// sub-steps lie inside the DEM's time, the reaction's spread once a step outside it and timed
// on its own, so that the DEM's own share (dem - coupling) is never negative and the parts add
// up to no more than the wall time. (The reaction's spread was once summed with the sub-steps'
// forces and taken from the DEM's time; these bounds alone would not show that, the reaction's
// own timer does.) With drag and without.
// The paper's base case as set up from cases/spray_drying.toml (MODEL.md §4, table 2): the α
// field holds the whole drop, 4/3 π R³ at R = 250 µm (the particles' volume included: docs),
// and the particles fill 30 % of it, 0.3 (R/r)³ = 4 687 of r = 10 µm, each whole inside the
// drop, none overlapping another.
TEST(Drying, TheBaseCaseSetsUpThePapersDropAndParticles) {
    std::ifstream in(std::string(GRANULA_SOURCE_DIR) + "/cases/spray_drying.toml");
    std::stringstream text;
    text << in.rdbuf();
    DryingSetup setup = buildFromText(text.str());
    const double R = 250e-6, r = 10e-6;
    const Vec3 centre{0.5e-3, 0.5e-3, 0.5e-3};
    EXPECT_NEAR(setup.run->fluid().liquidVolume() / (4.0 / 3.0 * std::numbers::pi * R * R * R), 1.0,
                2e-3);
    const Particles& p = setup.run->dem().particles();
    ASSERT_EQ(p.size(), 4687u);
    for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_EQ(p.radius[i], r);
        EXPECT_LE(norm(p.position[i] - centre), R - r + 1e-15) << i;
    }
    // No pair overlaps: the union of the spheres (less each contact's lens, analysis/granule)
    // is then their whole volume.
    const double spheres = double(p.size()) * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    EXPECT_NEAR(unionVolume(p.position, p.radius) / spheres, 1.0, 1e-12);
}

// A fluid step holds the fewest DEM sub-steps that keep each within the DEM's time step:
// ⌈Δt/Δt_DEM⌉, a whole ratio taking exactly that many, and the DEM advancing by as many.
TEST(Drying, AFluidStepHoldsTheFewestSubStepsWithinTheDemStep) {
    DryingSetup setup = buildFromText(tinyDrop());
    DryingRun& run = *setup.run;
    const double dem = run.demTimeStep();
    for (const double ratio : {0.5, 5.3, 7.0, 7.0 * (1 + 1e-9), 1.0}) {
        const long before = run.dem().steps();
        const DryingStepReport r = run.step(ratio * dem, 1.0);
        const int expected = ratio == 7.0 ? 7 : int(std::ceil(ratio));
        EXPECT_EQ(r.substeps, expected) << ratio;
        EXPECT_LE(r.dt / r.substeps, dem * (1 + 1e-12)) << ratio;
        EXPECT_DOUBLE_EQ(r.dt, ratio * dem);
        EXPECT_EQ(run.dem().steps() - before, r.substeps) << ratio;
    }
}

TEST(Drying, TheTimeSplitsIntoDisjointParts) {
    for (const std::string& text : {tinyDrop(), tinyDrop() + "\n[drag]\nenabled = true\n"}) {
        DryingSetup setup = buildFromText(text);
        DryingRun& run = *setup.run;
        const auto t0 = std::chrono::steady_clock::now();
        for (int n = 0; n < 40; ++n) run.step(1e9);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const auto& tm = run.timing();
        EXPECT_EQ(tm.steps, 40);
        EXPECT_GT(tm.coupling, 0.0);
        EXPECT_GT(tm.reaction, 0.0);
        EXPECT_LE(tm.coupling, tm.dem);
        EXPECT_LE(tm.fluid + tm.dem + tm.reaction + tm.transfer + tm.evaporation,
                  wall * (1 + 1e-9));
        // The solves lie inside the fluid step's wall time, which beside the DEM is the fluid's
        // share plus the sub-steps' (their surface update included).
        EXPECT_LE(tm.viscousSolves + tm.pressureSolve, tm.fluid + tm.dem + tm.transfer);
    }
}

// The particles' reaction reaches the fluid one step late, on a step of another length: it must
// still hand over the impulse the particles received, Σ F_n Δt_n, not Σ F_n Δt_{n+1}. With the
// momentum budget on, the fluid's force term plus the particles' coupling impulse is then the
// last step's impulse alone (not yet handed over), to round-off, however much Δt varied; and
// the budget's terms add up to the fluid's momentum change.
TEST(Drying, ReactionHandsOverTheParticlesImpulseWhenTheStepChanges) {
    for (const double lead : {0.0, 0.5}) {
        std::string text = tinyDrop();
        text.replace(text.find("[output]"), 8, "[output]\nmomentum_budget = true");
        DryingSetup setup = buildFromText(text);
        DryingRun& run = *setup.run;
        run.setReactionLead(lead);
        const Vec3 start = run.fluid().momentum();
        const double startEnergy = run.fluid().kineticEnergy();
        double dtMin = 1e9, dtMax = 0, impulseScale = 0;
        Vec3 held;
        for (int n = 0; n < 150; ++n) {
            // Every seventh step cut short, as at an output time.
            const double cut = n % 7 == 3 ? 0.3 * run.fluid().stableTimeStep() : 1e9;
            const DryingStepReport r = run.step(cut);
            dtMin = std::min(dtMin, r.dt), dtMax = std::max(dtMax, r.dt);
            held = run.lastReactionForce() * r.dt; // what the fluid's next step is handed
            double magnitude = 0;
            for (const auto& f : run.dem().particles().external) magnitude += norm(f) * r.dt;
            impulseScale = std::max(impulseScale, magnitude);
        }
        ASSERT_GT(dtMax, 1.2 * dtMin) << "the step must vary for this test to mean anything";
        const MomentumBudget& b = run.fluid().momentumBudget();
        const auto& pm = run.particleMomentum();
        // The fluid's total, with what it holds for its next step, is the particles' reaction
        // total plus what was lent to it ahead (nothing without a lead).
        if (lead == 0.0)
            EXPECT_EQ(norm(run.lentImpulse()), 0.0);
        else
            EXPECT_GT(norm(run.lentImpulse()), 1e-3 * impulseScale);
        EXPECT_LT(norm(b.force + held + pm.coupling - run.lentImpulse()),
                  1e-12 * impulseScale * 150)
            << "lead " << lead;
        const Vec3 sum =
            b.outside + b.interface + b.advection + b.force + b.viscous + b.surface + b.pressure;
        const Vec3 change = run.fluid().momentum() - start;
        EXPECT_LT(norm(sum - change), 1e-10 * (norm(change) + norm(b.force)));
        // Surface tension with its net force removed adds nothing.
        EXPECT_LT(norm(b.surface), 1e-12 * norm(b.force));
        // The kinetic energy's ledger adds up too, and the projection (orthogonal in the
        // ρ_f-weighted norm the ledger uses) only ever takes energy out.
        const EnergyBudget& e = run.fluid().energyBudget();
        const double parts[] = {e.outside, e.interface, e.advection,
                                e.viscous, e.surface,   e.pressure};
        double total = 0, scale = 0;
        for (double p : parts) total += p, scale += std::abs(p);
        ASSERT_GT(scale, 0.0);
        EXPECT_NEAR(total, run.fluid().kineticEnergy() - startEnergy, 1e-10 * scale);
        EXPECT_LT(e.pressure, 0.0);
        EXPECT_LT(e.viscous, 0.0);
    }
}

// coupling.reaction_lead: each particle's reaction F is handed on with θ times its change over
// the stable step, (F s − F_prev s_prev)/Δt, and spread as F is. On the first step there is no
// F_prev, and a step that is not cut has s = Δt: the field handed on is (1 + θ) f, cell by cell,
// where the same run without the lead hands on f. On a step cut short, s is the uncut step:
// θ f s/Δt, not θ f.
TEST(Drying, ReactionLeadAddsItsShareOfTheChange) {
    for (const double cut : {1e9, 0.25}) {
        auto firstReaction = [&](double lead) {
            DryingSetup setup = buildFromText(tinyDrop());
            DryingRun& run = *setup.run;
            run.setReactionLead(lead);
            const double stable = run.fluid().stableTimeStep();
            const DryingStepReport r = run.step(cut < 1 ? cut * stable : cut);
            return std::make_tuple(run.fluid().volumeForce(), stable, r.dt);
        };
        const auto [plain, s0, dt0] = firstReaction(0.0);
        const auto [led, s, dt] = firstReaction(0.5);
        ASSERT_EQ(plain.size(), led.size());
        ASSERT_EQ(dt, dt0);
        ASSERT_EQ(s, s0);
        double worst = 0, scale = 0;
        std::size_t nonzero = 0;
        for (std::size_t c = 0; c < plain.size(); ++c) {
            const Vec3 expected = plain[c] + 0.5 * plain[c] * s / dt;
            worst = std::max(worst, norm(led[c] - expected));
            scale = std::max(scale, norm(plain[c]));
            nonzero += norm(plain[c]) > 0;
        }
        ASSERT_GT(nonzero, 0u);
        EXPECT_LT(worst, 1e-14 * scale) << "cut " << cut;
    }
}

// One particle's lead over the steps of its leaving the drop and meeting liquid again: it lends
// θ F s, keeps the loan while it has no force and no liquid about it, pays it back onto the
// liquid it meets, and the fluid's running total is the particle's plus θ times the loan at
// every step (to round-off).
TEST(Drying, ReactionLeadKeepsTheLoanOfAParticleThatLeftTheDropUntilItMeetsLiquid) {
    const double theta = 0.5;
    struct Step {
        Vec3 F;
        double stable, dt;
        bool liquidAbout;
    };
    const Vec3 F(2e-7, -1e-7, 5e-8);
    const std::vector<Step> steps = {
        {F, 3e-6, 3e-6, true},       // in the drop: lends θ F s
        {2 * F, 3e-6, 1e-6, false},  // a force with no liquid about still lends (cut step)
        {Vec3{}, 4e-6, 4e-6, false}, // left the drop: keeps its loan
        {Vec3{}, 4e-6, 2e-6, false}, //   and again
        {Vec3{}, 5e-6, 5e-6, true},  // meets liquid: pays it back
        {Vec3{}, 5e-6, 5e-6, true},  // nothing lent, nothing handed over
    };
    Vec3 lent, fluidTotal, particleTotal;
    std::vector<Vec3> led;
    for (const Step& st : steps) {
        led.push_back(leadParticleReaction(st.F, lent, theta, st.stable, st.dt, st.liquidAbout));
        fluidTotal += led.back() * st.dt;
        particleTotal += st.F * st.dt;
        EXPECT_LT(norm(fluidTotal - particleTotal - theta * lent), 1e-12 * norm(F) * 1e-6);
    }
    const double tol = 1e-12 * norm(F);
    EXPECT_LT(norm(led[0] - (F + theta * F * 3e-6 / 3e-6)), tol);
    EXPECT_LT(norm(led[1] - (2 * F + theta * (2 * F * 3e-6 - F * 3e-6) / 1e-6)), 10 * tol);
    EXPECT_TRUE(isZero(led[2]) && isZero(led[3]))
        << "a particle out of the drop hands nothing over";
    EXPECT_LT(norm(led[4] + theta * 2 * F * 3e-6 / 5e-6), tol) << "the loan is paid back in full";
    EXPECT_TRUE(isZero(led[5]) && isZero(lent));
    EXPECT_LT(norm(fluidTotal - particleTotal), 1e-12 * norm(F) * 1e-6);
}

// With the drag on, its reaction is the fluid's implicit linear drag, which acts on the velocity
// the fluid solves for, while the particles felt the fluid velocity of the step before; each
// particle is then handed the difference (DryingRun::settleDrag). Momentum must still pass
// between the phases exactly: the fluid's force term (the reaction and the drag) plus the
// particles' coupling impulses is the last step's impulse alone, not yet handed over, to
// round-off. At both reaction weightings (the drag's fluid velocity is interpolated with the
// weights its reaction is spread with).
TEST(Drying, DragHandsOverItsMomentumExactly) {
    for (const char* weights : {"liquid", "trilinear"}) {
        std::string text = tinyDrop();
        text.replace(text.find("[output]"), 8, "[output]\nmomentum_budget = true");
        text += "[drag]\nenabled = true\n[coupling]\nreaction_weights = \"" + std::string(weights) +
                "\"\n";
        text.replace(text.find("liquid_viscosity = 0.1"), 22, "liquid_viscosity = 1e-3");
        DryingSetup setup = buildFromText(text);
        DryingRun& run = *setup.run;
        double dtMin = 1e9, dtMax = 0, impulseScale = 0;
        for (int n = 0; n < 150; ++n) {
            const DryingStepReport r = run.step(1e9);
            dtMin = std::min(dtMin, r.dt), dtMax = std::max(dtMax, r.dt);
            impulseScale = std::max(impulseScale, norm(run.lastCouplingImpulse()));
            const auto& p = run.dem().particles();
            double drag = 0;
            for (std::size_t i = 0; i < p.size(); ++i)
                drag += stokesDragCoefficient(1e-3, p.radius[i]) * norm(p.velocity[i]) * r.dt;
            impulseScale = std::max(impulseScale, drag);
        }
        ASSERT_GT(dtMax, 1.2 * dtMin) << "the step must vary for this test to mean anything";
        ASSERT_GT(impulseScale, 0.0);
        const MomentumBudget& b = run.fluid().momentumBudget();
        const auto& pm = run.particleMomentum();
        EXPECT_LT(norm(b.force + pm.coupling - run.lastCouplingImpulse()),
                  1e-11 * impulseScale * 150)
            << weights;
    }
}
