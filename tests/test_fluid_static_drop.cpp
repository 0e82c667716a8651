// Reduced static-drop validation (MODEL.md §3): Laplace jump, parasitic currents, volume.
#include "fluid/blow_up_place.hpp"
#include "fluid/curvature.hpp"
#include "fluid/fluid_solver.hpp"
#include "fluid/shapes.hpp"
#include "validation/fluid_scenarios.hpp"
#include "validation/validation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include <omp.h>

using namespace granula;

namespace {
// One fluid (water-like on both sides of any interface), no surface tension.
FluidProperties water() {
    FluidProperties f;
    f.liquidDensity = f.gasDensity = 1000;
    f.liquidViscosity = f.gasViscosity = 1e-3;
    f.surfaceTension = 0;
    return f;
}
} // namespace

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

// The pressure solve by granula's own multigrid CG (solver.pressure_solver = "aggregation")
// holds the same drop as hypre's PFMG-CG: both solve to 10⁻¹⁰, and the Laplace jumps agree to
// 10⁻¹² (tolerance 10⁻⁹), the parasitic currents' Ca to 2·10⁻⁷ (tolerance 10⁻⁵).
TEST(FluidStaticDrop, BothPressureSolversHoldTheSameDrop) {
    StaticDropConfig c;
    c.cells = 20;
    c.fluid.surfaceTension = 0.0707;
    c.fluid.liquidViscosity = 0.1;
    c.endTime = 2 * 0.1 * c.radius / 0.0707; // two visco-capillary times
    c.samples = 10;
    c.pressureSolver = PressureSolver::Pfmg;
    const StaticDropResult pfmg = runStaticDrop(c);
    c.pressureSolver = PressureSolver::Aggregation;
    const StaticDropResult aggregation = runStaticDrop(c);
    EXPECT_NEAR(aggregation.laplaceMeasured / aggregation.laplaceExact, 1.0, 0.03);
    EXPECT_NEAR(aggregation.laplaceMeasured / pfmg.laplaceMeasured, 1.0, 1e-9);
    EXPECT_LT(aggregation.volumeDrift, 1e-10);
    ASSERT_EQ(aggregation.capillaryNumber.size(), pfmg.capillaryNumber.size());
    for (std::size_t i = 0; i < pfmg.capillaryNumber.size(); ++i)
        EXPECT_NEAR(aggregation.capillaryNumber[i] / pfmg.capillaryNumber[i], 1.0, 1e-5) << i;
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
    const FluidProperties f = water();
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
    const double start = s.maxSpeed(); // the face samples' largest, 0.995 U
    for (int n = 0; n < steps; ++n) s.step(tEnd / steps);
    // The discrete Laplacian's eigenvalue, so that only the time error is measured.
    const double kh = 4 / (g.dx * g.dx) * std::pow(std::sin(k * g.dx / 2), 2);
    const double expected = U * std::exp(-nu * kh * tEnd);
    EXPECT_NEAR(s.maxSpeed() / expected, 1.0, 0.02);
    EXPECT_LT(s.maxSpeed(), U * std::exp(-0.9));
    // The scheme's own answer: each implicit step multiplies the mode by 1/(1 + ν λ_h Δt), to
    // the viscous solve's tolerance: 3·10⁻¹¹ measured (a viscosity off by 10⁻⁷ fails this).
    const double exact = start * std::pow(1 + nu * kh * tEnd / steps, -steps);
    EXPECT_NEAR(s.maxSpeed() / exact, 1.0, 1e-8);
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
        const FluidProperties f = water();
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
        const double start = s.maxSpeed();
        for (int n = 0; n < steps; ++n) s.step(tEnd / steps);
        const double kh = 4 / (h * h) * std::pow(std::sin(k * h / 2), 2);
        const double expected = U * std::exp(-2 * nu * kh * tEnd);
        EXPECT_NEAR(s.maxSpeed() / expected, 1.0, 0.02);
        // The scheme's own factor per step, as above: 2·10⁻⁷ measured with the explicit cross
        // terms (their lag), less coupled.
        const double a = nu * kh * tEnd / steps;
        const double factor = coupled ? 1 / (1 + 2 * a) : (1 + a) / (1 + 3 * a);
        EXPECT_NEAR(s.maxSpeed() / (start * std::pow(factor, steps)), 1.0, 1e-6);
        EXPECT_LT(s.divergenceNorm(), 1e-9 * U / h);
    }
}

