// DEM contact law against analytic and independent references (MODEL.md §1).
#include "particles/cohesion.hpp"
#include "particles/contact_law.hpp"
#include "particles/dem.hpp"
#include "particles/friction.hpp"
#include "validation/dem_scenarios.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace granula;

namespace {

Material elasticMaterial() {
    Material m = tableTwoMaterial();
    m.damping = 0, m.cohesionDry = m.cohesionWet = 0, m.friction = 0;
    return m;
}
const double r = kTableTwoRadius;

// The normal speed with which an equal-sphere pair leaves contact, by an independent RK4
// integration of m* x'' = -(2/3) Ebar sqrt(rbar) x^{3/2} - gamma sqrt(rbar x) x' for the
// overlap x, from x0 at speed u0 (x' = u0) until the overlap is gone. NAN if it never is.
double leavingSpeed(const Material& m, double x0, double u0) {
    const double mass = m.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const double ms = mass / 2, rb = r / 2;
    auto a = [&](double x, double u) {
        return x <= 0 ? 0.0
                      : (-(2.0 / 3.0) * m.effectiveModulus() * std::sqrt(rb) * std::pow(x, 1.5) -
                         m.damping * std::sqrt(rb * x) * u) /
                            ms;
    };
    double x = x0, u = u0;
    const double h = 1e-11;
    for (int i = 0; i < 5000000; ++i) {
        double k1x = u, k1u = a(x, u);
        double k2x = u + h / 2 * k1u, k2u = a(x + h / 2 * k1x, k2x);
        double k3x = u + h / 2 * k2u, k3u = a(x + h / 2 * k2x, k3x);
        double k4x = u + h * k3u, k4u = a(x + h * k3x, k4x);
        double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
        double un = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
        if (i > 0 && xn <= 0) return std::abs(un);
        x = xn, u = un;
    }
    return NAN;
}

} // namespace

// 1. Head-on impact: Hertz's contact time t_c = 2.868 (m*^2 / (R* E*^2 v))^{1/5}.
TEST(HertzImpact, ContactTimeMatchesHertzWithinOnePercent) {
    const Material m = elasticMaterial();
    const double mass = m.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const double ms = mass / 2, rs = r / 2, es = m.effectiveModulus() / 2, v = 1.0;
    const double hertz = 2.868 * std::pow(ms * ms / (rs * es * es * v), 0.2);
    const auto hit = headOnCollision(m, r, v, 80);
    EXPECT_NEAR(hit.contactTime / hertz, 1.0, 1e-2);
    EXPECT_NEAR(hit.energyRatio, 1.0, 1e-4);
    // MODEL.md quotes ~3.7 us at 1 m/s for these particles.
    EXPECT_NEAR(hertz, 3.7e-6, 0.1e-6);
}

TEST(HertzImpact, VerletIsSecondOrderInTheTimeStep) {
    const Material m = elasticMaterial();
    const double tc = hertzContactTime(m, r, 1.0);
    const double e1 = std::abs(headOnCollision(m, r, 1.0, 20).contactTime / tc - 1);
    const double e2 = std::abs(headOnCollision(m, r, 1.0, 40).contactTime / tc - 1);
    const double e3 = std::abs(headOnCollision(m, r, 1.0, 80).contactTime / tc - 1);
    EXPECT_GT(std::log2(e1 / e2), 1.6);
    EXPECT_GT(std::log2(e2 / e3), 1.6);
}

// 2. Damped impact: the restitution coefficient against an independent integration of
// the damped Hertz law (leavingSpeed, above, from first touch at the impact speed).
TEST(DampedImpact, RestitutionMatchesIndependentOdeWithinHalfPercent) {
    Material m = elasticMaterial();
    m.damping = 0.2;
    const double v = 1.0;
    const double eRef = leavingSpeed(m, 0.0, v) / v;
    ASSERT_TRUE(std::isfinite(eRef));
    EXPECT_LT(eRef, 0.99); // damping did something
    const auto hit = headOnCollision(m, r, v, 100);
    EXPECT_NEAR(hit.restitution / eRef, 1.0, 5e-3);
}

// 3. Cohesive equilibrium, solved here by Newton on (2/3) Ebar sqrt(rbar) d^{3/2} = w pi a^2(d).
TEST(Cohesion, PairSettlesAtForceBalance) {
    Material m = tableTwoMaterial();
    m.friction = 0;
    const double eb = m.effectiveModulus(), rb = r / 2, w = m.cohesionDry;
    // Equal spheres: a^2 = d (4r - d) / 4.
    auto g = [&](double d) {
        return (2.0 / 3.0) * eb * std::sqrt(rb) * std::pow(d, 1.5) -
               w * std::numbers::pi * d * (4 * r - d) / 4;
    };
    double d = 0.3 * r;
    for (int i = 0; i < 50; ++i) d -= g(d) / ((g(d * (1 + 1e-7)) - g(d)) / (d * 1e-7));
    EXPECT_NEAR(d, 2.4e-6, 0.15e-6); // MODEL.md: "an isolated dry pair rests at ~2.4 um"
    const auto rest = cohesivePairAtRest(m, r, 0.02 * r, 2e-4, 0.1);
    EXPECT_NEAR(rest.overlap / d, 1.0, 5e-3);
    EXPECT_LT(rest.kinetic, 1e-20);
}

