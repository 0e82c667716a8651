// Reduced deformation and d2-law validations (MODEL.md §3), and the vapour correlation.
#include "evaporation/evaporation.hpp"
#include "evaporation/vapour.hpp"
#include "fluid/shapes.hpp"
#include "fluid/vof_advection.hpp"
#include "validation/validation.hpp"

#include <gtest/gtest.h>

#include <filesystem>

using namespace granula;

namespace {

void expectAllPass(const std::vector<Check>& checks) {
    ASSERT_FALSE(checks.empty());
    for (const auto& c : checks)
        EXPECT_TRUE(c.passed) << c.name << ": " << c.measured << " vs " << c.tolerance << " "
                              << c.detail;
}

std::filesystem::path scratch(const char* name) {
    const auto dir = std::filesystem::temp_directory_path() / name;
    std::filesystem::create_directories(dir);
    return dir;
}

} // namespace

TEST(FluidDeformation, ReducedValidationPasses) {
    expectAllPass(validateDeformation({scratch("granula_test_deformation"), true}));
}

TEST(Evaporation, ReducedD2LawPasses) {
    expectAllPass(validateD2Law({scratch("granula_test_d2"), true}));
}

TEST(Evaporation, SaturationPressureAgainstSteamTables) {
    // IAPWS-IF97 saturation pressures: 373.124 K -> 101325 Pa, 423.15 K -> 476.16 kPa,
    // 313.15 K -> 7.3849 kPa. Antoine is good to ~1 % there.
    EXPECT_NEAR(waterSaturationPressure(373.124) / 101325.0, 1.0, 0.01);
    EXPECT_NEAR(waterSaturationPressure(423.15) / 476.16e3, 1.0, 0.015);
    EXPECT_NEAR(waterSaturationPressure(313.15) / 7.3849e3, 1.0, 0.01);
    // MODEL.md: c_f ≈ 2.42 kg/m³ at 150 °C.
    EXPECT_NEAR(saturatedVapourDensity(423.15), 2.42, 0.03);
}

TEST(Evaporation, NeverAddsLiquidAndKeepsAlphaInRange) {
    Grid g;
    g.nx = g.ny = g.nz = 8;
    g.dx = 1e-5;
    std::vector<double> alpha(g.cells(), 0.0), kappa(g.cells(), 0.0);
    std::vector<std::uint8_t> has(g.cells(), 0);
    // A slab of liquid with a concave (negative-curvature) interface: no change at all.
    for (int k = 0; k < 8; ++k)
        for (int j = 0; j < 8; ++j)
            for (int i = 0; i < 8; ++i) {
                const auto c = g.index(i, j, k);
                alpha[c] = k < 3 ? 1.0 : (k == 3 ? 0.4 : 0.0);
                if (k == 3) has[c] = 1, kappa[c] = -1e4;
            }
    EvaporationParams p;
    auto before = alpha;
    auto st = applyEvaporation(g, alpha, kappa, has, p, 1.0);
    EXPECT_EQ(st.volumeRemoved, 0.0);
    EXPECT_EQ(alpha, before);
    // Positive curvature and a huge step: the interface cells empty, none goes below zero.
    for (auto& k : kappa) k = -k;
    st = applyEvaporation(g, alpha, kappa, has, p, 10.0);
    EXPECT_GT(st.volumeRemoved, 0.0);
    for (double a : alpha) {
        EXPECT_GE(a, 0.0);
        EXPECT_LE(a, 1.0);
    }
    // Condensing conditions (c_inf > c_f) add nothing either.
    p.ambientVapour = 2 * p.surfaceVapour;
    before = alpha;
    applyEvaporation(g, alpha, kappa, has, p, 1.0);
    EXPECT_EQ(alpha, before);
}

TEST(FluidOscillatingDrop, ReducedFrequencyMatchesLamb) {
    expectAllPass(validateOscillatingDrop({scratch("granula_test_oscillating"), true}));
}

TEST(FluidVof, PeriodicTranslationReturnsTheSphere) {
    // A sphere carried once across a periodic box (u = (1, 1, 0) box lengths per unit time)
    // comes back to where it started: volume to round-off, shape within a few % (L1).
    Grid g;
    g.nx = g.ny = g.nz = 16;
    g.dx = 1.0 / 16;
    BoxBoundaries bc;
    bc.fill(BoundaryKind::Periodic);
    FaceVelocity u;
    u.resize(16, 16, 16);
    for (auto& v : u.c[0].data) v = 1.0;
    for (auto& v : u.c[1].data) v = 1.0;
    std::vector<double> alpha, alpha0;
    fillSphere(g, {0.8, 0.3, 0.5}, 0.25, alpha0, 8); // straddles the x = 1 side
    alpha = alpha0;
    VofAdvection vof;
    const int steps = 64; // CFL 0.25 per sweep
    double clipped = 0;
    for (int s = 0; s < steps; ++s) clipped += vof.advance(g, bc, u, 1.0 / steps, s, alpha).clipped;
    double v0 = 0, v1 = 0, err = 0;
    for (std::size_t c = 0; c < alpha.size(); ++c)
        v0 += alpha0[c], v1 += alpha[c], err += std::abs(alpha[c] - alpha0[c]);
    EXPECT_NEAR(v1 / v0, 1.0, 1e-13);
    EXPECT_LT(clipped / v0, 1e-12);
    EXPECT_LT(err / v0, 0.08);
}
