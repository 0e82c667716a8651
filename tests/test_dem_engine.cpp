// Engine-level properties: history across rebuilds, momentum, neighbour lists, threads, wet/dry.
#include "particles/cohesion.hpp"
#include "particles/dem.hpp"
#include "particles/insertion.hpp"
#include "particles/overlap_peak.hpp"
#include "validation/dem_scenarios.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <limits>
#include <numbers>
#include <random>
#include <set>

using namespace granula;

namespace {

const double r = kTableTwoRadius;

Particles cluster(std::size_t n, std::uint64_t seed, double solidFraction = 0.3) {
    const double R = r * std::cbrt(double(n) / solidFraction);
    auto ins = insertInSphere({0, 0, 0}, R, r, n, seed);
    Particles p;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    for (const auto& x : ins.centres) p.add(x, {u(rng), u(rng), u(rng)}, r, 2000);
    return p;
}

// Pull a cluster together so it has many contacts, with friction history.
std::unique_ptr<Dem> collapsed(std::size_t n, long steps) {
    Material m = tableTwoMaterial();
    auto dem = std::make_unique<Dem>(cluster(n, 7), m, std::vector<Wall>{}, 0.2 * m.rayleighTime(r),
                                     0.2 * r);
    dem->body.centralAcceleration = 3000;
    for (long s = 0; s < steps; ++s) dem->step();
    return dem;
}

} // namespace

TEST(NeighborList, EqualsBruteForceOnRandomConfigurations) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        Particles p = cluster(600, seed, 0.2);
        // Random positions too, not only the packing.
        std::mt19937_64 rng(seed);
        std::uniform_real_distribution<double> u(-1.5e-4, 1.5e-4);
        for (std::size_t i = 0; i < 100; ++i) p.position[i] = {u(rng), u(rng), u(rng)};
        NeighborList list;
        list.setSkin(0.3 * r);
        list.build(p);
        std::set<std::pair<std::uint32_t, std::uint32_t>> got;
        for (std::size_t i = 0; i < p.size(); ++i)
            for (auto k = list.offset[i]; k < list.offset[i + 1]; ++k)
                got.insert({std::uint32_t(i), list.neighbor[k]});
        auto ref = bruteForcePairs(p, 0.3 * r);
        EXPECT_EQ(got.size(), list.pairs()); // no duplicates
        EXPECT_EQ(std::set(ref.begin(), ref.end()), got);
    }
}

