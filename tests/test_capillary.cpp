// The capillary particle-surface model (MODEL.md §2) against analytic and independent
// references: the force law and its integrals, the three surface representations on flat
// alpha fields built here by exact integration, the forces of the coupling, and reduced
// versions of the paper's validations §3.1 and §3.2 against a 1-D equation of motion written
// here.
#include "core/case_file.hpp"
#include "coupling/capillary_force.hpp"
#include "coupling/coupling_case.hpp"
#include "coupling/drag.hpp"
#include "coupling/grid_transfer.hpp"
#include "coupling/interface_normal.hpp"
#include "coupling/pressure_force.hpp"
#include "fluid/shapes.hpp"
#include "validation/capillary_scenarios.hpp"
#include "validation/validation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

using namespace granula;

namespace {

constexpr double pi = std::numbers::pi;
const double r = kCapillaryRadius, sigma = kCapillarySigma;

double rad(double deg) {
    return deg * pi / 180.0;
}

// Eq. 18 as printed, in omega (capillary_force.hpp uses an algebraic rewrite).
double eq18(double h, double theta) {
    if (std::abs(h) >= r) return 0.0;
    const double omega = std::acos(-h / r);
    return 2 * pi * r * sigma * std::sin(omega) * std::sin(omega + theta);
}

// Integral of F over [-r, r] with h = -r cos(phi), which removes the square-root ends.
template <class F> double passageIntegral(F f) {
    const int n = 20000;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        const double phi = (i + 0.5) * pi / n;
        sum += f(-r * std::cos(phi)) * r * std::sin(phi);
    }
    return sum * pi / n;
}

// Liquid fraction of the cell [lo, lo + dx]^3 for the liquid {n.x > c} with n_y = 0, by exact
// integration of the piecewise-linear column height over x (independent of src/fluid/plic).
double exactFraction(const Vec3& n, double c, const Vec3& lo, double dx) {
    // Fraction of the column at x that is liquid: (z_top - max(z_lo, z_i(x))) / dx, where the
    // interface z_i(x) = (c - n_x x) / n_z (n_z > 0: the liquid is above it).
    auto column = [&](double x) {
        const double zi = (c - n.x * x) / n.z;
        return std::clamp((lo.z + dx - zi) / dx, 0.0, 1.0);
    };
    // Breakpoints where the clamp switches: the integrand is linear between them.
    std::vector<double> xs = {lo.x, lo.x + dx};
    if (n.x != 0.0)
        for (double z : {lo.z, lo.z + dx}) {
            const double x = (c - n.z * z) / n.x;
            if (x > lo.x && x < lo.x + dx) xs.push_back(x);
        }
    std::sort(xs.begin(), xs.end());
    double sum = 0.0;
    for (std::size_t i = 0; i + 1 < xs.size(); ++i)
        sum += 0.5 * (column(xs[i]) + column(xs[i + 1])) * (xs[i + 1] - xs[i]);
    return sum / dx;
}

struct FlatField {
    Grid g;
    std::vector<double> alpha;
    Vec3 n, point;
    double h(const Vec3& x) const { return dot(x - point, n); }
};

FlatField flatField(double tiltDeg, double zCross, int cells = 10) {
    FlatField f;
    f.g.nx = f.g.ny = f.g.nz = cells;
    f.g.dx = kCapillaryGridSpacing;
    f.n = Vec3(std::sin(rad(tiltDeg)), 0, std::cos(rad(tiltDeg)));
    f.point = Vec3(5.3 * f.g.dx, 5.6 * f.g.dx, zCross);
    f.alpha.resize(f.g.cells());
    for (int k = 0; k < cells; ++k)
        for (int j = 0; j < cells; ++j)
            for (int i = 0; i < cells; ++i)
                f.alpha[f.g.index(i, j, k)] = exactFraction(
                    f.n, dot(f.n, f.point), Vec3(i * f.g.dx, j * f.g.dx, k * f.g.dx), f.g.dx);
    return f;
}

// Independent 1-D reference of §3.1: m s'' = F(s) by RK4 from s = -2r at v0 until |s| > 2r.
double passageReference(double theta, double v0) {
    const double m = capillaryParticleMass(), dt = 2 * r / v0 / 20000;
    double s = -2 * r, v = v0;
    auto a = [&](double x) { return eq18(x, theta) / m; };
    while (std::abs(s) <= 2 * r + 1e-15) {
        const double k1 = v, l1 = a(s);
        const double k2 = v + 0.5 * dt * l1, l2 = a(s + 0.5 * dt * k1);
        const double k3 = v + 0.5 * dt * l2, l3 = a(s + 0.5 * dt * k2);
        const double k4 = v + dt * l3, l4 = a(s + dt * k3);
        s += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        v += dt / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
    }
    return std::abs(v) * (s > 0 ? 1 : -1); // negative: turned back
}

// Independent 1-D reference of §3.2: m h'' = F(h) - 6 pi eta r h', semi-implicit (symplectic)
// Euler on a fine step, from rest at h = 0; returns h at rest, or +-r when it leaves.
struct Pin1D {
    bool ejected;
    double h;
};
Pin1D pinningReference1D(double theta, double eta) {
    const double m = capillaryParticleMass(), c = 6 * pi * eta * r;
    const double dt = capillaryTime() / 20000;
    double h = 0, v = 0;
    for (long i = 0; i < 200L * 20000; ++i) {
        v += dt * (eq18(h, theta) - c * v) / m;
        h += dt * v;
        if (std::abs(h) >= r) return {true, h};
        if (i > 1000 && std::abs(v) < 1e-6 && std::abs(eq18(h, theta)) < 1e-5 * 2 * pi * r * sigma)
            return {false, h};
    }
    return {false, h};
}

} // namespace

// ---- the force law ------------------------------------------------------------------------