// Plane Poiseuille flow driven by a body force g along x, one fluid, walls at y = 0 and H,
// periodic in x and z: the steady profile is u = g y (H − y)/(2ν) between two no-slip walls,
// and u = g y (2H − y)/(2ν) with a free-slip wall at H (the half channel's symmetry plane).
// The staggered faces sit at y = (j + ½)Δy; the no-slip ghost mirrors the first face, which
// puts a parabola off by g Δy²/(4ν) at the wall: within 1 % of the peak at 16 cells. A no-slip
// wall acting as a free-slip one never reaches a steady state, and a free-slip wall acting as
// a no-slip one halves the half channel's peak. Both viscous couplings.
TEST(FluidViscosity, PoiseuilleFlowBetweenNoSlipAndFreeSlipWalls) {
    for (const bool coupled : {true, false})
        for (const BoundaryKind upper : {BoundaryKind::NoSlip, BoundaryKind::FreeSlip}) {
            const bool half = upper == BoundaryKind::FreeSlip;
            SCOPED_TRACE(std::string(coupled ? "coupled" : "explicit cross terms") +
                         (half ? ", free-slip top" : ", no-slip top"));
            Grid g;
            g.nx = 4, g.ny = 16, g.nz = 3;
            const double H = 1e-3;
            g.dx = H / g.ny;
            FluidProperties f = water();
            const double nu = f.liquidViscosity / f.liquidDensity, accel = 1e-3;
            f.gravity = {accel, 0, 0};
            FluidOptions o;
            o.boundaries.fill(BoundaryKind::Periodic);
            o.boundaries[2] = BoundaryKind::NoSlip;
            o.boundaries[3] = upper;
            o.advectMomentum = false;
            o.coupledViscosity = coupled;
            FluidSolver s(g, f, o);
            // 100 steps: the slowest mode, exp(−ν (π/H)² t) or exp(−ν (π/2H)² t) in the half
            // channel, decays by e⁻²⁰.
            const double dt = (half ? 0.08 : 0.02) * H * H / nu;
            const double top = half ? accel * H * H / (2 * nu) : accel * H * H / (8 * nu);
            for (int n = 0; n < 100; ++n) s.step(dt);
            double peak = 0;
            for (int j = 0; j < g.ny; ++j) {
                const double y = (j + 0.5) * g.dx;
                const double exact =
                    half ? accel * y * (2 * H - y) / (2 * nu) : accel * y * (H - y) / (2 * nu);
                peak = std::max(peak, exact);
                for (int k = 0; k < g.nz; ++k)
                    for (int i = 0; i <= g.nx; ++i) {
                        EXPECT_NEAR(s.faceVelocity().c[0](i, j, k), exact, 1e-2 * top)
                            << "j = " << j;
                        if (i < g.nx) {
                            EXPECT_NEAR(s.faceVelocity().c[1](i, j, k), 0.0, 1e-12);
                        }
                    }
            }
            EXPECT_NEAR(peak / top, 1.0, 0.01);
        }
}

namespace {
// Σ ρ_f u_f ΔV over the active faces of a fully periodic box (face 0 of each axis stands for
// the last one), with ρ_f the mean of the two cells as in the solver.
Vec3 periodicMomentum(const FluidSolver& s) {
    const Grid& g = s.grid();
    const auto& rho = s.density();
    auto cellOf = [&](int i, int j, int k) {
        return g.index((i + g.nx) % g.nx, (j + g.ny) % g.ny, (k + g.nz) % g.nz);
    };
    Vec3 m;
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const std::size_t c = cellOf(i, j, k);
                m.x += 0.5 * (rho[c] + rho[cellOf(i - 1, j, k)]) * s.faceVelocity().c[0](i, j, k);
                m.y += 0.5 * (rho[c] + rho[cellOf(i, j - 1, k)]) * s.faceVelocity().c[1](i, j, k);
                m.z += 0.5 * (rho[c] + rho[cellOf(i, j, k - 1)]) * s.faceVelocity().c[2](i, j, k);
            }
    return m * g.cellVolume();
}

