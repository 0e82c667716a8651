// Granule measures (MODEL.md §5) on configurations with known answers: exact ones for lattices
// and lenses, and independent Monte Carlo / surface-sampled hulls for packings and shells.
#include "analysis/convex_hull.hpp"
#include "analysis/granule.hpp"
#include "particles/dem.hpp"
#include "particles/insertion.hpp"
#include "validation/dem_scenarios.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace granula;

namespace {

const double r = 10e-6;
const double kPi = std::numbers::pi;

// Independent reference: union volume by Monte Carlo, hull volume from qhull on points sampled
// on every sphere's surface (no Steiner formula involved).
double referencePackingDensity(const std::vector<Vec3>& x, double radius, int samples = 1000000) {
    Vec3 lo = x[0], hi = x[0];
    for (const auto& p : x)
        for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
    lo -= Vec3(radius, radius, radius), hi += Vec3(radius, radius, radius);
    // Cell grid for the point-in-union test.
    const double h = 2 * radius;
    const int n[3] = {int((hi.x - lo.x) / h) + 1, int((hi.y - lo.y) / h) + 1,
                      int((hi.z - lo.z) / h) + 1};
    std::vector<std::vector<int>> cells(std::size_t(n[0]) * n[1] * n[2]);
    auto cellOf = [&](const Vec3& p, int c) {
        return std::min(n[c] - 1, std::max(0, int((p[c] - lo[c]) / h)));
    };
    for (int i = 0; i < int(x.size()); ++i)
        cells[cellOf(x[i], 0) + n[0] * (cellOf(x[i], 1) + n[1] * cellOf(x[i], 2))].push_back(i);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    long in = 0;
    for (int s = 0; s < samples; ++s) {
        const Vec3 p{lo.x + u(rng) * (hi.x - lo.x), lo.y + u(rng) * (hi.y - lo.y),
                     lo.z + u(rng) * (hi.z - lo.z)};
        const int ci = cellOf(p, 0), cj = cellOf(p, 1), ck = cellOf(p, 2);
        bool hit = false;
        for (int a = -1; a <= 1 && !hit; ++a)
            for (int b = -1; b <= 1 && !hit; ++b)
                for (int c = -1; c <= 1 && !hit; ++c) {
                    const int i = ci + a, j = cj + b, k = ck + c;
                    if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2]) continue;
                    for (int q : cells[i + n[0] * (j + n[1] * k)])
                        if (norm2(p - x[q]) < radius * radius) {
                            hit = true;
                            break;
                        }
                }
        in += hit;
    }
    const double box = (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
    const double solid = box * double(in) / samples;
    // Only spheres near the outside can touch the hull.
    Vec3 com{};
    for (const auto& c : x) com += c / double(x.size());
    double outer = 0;
    for (const auto& c : x) outer = std::max(outer, norm(c - com));
    std::vector<Vec3> surface;
    const int m = 600;
    for (const auto& c : x)
        if (norm(c - com) > outer - 4 * radius)
            for (int k = 0; k < m; ++k) { // Fibonacci points on the sphere
                const double z = 1 - 2 * (k + 0.5) / m, rho = std::sqrt(1 - z * z),
                             phi = k * kPi * (3 - std::sqrt(5.0));
                surface.push_back(c + radius * Vec3(rho * std::cos(phi), rho * std::sin(phi), z));
            }
    return solid / convexHull(surface).volume;
}

std::vector<Vec3> shell(double R, double spacing, Vec3 centre = {}) {
    // Fibonacci points, spaced so neighbours overlap slightly (the shell is one cluster).
    const int n = int(4 * kPi * R * R / (0.866 * spacing * spacing));
    std::vector<Vec3> x;
    for (int k = 0; k < n; ++k) {
        const double z = 1 - 2 * (k + 0.5) / n, rho = std::sqrt(1 - z * z),
                     phi = k * kPi * (3 - std::sqrt(5.0));
        x.push_back(centre + R * Vec3(rho * std::cos(phi), rho * std::sin(phi), z));
    }
    return x;
}

} // namespace

TEST(Granule, LensVolumeMatchesTheEqualSphereFormula) {
    for (double d : {0.5 * r, 1.2 * r, 1.9 * r})
        EXPECT_NEAR(lensVolume(r, r, d), kPi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12,
                    1e-12 * r * r * r);
    EXPECT_EQ(lensVolume(r, r, 2.1 * r), 0.0);
    EXPECT_NEAR(sphereInBallVolume(r, 0, 5 * r), 4.0 / 3 * kPi * r * r * r, 1e-20);
}