TEST(CapillaryForce, EqualsEquation18AndVanishesOutsideTheSurface) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.2, 1.2), t(0, pi);
    for (int i = 0; i < 2000; ++i) {
        const double h = u(rng) * r, theta = t(rng);
        const auto law = CapillaryLawParams::from(sigma, theta);
        EXPECT_NEAR(capillaryForce(law, h, r), eq18(h, theta), 1e-12 * 2 * pi * r * sigma);
    }
    const auto law = CapillaryLawParams::from(sigma, rad(40));
    EXPECT_EQ(capillaryForce(law, r, r), 0.0);
    EXPECT_EQ(capillaryForce(law, -r, r), 0.0);
    EXPECT_EQ(capillaryForce(law, 1.5 * r, r), 0.0);
    // A wetting particle touching from the gas is pulled in: F along +n.
    EXPECT_GT(capillaryForce(CapillaryLawParams::from(sigma, 0.0), -0.9 * r, r), 0.0);
}

TEST(CapillaryForce, EquilibriumAtRCosThetaWithStiffnessTwoPiSigma) {
    for (double deg : {30.0, 60.0, 90.0, 120.0, 150.0}) {
        const auto law = CapillaryLawParams::from(sigma, rad(deg));
        const double heq = r * std::cos(rad(deg)), e = 1e-6 * r;
        EXPECT_NEAR(capillaryForce(law, heq, r), 0.0, 1e-12 * 2 * pi * r * sigma) << deg;
        const double k =
            -(capillaryForce(law, heq + e, r) - capillaryForce(law, heq - e, r)) / (2 * e);
        EXPECT_NEAR(k / (2 * pi * sigma), 1.0, 1e-6) << deg;
        // Restoring on both sides.
        EXPECT_GT(capillaryForce(law, heq - 0.1 * r, r), 0.0);
        EXPECT_LT(capillaryForce(law, heq + 0.1 * r, r), 0.0);
    }
}

TEST(CapillaryForce, PassageWorkIsTheIntegralNotThePrintedEq20) {
    for (double deg : {0.0, 30.0, 75.0, 90.0, 135.0, 180.0}) {
        const double theta = rad(deg);
        const double w = passageIntegral([&](double h) { return eq18(h, theta); });
        const auto law = CapillaryLawParams::from(sigma, theta);
        EXPECT_NEAR(passageWork(law, r), w, 1e-7 * pi * sigma * r * r) << deg;
        EXPECT_NEAR(w, 8.0 / 3.0 * pi * sigma * r * r * std::cos(theta), 1e-7 * sigma * r * r);
        // The energy-consistent option integrates to 4 pi sigma r^2 cos Theta.
        const auto energy = CapillaryLawParams::from(sigma, theta, CapillaryLaw::SurfaceEnergy);
        const double we = passageIntegral([&](double h) { return capillaryForce(energy, h, r); });
        EXPECT_NEAR(passageWork(energy, r), we, 1e-7 * pi * sigma * r * r) << deg;
        EXPECT_NEAR(we, 4.0 * pi * sigma * r * r * std::cos(theta), 1e-7 * sigma * r * r) << deg;
        // Pointwise 2 pi r sigma (cos Theta + cos omega), omega = arccos(-h/r); its equilibrium
        // is eq. 18's, h = r cos Theta, with the stiffness 2 pi sigma.
        for (double x : {-0.9, -0.4, 0.0, 0.3, 0.8})
            EXPECT_NEAR(capillaryForce(energy, x * r, r),
                        2 * pi * r * sigma * (std::cos(theta) + std::cos(std::acos(-x))),
                        1e-12 * 2 * pi * r * sigma)
                << deg << " " << x;
        if (deg > 0.0 && deg < 180.0) {
            const double heq = r * std::cos(theta), e = 1e-6 * r;
            EXPECT_NEAR(capillaryForce(energy, heq, r), 0.0, 1e-12 * 2 * pi * r * sigma) << deg;
            const double k =
                -(capillaryForce(energy, heq + e, r) - capillaryForce(energy, heq - e, r)) /
                (2 * e);
            EXPECT_NEAR(k / (2 * pi * sigma), 1.0, 1e-6) << deg;
        }
    }
    // The printed eq. 20 is 9 pi / 32 of the integral: 11.6 % too small.
    EXPECT_NEAR(paperPrintedPassageWork(sigma, r, 1.0) /
                    passageWork(CapillaryLawParams::from(sigma, 0.0), r),
                9 * pi / 32, 1e-14);
}

TEST(CapillaryForce, FinalSpeedFromTheEnergyBalance) {
    const double m = capillaryParticleMass();
    bool passes = false;
    EXPECT_NEAR(passageFinalSpeed(2.0, 3e-12, m, &passes), std::sqrt(4.0 + 6e-12 / m), 1e-14);
    EXPECT_TRUE(passes);
    EXPECT_EQ(passageFinalSpeed(1.0, -m, m, &passes), 1.0); // turned back with its speed
    EXPECT_FALSE(passes);
}

TEST(CouplingForces, DragAndPressureSigns) {
    const Vec3 f = stokesDrag(0.01, r, {0, 0, 0}, {1, 0, 0});
    EXPECT_NEAR(f.x, -6 * pi * 0.01 * r, 1e-18);
    EXPECT_DOUBLE_EQ(blendedViscosity(1e-3, 2e-5, 0.25), 0.25e-3 + 0.75 * 2e-5);
    // A drop (kappa = 2/R > 0) pushes out, along -n, with A_w = pi (r^2 - h^2).
    const double R = 250e-6;
    EXPECT_NEAR(pressureForce(0.3 * r, r, sigma, 2 / R),
                -pi * (r * r - 0.09 * r * r) * sigma * 2 / R, 1e-20);
    EXPECT_EQ(pressureForce(r, r, sigma, 2 / R), 0.0);
}