// The 1 mm box of 24³ cells, periodic on every side, and a liquid 1000 times the gas.
Grid box24() {
    Grid g;
    g.nx = g.ny = g.nz = 24;
    g.dx = 1e-3 / 24;
    return g;
}
FluidProperties liquidAndGas(double liquidViscosity, double gasViscosity, double sigma) {
    FluidProperties f;
    f.liquidDensity = 1000, f.gasDensity = 1;
    f.liquidViscosity = liquidViscosity, f.gasViscosity = gasViscosity;
    f.surfaceTension = sigma;
    return f;
}
} // namespace

TEST(FluidSurfaceTension, ConservesMomentumOnAnAsymmetricDrop) {
    // A drop with a smaller one fused to its side (a lopsided closed surface, at rest) in a
    // periodic box: pressure and a closed surface exert no net force, so one step from rest
    // leaves the momentum zero. The discrete curvature varies over the surface and its CSF sum
    // does not vanish by itself; with the net force removed the momentum is round-off
    // (1e-9 of the momentum the surface force moves), without it far from zero.
    const Grid g = box24();
    const FluidProperties f = liquidAndGas(0, 0, 0.07);
    double netWith = 0, netWithout = 0, scale = 0;
    for (const bool conserve : {true, false}) {
        FluidOptions o;
        o.boundaries.fill(BoundaryKind::Periodic);
        o.advectMomentum = false;
        o.advectInterface = false;
        o.conserveSurfaceMomentum = conserve;
        FluidSolver s(g, f, o);
        std::vector<double> big, small;
        fillSphere(g, {0.45e-3, 0.5e-3, 0.5e-3}, 6.3 * g.dx, big, 8);
        fillSphere(g, {0.68e-3, 0.53e-3, 0.48e-3}, 3.4 * g.dx, small, 8);
        for (std::size_t c = 0; c < g.cells(); ++c)
            s.alphaMutable()[c] = std::max(big[c], small[c]);
        s.interfaceChanged();
        s.step(0.5 * s.stableTimeStep());
        const Vec3 m = periodicMomentum(s);
        (conserve ? netWith : netWithout) = norm(m);
        // The momentum the surface force moves: Σ ρ_f |u_f| ΔV.
        if (!conserve) {
            const auto& rho = s.density();
            for (int c = 0; c < 3; ++c)
                for (double v : s.faceVelocity().c[c].data) scale += std::abs(v);
            scale *= *std::max_element(rho.begin(), rho.end()) * g.cellVolume();
        }
    }
    ASSERT_GT(scale, 0);
    EXPECT_LT(netWith, 1e-9 * scale);
    EXPECT_GT(netWithout, 1e-4 * scale); // the test can fail: the error it guards against
}

TEST(FluidCurvature, CappedWhereTheInterfaceIsNotResolved) {
    // A drop of one cell radius (2/R = 2/Δx) is not resolved: |κ| ≤ 1/Δx in every cell.
    Grid g;
    g.nx = g.ny = g.nz = 12;
    g.dx = 1.0 / 12;
    FluidSolver s(g, FluidProperties{}, FluidOptions{});
    s.setSphere({0.5 + 0.01, 0.5, 0.5 - 0.02}, 1.0 * g.dx, 16);
    int cells = 0;
    for (std::size_t c = 0; c < g.cells(); ++c)
        if (s.hasCurvature()[c]) {
            ++cells;
            EXPECT_LE(std::abs(s.curvature()[c]) * g.dx, 1.0 + 1e-12);
        }
    EXPECT_GT(cells, 0);
}