TEST(Granule, HullOfALatticeIsTheRoundedCube) {
    // 5^3 touching spheres: hull = a^3 + 6 a^2 r + 3 pi a r^2 + 4/3 pi r^3, a = 4 d; no lenses.
    std::vector<Vec3> x;
    std::vector<double> rad;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j)
            for (int k = 0; k < 5; ++k)
                x.push_back({2 * r * i, 2 * r * j, 2 * r * k}), rad.push_back(r);
    const double a = 8 * r;
    const double hull = a * a * a + 6 * a * a * r + 3 * kPi * a * r * r + 4.0 / 3 * kPi * r * r * r;
    const auto m = measureGranule(x, rad);
    EXPECT_EQ(m.granule, 125u);
    EXPECT_NEAR(m.hullVolume / hull, 1.0, 1e-9);
    EXPECT_NEAR(m.solidVolume / (125 * 4.0 / 3 * kPi * r * r * r), 1.0, 1e-12);
    EXPECT_NEAR(m.meanCoordination, 2.0 * 3 * 4 * 25 / 125.0, 1e-12);
}

TEST(Granule, DenseRandomPackingAgainstMonteCarlo) {
    // A DEM-collapsed cohesive cluster: overlapping contacts, a dense random packing.
    Material mat = tableTwoMaterial();
    const double R = r * std::cbrt(400 / 0.3);
    auto ins = insertInSphere({0, 0, 0}, R, r, 400, 3);
    Particles p;
    for (const auto& c : ins.centres) p.add(c, {}, r, mat.density);
    Dem dem(std::move(p), mat, {}, 0.2 * mat.rayleighTime(r), 0.2 * r);
    dem.body.centralAcceleration = 3000;
    dem.body.viscousDrag = 2e-7;
    for (int s = 0; s < 6000; ++s) dem.step();
    const auto& x = dem.particles().position;
    const auto m = measureGranule(x, dem.particles().radius);
    ASSERT_GT(m.granule, 390u);
    std::vector<Vec3> g;
    for (auto i : largestCluster(x, dem.particles().radius)) g.push_back(x[i]);
    const double ref = referencePackingDensity(g, r);
    EXPECT_GT(m.packingDensityHull, 0.45);
    EXPECT_NEAR(m.packingDensityHull / ref, 1.0, 1e-2);
    // The packing inside the sphere of the hull's volume about the centre of mass, against the
    // share of points drawn uniformly in that sphere that fall in a particle (2·10⁵ points: a
    // standard error of 0.2 %). The lenses of the overlaps, 3.2 % of the solid here, are
    // counted once.
    std::vector<Vec3> all;
    for (auto i : largestCluster(x, dem.particles().radius)) all.push_back(x[i]);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    long in = 0, drawn = 0;
    while (drawn < 200000) {
        const Vec3 d{u(rng), u(rng), u(rng)};
        if (norm2(d) > 1) continue;
        ++drawn;
        const Vec3 p = m.centreOfMass + m.equivalentRadius * d;
        for (const auto& c : all)
            if (norm2(p - c) < r * r) {
                ++in;
                break;
            }
    }
    const double lensShare = 1 - m.solidVolume / (double(all.size()) * 4.0 / 3.0 * kPi * r * r * r);
    EXPECT_GT(lensShare, 0.01);
    EXPECT_NEAR(m.packingDensityEquivalentSphere / (double(in) / double(drawn)), 1.0, 1e-2);
}

TEST(Granule, HollowShellComesOutLow) {
    const auto x = shell(150e-6, 1.9 * r);
    const std::vector<double> rad(x.size(), r);
    const auto m = measureGranule(x, rad);
    EXPECT_EQ(m.strays, 0u);
    const double ref = referencePackingDensity(x, r);
    EXPECT_LT(m.packingDensityHull, 0.25);
    EXPECT_NEAR(m.packingDensityHull / ref, 1.0, 1e-2);
    EXPECT_NEAR(m.outerRadius, 150e-6 + r, 1e-3 * r);
}