TEST(AnalyticSurface, SphereDistanceNormalAndCurvature) {
    const SphereSurface drop{{1e-4, 0, 0}, 50e-6, true};
    const auto s = drop.sample({1e-4 + 45e-6, 0, 0}, r);
    EXPECT_NEAR(s.h, 5e-6, 1e-18); // inside the drop: liquid side
    EXPECT_NEAR(s.normal.x, -1.0, 1e-15);
    EXPECT_NEAR(s.curvature, 2 / 50e-6, 1e-6);
    EXPECT_NEAR(s.liquidFraction, 0.5 + 0.75 * 0.5 - 0.25 * 0.125, 1e-14);
    const SphereSurface bubble{{0, 0, 0}, 50e-6, false};
    const auto b = bubble.sample({0, 55e-6, 0}, r);
    EXPECT_NEAR(b.h, 5e-6, 1e-18);
    EXPECT_NEAR(b.normal.y, 1.0, 1e-15);
    EXPECT_LT(b.curvature, 0.0);
}

// ---- the surface from an alpha field --------------------------------------------------------

// The estimator's fields are stored in single precision (alpha_gradient_surface.hpp): an h_c
// that is exact in exact arithmetic comes out within ~1e-7 r (dx = 2 r).
constexpr double kSinglePrecisionH = 1e-6;

TEST(AlphaGradientSurface, ThePapersEstimatorOnAFaceAlignedInterfaceDoublesTheDistance) {
    // Interface on the face z = 5 dx. Cell centres carry alpha 0 | 1 across it, the central
    // differences give |grad alpha| = 1/(2 dx) on both sides, while the interpolated alpha
    // changes by 1/dx: h_c = (alpha - 1/2)/|grad alpha| = 2 h, exactly, for |h| < dx/2.
    const FlatField f = flatField(0.0, 5 * kCapillaryGridSpacing);
    AlphaGradientSurface a;
    a.smoothAlpha = false; // the raw field, as printed
    a.update(f.g, f.alpha);
    for (double s : {-0.45, -0.2, 0.0, 0.1, 0.3, 0.49}) {
        const Vec3 x = f.point + s * f.g.dx * f.n;
        const auto q = a.sample(x, r);
        ASSERT_TRUE(q.surface);
        EXPECT_NEAR(q.h, 2 * f.h(x), kSinglePrecisionH * r) << s;
        EXPECT_NEAR(q.normal.z, 1.0, 1e-14);
    }
    // Interface through cell centres (z = 5.5 dx): alpha ramps over two cells and |grad alpha|
    // falls from 1/(2dx) to 1/(4dx) away from it, h_c = h / (1 - |h|/(2 dx)).
    const FlatField c = flatField(0.0, 5.5 * kCapillaryGridSpacing);
    a.update(c.g, c.alpha);
    for (double s : {-0.9, -0.5, 0.0, 0.25, 0.7}) {
        const Vec3 x = c.point + s * c.g.dx * c.n;
        const double h = c.h(x);
        EXPECT_NEAR(a.sample(x, r).h, h / (1 - std::abs(h) / (2 * c.g.dx)), kSinglePrecisionH * r)
            << s;
    }
}

// The paper's estimator (no smoothing) at a side of the box: there the gradient is one-sided,
// over the one cell to the neighbour, and a linear α still gives h_c = (α − 1/2)/|∇α| = its
// distance exactly, between the first two cell centres along x (past the first centre the
// interpolation clamps at the side). Half the one-sided gradient would double h_c there.
TEST(AlphaGradientSurface, ThePapersEstimatorIsOneSidedAtASideOfTheBox) {
    Grid g;
    g.nx = 8, g.ny = g.nz = 4;
    g.dx = kCapillaryGridSpacing;
    const double x0 = g.dx, slope = 1 / (16 * g.dx); // α = 1/2 at x = x0, 0.47..0.97 over the box
    std::vector<double> alpha(g.cells());
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i)
                alpha[g.index(i, j, k)] = 0.5 + slope * ((i + 0.5) * g.dx - x0);
    AlphaGradientSurface a;
    a.smoothAlpha = false;
    a.update(g, alpha);
    for (double s : {-0.45, -0.2, 0.0, 0.25, 0.45}) {
        const Vec3 x{x0 + s * g.dx, 2 * g.dx, 2 * g.dx};
        const auto q = a.sample(x, r);
        ASSERT_TRUE(q.surface) << s;
        EXPECT_NEAR(q.h, s * g.dx, kSinglePrecisionH * r) << s;
        EXPECT_NEAR(q.normal.x, 1.0, 1e-6);
    }
}

TEST(AlphaGradientSurface, ThreeCellAverageIsExactWithinHalfACellOfAnAlignedPlane) {
    // The average of a plane's cut fractions is the ramp 1/2 + h/(3 dx) at every cell centre
    // within 3 dx/2 of it, whatever the sub-cell offset, and the one-sided differences towards
    // the plane are its slope: h_c = h to round-off for |h| <= dx/2 (= r, the force's reach).
    // Central differences on the same average are not (they reach past the ramp's end).
    for (double offset : {0.0, 0.1, 0.25, 0.5, 0.75, 0.9}) {
        const FlatField f = flatField(0.0, (5.0 + offset) * kCapillaryGridSpacing);
        AlphaGradientSurface a;
        a.update(f.g, f.alpha);
        for (double s : {-0.5, -0.37, -0.2, 0.0, 0.13, 0.3, 0.5}) {
            const Vec3 x = f.point + s * f.g.dx * f.n;
            const auto q = a.sample(x, r);
            ASSERT_TRUE(q.surface);
            EXPECT_NEAR(q.h, f.h(x), kSinglePrecisionH * r) << offset << " " << s;
            EXPECT_NEAR(q.normal.z, 1.0, 1e-14);
            // The wet/dry rule reads the raw field: alpha's own interpolation.
            EXPECT_NEAR(q.liquidFraction, interpolate(f.g, f.alpha, x), 1e-14);
        }
    }
}