TEST(FluidCurvature, ParaboloidsOnASmallSphere) {
    // A drop of 2.5 cells radius has no complete height columns: every interface cell takes
    // the paraboloid through the fragments of its block. κ = 2/R within 16 % on average and
    // 25 % in every cell (measured: +14 %, worst 22 %; the fit over a block of the drop's own
    // size overestimates, see curvature.cpp).
    Grid g;
    g.nx = g.ny = g.nz = 16;
    g.dx = 1.0 / 16;
    std::vector<double> alpha(g.cells(), 0.0), kappa;
    std::vector<std::uint8_t> has;
    const double R = 2.5 * g.dx;
    fillSphere(g, {0.5 + 0.013, 0.5 - 0.021, 0.5 + 0.007}, R, alpha, 16);
    const CurvatureStats st = computeCurvature(g, alpha, {false, false, false}, kappa, has);
    EXPECT_GT(st.interfaceCells, 100);
    EXPECT_EQ(st.paraboloid, st.interfaceCells);
    double mean = 0, worst = 0;
    for (std::size_t c = 0; c < g.cells(); ++c)
        if (has[c]) {
            mean += kappa[c] * R / 2 / st.interfaceCells;
            worst = std::max(worst, std::abs(kappa[c] * R / 2 - 1));
        }
    EXPECT_NEAR(mean, 1.0, 0.16);
    EXPECT_LT(worst, 0.25);
}

TEST(FluidCurvature, FallbacksDoNotDependOnTheThreadCount) {
    // Droplets of 1.2 to 2 cells radius scattered through a 32³ box, some on a drop of 6 and
    // some cut by the box's sides, and lone part-filled cells: heights fail on most of the
    // droplets and where they touch the drop, so the neighbour means and paraboloids run, and
    // the lone cells, with too few fragments for a fit, take the normals' divergence. All in
    // threaded passes. One and two threads give the same κ to the bit and the same statistics,
    // with closed and with periodic sides.
    Grid g;
    g.nx = g.ny = g.nz = 32;
    g.dx = 1.0 / 32;
    std::vector<double> alpha(g.cells(), 0.0), drop(g.cells(), 0.0);
    unsigned seed = 12345;
    auto uniform = [&] {
        seed = seed * 1664525u + 1013904223u;
        return (seed >> 8) / double(1u << 24);
    };
    fillSphere(g, {0.5, 0.5, 0.5}, 6 * g.dx, alpha, 8);
    for (int d = 0; d < 60; ++d) {
        const Vec3 centre(0.8 * uniform() - 0.1, 0.8 * uniform() + 0.1, 1.2 * uniform() - 0.1);
        fillSphere(g, centre, (1.2 + 0.8 * uniform()) * g.dx, drop, 8);
        for (std::size_t c = 0; c < g.cells(); ++c) alpha[c] = std::min(1.0, alpha[c] + drop[c]);
    }
    for (int lone = 0; lone < 40; ++lone) {
        const int i = int(32 * uniform()), j = int(32 * uniform()), k = int(32 * uniform());
        double& a = alpha[g.index(i, j, k)];
        if (a == 0.0) a = 0.2 + 0.6 * uniform();
    }
    for (const std::array<bool, 3> periodic :
         {std::array<bool, 3>{false, false, false}, std::array<bool, 3>{true, false, true}}) {
        std::vector<double> kappa1, kappa2;
        std::vector<std::uint8_t> has1, has2;
        const int threads = omp_get_max_threads();
        omp_set_num_threads(1);
        const CurvatureStats a = computeCurvature(g, alpha, periodic, kappa1, has1);
        omp_set_num_threads(2);
        CurvatureWorkspace ws;
        const CurvatureStats b = computeCurvature(g, alpha, periodic, kappa2, has2, ws);
        // Again with the workspace of the call before (a solver reuses it at every step).
        const CurvatureStats c = computeCurvature(g, alpha, periodic, kappa2, has2, ws);
        omp_set_num_threads(threads);
        EXPECT_GT(a.interfaceCells, 1000);
        EXPECT_GT(a.paraboloid, 50);
        EXPECT_GT(a.neighbourMean, 50);
        EXPECT_GT(a.normalDivergence, 10);
        for (const CurvatureStats& s : {b, c}) {
            EXPECT_EQ(s.interfaceCells, a.interfaceCells);
            EXPECT_EQ(s.heightFunction, a.heightFunction);
            EXPECT_EQ(s.neighbourMean, a.neighbourMean);
            EXPECT_EQ(s.paraboloid, a.paraboloid);
            EXPECT_EQ(s.normalDivergence, a.normalDivergence);
            EXPECT_EQ(s.capped, a.capped);
        }
        EXPECT_EQ(has1, has2);
        ASSERT_EQ(kappa1.size(), kappa2.size());
        int differ = 0;
        for (std::size_t i = 0; i < kappa1.size(); ++i) {
            differ += kappa1[i] != kappa2[i];
            EXPECT_TRUE(std::isfinite(kappa1[i]));
            EXPECT_LE(std::abs(kappa1[i]) * g.dx, 1.0 + 1e-12);
        }
        EXPECT_EQ(differ, 0);
    }
}

