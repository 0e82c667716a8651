// `granula validate d2-law`: MODEL.md §3 eq. 12. A pure drop (R0 = 250 µm, table-2 values:
// D = 20.7 mm²/s, c_f = 2.42 kg/m³, c_∞ = 0, ρ_l = 1000 kg/m³) loses liquid through the sink
//     α̇ = −½ D κ (c_f − c_∞)/ρ_l |∇α|
// in its interface cells; with κ = 2/R and ∫|∇α| dV = 4πR² this is the d²-law
//     R² = R0² − 2 D (c_f − c_∞) t / ρ_l.
// The α equation is integrated with the flow at rest (a static drop stays at rest, see
// static-drop), because the capillary step of the flow would need ~10⁴ steps to half volume:
// the test isolates the source, and whether it keeps the drop spherical on its own. The full
// run adds a short window with the flow solver on, measuring dV/dt against 4πR D Δc/ρ_l.
#include "evaporation/evaporation.hpp"
#include "fluid/curvature.hpp"
#include "fluid/fluid_solver.hpp"
#include "fluid/plic.hpp"
#include "fluid/shapes.hpp"
#include "io/plot.hpp"
#include "io/progress.hpp"
#include "validation/validation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <numbers>

namespace granula {

namespace {

double volumeOf(const Grid& g, const std::vector<double>& alpha) {
    double v = 0;
    for (double a : alpha) v += a;
    return v * g.cellVolume();
}

// RMS of (|centroid − centre| − R_eq) over the PLIC fragments, area-weighted, in cells.
double sphericity(const Grid& g, const std::vector<double>& alpha, const Vec3& centre, double Req) {
    double s2 = 0, w = 0;
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                if (!isInterfaceCell(alpha[g.index(i, j, k)])) continue;
                const auto p = reconstructPlane(g, alpha, i, j, k);
                const auto poly = cutPolygon(p, g.origin + Vec3(i, j, k) * g.dx, g.dx);
                if (poly.area <= 0) continue;
                const double d = norm(poly.centroid - centre) - Req;
                s2 += poly.area * d * d, w += poly.area;
            }
    return w > 0 ? std::sqrt(s2 / w) / g.dx : 0.0;
}

} // namespace