TEST(AlphaGradientSurface, ThreeCellAverageTiltedAndOnADropStaysNearTheDistance) {
    // A plane tilted by 30 deg: within dx/2 of it h_c is within 0.02 dx of the distance.
    const FlatField f = flatField(30.0, 5.37 * kCapillaryGridSpacing);
    AlphaGradientSurface a;
    a.update(f.g, f.alpha);
    double worst = 0.0;
    for (double s = -0.5; s <= 0.5; s += 0.05) {
        const Vec3 x = f.point + s * f.g.dx * f.n;
        worst = std::max(worst, std::abs(a.sample(x, r).h - f.h(x)));
    }
    EXPECT_LT(worst, 0.02 * f.g.dx); // 0.011 dx measured
    // A drop of 7.5 cells, the base case's: the averages (the cut fraction's and the three
    // cells', variance dx^2/12 + 2 dx^2/3 per axis) move the 0.5 level inward by about
    // 3 dx^2/(4R) = 0.1 dx (0.14 measured), and along any radius h_c is R - |x - c| less that
    // shift, to within 0.075 dx (0.057 on the diagonal). The raw field's h_c is off by
    // -0.4 dx ... +0.26 dx on the same radii.
    Grid g;
    g.nx = g.ny = g.nz = 24;
    g.dx = kCapillaryGridSpacing;
    const Vec3 c(12.1 * g.dx, 11.8 * g.dx, 12.3 * g.dx);
    const double R = 7.5 * g.dx;
    std::vector<double> alpha(g.cells());
    fillSphere(g, c, R, alpha, 8);
    a.update(g, alpha);
    std::vector<double> errors;
    for (Vec3 dir : {Vec3(1, 0, 0), Vec3(0, 0, -1), Vec3(1, 1, 1), Vec3(-1, 2, 0.5)}) {
        dir = dir / norm(dir);
        for (double s = -0.5; s <= 0.5; s += 0.1) {
            const Vec3 x = c + (R - s * g.dx) * dir; // s > 0: inside, h = s dx
            const auto q = a.sample(x, r);
            ASSERT_TRUE(q.surface);
            errors.push_back(q.h - s * g.dx);
            EXPECT_GT(dot(q.normal, -1.0 * dir), 0.99) << s; // into the drop
        }
    }
    double shift = 0.0;
    for (double e : errors) shift += e / double(errors.size());
    EXPECT_NEAR(shift, -0.75 * g.dx * g.dx / R, 0.05 * g.dx);
    for (double e : errors) EXPECT_NEAR(e, shift, 0.075 * g.dx);
}

namespace {

// A drop on a grid and a partial block of points all over and beyond the box, `band` of them
// on a radius through the surface band, every `largeEvery`-th of those a large particle (the
// PLIC search); for the block-against-point tests below.
struct BlockScene {
    Grid g;
    std::vector<double> alpha, kappa;
    std::vector<Vec3> x;
    std::vector<double> rad;
};

BlockScene blockScene(unsigned seed, std::size_t n, std::size_t band, double bandStep,
                      std::size_t largeEvery) {
    BlockScene sc;
    Grid& g = sc.g;
    g.nx = 20, g.ny = 18, g.nz = 22;
    g.dx = kCapillaryGridSpacing;
    g.origin = Vec3(-1e-4, 2e-4, 0.0);
    sc.alpha.resize(g.cells());
    sc.kappa.assign(g.cells(), 2.0 / (6.5 * g.dx));
    const Vec3 c = g.origin + Vec3(9.7 * g.dx, 9.1 * g.dx, 11.2 * g.dx);
    fillSphere(g, c, 6.5 * g.dx, sc.alpha, 8);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-2.0, 24.0);
    sc.x.resize(n);
    sc.rad.assign(n, r);
    for (auto& p : sc.x) p = g.origin + g.dx * Vec3(u(rng), u(rng), u(rng));
    for (std::size_t i = 0; i < band; ++i)
        sc.x[i] = c + (6.5 + bandStep * double(i) - 1.0) * g.dx * Vec3(0.6, -0.48, 0.64);
    if (largeEvery > 0)
        for (std::size_t i = 0; i < band; i += largeEvery) sc.rad[i] = 2 * r;
    return sc;
}

// sampleBlock against sample, every field bit for bit; returns how many points saw a surface.
template <class S>
int expectBlockMatchesPoints(const S& surface, const BlockScene& sc, bool wantFraction) {
    SampleBlock b;
    const std::size_t n = sc.x.size();
    surface.sampleBlock(sc.x.data(), sc.rad.data(), n, wantFraction, b);
    int surfaces = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const SurfaceSample q = surface.sample(sc.x[i], sc.rad[i], wantFraction);
        surfaces += q.surface;
        EXPECT_EQ(b.surface[i], q.surface ? 1.0 : 0.0) << i;
        EXPECT_EQ(b.h[i], q.h) << i;
        EXPECT_EQ(b.nx[i], q.normal.x) << i;
        EXPECT_EQ(b.ny[i], q.normal.y) << i;
        EXPECT_EQ(b.nz[i], q.normal.z) << i;
        EXPECT_EQ(b.curvature[i], q.curvature) << i;
        EXPECT_EQ(b.liquidFraction[i], q.liquidFraction) << i;
    }
    return surfaces;
}

} // namespace

TEST(AlphaGradientSurface, BlockSamplesAreThePointSamplesBitForBit) {
    // The coupling samples particles a block at a time (sampleBlock); diagnostics and tests one
    // at a time (sample). Both must give the same numbers: a drop, points all over the box
    // (inside, outside, in the surface band and beyond the box's sides), a partial block.
    const BlockScene sc = blockScene(3, SampleBlock::capacity - 5, 20, 0.1, 0);
    for (const bool smooth : {true, false}) {
        AlphaGradientSurface a;
        a.smoothAlpha = smooth;
        a.update(sc.g, sc.alpha, &sc.kappa);
        for (const bool wantFraction : {true, false})
            EXPECT_GE(expectBlockMatchesPoints(a, sc, wantFraction), 20);
    }
}

TEST(AlphaGradientSurface, NoSurfaceWhereAlphaIsUniform) {
    const FlatField f = flatField(0.0, 5.3 * kCapillaryGridSpacing);
    AlphaGradientSurface a;
    a.update(f.g, f.alpha);
    const auto deep = a.sample(f.point + 4 * f.g.dx * f.n, r);
    EXPECT_FALSE(deep.surface);
    EXPECT_NEAR(deep.liquidFraction, 1.0, 1e-14);
}