TEST(Cohesion, WithoutCohesionAnOverlappingPairSeparates) {
    Material m = tableTwoMaterial();
    m.cohesionDry = m.cohesionWet = 0;
    const auto apart = cohesivePairAtRest(m, r, 0.02 * r, 2e-4, 0.1);
    EXPECT_GT(apart.distance, 2 * r);
    // The speed it leaves with, from the independent integration of the damped Hertz law
    // (leavingSpeed) from x = 0.02 r at rest.
    const double leaving = leavingSpeed(m, 0.02 * r, 0.0);
    ASSERT_TRUE(std::isfinite(leaving));
    EXPECT_NEAR(apart.separatingSpeed / leaving, 1.0, 5e-3); // 1.7e-3 measured
}

TEST(Cohesion, IntersectionAreaOfEqualAndUnequalSpheres) {
    // Equal spheres: a^2 = r^2 - (d/2)^2.
    EXPECT_NEAR(intersectionRadius2(1.0, 1.0, 1.5 * 1.5), 1.0 - 0.75 * 0.75, 1e-14);
    // r1 = 2, r2 = 1, d = 2: the circle lies at x = (d^2 + r1^2 - r2^2) / 2d = 7/4 from 1.
    EXPECT_NEAR(intersectionRadius2(2.0, 1.0, 4.0), 4.0 - 49.0 / 16.0, 1e-14);
    EXPECT_NEAR(wallIntersectionRadius2(1.0, 0.2), 1.0 - 0.8 * 0.8, 1e-14);
}

// 4. Friction at a wall.
TEST(Friction, SticksBelowAndSlidesAtCoulombLimitAbove) {
    const Material m = tableTwoMaterial();
    const double fn = 1e-6, mu = m.friction;
    const double delta =
        std::pow(fn / ((2.0 / 3.0) * m.effectiveModulus() * std::sqrt(r)), 2.0 / 3.0);
    const double kt = 8.0 * m.effectiveShearModulus() * std::sqrt(r * delta);
    const auto stick = slidingOnWall(m, r, fn, 0.3 * mu * fn, 4e-4, 0.1);
    EXPECT_LT(std::abs(stick.slip), 1.05 * 2 * 0.3 * mu * fn / kt);
    const auto slide = slidingOnWall(m, r, fn, 1.5 * mu * fn, 4e-4, 0.1);
    EXPECT_NEAR(slide.tangentialForce / (mu * fn), 1.0, 5e-3);
    EXPECT_GT(slide.slip, 100 * 2 * 1.5 * mu * fn / kt); // it really slides
}

TEST(Friction, HistoryStaysInTangentPlaneWithItsLength) {
    Vec3 xi{1e-7, 0, 0};
    for (int k = 1; k <= 90; ++k) {
        const double a = k * std::numbers::pi / 180.0 * 0.5; // normal turns in the x-z plane
        const Vec3 n{-std::sin(a), 0, std::cos(a)};
        frictionForce(xi, n, {}, 1e-7, 1.0, 1e9);
        EXPECT_NEAR(dot(xi, n), 0.0, 1e-20);
        EXPECT_NEAR(norm(xi), 1e-7, 1e-19);
    }
}

TEST(Friction, SlidingCutsTheSpringBackToTheLimit) {
    Vec3 xi{};
    const Vec3 n{0, 0, 1};
    const Vec3 f = frictionForce(xi, n, {1.0, 0, 0}, 1e-3, 2.0, 1e-4);
    EXPECT_NEAR(norm(f), 1e-4, 1e-18);
    EXPECT_NEAR(2.0 * norm(xi), 1e-4, 1e-18); // kt |xi| = mu |F_n|
    EXPECT_LT(f.x, 0.0);                      // opposes the motion
}