std::vector<Check> validateD2Law(const ValidationOptions& o) {
    std::vector<Check> checks;
    EvaporationParams ep; // table 2 defaults
    const double R0 = 250e-6, box = 1e-3, slope = ep.d2Slope();
    // Half the volume gone: R² = 2^{-2/3} R0².
    const double tHalf = (1 - std::pow(0.5, 2.0 / 3.0)) * R0 * R0 / -slope;
    std::ofstream csv(o.outputDir / "d2_law.csv");
    csv << "cells,time,R2_over_R02,theory\n";
    const std::vector<int> sizes = o.reduced ? std::vector<int>{30} : std::vector<int>{30, 60};
    for (int n : sizes) {
        Grid g;
        g.nx = g.ny = g.nz = n;
        g.dx = box / n;
        const Vec3 centre(0.5 * box, 0.5 * box, 0.5 * box);
        std::vector<double> alpha, kappa;
        std::vector<std::uint8_t> has;
        CurvatureWorkspace curvatureWork; // reused at every step
        fillSphere(g, centre, R0, alpha, 16);
        const double V0 = volumeOf(g, alpha);
        const int steps = o.reduced ? 150 : 10 * n;
        const double dt = tHalf / steps;
        // Least-squares line through (t, R²) up to half volume.
        double st = 0, sr = 0, stt = 0, str = 0;
        int m = 0, limited = 0;
        double worstShape = 0;
        for (int s = 0; s <= steps; ++s) {
            const double t = s * dt, V = volumeOf(g, alpha);
            const double R2 = std::pow(3 * V / (4 * std::numbers::pi), 2.0 / 3.0);
            csv << fmt::format("{},{:.6e},{:.6e},{:.6e}\n", n, t, R2 / (R0 * R0),
                               1 + slope * t / (R0 * R0));
            st += t, sr += R2, stt += t * t, str += t * R2, ++m;
            if (s % (steps / 5) == 0)
                worstShape = std::max(worstShape, sphericity(g, alpha, centre, std::sqrt(R2)));
            if (s == steps) break;
            computeCurvature(g, alpha, {false, false, false}, kappa, has, curvatureWork);
            limited += applyEvaporation(g, alpha, kappa, has, ep, dt).limited;
        }
        const double fitted = (m * str - st * sr) / (m * stt - st * st);
        const double err = fitted / slope - 1;
        fmt::print("  {}^3: dR²/dt = {:.5e} m²/s vs {:.5e} (theory), V/V0 = {:.3f}, sphericity "
                   "RMS {:.3f} cells, {} emptied cells\n",
                   n, fitted, slope, volumeOf(g, alpha) / V0, worstShape, limited);
        const double tol = 0.03;
        checks.push_back(makeCheck(fmt::format("{}^3: d(R²)/dt vs -2D dc/rho_l (rel.)", n), err,
                                   tol, fmt::format("{:.4e} vs {:.4e} m²/s", fitted, slope)));
        // Spherical: the fragments stay within a tenth of a cell (RMS) of the equivalent sphere.
        checks.push_back(makeCheck(fmt::format("{}^3: sphericity, RMS radius deviation (cells)", n),
                                   worstShape, 0.1));
    }
    if (!o.reduced) {
        // With the flow on (σ0 = 7.07 mN/m, paper's fluids): the evaporation rate over a short
        // window, against the Maxwell rate dV/dt = −4π R D Δc / ρ_l.
        Grid g;
        g.nx = g.ny = g.nz = 30;
        g.dx = box / 30;
        FluidProperties fp;
        fp.surfaceTension = 7.07e-3;
        FluidSolver s(g, fp, FluidOptions{});
        const Vec3 centre(0.5 * box, 0.5 * box, 0.5 * box);
        s.setSphere(centre, R0, 16);
        const double V0 = s.liquidVolume(), window = 0.01;
        Progress progress(window);
        while (s.time() < window * (1 - 1e-12)) {
            const double dt = std::min(s.stableTimeStep(), window - s.time());
            applyEvaporation(g, s.alphaMutable(), s.curvature(), s.hasCurvature(), ep, dt);
            s.alphaChangedBeforeStep();
            s.step(dt);
            progress.update(s.time(), fmt::format("30^3 with flow, step {}", s.steps()));
        }
        progress.finish();
        const double V1 = s.liquidVolume();
        const double Rm = std::cbrt(3 * 0.5 * (V0 + V1) / (4 * std::numbers::pi));
        const double rate = (V0 - V1) / window;
        const double maxwell = 4 * std::numbers::pi * Rm * ep.diffusion *
                               (ep.surfaceVapour - ep.ambientVapour) / ep.liquidDensity;
        fmt::print("  30^3 with flow: dV/dt = {:.5e} vs Maxwell {:.5e} m³/s over {} steps\n", rate,
                   maxwell, s.steps());
        checks.push_back(makeCheck("30^3 with flow: dV/dt vs 4 pi R D dc/rho_l (rel.)",
                                   rate / maxwell - 1, 0.03));
        // The sink reshapes the interface every step; surface tension must keep it round.
        const double shape =
            sphericity(g, s.alpha(), centre, std::cbrt(3 * V1 / (4 * std::numbers::pi)));
        fmt::print("  30^3 with flow: sphericity RMS {:.3f} cells, Ca {:.2e}\n", shape,
                   fp.liquidViscosity * s.maxSpeed() / fp.surfaceTension);
        checks.push_back(
            makeCheck("30^3 with flow: sphericity, RMS radius deviation (cells)", shape, 0.1));
    }
    csv.close();
    plot("plot_series.py",
         {(o.outputDir / "d2_law.csv").string(), (o.outputDir / "d2_law.png").string(), "--x",
          "time", "--y", "R2_over_R02", "--group", "cells", "--ref", "theory", "--ylabel",
          "R^2 / R0^2", "--title", "d2-law: evaporating drop"});
    return checks;
}

} // namespace granula