TEST(FluidTimeStep, VolumeForceCountsAgainstTheCfl) {
    // At rest with an acceleration a = f/ρ in one cell: (u + aΔt)Δt = C Δx gives
    // Δt = √(CΔx/a); with a velocity u as well, the root of the quadratic.
    Grid g;
    g.nx = g.ny = g.nz = 8;
    g.dx = 1e-4;
    FluidProperties f;
    f.surfaceTension = 0;
    FluidOptions o;
    FluidSolver s(g, f, o);
    s.volumeForce().assign(g.cells(), Vec3{});
    const std::size_t c = g.index(3, 4, 5);
    s.volumeForce()[c] = {0, 3e4 * s.density()[c], 0}; // a = 3e4 m/s²
    const double cdx = o.cfl * g.dx;
    EXPECT_NEAR(s.timeStepLimits().advective / std::sqrt(cdx / 3e4), 1.0, 1e-12);
    s.faceVelocityMutable().c[0](2, 2, 2) = 0.5;
    const double dt = s.timeStepLimits().advective;
    EXPECT_NEAR((0.5 + 3e4 * dt) * dt / cdx, 1.0, 1e-12);
}

// Explicit surface tension's bound, √(ρ̄Δx³/(2πσ)): MODEL.md §3 quotes ≈6.5 µs at 70.7 mN/m
// and ≈65 µs at 0.707 mN/m on the paper's grid (1 mm in 30 cells); at σ0 = 7.07 mN/m the base
// case's history gives 2.0426·10⁻⁵ s while no other bound binds. The solver's limit is it
// times solver.capillary_factor, and the step of a fluid at rest.
TEST(FluidTimeStep, TheCapillaryBoundIsBrackbillsOnThePapersGrid) {
    FluidProperties f; // ρ_l 1000, ρ_g 0.83 kg/m³
    const double dx = 1e-3 / 30;
    f.surfaceTension = 70.7e-3;
    EXPECT_NEAR(capillaryTimeStep(f, dx), 6.5e-6, 0.05e-6);
    f.surfaceTension = 0.707e-3;
    EXPECT_NEAR(capillaryTimeStep(f, dx), 65e-6, 0.5e-6);
    f.surfaceTension = 7.07e-3;
    EXPECT_NEAR(capillaryTimeStep(f, dx) / 2.0426e-5, 1.0, 1e-4);
    // Ten times σ: √10 shorter; a tenth of the cell: 10^{3/2} shorter.
    FluidProperties ten = f;
    ten.surfaceTension *= 10;
    EXPECT_NEAR(capillaryTimeStep(f, dx) / capillaryTimeStep(ten, dx), std::sqrt(10.0), 1e-12);
    EXPECT_NEAR(capillaryTimeStep(f, dx) / capillaryTimeStep(f, dx / 10), std::pow(10.0, 1.5),
                1e-9);
    f.surfaceTension = 0;
    EXPECT_TRUE(std::isinf(capillaryTimeStep(f, dx)));

    Grid g;
    g.nx = g.ny = g.nz = 8;
    g.dx = dx;
    FluidProperties p;
    p.surfaceTension = 7.07e-3;
    FluidOptions o;
    o.capillaryFactor = 0.5;
    FluidSolver s(g, p, o);
    EXPECT_NEAR(s.timeStepLimits().capillary / (0.5 * 2.0426e-5), 1.0, 1e-4);
    EXPECT_EQ(s.stableTimeStep(), s.timeStepLimits().capillary); // at rest, no force
}