TEST(PlicSurface, BlockSamplesAreThePointSamplesBitForBit) {
    // As for the alpha-gradient surface: sampleBlock (the coupling) and sample (diagnostics)
    // give the same numbers, on a drop, for points all over and beyond the box, with large
    // particles (the search) mixed in and a partial block.
    const BlockScene sc = blockScene(4, SampleBlock::capacity - 3, 30, 0.07, 7);
    PlicSurface a;
    a.update(sc.g, sc.alpha, &sc.kappa);
    for (const bool wantFraction : {true, false})
        EXPECT_GE(expectBlockMatchesPoints(a, sc, wantFraction), 25);
}

TEST(PlicSurface, BlockSamplesMatchThePointSamplesAtTheBoxEdges) {
    // A tilted plane across the whole box has planes in the edge cells. Points near the plane
    // beyond the box's sides have feet outside the box whose clamped cell is an edge plane's
    // own: the block's own-cell test must send them to the same answer as sample().
    const FlatField f = flatField(30.0, 5.37 * kCapillaryGridSpacing);
    BlockScene sc;
    sc.g = f.g;
    sc.alpha = f.alpha;
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> side(-1.5, 11.5), off(-0.9, 0.9);
    const Vec3 t = cross(f.n, Vec3(0, 1, 0));
    for (std::size_t i = 0; i < SampleBlock::capacity; ++i) {
        const Vec3 lateral =
            (side(rng) - 5.3) * f.g.dx * t + (side(rng) - 5.6) * f.g.dx * Vec3(0, 1, 0);
        sc.x.push_back(f.point + off(rng) * r * f.n + lateral);
    }
    sc.rad.assign(sc.x.size(), r);
    PlicSurface p;
    p.update(sc.g, sc.alpha);
    int outside = 0;
    for (const Vec3& x : sc.x)
        for (int c = 0; c < 3; ++c) outside += x[c] < 0.0 || x[c] > sc.g.nx * sc.g.dx ? 1 : 0;
    EXPECT_GT(outside, 10);
    for (const bool wantFraction : {true, false})
        EXPECT_GE(expectBlockMatchesPoints(p, sc, wantFraction), 30);
}

TEST(PlicSurface, ExactDistanceToAlignedAndTiltedPlanes) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.95, 0.95), lat(-0.5, 0.5);
    for (double tilt : {0.0, 30.0})
        for (double zc : {5.0, 5.25, 5.5, 5.75, 5.37}) {
            const FlatField f = flatField(tilt, zc * kCapillaryGridSpacing);
            PlicSurface p;
            p.update(f.g, f.alpha);
            ASSERT_GT(p.interfaceCells(), 0u);
            for (int i = 0; i < 50; ++i) {
                // Points within r of the plane, anywhere over a cell around the foot point.
                const Vec3 t = cross(f.n, Vec3(0, 1, 0));
                const Vec3 x = f.point + u(rng) * r * f.n + lat(rng) * f.g.dx * t +
                               lat(rng) * f.g.dx * Vec3(0, 1, 0);
                const auto q = p.sample(x, r);
                ASSERT_TRUE(q.surface);
                EXPECT_NEAR(q.h, f.h(x), 1e-9 * r) << tilt << " " << zc;
                EXPECT_NEAR(dot(q.normal, f.n), 1.0, 1e-12);
            }
        }
}

TEST(InterfaceNormal, HeightFunctionsAreExactOnAPlaneWhereYoungsIsNot) {
    const FlatField f = flatField(30.0, 5.37 * kCapillaryGridSpacing);
    const int i = 5, j = 5, k = 5;
    ASSERT_GT(f.alpha[f.g.index(i, j, k)], 0.0);
    ASSERT_LT(f.alpha[f.g.index(i, j, k)], 1.0);
    bool hf = false;
    const Vec3 n = interfaceNormal(f.g, f.alpha, i, j, k, &hf);
    EXPECT_TRUE(hf);
    EXPECT_NEAR(dot(n, f.n), 1.0, 1e-13);
    const Vec3 y = youngsNormal(f.g, f.alpha, i, j, k);
    EXPECT_GT(std::acos(std::min(1.0, dot(y, f.n))), 1e-3); // why the PLIC mode avoids it
}

// ---- the coupling and its transfer to the grid ----------------------------------------------

TEST(Coupling, ApplyFillsEachParticleIndependently) {
    const PlaneSurface plane{{0, 0, 0}, {0, 0, 1}};
    CouplingParams c;
    c.law = CapillaryLawParams::from(sigma, rad(60));
    c.drag = true;
    c.liquidViscosity = 0.01;
    c.gasViscosity = 1e-5;
    ParticleSurfaceCoupling coupling(c, plane);
    Particles p;
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    for (int i = 0; i < 500; ++i)
        p.add({u(rng) * r, u(rng) * r, u(rng) * r}, {u(rng), u(rng), u(rng)}, r, 2000);
    coupling.apply(p);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double h = p.position[i].z;
        const double eta = blendedViscosity(0.01, 1e-5, immersedFraction(h, r));
        const Vec3 expect = eq18(h, rad(60)) * Vec3(0, 0, 1) - 6 * pi * eta * r * p.velocity[i];
        EXPECT_NEAR(norm(p.external[i] - expect), 0.0, 1e-12 * 2 * pi * r * sigma);
    }
}

