// PLIC primitives against exact geometry: round trips, symmetries, and volumes of flat, tilted
// and corner cuts compared with closed forms and an independent column integration.
#include "fluid/plic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace granula;

namespace {

// Independent reference: integrate the liquid height of each z-column over a fine x-y midpoint
// grid (exact per column), for the cell [o, o+dx]^3 and liquid n·x > offset.
double columnIntegral(const InterfacePlane& p, const Vec3& o, double dx, int n = 1500) {
    double sum = 0;
    const double h = dx / n;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
            const double x = o.x + (a + 0.5) * h, y = o.y + (b + 0.5) * h;
            const double r = p.offset - p.normal.x * x - p.normal.y * y; // need nz*z > r
            double len;
            if (std::abs(p.normal.z) < 1e-300) {
                len = r < 0 ? dx : 0.0;
            } else {
                const double zc = r / p.normal.z;
                if (p.normal.z > 0)
                    len = std::clamp(o.z + dx - zc, 0.0, dx);
                else
                    len = std::clamp(zc - o.z, 0.0, dx);
            }
            sum += len;
        }
    return sum / (double(n) * n * dx);
}

Vec3 unit(Vec3 v) {
    return v / norm(v);
}

std::vector<Vec3> testNormals() {
    std::vector<Vec3> ns = {{1, 0, 0},    {0, -1, 0},        {0, 0, 1},          {1, 1, 0},
                            {1, -2, 0},   {1, 1, 1},         {-1, 2, 3},         {3, -1e-9, 1},
                            {1e-7, 1, 1}, {1e-12, 1e-12, 1}, {0.3, -0.2, -0.93}, {-1, -1, -1}};
    std::mt19937_64 rng(42);
    std::normal_distribution<double> g;
    for (int k = 0; k < 200; ++k) ns.push_back({g(rng), g(rng), g(rng)});
    for (auto& n : ns) n = unit(n);
    return ns;
}

} // namespace

TEST(Plic, RoundTripFractionToPlaneToFraction) {
    const Vec3 o(-3e-4, 1e-4, 2e-5);
    const double dx = 3.3e-5;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    double worst = 0;
    for (const auto& n : testNormals()) {
        for (double alpha : {1e-14, 1e-9, 1e-4, 0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 0.999, 1 - 1e-10,
                             u(rng), u(rng), u(rng), u(rng)}) {
            const auto plane = planeForFraction(n, alpha, o, dx);
            worst = std::max(worst, std::abs(cutVolumeFraction(plane, o, dx) - alpha));
        }
    }
    EXPECT_LT(worst, 1e-12);
}

TEST(Plic, RoundTripPlaneToFractionToPlane) {
    // Unit-cube form: the plane constant of a cut is recovered from its volume.
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    double worst = 0;
    for (const auto& n : testNormals()) {
        const double s = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
        const double m1 = std::abs(n.x) / s, m2 = std::abs(n.y) / s, m3 = std::abs(n.z) / s;
        for (int k = 0; k < 20; ++k) {
            const double a = 1e-3 + (1 - 2e-3) * u(rng);
            const double v = unitCubeVolume(m1, m2, m3, a);
            // The inverse is well posed only where the cut area (dV/da) is not tiny.
            worst = std::max(
                worst,
                std::abs(unitCubeVolume(m1, m2, m3, unitCubePlaneConstant(m1, m2, m3, v)) - v));
        }
    }
    EXPECT_LT(worst, 1e-13);
}

TEST(Plic, ComplementAndPermutationSymmetry) {
    const Vec3 o(0, 0, 0);
    const double dx = 1.0;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-0.3, 2.0);
    for (const auto& n : testNormals()) {
        const InterfacePlane p{n, u(rng)};
        const InterfacePlane q{-n, -p.offset};
        EXPECT_NEAR(cutVolumeFraction(p, o, dx) + cutVolumeFraction(q, o, dx), 1.0, 1e-14);
        // Permuting the axes (about a cube centred on the origin) leaves the fraction unchanged.
        const Vec3 c(-0.5, -0.5, -0.5);
        const double f = cutVolumeFraction(p, c, 1.0);
        EXPECT_NEAR(cutVolumeFraction({{n.y, n.z, n.x}, p.offset}, c, 1.0), f, 1e-14);
        EXPECT_NEAR(cutVolumeFraction({{n.z, n.x, n.y}, p.offset}, c, 1.0), f, 1e-14);
        EXPECT_NEAR(cutVolumeFraction({{n.x, n.z, n.y}, p.offset}, c, 1.0), f, 1e-14);
        // Mirroring one axis about the centre.
        EXPECT_NEAR(cutVolumeFraction({{-n.x, n.y, n.z}, p.offset}, c, 1.0), f, 1e-14);
    }
}