TEST(Granule, ShellWithInnerLumpConnectedByAChain) {
    auto x = shell(150e-6, 1.9 * r);
    // A lump at the centre (a 3^3 block of touching spheres) joined to the shell by a chain
    // along z of slightly overlapping spheres.
    for (int i = -1; i <= 1; ++i)
        for (int j = -1; j <= 1; ++j)
            for (int k = -1; k <= 1; ++k) x.push_back({2 * r * i, 2 * r * j, 2 * r * k});
    for (double s = 2 * r + 1.9 * r; s < 150e-6; s += 1.9 * r) x.push_back({0, 0, s});
    const std::vector<double> rad(x.size(), r);
    const auto m = measureGranule(x, rad);
    EXPECT_EQ(m.strays, 0u);
    EXPECT_NEAR(m.packingDensityHull / referencePackingDensity(x, r), 1.0, 1e-2);
    // A stray particle far away is excluded.
    x.push_back({1e-3, 0, 0});
    const std::vector<double> rad2(x.size(), r);
    const auto m2 = measureGranule(x, rad2);
    EXPECT_EQ(m2.strays, 1u);
    EXPECT_NEAR(m2.packingDensityHull, m.packingDensityHull, 1e-12);
}

TEST(Granule, RadialProfileOfAUniformBlock) {
    // A simple cubic block: far inside, the solid fraction is pi/6.
    std::vector<Vec3> x;
    std::vector<double> rad;
    for (int i = -10; i <= 10; ++i)
        for (int j = -10; j <= 10; ++j)
            for (int k = -10; k <= 10; ++k)
                x.push_back({2 * r * i, 2 * r * j, 2 * r * k}), rad.push_back(r);
    const auto bins = radialProfile(x, rad, {0, 0, 0}, 40e-6, 200e-6);
    ASSERT_EQ(bins.size(), 5u);
    for (int k = 1; k < 5; ++k) EXPECT_NEAR(bins[k].solidFraction, kPi / 6, 0.02) << k;
}

TEST(Granule, PairNearTheOriginIsCountedOnce) {
    // Cells (0,0,0) and (0,1,-1) hold the two spheres: neighbour cells whose hash keys
    // coincide with another neighbour's must not bring a particle twice.
    const double h = 2 * r * (1 + 1e-9);
    const std::vector<Vec3> x = {{0.1 * h, 0.1 * h, 0.1 * h}, {0.1 * h, 1.05 * h, -0.05 * h}};
    const std::vector<double> rad = {r, r};
    const double d = norm(x[0] - x[1]);
    ASSERT_LT(d, 2 * r);
    EXPECT_NEAR(unionVolume(x, rad), 2 * 4.0 / 3 * kPi * r * r * r - lensVolume(r, r, d), 1e-30);
    const auto m = measureGranule(x, rad);
    EXPECT_EQ(m.granule, 2u);
    EXPECT_NEAR(m.meanCoordination, 1.0, 1e-12);
}

TEST(Granule, RadialProfileCountsOverlapsOnce) {
    // Two spheres overlapping by a quarter radius: the profile's solid adds up to their union.
    const std::vector<Vec3> x = {{-0.875 * r, 0, 0}, {0.875 * r, 0, 0}};
    const std::vector<double> rad = {r, r};
    double solid = 0;
    for (const auto& b : radialProfile(x, rad, {0, 0, 0}, 0.5 * r, 3 * r))
        solid += b.solidFraction * 4.0 / 3 * kPi * (std::pow(b.outer, 3) - std::pow(b.inner, 3));
    EXPECT_NEAR(solid / unionVolume(x, rad), 1.0, 1e-12);
}

TEST(Granule, BoxClearanceIsTheNearestSideOfTheGranulesSpheres) {
    // A chain of three spheres in contact along x, and a stray near the x+ side: the stray is
    // no part of the granule, so the nearest side is the granule's own z- (gap 0.2 r).
    const std::vector<Vec3> x = {{3 * r, 4 * r, 1.2 * r},
                                 {5 * r, 4 * r, 1.2 * r},
                                 {7 * r, 4 * r, 1.2 * r},
                                 {19.5 * r, 4 * r, 5 * r}};
    const std::vector<double> rad(4, r);
    const auto m = measureGranule(x, rad);
    ASSERT_EQ(m.granule, 3u);
    EXPECT_NEAR(m.lower.x, 2 * r, 1e-18);
    EXPECT_NEAR(m.upper.x, 8 * r, 1e-18);
    const auto c = boxClearance(m, Vec3{}, Vec3(20 * r, 10 * r, 10 * r));
    EXPECT_NEAR(c.gap, 0.2 * r, 1e-18);
    EXPECT_STREQ(c.side, "z-");
    // Overlapping a side: a negative gap.
    const auto o = boxClearance(m, Vec3(2.5 * r, 0, 0), Vec3(20 * r, 10 * r, 10 * r));
    EXPECT_NEAR(o.gap, -0.5 * r, 1e-18);
    EXPECT_STREQ(o.side, "x-");
}