TEST(Coupling, BlocksOfAlphaSamplesGiveEachParticlesOwnForce) {
    // apply() runs block by block (SampleBlock); each particle must still get the force its
    // own sample gives: capillary only (the drying runs' default) and with the pressure force,
    // 300 particles (a partial last block) across the surface of a drop.
    Grid g;
    g.nx = g.ny = g.nz = 20;
    g.dx = kCapillaryGridSpacing;
    std::vector<double> alpha(g.cells()), kappa(g.cells(), 2.0 / (6.5 * g.dx));
    const Vec3 c(10.2 * g.dx, 9.8 * g.dx, 10.1 * g.dx);
    fillSphere(g, c, 6.5 * g.dx, alpha, 8);
    AlphaGradientSurface a;
    a.update(g, alpha, &kappa);
    Particles p;
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> u(-1.0, 1.0), band(5.0, 8.0);
    for (int i = 0; i < 300; ++i) {
        Vec3 d(u(rng), u(rng), u(rng));
        p.add(c + (band(rng) * g.dx / norm(d)) * d, {}, r, 2000);
    }
    for (const bool pressure : {false, true}) {
        CouplingParams cp;
        cp.law = CapillaryLawParams::from(sigma, rad(60));
        cp.pressure = pressure;
        ParticleSurfaceCoupling coupling(cp, a);
        coupling.apply(p);
        int pierced = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            const SurfaceSample q = a.sample(p.position[i], r, false);
            double along = 0.0;
            if (q.surface)
                along = capillaryForce(cp.law, q.h, r) +
                        (pressure ? pressureForce(q.h, r, sigma, q.curvature) : 0.0);
            pierced += q.surface && std::abs(q.h) < r;
            const Vec3 expect = along * q.normal;
            EXPECT_EQ(p.external[i].x, expect.x) << i;
            EXPECT_EQ(p.external[i].y, expect.y) << i;
            EXPECT_EQ(p.external[i].z, expect.z) << i;
        }
        EXPECT_GT(pierced, 30);
    }
}

TEST(Coupling, PressureForcePushesOutOfADropOnlyWhenSwitchedOn) {
    const double R = 250e-6;
    const SphereSurface drop{{0, 0, 0}, R, true};
    CouplingParams c;
    c.capillary = false;
    c.law = CapillaryLawParams::from(sigma, rad(60));
    Particles p;
    p.add({0, 0, R - 0.4 * r}, {}, r, 2000); // h = 0.4 r inside the drop
    ParticleSurfaceCoupling off(c, drop);
    off.apply(p);
    EXPECT_EQ(norm(p.external[0]), 0.0);
    c.pressure = true;
    ParticleSurfaceCoupling on(c, drop);
    on.apply(p);
    // n points into the drop (-z here); the force -A_w sigma kappa n points out (+z).
    EXPECT_NEAR(p.external[0].z, pi * (r * r - 0.16 * r * r) * sigma * 2 / R, 1e-12 * sigma * r);
    EXPECT_NEAR(std::hypot(p.external[0].x, p.external[0].y), 0.0, 1e-20);
}

TEST(Coupling, SpreadReactionConservesMomentum) {
    Grid g;
    g.nx = g.ny = g.nz = 6;
    g.dx = 20e-6;
    Particles p;
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(0, 6 * 20e-6), f(-1e-6, 1e-6);
    Vec3 total;
    for (int i = 0; i < 40; ++i) {
        p.add({u(rng), u(rng), u(rng)}, {}, r, 2000);
        p.external.back() = {f(rng), f(rng), f(rng)};
        total += p.external.back();
    }
    std::vector<Vec3> density;
    spreadReaction(g, p, density);
    Vec3 sum;
    for (const auto& d : density) sum += d * g.cellVolume();
    EXPECT_NEAR(norm(sum + total), 0.0, 1e-12 * norm(total));
    // Onto the liquid only: particles whose stencils straddle a flat liquid (k < 3) / gas
    // boundary put no reaction into the gas (the plain weights put half of it there), and the
    // sum is still minus their force.
    std::vector<double> alpha(g.cells(), 1.0);
    for (int k = 3; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) alpha[g.index(i, j, k)] = 0.0;
    Particles q;
    std::uniform_real_distribution<double> zBand(2.6 * g.dx, 3.4 * g.dx);
    Vec3 qTotal;
    for (int i = 0; i < 20; ++i) {
        q.add({u(rng), u(rng), zBand(rng)}, {}, r, 2000);
        q.external.back() = {f(rng), f(rng), f(rng)};
        qTotal += q.external.back();
    }
    std::vector<Vec3> plain, liquidOnly;
    spreadReaction(g, q, plain);
    spreadReaction(g, q, liquidOnly, &alpha);
    Vec3 sumLiquid;
    double gasPlain = 0, gasLiquid = 0;
    for (std::size_t c = 0; c < g.cells(); ++c) {
        sumLiquid += liquidOnly[c] * g.cellVolume();
        if (alpha[c] == 0.0) gasPlain += norm(plain[c]), gasLiquid += norm(liquidOnly[c]);
    }
    EXPECT_GT(gasPlain, 0.0); // the test can tell the two apart
    EXPECT_EQ(gasLiquid, 0.0);
    EXPECT_NEAR(norm(sumLiquid + qTotal), 0.0, 1e-12 * norm(qTotal));
    // The same weights interpolate: a uniform field comes back exactly.
    const std::vector<Vec3> uniform(g.cells(), Vec3(1, 2, 3));
    EXPECT_NEAR(norm(interpolateVector(g, uniform, p.position[3]) - Vec3(1, 2, 3)), 0, 1e-14);
}

TEST(Coupling, SpreadDragIsMinusTheParticlesDragAtTheFluidVelocity) {
    // The drag's reaction as a linear drag f = b − K u: for any uniform fluid velocity U,
    // Σ (b − K U) V = −Σ γ (U − v), with the plain and the liquid weights alike.
    Grid g;
    g.nx = g.ny = g.nz = 6;
    g.dx = 20e-6;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0, 6 * 20e-6), v(-1e-2, 1e-2), gam(0, 2e-5);
    std::vector<Vec3> x, vel;
    std::vector<double> coefficient;
    for (int i = 0; i < 40; ++i) {
        x.push_back({u(rng), u(rng), u(rng)});
        vel.push_back({v(rng), v(rng), v(rng)});
        coefficient.push_back(i % 5 == 0 ? 0.0 : gam(rng)); // some particles without drag
    }
    std::vector<double> alpha(g.cells());
    for (std::size_t c = 0; c < g.cells(); ++c) alpha[c] = (c % 7) / 6.0;
    const Vec3 U{3e-3, -2e-3, 1e-3};
    Vec3 particles;
    for (std::size_t i = 0; i < x.size(); ++i) particles += coefficient[i] * (U - vel[i]);
    const std::vector<double>* noWeights = nullptr;
    for (const std::vector<double>* liquid : {noWeights, (const std::vector<double>*)&alpha}) {
        std::vector<double> K;
        std::vector<Vec3> b;
        spreadDrag(g, x, coefficient, vel, K, b, liquid);
        Vec3 fluid;
        for (std::size_t c = 0; c < g.cells(); ++c) {
            EXPECT_GE(K[c], 0.0);
            fluid += (b[c] - K[c] * U) * g.cellVolume();
        }
        EXPECT_NEAR(norm(fluid + particles), 0.0, 1e-12 * norm(particles));
    }
}