// The exact rebuild test: particles that rattle beyond skin/2 do not call for a rebuild as long
// as every pair that touches is listed; an unlisted pair that touches does, and so does a
// particle that moved a full skin. Whenever it says no, every touching pair is listed.
TEST(NeighborList, RebuildsExactlyWhenAPairCouldBeMissing) {
    const double skin = 0.4 * r;
    Particles p = cluster(500, 4, 0.3);
    // Particle 1 just outside particle 0's reach: 1.05 skin between their surfaces.
    const Vec3 e{1, 0, 0};
    p.position[1] = p.position[0] + (2 * r + 1.05 * skin) * e;
    NeighborList list;
    list.setSkin(skin);
    list.build(p);
    const std::vector<Vec3> x0 = p.position;
    ASSERT_FALSE(list.listed(0, 1));
    EXPECT_FALSE(list.needsRebuild(p));
    // Towards each other by 0.8 and 0.3 skin: they touch, so rebuild; by 0.8 and 0.2 they
    // do not, and the list stays (the usual test would have rebuilt for the 0.8).
    p.position[0] = x0[0] + 0.8 * skin * e, p.position[1] = x0[1] - 0.3 * skin * e;
    EXPECT_TRUE(list.needsRebuild(p));
    p.position[1] = x0[1] - 0.2 * skin * e;
    EXPECT_FALSE(list.needsRebuild(p));
    // Beyond the full skin, away from 1, touching nothing new: still no rebuild of the list.
    p.position = x0;
    p.position[0] = x0[0] - 1.3 * skin * e;
    EXPECT_FALSE(list.needsRebuild(p)) << "(unless it touches an unlisted particle there)";
    // A particle gone NaN (beside one beyond skin/2, which calls for the test): rebuild, so
    // that the build reports it.
    p.position = x0;
    p.position[0] = x0[0] + 0.6 * skin * e;
    p.position[7].y = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(list.needsRebuild(p));
    // A listed pair pushed into each other by 0.9 skin each: no rebuild.
    p.position = x0;
    std::uint32_t i = 2;
    while (list.offset[i + 1] == list.offset[i]) ++i;
    const std::uint32_t j = list.neighbor[list.offset[i]];
    const Vec3 ij = (x0[j] - x0[i]) / norm(x0[j] - x0[i]);
    p.position[i] += 0.9 * skin * ij, p.position[j] -= 0.9 * skin * ij;
    EXPECT_FALSE(list.needsRebuild(p));
    // Random trials. Even ones: one particle moves 0.9 skin and the rest up to 0.05 skin, which
    // never needs a rebuild. Odd ones: a particle and its nearest unlisted one move 0.6 skin
    // towards each other, which needs one exactly when they then touch. Whenever no rebuild is
    // called for, every touching pair is in the list (brute force).
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    int kept = 0, touching = 0;
    for (int trial = 0; trial < 100; ++trial) {
        p.position = x0;
        list.build(p);
        const std::uint32_t first = std::uint32_t(trial * 37) % std::uint32_t(p.size());
        bool expected = false;
        if (trial % 2 == 0) {
            for (std::size_t k = 0; k < p.size(); ++k) {
                Vec3 d{u(rng), u(rng), u(rng)};
                d = d / norm(d);
                p.position[k] += (k == first ? 0.9 : 0.05 * std::abs(u(rng))) * skin * d;
            }
        } else {
            std::uint32_t near = first;
            double best = 1e300;
            for (std::uint32_t k = 0; k < p.size(); ++k)
                if (k != first && !list.listed(std::min(k, first), std::max(k, first)) &&
                    norm(x0[k] - x0[first]) < best)
                    best = norm(x0[k] - x0[first]), near = k;
            const Vec3 d = (x0[near] - x0[first]) / best;
            p.position[first] += 0.6 * skin * d, p.position[near] -= 0.6 * skin * d;
            expected = best - 1.2 * skin < 2 * r;
            touching += expected;
        }
        const bool rebuild = list.needsRebuild(p);
        EXPECT_EQ(rebuild, expected) << "trial " << trial;
        if (rebuild) continue;
        ++kept;
        for (const auto& [pi, pj] : bruteForcePairs(p, 0.0))
            ASSERT_TRUE(list.listed(pi, pj))
                << "touching pair " << pi << ", " << pj << " missing, trial " << trial;
    }
    EXPECT_GT(touching, 5); // both outcomes of the odd trials occurred
    EXPECT_GT(kept, 55);
}

// The list of particles of mixed radii is the brute force's, and the same, pair for pair and in
// the same order, on one, two and three threads (each lists its range into its own buffer).
TEST(NeighborList, MixedRadiiTheSameOnAnyThreadCount) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0, 1);
    Particles p;
    for (int k = 0; k < 800; ++k)
        p.add({2e-4 * u(rng), 2e-4 * u(rng), 1e-4 * u(rng)}, {}, r * (0.5 + u(rng)), 2000);
    const double skin = 0.3 * r;
    std::vector<std::uint32_t> offset, neighbor;
    for (int threads : {1, 2, 3}) {
        omp_set_num_threads(threads);
        NeighborList list;
        list.setSkin(skin);
        list.build(p);
        if (threads == 1) {
            offset = list.offset, neighbor = list.neighbor;
            std::set<std::pair<std::uint32_t, std::uint32_t>> got;
            for (std::size_t i = 0; i < p.size(); ++i)
                for (auto k = list.offset[i]; k < list.offset[i + 1]; ++k)
                    got.insert({std::uint32_t(i), list.neighbor[k]});
            const auto ref = bruteForcePairs(p, skin);
            EXPECT_GT(ref.size(), 1000u);
            EXPECT_EQ(std::set(ref.begin(), ref.end()), got);
        } else {
            EXPECT_EQ(list.offset, offset) << threads << " threads";
            EXPECT_EQ(list.neighbor, neighbor) << threads << " threads";
        }
    }
    omp_set_num_threads(1);
}

