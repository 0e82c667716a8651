// `granula validate capillary-pinning`: paper §3.2, a particle released at rest with its
// centre on a flat surface, with Stokes drag on both sides (MODEL.md §2, table 1). It must
// come to rest at h_eq = r cos Theta or leave the surface, as an independent 1-D integration
// of m h'' = F_cap(h) - 6 pi eta r h' says.
#include "coupling/capillary_force.hpp"
#include "io/plot.hpp"
#include "validation/capillary_scenarios.hpp"
#include "validation/validation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>

namespace granula {

namespace {

struct PinRun {
    std::size_t surface, theta, eta;
    PinningResult result;
};

} // namespace

std::vector<Check> validateCapillaryPinning(const ValidationOptions& o) {
    const double r = kCapillaryRadius, sigma = kCapillarySigma;
    const auto surfaces = capillarySurfaceCases(o.reduced);
    std::vector<double> thetas;
    if (o.reduced)
        thetas = {0.0, 60.0, 150.0};
    else
        for (int d = 0; d <= 180; d += 30) thetas.push_back(d);
    const std::vector<double> etas =
        o.reduced ? std::vector<double>{5e-3, 25e-3} : std::vector<double>{5e-3, 10e-3, 25e-3};
    auto law = [&](std::size_t t) {
        return CapillaryLawParams::from(sigma, thetas[t] * std::numbers::pi / 180.0);
    };

    std::vector<PinRun> runs;
    for (std::size_t s = 0; s < surfaces.size(); ++s)
        for (std::size_t t = 0; t < thetas.size(); ++t)
            for (std::size_t e = 0; e < etas.size(); ++e) runs.push_back({s, t, e, {}});
    std::vector<PinningResult> ref(thetas.size() * etas.size());
    std::vector<double> threshold(thetas.size());

    const int levels = omp_get_max_active_levels();
    omp_set_max_active_levels(1);
#pragma omp parallel
    {
#pragma omp for schedule(dynamic) nowait
        for (std::size_t t = 0; t < thetas.size(); ++t)
            threshold[t] = pinningThresholdViscosity(law(t));
#pragma omp for schedule(dynamic) nowait
        for (std::size_t i = 0; i < ref.size(); ++i)
            ref[i] = pinningReference(law(i / etas.size()), etas[i % etas.size()]);
#pragma omp for schedule(dynamic)
        for (std::size_t i = 0; i < runs.size(); ++i)
            runs[i].result =
                runPinning(surfaces[runs[i].surface], law(runs[i].theta), etas[runs[i].eta], 1e-6);
    }
    omp_set_max_active_levels(levels);

    std::ofstream csv(o.outputDir / "capillary_pinning.csv");
    csv << "surface_mode,theta_deg,viscosity,h_final_over_r,h_eq_over_r,outcome\n";
    std::ofstream traj(o.outputDir / "capillary_pinning_traj.csv");
    traj << "surface_mode,theta_deg,viscosity,t,h_over_r\n";
    for (const auto& p : runs) {
        const std::string& label = surfaces[p.surface].label;
        const double th = thetas[p.theta], eta = etas[p.eta];
        csv << fmt::format("{},{:g},{:g},{:.8f},{:.8f},{}\n", label, th, eta,
                           p.result.finalHeight / r, std::cos(th * std::numbers::pi / 180.0),
                           p.result.ejected ? "ejected" : "pinned");
        for (const auto& [t, h] : p.result.trajectory)
            traj << fmt::format("{},{:g},{:g},{:.6e},{:.6f}\n", label, th, eta, t, h / r);
    }
    csv.close();
    traj.close();

    std::vector<Check> checks;
    // The reference itself against the analytic equilibrium.
    double refWorst = 0.0;
    for (std::size_t i = 0; i < ref.size(); ++i)
        if (!ref[i].ejected)
            refWorst = std::max(
                refWorst, std::abs(ref[i].finalHeight / r -
                                   std::cos(thetas[i / etas.size()] * std::numbers::pi / 180.0)));
    checks.push_back(makeCheck("1-D reference: |h_final - r cos Theta| / r", refWorst, 5e-3));
    std::string thresholds;
    for (std::size_t t = 0; t < thetas.size(); ++t)
        if (threshold[t] > 0)
            thresholds += fmt::format("{}Theta={:g}: {:.4g} mPa s", thresholds.empty() ? "" : ", ",
                                      thetas[t], 1e3 * threshold[t]);
    fmt::print("1-D reference: ejected below the viscosity {}\n", thresholds);

    for (std::size_t s = 0; s < surfaces.size(); ++s) {
        const SurfaceCase& sc = surfaces[s];
        // alpha_gradient's errors are the estimator's; the raw field's outcomes are measured.
        const bool paper = sc.mode == SurfaceMode::AlphaGradient;
        const double inf = std::numeric_limits<double>::infinity(), strict = sc.rawAlpha ? inf : 0;
        double worst = 0.0;
        int mismatch = 0, mismatchFar = 0, wrongSide = 0, pinned = 0;
        for (const auto& p : runs) {
            if (p.surface != s) continue;
            const PinningResult& rf = ref[p.theta * etas.size() + p.eta];
            const double cosT = std::cos(thetas[p.theta] * std::numbers::pi / 180.0);
            const bool near =
                threshold[p.theta] > 0 && std::abs(etas[p.eta] / threshold[p.theta] - 1.0) < 0.05;
            if (p.result.ejected != rf.ejected) ++mismatch, mismatchFar += !near;
            if (p.result.ejected || rf.ejected) continue;
            ++pinned;
            worst = std::max(worst, std::abs(p.result.finalHeight / r - cosT));
            if (std::abs(cosT) > 1e-9 && p.result.finalHeight * cosT <= 0.0) ++wrongSide;
        }
        const std::string what = sc.label + ": |h_final - r cos Theta| / r";
        const std::string detail = fmt::format("{} pinned runs", pinned);
        if (paper) {
            // The tilted plane's measured 0.022.
            checks.push_back(
                makeCheck(what, worst, estimatorTolerance(sc, 5e-3, 0.04),
                          detail + (sc.rawAlpha ? "; measured, the estimator on the raw field"
                                                : "; the paper's estimator")));
            checks.push_back(makeCheck(sc.label + ": pinned on the wrong side", wrongSide, strict));
        } else {
            checks.push_back(makeCheck(what, worst, 5e-3, detail));
        }
        checks.push_back(makeCheck(sc.label + ": outcomes unlike the 1-D reference",
                                   paper ? mismatchFar : mismatch, strict,
                                   fmt::format("{} differ, {} within 5 % of a threshold viscosity",
                                               mismatch, mismatch - mismatchFar)));
    }

    plot("plot_capillary_pinning.py", {(o.outputDir / "capillary_pinning_traj.csv").string(),
                                       (o.outputDir / "capillary_pinning.csv").string(),
                                       (o.outputDir / "capillary_pinning.png").string()});
    return checks;
}

} // namespace granula