TEST(FluidDrag, ImplicitLinearDragRelaxesWithoutOvershoot) {
    // One fluid at rest in a periodic box, pulled by a uniform linear drag f = K (V − u)
    // with Δt K/ρ = 50: the explicit update would overshoot V by a factor 49 and grow; the
    // implicit one gives u_{n+1} = (u_n + λ V)/(1 + λ), λ = Δt K/ρ, rising monotonically to V.
    Grid g;
    g.nx = g.ny = g.nz = 8;
    g.dx = 1e-4;
    FluidProperties f;
    f.surfaceTension = 0;
    FluidOptions o;
    o.boundaries.fill(BoundaryKind::Periodic);
    FluidSolver s(g, f, o);
    const double dt = 1e-5, rho = f.gasDensity, K = 50 * rho / dt, lambda = dt * K / rho;
    const Vec3 V{0.02, 0, -0.01};
    s.dragCoefficient().assign(g.cells(), K);
    s.dragSource().assign(g.cells(), K * V);
    Vec3 expected;
    for (int n = 0; n < 5; ++n) {
        s.step(dt);
        expected = (expected + lambda * V) * (1.0 / (1 + lambda));
        for (int c : {0, 2}) {
            const FaceComponent& uc = s.faceVelocity().c[c];
            EXPECT_NEAR(uc(3, 4, 5), expected[c], 1e-12 * norm(V));
            EXPECT_LE(std::abs(uc(3, 4, 5)), std::abs(V[c]) * (1 + 1e-12));
        }
        EXPECT_NEAR(s.faceVelocity().c[1](2, 2, 2), 0.0, 1e-12 * norm(V));
    }
}

TEST(FluidMomentum, ConservativeAdvectionConservesMomentumAcrossTheInterface) {
    // A drop off-centre in a shear flow u_x = A sin(2πy/L), fully periodic box, no surface
    // tension: every force sums to zero over the box, so Σ ρ_f u_f must stay. The advective
    // form (u·∇u per unit mass, while ρ_f jumps as the interface crosses faces) loses 0.4 % of
    // the momentum in 100 steps; advected as ρu with the VoF's mass fluxes it keeps it to the
    // solver tolerances. The momentum is summed here, apart from the solver's own sum
    // (FluidSolver::momentum, the drying run's diagnostic), which must agree with it. At the
    // paper's density ratio of about 1000 and at 10, where the gas's own mass flux counts.
    const Grid g = box24();
    for (const double gas : {1.0, 100.0}) { // density ratios 1000 and 10
        SCOPED_TRACE(gas);
        FluidProperties f = liquidAndGas(1e-3, 1e-5, 0);
        f.gasDensity = gas;
        double error[2] = {0, 0};
        for (const bool conservative : {false, true}) {
            FluidOptions o;
            o.boundaries.fill(BoundaryKind::Periodic);
            o.conservativeMomentum = conservative;
            FluidSolver s(g, f, o);
            s.setSphere({0.5e-3, 0.37e-3, 0.5e-3}, 0.25e-3);
            FaceComponent& ux = s.faceVelocityMutable().c[0];
            for (int k = 0; k < g.nz; ++k)
                for (int j = 0; j < g.ny; ++j)
                    for (int i = 0; i < ux.n[0]; ++i)
                        ux(i, j, k) = 0.05 * std::sin(2 * std::numbers::pi * (j + 0.5) / g.ny);
            const double p0 = periodicMomentum(s).x;
            for (int n = 0; n < 100; ++n) s.step(2e-5);
            const Vec3 p = periodicMomentum(s);
            EXPECT_NEAR(norm(s.momentum() - p), 0.0, 1e-12 * std::abs(p0));
            error[conservative] = std::abs(p.x - p0) / std::abs(p0);
        }
        EXPECT_GT(error[0], 1e-3);
        // 2.3·10⁻⁶ and 1.2·10⁻⁷ measured; a mass flux without its gas part keeps the momentum to
        // 5.8·10⁻⁵ only at the ratio of 10, where the gas carries a tenth of the liquid's mass.
        EXPECT_LT(error[1], gas == 1.0 ? 1e-5 : 1e-6);
    }
}