// A floor lowered a little at every step, with particles pressed onto it sliding along it:
// once the floor has gone down by more than the skin since the build, the particles are far
// from where they were built, but their wall contacts (friction history, dry bonds) must stay,
// as with a list rebuilt before every step.
TEST(WallCandidates, ALoweredFloorKeepsTheContactsOfParticlesThatFollowIt) {
    Material m = tableTwoMaterial();
    const double dt = 0.2 * m.rayleighTime(r);
    auto row = [&] {
        Particles p;
        for (int k = 0; k < 8; ++k) p.add({3 * k * r, 0, 0.9 * r}, {0.02, 0.01 * k, 0}, r, 2000);
        return p;
    };
    std::vector<Wall> floor(1);
    floor[0].point = {0, 0, 0}, floor[0].normal = {0, 0, 1};
    Dem a(row(), m, floor, dt, 0.4 * r), b(row(), m, floor, dt, 0.4 * r);
    a.body.gravity = b.body.gravity = {0, 0, -1e5};
    for (int s = 0; s < 20000; ++s) {
        a.walls()[0].point.z -= 5e-5 * r, b.walls()[0].point.z -= 5e-5 * r;
        b.neighbors().build(b.particles());
        a.step(), b.step();
    }
    EXPECT_LT(a.particles().position[0].z, 0.2 * r); // they followed the floor down by ~r
    for (std::size_t k = 0; k < a.particles().size(); ++k) {
        ASSERT_EQ(a.particles().position[k].x, b.particles().position[k].x) << k;
        ASSERT_EQ(a.particles().velocity[k].y, b.particles().velocity[k].y) << k;
        ASSERT_EQ(a.walls()[0].shear[k].x, b.walls()[0].shear[k].x) << k;
    }
}

// A gas of fast particles in a walled box, bouncing off each other and the walls, cohesive and
// with friction: the exact test's rebuilds, far fewer than the usual test's, give the same
// trajectory to the bit as a list rebuilt before every step, on the plain path and on the one
// with coupling forces (the drying run's).
TEST(NeighborList, FastParticlesMeetAndHitWallsAsWithARebuildEveryStep) {
    Material m = tableTwoMaterial();
    const double dt = 0.2 * m.rayleighTime(r), box = 12 * r;
    auto gas = [&] {
        Particles p;
        std::mt19937_64 rng(5);
        std::uniform_real_distribution<double> u(-1, 1);
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                for (int c = 0; c < 3; ++c)
                    p.add({(2 + 4 * a) * r, (2 + 4 * b) * r, (2 + 4 * c) * r},
                          {u(rng), u(rng), u(rng)}, r, 2000);
        return p;
    };
    auto walls = boxWalls({0, 0, 0}, {box, box, box}, true, true);
    Dem a(gas(), m, walls, dt, 0.4 * r), b(gas(), m, walls, dt, 0.4 * r);
    // The coupled drying run's path (the callback between the drift and the forces) in the
    // second half: a weak swirl about the box's centre.
    auto swirl = [&](double, Particles& p) {
        for (std::size_t k = 0; k < p.size(); ++k) {
            const Vec3 d = p.position[k] - Vec3(box / 2, box / 2, box / 2);
            p.force[k] += 1e-9 / r * Vec3(-d.y, d.x, 0.0);
        }
    };
    long wallTouches = 0;
    for (int s = 0; s < 40000; ++s) {
        if (s == 20000) a.couplingForces = b.couplingForces = swirl;
        b.neighbors().build(b.particles());
        a.step(), b.step();
        for (const auto& x : a.particles().position)
            wallTouches += x.x < r || x.y < r || x.z < r || x.x > box - r;
    }
    EXPECT_GT(wallTouches, 100);
    EXPECT_LT(a.neighbors().builds(), 40000 / 4);
    for (std::size_t k = 0; k < a.particles().size(); ++k) {
        ASSERT_EQ(a.particles().position[k].x, b.particles().position[k].x) << k;
        ASSERT_EQ(a.particles().position[k].z, b.particles().position[k].z) << k;
        ASSERT_EQ(a.particles().velocity[k].y, b.particles().velocity[k].y) << k;
    }
}