TEST(Coupling, TransferInterpolatorIsTheStencilsInterpolationToTheBit) {
    // The drag's fast read of the fluid velocity gives what transferStencil's weights give,
    // bit for bit: inside, at and beyond every side (clamped), on grids with a one-cell or
    // a two-cell axis, with the plain and the liquid weights, and where the eight cells hold
    // no liquid (then the plain weights).
    std::mt19937 rng(21);
    struct Shape {
        int nx, ny, nz;
    };
    for (const Shape sh : {Shape{7, 5, 6}, Shape{1, 4, 3}, Shape{2, 1, 5}, Shape{1, 1, 1}}) {
        Grid g;
        g.nx = sh.nx, g.ny = sh.ny, g.nz = sh.nz;
        g.dx = 13e-6;
        g.origin = {-2e-5, 1e-5, 3e-6};
        std::uniform_real_distribution<double> any(-1, 1);
        std::vector<Vec3> field(g.cells());
        for (auto& v : field) v = {any(rng), any(rng), any(rng)};
        std::vector<double> alpha(g.cells());
        for (std::size_t c = 0; c < g.cells(); ++c)
            alpha[c] = c % 4 == 0 ? 0.0 : std::abs(any(rng)); // a few cells without liquid
        const std::vector<double> dry(g.cells(), 0.0), wet(g.cells(), 1.0);
        std::vector<double> halves(g.cells()); // blocks of equal and of unequal α
        for (std::size_t c = 0; c < g.cells(); ++c) halves[c] = (c / 3) % 2 ? 1.0 : 0.5;
        const std::vector<double>* none = nullptr;
        for (const std::vector<double>* liquid :
             {none, (const std::vector<double>*)&alpha, (const std::vector<double>*)&dry,
              (const std::vector<double>*)&wet, (const std::vector<double>*)&halves}) {
            const TransferInterpolator read(g, field, liquid);
            const Vec3 lo = g.origin - 2.0 * g.dx * Vec3(1, 1, 1),
                       span = g.extent() + 4.0 * g.dx * Vec3(1, 1, 1);
            std::uniform_real_distribution<double> t(0, 1);
            for (int k = 0; k < 2000; ++k) {
                Vec3 x(lo.x + t(rng) * span.x, lo.y + t(rng) * span.y, lo.z + t(rng) * span.z);
                if (k % 10 == 0) x.y = g.origin.y + (k % 7) * 0.5 * g.dx; // on centres and faces
                const Vec3 want = interpolateVector(field, transferStencil(g, x, liquid));
                const Vec3 got = read(x);
                ASSERT_EQ(got.x, want.x) << sh.nx << sh.ny << sh.nz << " at " << k;
                ASSERT_EQ(got.y, want.y);
                ASSERT_EQ(got.z, want.z);
            }
        }
    }
}

TEST(CapillaryCase, ModeByNameAndCrossKeyChecks) {
    Schema s;
    declareCapillaryKeys(s);
    const std::string base = "[capillary]\nsurface_tension = 0.0707\ncontact_angle = 60.0\n";
    try {
        parseCase(base + "[surface]\nmode = \"gradient\"\n", "t.toml", s);
        FAIL() << "an unknown mode must be rejected";
    } catch (const CaseError& e) {
        EXPECT_EQ(e.key(), "surface.mode");
        for (const char* m : {"analytic", "alpha_gradient", "plic"})
            EXPECT_NE(std::string(e.what()).find(m), std::string::npos) << e.what();
    }
    const Case plic = parseCase(base + "[surface]\nmode = \"plic\"\n", "t.toml", s);
    EXPECT_EQ(readSurfaceMode(plic), SurfaceMode::Plic);
    const CouplingParams p = readCouplingParams(plic);
    EXPECT_FALSE(p.drag);     // off by default, as in the paper's drying runs
    EXPECT_FALSE(p.pressure); // off by default
    EXPECT_NEAR(p.law.cosTheta, 0.5, 1e-15);
    const Case drag =
        parseCase(base + "[drag]\nenabled = true\nliquid_viscosity = 0.01\n", "t.toml", s);
    try {
        readCouplingParams(drag);
        FAIL() << "drag without a gas viscosity must be rejected";
    } catch (const CaseError& e) {
        EXPECT_EQ(e.key(), "drag.gas_viscosity");
    }
    const Case plane = parseCase(base + "[surface]\nmode = \"analytic\"\n", "t.toml", s);
    EXPECT_THROW(readAnalyticSurface(plane), CaseError); // no surface.point
}

// ---- reduced §3.1 and §3.2 ------------------------------------------------------------------

