// Reduced static-drop validation (MODEL.md §3): Laplace jump, parasitic currents, volume.
#include "validation/fluid_scenarios.hpp"
#include "validation/validation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

using namespace granula;

TEST(FluidStaticDrop, ReducedValidationPasses) {
    const auto dir = std::filesystem::temp_directory_path() / "granula_test_static_drop";
    std::filesystem::create_directories(dir);
    ValidationOptions o{dir, true};
    const auto checks = validateStaticDrop(o);
    ASSERT_FALSE(checks.empty());
    for (const auto& c : checks)
        EXPECT_TRUE(c.passed) << c.name << ": " << c.measured << " vs " << c.tolerance;
    EXPECT_TRUE(std::filesystem::exists(dir / "static_drop.csv"));
}

TEST(FluidCurvature, HeightFunctionsOnASphere) {
    // κ = 2/R in every interface cell of a sphere of 8 cells radius: within 3 %, 1 % on average.
    Grid g;
    g.nx = g.ny = g.nz = 24;
    g.dx = 1.0 / 24;
    FluidProperties f;
    FluidSolver s(g, f, FluidOptions{});
    const double R = 8 * g.dx;
    s.setSphere({0.5 + 0.013, 0.5 - 0.021, 0.5 + 0.007}, R, 16);
    double worst = 0, mean = 0;
    int cells = 0;
    for (std::size_t c = 0; c < g.cells(); ++c)
        if (s.hasCurvature()[c]) {
            const double e = std::abs(s.curvature()[c] * R / 2 - 1);
            worst = std::max(worst, e);
            mean += e;
            ++cells;
        }
    EXPECT_GT(cells, 500);
    EXPECT_LT(worst, 0.03);
    EXPECT_LT(mean / cells, 0.01);
}

TEST(FluidViscosity, PeriodicShearWaveDecaysAtNuKSquared) {
    // u_x = U sin(k y) in one fluid, periodic box: U(t) = U exp(-ν k² t) (the implicit
    // viscous step is first order: tolerance 2 % over one e-folding with 40 steps).
    Grid g;
    g.nx = 4, g.ny = 32, g.nz = 4;
    g.dx = 1e-3 / 32;
    FluidProperties f;
    f.liquidDensity = f.gasDensity = 1000;
    f.liquidViscosity = f.gasViscosity = 1e-3;
    f.surfaceTension = 0;
    FluidOptions o;
    o.boundaries.fill(BoundaryKind::Periodic);
    FluidSolver s(g, f, o);
    const double k = 2 * std::numbers::pi / 1e-3, U = 1e-3;
    auto& ux = s.faceVelocityMutable().c[0];
    for (int kk = 0; kk < g.nz; ++kk)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i <= g.nx; ++i) ux(i, j, kk) = U * std::sin(k * (j + 0.5) * g.dx);
    const double nu = 1e-6, tEnd = 1 / (nu * k * k);
    const int steps = 40;
    for (int n = 0; n < steps; ++n) s.step(tEnd / steps);
    // The discrete Laplacian's eigenvalue, so that only the time error is measured.
    const double kh = 4 / (g.dx * g.dx) * std::pow(std::sin(k * g.dx / 2), 2);
    const double expected = U * std::exp(-nu * kh * tEnd);
    EXPECT_NEAR(s.maxSpeed() / expected, 1.0, 0.02);
    EXPECT_LT(s.maxSpeed(), U * std::exp(-0.9));
}

TEST(FluidViscosity, TaylorGreenVortexDecaysAtTwoNuKSquared) {
    // u = U sin(kx) cos(ky), v = −U cos(kx) sin(ky) in one fluid, periodic box, no advection:
    // both components decay as exp(−2ν k² t). Unlike the shear wave this flow has ∂_c u_d ≠ 0
    // for c ≠ d, so it exercises the cross terms ∂_d(η ∂_c u_d) (placement and sign): with the
    // discrete eigenvalue λ_h a step multiplies by 1/(1 + 2νλ_hΔt) (coupled implicit) or by
    // (1 + νλ_hΔt)/(1 + 3νλ_hΔt) (cross terms explicit). Tolerance 2 % after one e-folding in
    // 80 steps, for both (a wrong sign of the cross terms would be off by ~60 %).
    for (const bool coupled : {true, false}) {
        SCOPED_TRACE(coupled ? "coupled implicit" : "explicit cross terms");
        Grid g;
        g.nx = g.ny = 32, g.nz = 3;
        g.dx = 1e-3 / 32;
        FluidProperties f;
        f.liquidDensity = f.gasDensity = 1000;
        f.liquidViscosity = f.gasViscosity = 1e-3;
        f.surfaceTension = 0;
        FluidOptions o;
        o.boundaries.fill(BoundaryKind::Periodic);
        o.advectMomentum = false;
        o.coupledViscosity = coupled;
        FluidSolver s(g, f, o);
        const double k = 2 * std::numbers::pi / 1e-3, U = 1e-3, h = g.dx;
        auto& u = s.faceVelocityMutable();
        for (int kk = 0; kk < g.nz; ++kk)
            for (int j = 0; j <= g.ny; ++j)
                for (int i = 0; i <= g.nx; ++i) {
                    u.c[0](i, j, kk) = U * std::sin(k * i * h) * std::cos(k * (j + 0.5) * h);
                    u.c[1](i, j, kk) = -U * std::cos(k * (i + 0.5) * h) * std::sin(k * j * h);
                }
        const double nu = 1e-6, tEnd = 1 / (2 * nu * k * k);
        const int steps = 80;
        for (int n = 0; n < steps; ++n) s.step(tEnd / steps);
        const double kh = 4 / (h * h) * std::pow(std::sin(k * h / 2), 2);
        const double expected = U * std::exp(-2 * nu * kh * tEnd);
        EXPECT_NEAR(s.maxSpeed() / expected, 1.0, 0.02);
        EXPECT_LT(s.divergenceNorm(), 1e-9 * U / h);
    }
}