// Skipping the rebuilds the exact test allows changes nothing: a collapsing cluster and a
// copy whose list is rebuilt before every step stay the same to the bit.
TEST(NeighborList, FewerRebuildsGiveTheSameTrajectory) {
    Material m = tableTwoMaterial();
    const double dt = 0.2 * m.rayleighTime(r);
    Dem a(cluster(300, 7), m, {}, dt, 0.2 * r), b(cluster(300, 7), m, {}, dt, 0.2 * r);
    a.body.centralAcceleration = b.body.centralAcceleration = 3000;
    for (int s = 0; s < 3000; ++s) {
        b.neighbors().build(b.particles());
        a.step(), b.step();
    }
    EXPECT_LT(a.neighbors().builds(), 1000);
    for (std::size_t k = 0; k < a.particles().size(); ++k) {
        ASSERT_EQ(a.particles().position[k].x, b.particles().position[k].x) << k;
        ASSERT_EQ(a.particles().position[k].y, b.particles().position[k].y) << k;
        ASSERT_EQ(a.particles().velocity[k].z, b.particles().velocity[k].z) << k;
    }
}

TEST(ContactHistory, SurvivesRebuildAndIsDroppedWhenTheContactOpens) {
    auto dem = collapsed(300, 3000);
    auto& nl = dem->neighbors();
    std::set<std::tuple<std::uint32_t, std::uint32_t, double, double, double>> before;
    for (std::size_t i = 0; i < dem->particles().size(); ++i)
        for (auto k = nl.offset[i]; k < nl.offset[i + 1]; ++k)
            if (nl.flags[k])
                before.insert({std::uint32_t(i), nl.neighbor[k], nl.shear[k].x, nl.shear[k].y,
                               nl.shear[k].z});
    ASSERT_GT(before.size(), 100u);
    nl.build(dem->particles());
    std::set<std::tuple<std::uint32_t, std::uint32_t, double, double, double>> after;
    for (std::size_t i = 0; i < dem->particles().size(); ++i)
        for (auto k = nl.offset[i]; k < nl.offset[i + 1]; ++k)
            if (nl.flags[k])
                after.insert({std::uint32_t(i), nl.neighbor[k], nl.shear[k].x, nl.shear[k].y,
                              nl.shear[k].z});
    EXPECT_EQ(before, after);
    // Nonzero history exists (friction was active).
    EXPECT_TRUE(
        std::any_of(before.begin(), before.end(), [](auto& t) { return std::get<2>(t) != 0.0; }));
    // Move the particle with the most listed contacts far away: its contacts open and their
    // history goes.
    std::size_t mover = 0, most = 0;
    for (std::size_t i = 0; i < dem->particles().size(); ++i) {
        std::size_t held = 0;
        for (auto k = nl.offset[i]; k < nl.offset[i + 1]; ++k)
            held += nl.flags[k] && norm2(nl.shear[k]) > 0.0;
        if (held > most) most = held, mover = i;
    }
    ASSERT_GE(most, 2u); // contacts with history to drop
    dem->particles().position[mover] += Vec3{1e-3, 0, 0};
    dem->computeForces();
    for (auto k = nl.offset[mover]; k < nl.offset[mover + 1]; ++k) {
        EXPECT_EQ(nl.flags[k], 0);
        EXPECT_EQ(norm2(nl.shear[k]), 0.0);
    }
}

