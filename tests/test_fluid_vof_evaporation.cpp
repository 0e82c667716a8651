// Reduced deformation and d2-law validations (MODEL.md §3), and the vapour correlation.
#include "evaporation/evaporation.hpp"
#include "evaporation/vapour.hpp"
#include "fluid/shapes.hpp"
#include "fluid/vof_advection.hpp"
#include "validation/validation.hpp"

#include "fluid/curvature.hpp"
#include "fluid/plic.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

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
    // Positive curvature: eq. 12 takes ½ D κ (c_f − c_∞)/ρ_l per unit area and time, over the
    // flat interface's 8 × 8 cell faces, all from the layer that holds it.
    for (auto& k : kappa) k = -k;
    {
        auto a = alpha;
        const double dt = 1e-3;
        const auto small = applyEvaporation(g, a, kappa, has, p, dt);
        const double expected = 0.5 * p.diffusion * 1e4 * (p.surfaceVapour - p.ambientVapour) /
                                p.liquidDensity * 64 * g.dx * g.dx * dt;
        EXPECT_NEAR(small.volumeRemoved / expected, 1.0, 1e-12);
        EXPECT_EQ(small.cells, 64);
        EXPECT_EQ(small.limited, 0);
    }
    // A huge step: the interface cells empty, none goes below zero.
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

namespace {

// The sink as a plain serial sweep over the faces (a list of faces, then the sums over it in
// the list's order): what applyEvaporation computes, however it splits the work.
std::vector<double> serialEvaporation(const Grid& g, std::vector<double> alpha,
                                      const std::vector<double>& kappa,
                                      const std::vector<std::uint8_t>& has,
                                      const EvaporationParams& p, double dt) {
    const double rate = 0.5 * p.diffusion * (p.surfaceVapour - p.ambientVapour) / p.liquidDensity;
    auto kappaNear = [&](int i, int j, int k) {
        const std::size_t c = g.index(i, j, k);
        if (has[c]) return kappa[c];
        double s = 0;
        int m = 0;
        for (int r = std::max(k - 1, 0); r <= std::min(k + 1, g.nz - 1); ++r)
            for (int q = std::max(j - 1, 0); q <= std::min(j + 1, g.ny - 1); ++q)
                for (int a = std::max(i - 1, 0); a <= std::min(i + 1, g.nx - 1); ++a)
                    if (has[g.index(a, q, r)]) s += kappa[g.index(a, q, r)], ++m;
        return m ? s / m : 0.0;
    };
    struct Face {
        std::size_t primary, secondary;
        double amount;
    };
    std::vector<Face> faces;
    std::vector<double> demand(g.cells(), 0.0), extra(g.cells(), 0.0);
    const int n[3] = {g.nx, g.ny, g.nz};
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i)
                for (int d = 0; d < 3; ++d) {
                    const int idx[3] = {i, j, k};
                    if (idx[d] + 1 >= n[d]) continue;
                    int nb[3] = {i, j, k};
                    nb[d] += 1;
                    const std::size_t c = g.index(i, j, k), cn = g.index(nb[0], nb[1], nb[2]);
                    const double jump = std::abs(alpha[cn] - alpha[c]);
                    if (jump <= kAlphaEps) continue;
                    const double kf = 0.5 * (kappaNear(i, j, k) + kappaNear(nb[0], nb[1], nb[2]));
                    if (kf <= 0) continue;
                    const std::size_t lo = alpha[c] <= alpha[cn] ? c : cn, hi = lo == c ? cn : c;
                    const std::size_t primary = alpha[lo] > kAlphaEps ? lo : hi;
                    const int* P = primary == c ? idx : nb;
                    const Vec3 nrm = youngsNormal(g, alpha, P[0], P[1], P[2]);
                    const double l1 = std::abs(nrm.x) + std::abs(nrm.y) + std::abs(nrm.z);
                    const double area = jump * g.dx * g.dx / std::max(l1, 1.0);
                    const double amount = rate * kf * area / g.cellVolume() * dt;
                    faces.push_back({primary, primary == lo ? hi : lo, amount});
                    demand[primary] += amount;
                }
    for (const auto& f : faces) {
        const double served =
            demand[f.primary] > alpha[f.primary] ? alpha[f.primary] / demand[f.primary] : 1.0;
        if (served < 1.0) extra[f.secondary] += f.amount * (1.0 - served);
    }
    for (std::size_t c = 0; c < g.cells(); ++c) {
        const double want = std::min(demand[c], alpha[c]) + extra[c];
        if (want > 0) alpha[c] -= std::min(want, alpha[c]);
    }
    return alpha;
}

} // namespace

// The sink's sums run per cell over its faces, threaded: the same bits as the serial sweep over
// a face list, on one thread and on two, on a ragged drop with a step long enough to empty
// some cells before their faces are served (the excess passed to the other cell), with the
// drop against two walls of a box whose axes all differ.
TEST(Evaporation, ThreadedSinkGivesTheSerialSweepsBits) {
    Grid g;
    g.nx = 26, g.ny = 24, g.nz = 22; // above the threading threshold, no two axes alike
    g.dx = 1e-5;
    std::vector<double> alpha, kappa(g.cells(), 0.0);
    // A drop cut by the x- and z- walls, so that faces at the walls carry a sink too.
    fillSphere(g, {6e-5, 12e-5, 7e-5}, 8e-5, alpha, 4);
    std::vector<std::uint8_t> has(g.cells(), 0);
    unsigned seed = 12345;
    auto uniform = [&] { return (seed = seed * 1103515245u + 12345u) / 4294967296.0; };
    for (std::size_t c = 0; c < g.cells(); ++c) {
        if (alpha[c] > 0 && alpha[c] < 1) alpha[c] = std::min(1.0, alpha[c] * (0.5 + uniform()));
        if (alpha[c] > 0 && alpha[c] < 1 && uniform() < 0.8)
            has[c] = 1, kappa[c] = (uniform() - 0.1) * 4e4; // a few concave cells
    }
    EvaporationParams p;
    const double dt = 2e-3; // empties thin cells: the excess path runs
    const std::vector<double> reference = serialEvaporation(g, alpha, kappa, has, p, dt);
    const int threadsBefore = omp_get_max_threads();
    for (int threads : {1, 2}) {
        omp_set_num_threads(threads);
        std::vector<double> a = alpha;
        EvaporationWorkspace work;
        const EvaporationStats st = applyEvaporation(g, a, kappa, has, p, dt, 0.0, work);
        EXPECT_GT(st.limited, 0) << "no cell was emptied: the excess path did not run";
        std::size_t differ = 0;
        for (std::size_t c = 0; c < g.cells(); ++c) differ += a[c] != reference[c];
        EXPECT_EQ(differ, 0u) << "cells differing from the serial sweep on " << threads
                              << " threads";
        // Again with the same workspace: nothing of the last call is left in it.
        std::vector<double> b = alpha;
        applyEvaporation(g, b, kappa, has, p, dt, 0.0, work);
        EXPECT_EQ(a, b);
    }
    omp_set_num_threads(threadsBefore);
}

TEST(FluidOscillatingDrop, ReducedFrequencyAndDampingMatchLamb) {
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
