// The engine's shortcuts must not change the physics: wall contacts only tested for particles
// near a wall (refreshed at list builds and when a wall moves), the rebuild test folded into
// the drift, and the per-thread force buffers that start at each thread's first particle.
#include "particles/dem.hpp"
#include "particles/friction.hpp"
#include "particles/insertion.hpp"
#include "validation/dem_scenarios.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <numbers>

using namespace granula;

namespace {

const double r = kTableTwoRadius;

Material elasticMaterial() {
    Material m = tableTwoMaterial();
    m.damping = 0, m.friction = 0, m.cohesionDry = 0, m.cohesionWet = 0;
    return m;
}

std::vector<Wall> floorWall(bool cohesion = false) {
    return {{Vec3{0, 0, 0}, Vec3{0, 0, 1}, cohesion, false, {}, {}}};
}

} // namespace

// A particle flying at a wall from 12 radii away crosses many list builds before it touches;
// it must still hit the wall with Hertz's law: the largest overlap is the analytic
// delta_max = (15 m v^2 / (8 Ebar sqrt(r)))^(2/5) (energy balance, rbar = r, m* = m) within
// 0.5 % (the step resolves the contact with ~40 steps), and it leaves at the impact speed.
TEST(WallCandidates, FastParticleHitsTheWallAcrossRebuilds) {
    const Material m = elasticMaterial();
    const double v = 1.0, dt = 0.02 * m.rayleighTime(r);
    Particles p;
    p.add({0, 0, 12 * r}, {0, 0, -v}, r, m.density);
    Dem dem(std::move(p), m, floorWall(), dt, 0.2 * r);
    double maxOverlap = 0;
    while (dem.particles().velocity[0].z < 0 || dem.particles().position[0].z < r) {
        dem.step();
        maxOverlap = std::max(maxOverlap, r - dem.particles().position[0].z);
        ASSERT_LT(dem.steps(), 200000);
    }
    // Far from the wall at the first build, it reached it after moving 11 r: the list was
    // rebuilt a few times (the build's cells reach only so far), not at every 0.1 r as the usual
    // skin/2 test would (~110), and the first touch of the wall rebuilt it too.
    EXPECT_GE(dem.neighbors().builds(), 2);
    EXPECT_LT(dem.neighbors().builds(), 20);
    const double mass = dem.particles().mass[0];
    const double expected =
        std::pow(15.0 * mass * v * v / (8.0 * m.effectiveModulus() * std::sqrt(r)), 0.4);
    EXPECT_NEAR(maxOverlap / expected, 1.0, 5e-3);
    EXPECT_NEAR(dem.particles().velocity[0].z / v, 1.0, 1e-3);
}

// Walls may be moved between steps (through walls()): a wall put onto a particle that was far
// from every wall at the last build must act on it at once, with the Hertz force.
TEST(WallCandidates, AMovedWallActsAtOnce) {
    const Material m = elasticMaterial();
    Particles p;
    p.add({0, 0, 10 * r}, {}, r, m.density);
    Dem dem(std::move(p), m, floorWall(), 0.1 * m.rayleighTime(r), 0.2 * r);
    EXPECT_EQ(dem.particles().force[0].z, 0.0);
    const double delta = 0.05 * r;
    dem.walls()[0].point = {0, 0, 9 * r + delta};
    dem.computeForces();
    const double hertz = (2.0 / 3.0) * m.effectiveModulus() * std::sqrt(r) * std::pow(delta, 1.5);
    EXPECT_NEAR(dem.particles().force[0].z / hertz, 1.0, 1e-12);
}