TEST(Momentum, IsolatedCohesiveClusterConservesMomentum) {
    Material m = tableTwoMaterial();
    Dem dem(cluster(400, 3), m, {}, 0.2 * m.rayleighTime(r), 0.2 * r);
    auto momentum = [&] {
        Vec3 p{};
        for (std::size_t i = 0; i < dem.particles().size(); ++i)
            p += dem.particles().mass[i] * dem.particles().velocity[i];
        return p;
    };
    const Vec3 p0 = momentum();
    double scale = 0;
    for (std::size_t i = 0; i < dem.particles().size(); ++i)
        scale += dem.particles().mass[i] * norm(dem.particles().velocity[i]);
    for (int s = 0; s < 2000; ++s) dem.step();
    dem.recordNextForces();
    dem.step();
    EXPECT_GT(dem.diagnostics().contacts, 100); // it did collide
    EXPECT_LT(norm(momentum() - p0) / scale, 1e-13);
}

TEST(Threads, OneAndTwoThreadsAgreeToRoundOff) {
    auto run = [](int threads) {
        omp_set_num_threads(threads);
        auto dem = collapsed(500, 1500);
        omp_set_num_threads(2);
        return dem->particles().position;
    };
    const auto a = run(1), b = run(2);
    double worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, norm(a[i] - b[i]));
    // Contacts amplify round-off differences over many steps; far below the radius still.
    EXPECT_LT(worst, 1e-9 * r * 1e3);
}

TEST(WetDry, ContactDriesOnceAlphaFallsAndNeverRewets) {
    Material m = tableTwoMaterial();
    m.friction = 0;
    Particles p;
    p.add({-r + 0.1 * r, 0, 0}, {}, r, m.density);
    p.add({r - 0.1 * r, 0, 0}, {}, r, m.density);
    Dem dem(std::move(p), m, {}, 0.1 * m.rayleighTime(r), 0.2 * r);
    Grid g{4, 4, 4, {-2 * r, -2 * r, -2 * r}, r};
    std::vector<double> alpha(g.cells(), 1.0);
    dem.setLiquidFraction({&g, &alpha});
    // A new contact where alpha >= 0.5: wet (the constructor's evaluation had no liquid, so
    // reset its state first).
    dem.neighbors().flags.assign(dem.neighbors().flags.size(), 0);
    dem.computeForces();
    const auto flags = [&] { return dem.neighbors().flags[0]; };
    EXPECT_EQ(flags() & kDry, 0);
    const Vec3 fWet = dem.particles().force[0];
    std::fill(alpha.begin(), alpha.end(), 0.2);
    dem.setLiquidFraction({&g, &alpha}); // α changed
    dem.computeForces();
    EXPECT_NE(flags() & kDry, 0);
    const Vec3 fDry = dem.particles().force[0];
    // Dry cohesion is stronger: particle 0 (on the left) is pulled harder to the right.
    EXPECT_NEAR((fDry.x - fWet.x) /
                    (std::numbers::pi * intersectionRadius2(r, r, 1.8 * r * 1.8 * r)),
                m.cohesionDry - m.cohesionWet, 1e-6 * m.cohesionDry);
    std::fill(alpha.begin(), alpha.end(), 1.0);
    dem.setLiquidFraction({&g, &alpha});
    dem.computeForces();
    EXPECT_NE(flags() & kDry, 0) << "a dried bond must not re-wet";
}