TEST(Granule, RadiusOfGyrationOfTheGranuleAloneIgnoresStraysAndTravel) {
    // A shell of radius R: its centres' radius of gyration is R (about the centroid of the
    // Fibonacci points, which lies within a hair of the centre). Strays on a wall far away.
    const double R = 150e-6;
    auto x = shell(R, 1.9 * r);
    const std::size_t granule = x.size();
    for (int k = 0; k < 20; ++k) x.push_back({1.2e-3, 3 * r * k, 0}); // apart: no contacts
    const std::vector<double> rad(x.size(), r);
    const double rg = granuleRadiusOfGyration(x, rad);
    EXPECT_NEAR(rg, R, 1e-6 * R);
    Vec3 c; // equal radii: the centroid of the shell's centres
    for (std::size_t i = 0; i < granule; ++i) c += x[i] / double(granule);
    double s2 = 0;
    for (std::size_t i = 0; i < granule; ++i) s2 += norm2(x[i] - c);
    EXPECT_NEAR(rg, std::sqrt(s2 / double(granule)), 1e-12 * R);
    // The granule travels 0.4 mm towards the strays: its size stays, to round-off.
    auto moved = x;
    for (std::size_t i = 0; i < granule; ++i) moved[i] += Vec3(0.4e-3, 0.1e-3, 0);
    EXPECT_NEAR(granuleRadiusOfGyration(moved, rad), rg, 1e-12 * rg);
    // A shrinking granule: the measure follows it.
    auto shrunk = x;
    for (std::size_t i = 0; i < granule; ++i) shrunk[i] = 0.99 * shrunk[i];
    const std::vector<double> smaller(x.size(), 0.99 * r); // the same contacts
    EXPECT_NEAR(granuleRadiusOfGyration(shrunk, smaller), 0.99 * rg, 1e-9 * rg);
    EXPECT_EQ(granuleRadiusOfGyration({}, {}), 0.0);
}

// Unequal spheres: the centre of mass weighs each by r³, and a contact's lens is taken out of
// the radial profile at its own place, the plane of the intersection circle. Spheres of radius
// 2 at the origin and 1 at (2, 0, 0): the centre of mass is at (8·0 + 1·2)/9 = 2/9, the
// circle 7/4 from the larger's centre (d² + r₁² − r₂²)/2d. A ball of radius 1 about the
// larger's centre lies inside it: solid through and through.
TEST(Granule, UnequalSpheresWeighByVolumeAndPlaceTheirLensOnTheCircle) {
    const std::vector<Vec3> x = {{0, 0, 0}, {2, 0, 0}};
    const std::vector<double> rad = {2.0, 1.0};
    const auto m = measureGranule(x, rad);
    ASSERT_EQ(m.granule, 2u);
    EXPECT_NEAR(m.centreOfMass.x, 2.0 / 9.0, 1e-14);
    EXPECT_NEAR(m.radiusOfGyration,
                std::sqrt((std::pow(2.0 / 9.0, 2) + std::pow(2 - 2.0 / 9.0, 2)) / 2), 1e-14);
    EXPECT_NEAR(clusterRadiusOfGyration(x, rad), m.radiusOfGyration, 1e-15);
    const auto bins = radialProfile(x, rad, {0, 0, 0}, 1.0, 4.0);
    ASSERT_EQ(bins.size(), 4u);
    EXPECT_NEAR(bins[0].solidFraction, 1.0, 1e-12);
    // All four shells hold the union: both spheres less their lens, once.
    double solid = 0;
    for (const auto& b : bins)
        solid += b.solidFraction * 4.0 / 3.0 * kPi * (std::pow(b.outer, 3) - std::pow(b.inner, 3));
    EXPECT_NEAR(solid / (4.0 / 3.0 * kPi * 9 - lensVolume(2.0, 1.0, 2.0)), 1.0, 1e-12);
    EXPECT_NEAR(m.solidVolume / (4.0 / 3.0 * kPi * 9 - lensVolume(2.0, 1.0, 2.0)), 1.0, 1e-12);
}
