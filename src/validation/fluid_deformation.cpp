// `granula validate deformation`: MODEL.md §3, geometric VoF advection. LeVeque's 3-D
// deformation field (SIAM J. Numer. Anal. 33, 1996),
//     u = 2 sin²(πx) sin(2πy) sin(2πz) g(t),  v = −sin(2πx) sin²(πy) sin(2πz) g(t),
//     w = −sin(2πx) sin(2πy) sin²(πz) g(t),    g(t) = cos(π t / T),
// stretches a sphere (R = 0.15 at (0.35, 0.35, 0.35) in the unit box) into a thin sheet and
// brings it back at t = T. The field is the curl of A = (0, −ψ₂, ψ₁), ψ₁ = sin²πx sin²πy
// sin2πz / π, ψ₂ = sin²πx sin²πz sin2πy / π; face velocities from the circulation of A round
// each face are discretely divergence-free, so the volume must be conserved to round-off.
// Shape error: E₁ = Σ |α(T) − α(0)| ΔV, which must fall with resolution.
#include "fluid/shapes.hpp"
#include "fluid/vof_advection.hpp"
#include "io/plot.hpp"
#include "validation/validation.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>

namespace granula {

namespace {

struct DeformationResult {
    double shapeError = 0, volumeDrift = 0, clipped = 0, wall = 0;
    long steps = 0;
};

// Face velocities of curl A at amplitude 1 (x-fastest faces; nodes at multiples of dx).
void deformationVelocity(const Grid& g, FaceVelocity& u) {
    const double pi = std::numbers::pi, h = g.dx;
    auto psi1 = [&](double x, double y, double z) {
        return std::pow(std::sin(pi * x), 2) * std::pow(std::sin(pi * y), 2) *
               std::sin(2 * pi * z) / pi;
    };
    auto psi2 = [&](double x, double y, double z) {
        return std::pow(std::sin(pi * x), 2) * std::pow(std::sin(pi * z), 2) *
               std::sin(2 * pi * y) / pi;
    };
    // A_z = ψ₁ on z-edges (x_i, y_j, z_{k+½}); A_y = −ψ₂ on y-edges (x_i, y_{j+½}, z_k).
    auto Az = [&](int i, int j, double kk) { return psi1(i * h, j * h, kk * h); };
    auto Ay = [&](int i, double jj, int k) { return -psi2(i * h, jj * h, k * h); };
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i <= g.nx; ++i)
                u.c[0](i, j, k) = (Az(i, j + 1, k + 0.5) - Az(i, j, k + 0.5)) / h -
                                  (Ay(i, j + 0.5, k + 1) - Ay(i, j + 0.5, k)) / h;
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j <= g.ny; ++j)
            for (int i = 0; i < g.nx; ++i)
                u.c[1](i, j, k) = -(Az(i + 1, j, k + 0.5) - Az(i, j, k + 0.5)) / h;
    for (int k = 0; k <= g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i)
                u.c[2](i, j, k) = (Ay(i + 1, j + 0.5, k) - Ay(i, j + 0.5, k)) / h;
}

DeformationResult runDeformation(int n, double period, double cfl) {
    Grid g;
    g.nx = g.ny = g.nz = n;
    g.dx = 1.0 / n;
    BoxBoundaries bc;
    bc.fill(BoundaryKind::NoSlip);
    FaceVelocity base, u;
    base.resize(n, n, n);
    u.resize(n, n, n);
    deformationVelocity(g, base);
    std::vector<double> alpha, alpha0;
    fillSphere(g, {0.35, 0.35, 0.35}, 0.15, alpha0, 16);
    alpha = alpha0;
    double v0 = 0;
    for (double a : alpha0) v0 += a;
    // max |u| of the base field is 2: fixed step from the CFL.
    const long steps = long(std::ceil(period / (cfl * g.dx / 2.0)));
    const double dt = period / steps;
    VofAdvection vof;
    DeformationResult r;
    const auto t0 = std::chrono::steady_clock::now();
    for (long s = 0; s < steps; ++s) {
        // Velocity at mid-step (second order in time for the prescribed field).
        const double f = std::cos(std::numbers::pi * (s + 0.5) * dt / period);
        for (int c = 0; c < 3; ++c)
            for (std::size_t q = 0; q < u.c[c].data.size(); ++q)
                u.c[c].data[q] = f * base.c[c].data[q];
        r.clipped += vof.advance(g, bc, u, dt, s, alpha).clipped / v0;
        double v = 0;
        for (double a : alpha) v += a;
        r.volumeDrift = std::max(r.volumeDrift, std::abs(v / v0 - 1));
    }
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (std::size_t c = 0; c < alpha.size(); ++c) {
        r.shapeError += std::abs(alpha[c] - alpha0[c]) * g.cellVolume();
    }
    r.steps = steps;
    return r;
}

} // namespace

std::vector<Check> validateDeformation(const ValidationOptions& o) {
    std::vector<Check> checks;
    const double T = o.reduced ? 1.5 : 3.0;
    const std::vector<int> sizes =
        o.reduced ? std::vector<int>{16, 32} : std::vector<int>{16, 32, 64};
    std::ofstream csv(o.outputDir / "deformation.csv");
    csv << "cells,dx,shape_error_L1,volume_drift,clipped,steps,wall_s\n";
    std::vector<double> errs;
    for (int n : sizes) {
        const auto r = runDeformation(n, T, 0.3);
        errs.push_back(r.shapeError);
        csv << fmt::format("{},{:.6e},{:.6e},{:.3e},{:.3e},{},{:.2f}\n", n, 1.0 / n, r.shapeError,
                           r.volumeDrift, r.clipped, r.steps, r.wall);
        fmt::print("  {}^3: E1 = {:.4e}, volume drift {:.2e}, {} steps in {:.1f} s\n", n,
                   r.shapeError, r.volumeDrift, r.steps, r.wall);
        checks.push_back(
            makeCheck(fmt::format("{}^3: volume drift (rel.)", n), r.volumeDrift, 1e-12));
        // What the sweeps pushed outside [0, 1] before it was clipped back (round-off).
        checks.push_back(makeCheck(fmt::format("{}^3: alpha clipped into [0,1] (rel. volume)", n),
                                   r.clipped, 1e-12));
    }
    for (std::size_t k = 1; k < errs.size(); ++k) {
        const double order = std::log2(errs[k - 1] / errs[k]);
        checks.push_back(makeCheck(
            fmt::format("shape error ratio {}^3 / {}^3 (falls: < 1)", sizes[k], sizes[k - 1]),
            errs[k] / errs[k - 1], 1.0 - 1e-9, fmt::format("order {:.2f}", order)));
    }
    // On the finest pair at least first order (the thin sheet of the full run is
    // under-resolved on the coarsest grid; PLIC advection is second order on smooth shapes).
    const double finest = std::log2(errs[errs.size() - 2] / errs.back());
    checks.push_back(makeCheck("shape error order, finest pair (1 - order, <= 0)",
                               std::max(0.0, 1.0 - finest), 0.0,
                               fmt::format("order {:.2f}", finest)));
    csv.close();
    plot("plot_series.py",
         {(o.outputDir / "deformation.csv").string(), (o.outputDir / "deformation.png").string(),
          "--x", "dx", "--y", "shape_error_L1", "--logy", "--title",
          "Deformation: shape error vs dx"});
    return checks;
}

} // namespace granula