// The list is rebuilt when a pair it lacks comes into contact, not at every skin/2 that a
// particle travels: particle 0, at 0.3 m/s with dt = 1e-7 s (3e-8 m a step), starts 3 skins
// (6 um) from particle 1. It passes skin/2 at step 34 and the full skin at step 67 with the list
// unchanged; the step on which the two touch (the 201st: 6e-6 / 3e-8 = 200) rebuilds, and the
// collision then is the one a list rebuilt before every step gives, to the bit.
TEST(Rebuild, HappensWhenAnUnlistedPairTouches) {
    const Material m = elasticMaterial();
    auto pair = [&] {
        Particles p;
        p.add({0, 0, 0}, {0.3, 0, 0}, r, m.density);
        p.add({2 * r + 6e-6, 0, 0}, {}, r, m.density);
        return p;
    };
    Dem dem(pair(), m, {}, 1e-7, 2e-6), every(pair(), m, {}, 1e-7, 2e-6);
    EXPECT_EQ(dem.neighbors().builds(), 1);
    EXPECT_EQ(dem.neighbors().pairs(), 0u);
    int touched = 0;
    for (int s = 1; s <= 400; ++s) {
        every.neighbors().build(every.particles());
        dem.step(), every.step();
        const double gap = norm(dem.particles().position[1] - dem.particles().position[0]) - 2 * r;
        if (gap < 0 && !touched) touched = s;
        if (!touched) {
            ASSERT_EQ(dem.neighbors().builds(), 1) << "step " << s;
        }
        ASSERT_EQ(dem.particles().position[0].x, every.particles().position[0].x) << s;
        ASSERT_EQ(dem.particles().velocity[1].x, every.particles().velocity[1].x) << s;
    }
    EXPECT_EQ(touched, 201);
    EXPECT_EQ(dem.neighbors().builds(), 2);
    // The collision is over, and it was elastic and head-on between equal masses: the
    // velocities exchanged (to the Verlet step's energy error), the momentum exactly kept.
    const auto& v = dem.particles().velocity;
    EXPECT_GT(norm(dem.particles().position[1] - dem.particles().position[0]), 2 * r);
    EXPECT_NEAR(v[1].x, 0.3, 1e-3);
    EXPECT_NEAR(v[0].x, 0.0, 1e-3);
    EXPECT_NEAR(v[0].x + v[1].x, 0.3, 1e-12);
}

// Three threads (more than there are cores here) split the particles in three ranges; the
// third thread's buffer starts at its first particle. Results agree with one thread to
// round-off over a collapse with walls, cohesion and friction.
TEST(Threads, ThreeThreadsAgreeWithOneToRoundOff) {
    const Material m = tableTwoMaterial();
    auto run = [&](int threads) {
        omp_set_num_threads(threads);
        auto ins = insertInSphere({5e-4, 5e-4, 5e-4}, 80e-6, r, 120, 5);
        Particles p;
        for (const auto& x : ins.centres) p.add(x, {}, r, m.density);
        Dem dem(std::move(p), m,
                boxWalls({4.2e-4, 4.2e-4, 4.2e-4}, {5.8e-4, 5.8e-4, 5.8e-4}, true, true),
                0.2 * m.rayleighTime(r), 0.2 * r);
        dem.body.centralAcceleration = 3000;
        dem.body.centre = {5e-4, 5e-4, 4.3e-4}; // pulled onto the bottom wall
        for (int s = 0; s < 1500; ++s) dem.step();
        dem.recordNextForces();
        dem.computeForces();
        EXPECT_GE(dem.diagnostics().wallContacts, 3); // the walls took part
        omp_set_num_threads(2);
        return dem.particles().position;
    };
    const auto a = run(1), b = run(3);
    double worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, norm(a[i] - b[i]));
    EXPECT_LT(worst, 1e-6 * r);
}

// The history is turned into the tangent plane with its length kept, by a series for small
// turns (e < 1e-3) and exactly for large ones: both stay in the plane and keep the length to
// round-off, for turns of 0.1 to 10 degrees per step.
TEST(Friction, HistoryKeepsItsLengthForSmallAndLargeTurns) {
    for (double degrees : {0.1, 1.0, 1.8, 2.0, 5.0, 10.0}) {
        Vec3 xi{1e-7, 0, 0};
        for (int k = 1; k <= 9; ++k) {
            const double a = k * degrees * std::numbers::pi / 180.0;
            const Vec3 n{-std::sin(a), 0, std::cos(a)};
            frictionForce(xi, n, {}, 1e-7, 1.0, 1e9);
            EXPECT_NEAR(dot(xi, n) / 1e-7, 0.0, 1e-14) << degrees;
            EXPECT_NEAR(norm(xi) / 1e-7, 1.0, 1e-14) << degrees;
        }
    }
}