// The contact kernel's friction limit is μ |F_e + F_v| (MODEL.md eq. 7): the damping force
// enters it, cohesion does not. A sliding contact (a tangential displacement far past the
// limit in one step) of two table-2 spheres at an overlap of 0.05 r, approaching and
// receding at 0.5 m/s, so that F_v is ±16 % of F_e; with cohesion on, the limit is the same.
TEST(ContactLaw, TheSlidingLimitHoldsTheDampingForceAndNotTheCohesion) {
    const Material m = tableTwoMaterial();
    const double rbar = r / 2, delta = 0.05 * r, s = std::sqrt(rbar * delta);
    const Vec3 n{0, 0, 1};
    const double fe = (2.0 / 3.0) * m.effectiveModulus() * std::sqrt(rbar) * std::pow(delta, 1.5);
    const double d = 2 * r - delta, a2 = intersectionRadius2(r, r, d * d);
    ASSERT_GT(m.cohesionWet * std::numbers::pi * a2, 0.1 * fe); // cohesion that would count
    for (const double vn : {-0.5, 0.5}) {
        const double fv = -m.damping * s * vn; // eq. 5
        ASSERT_GT(std::abs(fv), 0.1 * fe);
        for (const bool cohesive : {false, true}) {
            ContactLaw law = ContactLaw::from(m);
            law.cohesion = cohesive;
            Vec3 xi{};
            double elastic = 0;
            const Vec3 f =
                contactForce(law, n, delta, rbar, a2, {1.0, 0, vn}, 1e-5, xi, false, elastic);
            const double ft = std::hypot(f.x, f.y);
            EXPECT_NEAR(ft / (m.friction * std::abs(fe + fv)), 1.0, 1e-12) << vn;
            EXPECT_LT(f.x, 0.0); // against the sliding
            const double fc = cohesive ? m.cohesionWet * std::numbers::pi * a2 : 0.0; // eq. 6
            EXPECT_NEAR(f.z / (fe + fv - fc), 1.0, 1e-12);
        }
    }
}

// A case's fixed tangential stiffness k (particles.tangential_stiffness) gives the spring
// k √(δ/r̄) |ξ| of eq. 7 below the limit; with k = 8 G* r̄ it is the Mindlin spring of the
// default, 8 G* √(r̄ δ), to round-off.
TEST(ContactLaw, AFixedTangentialStiffnessIsKTimesTheRootOfDeltaOverRbar) {
    Material m = tableTwoMaterial();
    m.damping = 0, m.cohesionDry = m.cohesionWet = 0;
    const double rbar = r / 2, delta = 0.05 * r, k = 3.0, slip = 1e-9, dt = 1e-6;
    m.tangentialStiffness = k;
    const ContactLaw law = ContactLaw::from(m);
    ASSERT_EQ(law.fixedStiffness, k);
    const Vec3 n{0, 0, 1}, v{slip / dt, 0, 0};
    Vec3 xi{};
    double elastic = 0;
    const Vec3 f = contactForce(law, n, delta, rbar, 0.0, v, dt, xi, false, elastic);
    const double fe = (2.0 / 3.0) * m.effectiveModulus() * std::sqrt(rbar) * std::pow(delta, 1.5);
    ASSERT_LT(k * std::sqrt(delta / rbar) * slip, 0.5 * m.friction * fe); // it sticks
    EXPECT_NEAR(-f.x / (k * std::sqrt(delta / rbar) * slip), 1.0, 1e-12);
    EXPECT_NEAR(f.y, 0.0, 1e-30);

    m.tangentialStiffness = 8.0 * m.effectiveShearModulus() * rbar;
    const ContactLaw asMindlin = ContactLaw::from(m);
    m.tangentialStiffness.reset();
    const ContactLaw mindlin = ContactLaw::from(m);
    ASSERT_LT(mindlin.fixedStiffness, 0.0);
    Vec3 xa{}, xb{};
    const Vec3 fa = contactForce(asMindlin, n, delta, rbar, 0.0, v, dt, xa, false, elastic);
    const Vec3 fb = contactForce(mindlin, n, delta, rbar, 0.0, v, dt, xb, false, elastic);
    EXPECT_NEAR(fa.x / fb.x, 1.0, 1e-12);
    EXPECT_NEAR(-fb.x / (8.0 * m.effectiveShearModulus() * std::sqrt(rbar * delta) * slip), 1.0,
                1e-12);
}

// The stored elastic energy the kernel reports is the work of the Hertz force,
// ∫₀^δ (2/3) Ē √r̄ x^{3/2} dx = (4/15) Ē √r̄ δ^{5/2}: against Simpson's rule over the force.
TEST(Hertz, TheStoredEnergyIsTheWorkOfTheForce) {
    const Material m = elasticMaterial();
    const double rbar = r / 2;
    for (const double delta : {1e-3 * r, 0.05 * r, 0.3 * r}) {
        const int n = 2000;
        const double h = delta / n;
        auto force = [&](double x) {
            return hertzForce(m.effectiveModulus(), std::sqrt(rbar * x), x);
        };
        double work = force(0) + force(delta);
        for (int i = 1; i < n; ++i) work += (i % 2 ? 4 : 2) * force(i * h);
        work *= h / 3;
        ContactLaw law = ContactLaw::from(m);
        Vec3 xi{};
        double elastic = 0;
        contactForce(law, {0, 0, 1}, delta, rbar, 0.0, {}, 1e-9, xi, false, elastic);
        EXPECT_NEAR(elastic / work, 1.0, 1e-6) << delta / r;
        EXPECT_NEAR(hertzEnergy(m.effectiveModulus(), std::sqrt(rbar * delta), delta) / work, 1.0,
                    1e-6);
    }
}