// The place a blow-up message names: the face of the largest speed, its centre, and a NaN
// face before any finite one; maxSpeed turns NaN with it (std::max alone would pass it by).
TEST(FluidBlowUp, FastestFaceAndNonFiniteSpeedsAreFound) {
    Grid g;
    g.nx = 4, g.ny = 5, g.nz = 6;
    g.dx = 0.1;
    FluidSolver s(g, FluidProperties{}, FluidOptions{});
    FaceVelocity& u = s.faceVelocityMutable();
    u.c[0](1, 2, 3) = 0.5;
    u.c[1](3, 5, 0) = -2.0; // the y-face on the box's high side, the largest
    u.c[2](0, 1, 4) = 1.5;
    EXPECT_EQ(s.maxSpeed(), 2.0);
    FluidSolver::FacePeak f = s.fastestFace();
    EXPECT_EQ(f.speed, 2.0);
    EXPECT_EQ(f.axis, 1);
    EXPECT_EQ(f.i, 3);
    EXPECT_EQ(f.j, 5);
    EXPECT_EQ(f.k, 0);
    EXPECT_NEAR(norm(f.position - Vec3(0.35, 0.5, 0.05)), 0.0, 1e-15);
    s.alphaMutable()[g.index(3, 4, 0)] = 0.25;
    const std::string side = describeFastestFace(s);
    EXPECT_NE(side.find("y-face of cell (3, 4, 0) on the box's high y side at (0.35, 0.5, 0.05) "
                        "m, alpha = 0.25"),
              std::string::npos)
        << side;
    u.c[1](3, 5, 0) = 0.0;
    s.alphaMutable()[g.index(0, 0, 4)] = 0.75;
    s.alphaMutable()[g.index(0, 1, 4)] = 0.5;
    const std::string inner = describeFastestFace(s); // the z-face (0, 1, 4) at 1.5 m/s
    EXPECT_NE(inner.find("z-face between cells (0, 1, 3) and (0, 1, 4) at (0.05, 0.15, 0.4) m, "
                         "alpha = 0 | 0.5"),
              std::string::npos)
        << inner;
    u.c[0](0, 0, 4) = -1.8; // the x-face on the low side, beside the cell of 0.75
    const std::string low = describeFastestFace(s);
    EXPECT_NE(low.find("x-face of cell (0, 0, 4) on the box's low x side at (0, 0.05, 0.45) m, "
                       "alpha = 0.75"),
              std::string::npos)
        << low;
    {
        // On a periodic axis the side face is the seam: both cells, the last and the first.
        FluidOptions po;
        po.boundaries[0] = po.boundaries[1] = BoundaryKind::Periodic;
        FluidSolver ps(g, FluidProperties{}, po);
        ps.faceVelocityMutable().c[0](0, 2, 1) = 3.0;
        ps.alphaMutable()[g.index(3, 2, 1)] = 0.5;
        ps.alphaMutable()[g.index(0, 2, 1)] = 1.0;
        const std::string seam = describeFastestFace(ps);
        EXPECT_NE(seam.find("x-face between cells (3, 2, 1) and (0, 2, 1) across the periodic x "
                            "seam at (0, 0.25, 0.15) m, alpha = 0.5 | 1"),
                  std::string::npos)
            << seam;
    }
    u.c[2](2, 2, 2) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(std::isnan(s.maxSpeed()));
    f = s.fastestFace();
    EXPECT_EQ(f.axis, 2);
    EXPECT_EQ(f.i * 100 + f.j * 10 + f.k, 222);
    EXPECT_EQ(describeNonFiniteAlpha(s), "");
    s.alphaMutable()[g.index(1, 2, 3)] = std::numeric_limits<double>::infinity();
    EXPECT_NE(describeNonFiniteAlpha(s).find("cell (1, 2, 3)"), std::string::npos);
}