// The rule decided from the liquid blocks where they know the answer gives what interpolating
// α at every contact point gives: random packings (mixed radii, inside and beyond the grid) on
// α fields that are 1, 0, 1/2 ± tiny amounts, and random, for new contacts and for wet ones.
TEST(WetDry, BlocksDecideAsTheInterpolationDoes) {
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(0, 1);
    Material m = tableTwoMaterial();
    Grid g{15, 13, 14, {-3 * r, -2 * r, -4 * r}, 1.7 * r};
    for (int trial = 0; trial < 6; ++trial) {
        Particles p;
        const Vec3 span = g.extent() + 4 * r * Vec3(1, 1, 1);
        for (int i = 0; i < 2500; ++i) {
            const double ri = (trial % 2 ? 0.6 + 0.8 * u(rng) : 1.0) * r;
            p.add(g.origin - 2 * r * Vec3(1, 1, 1) +
                      Vec3(u(rng) * span.x, u(rng) * span.y, u(rng) * span.z),
                  {}, ri, m.density);
        }
        Dem dem(std::move(p), m, {}, 0.1 * m.rayleighTime(r), 0.2 * r);
        std::vector<double> alpha(g.cells());
        // A drop (α = 1 inside, 0 outside) whose interface cells hold random values (kind 0),
        // values within 5e-9 of 1/2 (kind 1), or layers of 1, 0 and 1/2 +- 1e-9 (kind 2).
        const Vec3 centre = g.origin + 0.5 * g.extent();
        auto fill = [&](int kind) {
            for (int k = 0; k < g.nz; ++k)
                for (int j = 0; j < g.ny; ++j)
                    for (int i = 0; i < g.nx; ++i) {
                        const double v = u(rng);
                        const double dist = norm(g.cellCentre(i, j, k) - centre) - 5.0 * g.dx;
                        double a = dist < -0.7 * g.dx ? 1.0 : dist > 0.7 * g.dx ? 0.0 : v;
                        if (kind == 1 && a == v) a = 0.5 + (v - 0.5) * 1e-8;
                        if (kind == 2)
                            a = k % 11 < 5    ? 1.0
                                : k % 11 < 10 ? 0.0
                                              : 0.5 + (v < 0.5 ? -1e-9 : 1e-9);
                        alpha[g.index(i, j, k)] = a;
                    }
        };
        LiquidBlocks blocks;
        const auto& list = dem.neighbors();
        const Particles& q = dem.particles();
        const LiquidFractionView view{&g, &alpha};
        auto check = [&](const std::vector<std::uint8_t>& before, const char* what) {
            long decided = 0, known = 0;
            blocks.classify(view);
            for (std::size_t i = 0; i < q.size(); ++i)
                for (auto k = list.offset[i]; k < list.offset[i + 1]; ++k) {
                    const std::size_t j = list.neighbor[k];
                    const Vec3 dx = q.position[i] - q.position[j];
                    const double d = norm(dx), rs = q.radius[i] + q.radius[j];
                    if (d >= rs) continue;
                    const Vec3 n = dx / d;
                    const Vec3 cp =
                        q.position[i] -
                        ((d * d + q.radius[i] * q.radius[i] - q.radius[j] * q.radius[j]) /
                         (2.0 * d)) *
                            n;
                    const bool wet = view.at(cp) >= 0.5;
                    std::uint8_t want = before[k];
                    if (!(want & kTouching))
                        want = wet ? kTouching : (kTouching | kDry);
                    else if (!(want & kDry) && !wet)
                        want |= kDry;
                    ASSERT_EQ(int(list.flags[k]), int(want))
                        << what << ", trial " << trial << ", pair " << i << "-" << j;
                    ++decided;
                    known += blocks.at(q.position[i]) != 0;
                }
            EXPECT_GT(decided, 100) << what;
            EXPECT_GT(known, decided / 10) << what << ": the blocks decided too few to test them";
        };
        for (int kind = 0; kind < 3; ++kind) {
            fill(kind);
            dem.setLiquidFraction(view);
            auto& flags = dem.neighbors().flags;
            std::fill(flags.begin(), flags.end(), 0); // every contact new
            std::vector<std::uint8_t> before = flags;
            dem.computeForces();
            check(before, "new contacts");
            fill((kind + 1) % 3); // the same contacts, now touching: wet ones may dry
            dem.setLiquidFraction(view);
            before = flags;
            dem.computeForces();
            check(before, "touching contacts");
        }
    }
}