TEST(Plic, FlatTiltedAndCornerCutsAgainstExactGeometry) {
    const Vec3 o(1.0, 2.0, 3.0);
    const double dx = 0.5;
    // Flat: liquid above z = 3.2 -> fraction (3.5 - 3.2)/0.5.
    EXPECT_NEAR(cutVolumeFraction({{0, 0, 1}, 3.2}, o, dx), 0.6, 1e-15);
    EXPECT_NEAR(cutVolumeFraction({{-1, 0, 0}, -1.1}, o, dx), 0.2, 1e-15);
    EXPECT_EQ(cutVolumeFraction({{0, 0, 1}, 2.9}, o, dx), 1.0);
    EXPECT_EQ(cutVolumeFraction({{0, 0, 1}, 3.6}, o, dx), 0.0);
    // Tilted 45° in x-y through the cell's diagonal: half; a corner prism: area t²/2.
    const Vec3 d = unit({1, 1, 0});
    EXPECT_NEAR(cutVolumeFraction({d, dot(d, o + Vec3(0.25, 0.25, 0))}, o, dx), 0.5, 1e-14);
    const double t = 0.3; // the gas prism x' + y' < t (in units of dx)
    EXPECT_NEAR(cutVolumeFraction({d, dot(d, o) + t * dx / std::sqrt(2.0)}, o, dx), 1 - 0.5 * t * t,
                1e-14);
    // Corner tetrahedron of the (1,1,1) plane: gas volume s³/6 with intercepts s.
    const Vec3 e = unit({1, 1, 1});
    const double s = 0.7;
    EXPECT_NEAR(cutVolumeFraction({e, dot(e, o) + s * dx / std::sqrt(3.0)}, o, dx),
                1 - s * s * s / 6, 1e-14);
    // Through the centre with any normal: exactly half (central symmetry).
    for (const auto& n : testNormals())
        EXPECT_NEAR(cutVolumeFraction({n, dot(n, o + Vec3(0.25, 0.25, 0.25))}, o, dx), 0.5, 1e-14);
}

TEST(Plic, GeneralCutsAgainstColumnIntegration) {
    const Vec3 o(0.0, 0.0, 0.0);
    const double dx = 1.0;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    auto ns = testNormals();
    int done = 0;
    for (std::size_t k = 0; k < ns.size() && done < 12; k += 7) {
        const Vec3& n = ns[k];
        // The midpoint rule is exact to O(h^2) only where the column height is continuous.
        if (std::abs(n.z) < 0.2) continue;
        ++done;
        const double alpha = u(rng);
        const auto p = planeForFraction(n, alpha, o, dx);
        EXPECT_NEAR(columnIntegral(p, o, dx), alpha, 2e-6)
            << "normal " << n.x << "," << n.y << "," << n.z;
    }
    EXPECT_EQ(done, 12);
}

TEST(Plic, BoxFractionOfAFaceSlab) {
    // A flux slab of a cell: fraction of [0,0.2]x[0,1]x[0,1] under a tilted plane, against a
    // midpoint column integration over the slab.
    const InterfacePlane p{unit({0.4, 0.7, -0.3}), 0.1};
    const double f = boxLiquidFraction(p, {0, 0, 0}, {0.2, 1, 1});
    double sum = 0;
    const int n = 800;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
            const double x = 0.2 * (a + 0.5) / n, y = (b + 0.5) / n;
            const double zc = (p.offset - p.normal.x * x - p.normal.y * y) / p.normal.z;
            sum += std::clamp(zc, 0.0, 1.0); // normal.z < 0: liquid below zc
        }
    EXPECT_NEAR(f, sum / (double(n) * n), 5e-6);
}

TEST(Plic, ReconstructionOfAPlanarField) {
    // Exact volume fractions of a planar interface on a grid: the reconstructed plane leaves
    // the cell's fraction exactly and its normal is close to the true one.
    Grid g;
    g.nx = g.ny = g.nz = 8;
    g.dx = 0.1;
    g.origin = {0, 0, 0};
    for (const Vec3 n0 : {Vec3(0, 0, 1), unit({1, 0.5, 0.2}), unit({-0.3, 1, -0.6})}) {
        const InterfacePlane truth{n0, dot(n0, Vec3(0.43, 0.41, 0.37))};
        std::vector<double> alpha(g.cells());
        for (int k = 0; k < g.nz; ++k)
            for (int j = 0; j < g.ny; ++j)
                for (int i = 0; i < g.nx; ++i)
                    alpha[g.index(i, j, k)] =
                        cutVolumeFraction(truth, {i * g.dx, j * g.dx, k * g.dx}, g.dx);
        int cut = 0;
        for (int k = 2; k < 6; ++k)
            for (int j = 2; j < 6; ++j)
                for (int i = 2; i < 6; ++i) {
                    const double a = alpha[g.index(i, j, k)];
                    if (a <= 1e-9 || a >= 1 - 1e-9) continue;
                    ++cut;
                    const auto p = reconstructPlane(g, alpha, i, j, k);
                    EXPECT_NEAR(cutVolumeFraction(p, {i * g.dx, j * g.dx, k * g.dx}, g.dx), a,
                                1e-12);
                    EXPECT_GT(dot(p.normal, n0), std::cos(0.12)); // Youngs: within ~7°
                    EXPECT_NEAR(norm(p.normal), 1.0, 1e-14);
                }
        EXPECT_GT(cut, 0);
    }
}