TEST(FluidDiagnostics, LiquidOnTheWallsIsThatOfTheCellsTouchingAWall) {
    // A drop in the middle, and a film one cell thick with α = 0.3 along the x− side (no-slip)
    // and along the y+ side: only the film counts, each cell of the edge they share once.
    // With x periodic the x− film lies inside the flow, except where it meets the other walls.
    Grid g;
    g.nx = g.ny = g.nz = 10;
    g.dx = 1e-5;
    for (const bool periodicX : {false, true}) {
        FluidOptions o;
        if (periodicX) o.boundaries[0] = o.boundaries[1] = BoundaryKind::Periodic;
        FluidSolver s(g, FluidProperties{}, o);
        s.setSphere({5e-5, 5e-5, 5e-5}, 2.2e-5, 8);
        const double drop = s.liquidVolume();
        EXPECT_EQ(s.liquidVolumeOnWalls(), 0.0);
        auto& a = s.alphaMutable();
        for (int k = 0; k < 10; ++k)
            for (int j = 0; j < 10; ++j) a[g.index(0, j, k)] = 0.3, a[g.index(j, 9, k)] = 0.3;
        const double cell = g.cellVolume();
        const double xFilm = 0.3 * 100 * cell, yFilm = 0.3 * 100 * cell, shared = 0.3 * 10 * cell;
        EXPECT_NEAR(s.liquidVolume(), drop + xFilm + yFilm - shared, 1e-12 * drop);
        // In periodic x the y+ film still lies on a wall, and of the x− film the 36 cells along
        // the y and z walls, 10 of them the y+ film's.
        const double expect = periodicX ? yFilm + 0.3 * 26 * cell : xFilm + yFilm - shared;
        EXPECT_NEAR(s.liquidVolumeOnWalls(), expect, 1e-12 * expect) << periodicX;
    }
}

TEST(FluidDiagnostics, LiquidNearSpheresCountsEachCellWithinReachOnce) {
    // Unit cells, α = 1 everywhere, so the sums count cells. A sphere of radius 0.5 on a cell
    // centre reaches 1.5: the cell, its 6 face and 12 edge neighbours (distance 1 and √2), not
    // the 8 corners (√3). A second sphere one cell over shares 10 of its 19 cells with the first.
    Grid g;
    g.nx = g.ny = g.nz = 8;
    g.dx = 1.0;
    const std::vector<double> ones(g.cells(), 1.0);
    const std::array<bool, 3> walls{false, false, false}, periodicX{true, false, false};
    const Vec3 mid = g.cellCentre(4, 4, 4), next = g.cellCentre(5, 4, 4);
    EXPECT_EQ(sumNearSpheres(g, walls, ones, {mid}, {0.5}), 19.0);
    EXPECT_EQ(sumNearSpheres(g, walls, ones, {mid, next}, {0.5, 0.5}), 28.0);
    EXPECT_EQ(sumNearSpheres(g, walls, ones, {}, {}), 0.0);
    // In the corner cell the walls cut it to the cell, 3 face and 3 edge neighbours; with x
    // periodic the cells beyond x− are those at the x+ end: 1 face and 2 edge neighbours more.
    const Vec3 corner = g.cellCentre(0, 0, 0);
    EXPECT_EQ(sumNearSpheres(g, walls, ones, {corner}, {0.5}), 7.0);
    EXPECT_EQ(sumNearSpheres(g, periodicX, ones, {corner}, {0.5}), 10.0);
    // The sum weighs the cells: α = 0.25 in the sphere's own cell only.
    std::vector<double> a(g.cells(), 0.0);
    a[g.index(4, 4, 4)] = 0.25;
    a[g.index(0, 0, 0)] = 1.0; // out of reach
    EXPECT_EQ(sumNearSpheres(g, walls, a, {mid}, {0.5}), 0.25);
    // Through the solver: the volume, in m³.
    Grid h = g;
    h.dx = 1e-5;
    FluidSolver s(h, FluidProperties{}, FluidOptions{});
    s.alphaMutable().assign(h.cells(), 1.0);
    EXPECT_NEAR(s.liquidVolumeNear({h.cellCentre(4, 4, 4)}, {0.5e-5}), 19 * h.cellVolume(),
                1e-12 * h.cellVolume());
}