// The place an overlap blow-up names: the pair or wall of the largest overlap / min radius,
// with the particles' ids and the contact point.
TEST(OverlapPeak, FindsTheWorstPairOrWall) {
    Particles p;
    const double r = 1e-5;
    p.add({0, 0, 0}, {}, r, 2000);       // pair overlapping by 0.4 r ...
    p.add({1.6 * r, 0, 0}, {}, r, 2000); // ...
    p.add({10 * r, 0, 0}, {}, r, 2000);  // with the small one: 0.9 of the small radius
    p.add({10 * r, 1.1 * r, 0}, {}, 0.5 * r, 2000);
    p.add({20 * r, 0, -4.3 * r}, {}, r, 2000); // the wall at z = -5 r overlaps it by 0.3 r
    for (std::size_t i = 0; i < p.size(); ++i) p.id[i] = std::int64_t(100 + i);
    std::vector<Wall> walls =
        boxWalls({-5 * r, -5 * r, -5 * r}, {30 * r, 5 * r, 5 * r}, true, true);
    OverlapPeak w = largestOverlap(p, walls);
    EXPECT_NEAR(w.overRadius, 0.8, 1e-12); // 0.4 r over the small particle's 0.5 r
    EXPECT_EQ(w.wall, -1);
    EXPECT_EQ(w.i, 2u);
    EXPECT_EQ(w.j, 3u);
    EXPECT_NEAR(norm(w.position - Vec3(10 * r, 0.8 * r, 0)), 0.0, 1e-12 * r);
    EXPECT_NE(describeOverlap(w, p, walls).find("between particles 102 and 103"),
              std::string::npos);
    p.position[4].z = -4.95 * r; // now the wall: 0.95 r
    w = largestOverlap(p, walls);
    EXPECT_NEAR(w.overRadius, 0.95, 1e-12);
    ASSERT_GE(w.wall, 0);
    EXPECT_EQ(walls[std::size_t(w.wall)].normal.z, 1.0);
    EXPECT_NEAR(norm(w.position - Vec3(20 * r, 0, -5 * r)), 0.0, 1e-12 * r);
    EXPECT_NE(describeOverlap(w, p, walls).find("of particle 104 with the wall"),
              std::string::npos);
    // The blow-up's clause: the place alone where the figures agree, both figures where the
    // step moved the particles on after the force evaluation, and no place where none overlap.
    const std::string same = describeOverlapBlowUp(0.95, w, p, walls);
    EXPECT_EQ(same.rfind("an overlap reached 0.95 radii, of particle 104 with the wall", 0), 0u)
        << same;
    const std::string moved = describeOverlapBlowUp(1.3, w, p, walls);
    EXPECT_NE(moved.find("1.3 radii at the last force evaluation; in the current positions the "
                         "largest is 0.95 radii, of particle 104"),
              std::string::npos)
        << moved;
    const std::string apart = describeOverlapBlowUp(1.3, OverlapPeak{}, p, walls);
    EXPECT_NE(apart.find("no particles overlap"), std::string::npos) << apart;
    EXPECT_EQ(apart.find("no overlap found"), std::string::npos);
    // A non-finite particle is named by its id.
    EXPECT_EQ(describeNonFiniteParticle(p), "");
    p.velocity[3].y = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(describeNonFiniteParticle(p).rfind("particle 103 (position (", 0), 0u);
}

// The fresh neighbour list it searches finds what every pair would: random, crowded spheres
// of two sizes, against brute force over all pairs.
TEST(OverlapPeak, AgreesWithAllPairs) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    for (int trial = 0; trial < 5; ++trial) {
        Particles p;
        const double r = 1e-5;
        for (int i = 0; i < 400; ++i)
            p.add({u(rng) * 40 * r, u(rng) * 40 * r, u(rng) * 40 * r}, {}, (i % 3 ? 1.0 : 0.4) * r,
                  2000);
        double worst = 0;
        for (std::size_t i = 0; i < p.size(); ++i)
            for (std::size_t j = i + 1; j < p.size(); ++j) {
                const double overlap =
                    p.radius[i] + p.radius[j] - norm(p.position[j] - p.position[i]);
                if (overlap > 0)
                    worst = std::max(worst, overlap / std::min(p.radius[i], p.radius[j]));
            }
        ASSERT_GT(worst, 0.5) << "the test needs overlaps";
        EXPECT_NEAR(largestOverlap(p, {}).overRadius, worst, 1e-12) << trial;
    }
}