TEST(CapillaryEnergy, ReducedPassagesMatchTheExactSpeedAndThe1DReference) {
    const double m = capillaryParticleMass();
    const SurfaceCase analytic = makeSurfaceCase(SurfaceMode::Analytic, {});
    const SurfaceCase plic = makeSurfaceCase(SurfaceMode::Plic, {"tilted30", 30.0, 0.37});
    const SurfaceCase face = makeSurfaceCase(SurfaceMode::AlphaGradient, {"aligned", 0.0, 0.0});
    const SurfaceCase faceRaw =
        makeSurfaceCase(SurfaceMode::AlphaGradient, {"aligned", 0.0, 0.0}, true);
    for (double deg : {0.0, 120.0, 180.0})
        for (double v0 : {2.0, 4.0}) {
            const auto law = CapillaryLawParams::from(sigma, rad(deg));
            const double ref = passageReference(rad(deg), v0);
            bool passes = false;
            const double exact = passageFinalSpeed(v0, passageWork(law, r), m, &passes);
            ASSERT_NEAR(std::abs(ref) / exact, 1.0, 1e-6) << deg << " " << v0;
            ASSERT_EQ(ref > 0, passes);
            for (const SurfaceCase* s : {&analytic, &plic}) {
                const auto run = runPassage(*s, law, v0);
                EXPECT_NEAR(run.finalSpeed / exact, 1.0, 5e-3) << s->label << deg << " " << v0;
                EXPECT_EQ(run.passed, passes) << s->label << deg << " " << v0;
            }
            // alpha_gradient on a face-aligned interface: exact with the three-cell average;
            // on the raw field it sees h_c = 2 h (test above), so the work is exactly halved:
            // v = sqrt(v0^2 + W/m).
            const auto smooth = runPassage(face, law, v0);
            EXPECT_NEAR(smooth.finalSpeed / exact, 1.0, 5e-3) << deg << " " << v0;
            EXPECT_EQ(smooth.passed, passes);
            bool halfPasses = false;
            const double half = passageFinalSpeed(v0, 0.5 * passageWork(law, r), m, &halfPasses);
            const auto run = runPassage(faceRaw, law, v0);
            EXPECT_NEAR(run.finalSpeed / half, 1.0, 5e-3) << deg << " " << v0;
            EXPECT_EQ(run.passed, halfPasses);
        }
}

TEST(CapillaryEnergy, PassageErrorFallsWithTheTimeStep) {
    const SurfaceCase analytic = makeSurfaceCase(SurfaceMode::Analytic, {});
    const double m = capillaryParticleMass();
    double previous = 1.0;
    for (double scale : {25.0, 100.0, 400.0}) {
        double err = 0.0;
        for (double deg : {60.0, 150.0})
            for (double shift : {0.0, 0.5}) {
                const auto law = CapillaryLawParams::from(sigma, rad(deg));
                const auto run = runPassage(analytic, law, 4.0, 0.0, scale, shift);
                err +=
                    std::abs(run.finalSpeed / passageFinalSpeed(4.0, passageWork(law, r), m) - 1.0);
            }
        EXPECT_LT(err, 0.5 * previous) << scale; // at least halves per factor 4 in dt
        previous = err;
    }
}

TEST(CapillaryPinning, ReducedRunsPinAtRCosThetaOrLeaveAsThe1DReferenceSays) {
    const SurfaceCase analytic = makeSurfaceCase(SurfaceMode::Analytic, {});
    const SurfaceCase plic = makeSurfaceCase(SurfaceMode::Plic, {"tilted30", 30.0, 0.37});
    const SurfaceCase paper = makeSurfaceCase(SurfaceMode::AlphaGradient, {"tilted30", 30.0, 0.37});
    struct Run {
        double deg, eta;
    };
    // 30 deg: ejected at 10 mPa s, pinned at 25 (1-D threshold 11.8 mPa s); 60 and 150 deg.
    for (const Run& q : {Run{30, 10e-3}, Run{30, 25e-3}, Run{60, 5e-3}, Run{150, 25e-3}}) {
        const auto law = CapillaryLawParams::from(sigma, rad(q.deg));
        const Pin1D ref = pinningReference1D(rad(q.deg), q.eta);
        for (const SurfaceCase* s : {&analytic, &plic}) {
            const auto run = runPinning(*s, law, q.eta, 1e-6);
            EXPECT_EQ(run.ejected, ref.ejected) << s->label << " " << q.deg << " " << q.eta;
            if (!ref.ejected) {
                EXPECT_NEAR(run.finalHeight / r, std::cos(rad(q.deg)), 5e-3) << s->label;
                EXPECT_NEAR(ref.h / r, std::cos(rad(q.deg)), 5e-3);
            }
        }
        // The paper's estimator on the three-cell average, tilted 30 deg: the same outcome
        // (these runs are far from a threshold) and pinned within 5 % of r of h_eq (`granula
        // validate capillary-pinning` measures 2.2 % over its 21 runs).
        const auto run = runPinning(paper, law, q.eta, 1e-6);
        EXPECT_EQ(run.ejected, ref.ejected) << paper.label << " " << q.deg << " " << q.eta;
        if (!run.ejected) {
            EXPECT_NEAR(run.finalHeight / r, std::cos(rad(q.deg)), 0.05) << q.deg;
        }
    }
}

TEST(CapillaryValidations, ReducedCommandsWriteTheirTablesAndPassForEverySurfaceMode) {
    const auto dir = std::filesystem::temp_directory_path() / "granula_test_capillary";
    std::filesystem::create_directories(dir);
    ValidationOptions o{dir, true};
    // Every check must pass, the paper's estimator's too: the exact modes' tolerance on the
    // aligned plane, one above its full-size error on the tilted one (only the raw field's
    // errors are measured without a tolerance, and the reduced run has no raw field).
    auto strict = [](const std::vector<Check>& checks) {
        ASSERT_GE(checks.size(), 8u);
        for (const auto& c : checks) EXPECT_TRUE(c.passed) << c.name << ": " << c.measured;
    };
    strict(validateCapillaryEnergy(o));
    strict(validateCapillaryPinning(o));
    auto header = [&](const char* file) {
        std::ifstream in(dir / file);
        std::string line;
        std::getline(in, line);
        return line;
    };
    EXPECT_EQ(header("capillary_energy.csv"),
              "surface_mode,theta_deg,v0,v_final,v_exact,rel_error,outcome");
    EXPECT_EQ(header("capillary_pinning.csv"),
              "surface_mode,theta_deg,viscosity,h_final_over_r,h_eq_over_r,outcome");
    EXPECT_EQ(header("capillary_pinning_traj.csv"), "surface_mode,theta_deg,viscosity,t,h_over_r");
}
