// `granula validate capillary-energy`: paper §3.1, the energy balance of a particle passing a
// flat surface (MODEL.md §2, table 1). Each run is compared with the exact final speed
// v = sqrt(v0^2 + 2W/m), W = (8/3) pi sigma r^2 cos Theta the integral of eq. 18, or v0 for a
// particle turned back (v0^2 + 2W/m <= 0).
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
#include <map>
#include <numbers>
#include <numeric>

namespace granula {

namespace {

struct EnergyRun {
    std::size_t surface;
    double thetaDeg, v0;
    PassageResult result;
    double exact = 0.0, relError = 0.0;
    bool exactPasses = false, nearThreshold = false;
};

std::vector<double> degreesGrid(bool reduced) {
    if (reduced) return {0.0, 120.0, 180.0};
    std::vector<double> t;
    for (int d = 0; d <= 180; d += 30) t.push_back(d);
    return t;
}

} // namespace

std::vector<Check> validateCapillaryEnergy(const ValidationOptions& o) {
    const double r = kCapillaryRadius, m = capillaryParticleMass(), sigma = kCapillarySigma;
    const auto surfaces = capillarySurfaceCases(o.reduced);
    const std::vector<double> thetas = degreesGrid(o.reduced);
    const std::vector<double> speeds =
        o.reduced ? std::vector<double>{2.0, 4.0} : std::vector<double>{1, 2, 3, 4, 5};
    std::vector<EnergyRun> runs;
    for (std::size_t s = 0; s < surfaces.size(); ++s)
        for (double t : thetas)
            for (double v : speeds) runs.push_back({s, t, v, {}});

    // One run per thread: each engine then runs single-threaded inside (nested regions off).
    const int levels = omp_get_max_active_levels();
    omp_set_max_active_levels(1);
#pragma omp parallel for schedule(dynamic)
    for (std::size_t i = 0; i < runs.size(); ++i) {
        EnergyRun& e = runs[i];
        const auto law = CapillaryLawParams::from(sigma, e.thetaDeg * std::numbers::pi / 180.0);
        e.result = runPassage(surfaces[e.surface], law, e.v0);
        const double w = passageWork(law, r);
        e.exact = passageFinalSpeed(e.v0, w, m, &e.exactPasses);
        e.relError = e.result.finalSpeed / e.exact - 1.0;
        if (w < 0.0) e.nearThreshold = std::abs(e.v0 / std::sqrt(-2.0 * w / m) - 1.0) < 0.05;
    }

    // Time-step convergence of the passage error: the mean error over a set of runs, each
    // started at several shifts of a fraction of a step (one run alone converges unevenly:
    // where the steps fall on the square-root onset of the force at |h| = r decides its
    // error), for the analytic plane and PLIC on the tilted one.
    const std::vector<double> scales =
        o.reduced ? std::vector<double>{25, 50, 100} : std::vector<double>{25, 50, 100, 200, 400};
    const std::vector<double> convTheta =
        o.reduced ? std::vector<double>{60, 150} : std::vector<double>{0, 60, 120, 150, 180};
    const std::vector<double> convSpeed =
        o.reduced ? std::vector<double>{1, 4} : std::vector<double>{1, 3, 5};
    // analytic and the last plic interface (the tilted one).
    std::size_t lastPlic = 0;
    for (std::size_t s = 0; s < surfaces.size(); ++s)
        if (surfaces[s].mode == SurfaceMode::Plic) lastPlic = s;
    const std::vector<std::size_t> convSurface = {0, lastPlic};
    const int shifts = o.reduced ? 2 : 4;
    const std::size_t perScale = convTheta.size() * convSpeed.size() * shifts;
    std::vector<double> convError(convSurface.size() * scales.size() * perScale),
        convDt(scales.size());
#pragma omp parallel for schedule(dynamic)
    for (std::size_t i = 0; i < convError.size(); ++i) {
        const std::size_t run = i % perScale, k = (i / perScale) % scales.size();
        const SurfaceCase& s = surfaces[convSurface[i / (perScale * scales.size())]];
        const double shift = double(run % shifts) / shifts;
        const std::size_t tv = run / shifts;
        const double th = convTheta[tv / convSpeed.size()], v0 = convSpeed[tv % convSpeed.size()];
        const auto law = CapillaryLawParams::from(sigma, th * std::numbers::pi / 180.0);
        const auto res = runPassage(s, law, v0, 0.0, scales[k], shift);
        if (v0 == convSpeed.front()) convDt[k] = res.dt;
        convError[i] =
            std::abs(res.finalSpeed / passageFinalSpeed(v0, passageWork(law, r), m) - 1.0);
    }
    auto meanError = [&](std::size_t surf, std::size_t k) {
        const auto first =
            convError.begin() + std::ptrdiff_t((surf * scales.size() + k) * perScale);
        return std::accumulate(first, first + std::ptrdiff_t(perScale), 0.0) / double(perScale);
    };
    omp_set_max_active_levels(levels);

    std::ofstream csv(o.outputDir / "capillary_energy.csv");
    csv << "surface_mode,theta_deg,v0,v_final,v_exact,rel_error,outcome\n";
    for (const auto& e : runs)
        csv << fmt::format("{},{:g},{:g},{:.10g},{:.10g},{:.6e},{}\n", surfaces[e.surface].label,
                           e.thetaDeg, e.v0, e.result.finalSpeed, e.exact, e.relError,
                           e.result.passed ? "passed" : "repelled");
    csv.close();
    std::ofstream cc(o.outputDir / "capillary_energy_convergence.csv");
    cc << "surface_mode,dt_v0_1,steps_per_scale,mean_abs_rel_error\n";
    for (std::size_t c = 0; c < convSurface.size(); ++c)
        for (std::size_t k = 0; k < scales.size(); ++k)
            cc << fmt::format("{},{:.6e},{:g},{:.6e}\n", surfaces[convSurface[c]].label, convDt[k],
                              scales[k], meanError(c, k));
    cc.close();

    std::vector<Check> checks;
    for (std::size_t s = 0; s < surfaces.size(); ++s) {
        const SurfaceCase& sc = surfaces[s];
        // alpha_gradient's errors are the estimator's; the raw field's outcomes are measured.
        const bool paper = sc.mode == SurfaceMode::AlphaGradient;
        double worst = 0.0, worstPassed = 0.0, worstRepelled = 0.0;
        int mismatch = 0, mismatchFar = 0, n = 0;
        for (const auto& e : runs) {
            if (e.surface != s) continue;
            ++n;
            worst = std::max(worst, std::abs(e.relError));
            (e.exactPasses ? worstPassed : worstRepelled) =
                std::max(e.exactPasses ? worstPassed : worstRepelled, std::abs(e.relError));
            if (e.result.passed != e.exactPasses) ++mismatch, mismatchFar += !e.nearThreshold;
        }
        const std::string detail =
            fmt::format("{} runs; passed {:.2e}, repelled {:.2e}", n, worstPassed, worstRepelled);
        // The tilted plane's measured 0.099 (the final speed of a passed run; W within ~10 %).
        if (paper)
            checks.push_back(makeCheck(
                sc.label + ": max |v/v_exact - 1|", worst, estimatorTolerance(sc, 5e-3, 0.15),
                detail + (sc.rawAlpha ? "; measured, the estimator on the raw field"
                                      : "; the paper's estimator")));
        else
            checks.push_back(makeCheck(sc.label + ": max |v/v_exact - 1|", worst, 5e-3, detail));
        const double inf = std::numeric_limits<double>::infinity();
        checks.push_back(makeCheck(sc.label + ": outcomes unlike the exact one", mismatchFar,
                                   sc.rawAlpha ? inf : 0.0,
                                   fmt::format("{} differ, {} of them within 5 % of the "
                                               "threshold speed",
                                               mismatch, mismatch - mismatchFar)));
    }
    for (std::size_t c = 0; c < convSurface.size(); ++c) {
        int rises = 0;
        std::string list;
        for (std::size_t k = 0; k < scales.size(); ++k) {
            if (k && meanError(c, k) >= meanError(c, k - 1)) ++rises;
            list += fmt::format("{}{:.1e}", k ? " " : "", meanError(c, k));
        }
        const double order = std::log2(meanError(c, 0) / meanError(c, scales.size() - 1)) /
                             std::log2(scales.back() / scales.front());
        checks.push_back(makeCheck(
            surfaces[convSurface[c]].label + ": passage error falls with dt", rises, 0.0,
            fmt::format("mean error of {} runs {} for dt = scale/{:g}..{:g}; order {:.2f}",
                        perScale, list, scales.front(), scales.back(), order)));
    }
    const double ratio = paperPrintedPassageWork(sigma, r, 1.0) /
                         passageWork(CapillaryLawParams::from(sigma, 0.0), r);
    fmt::print("passage work at Theta = 0: exact integral of eq. 18 {:.4e} J, printed eq. 20 "
               "{:.4e} J ({:+.1f} %)\n",
               passageWork(CapillaryLawParams::from(sigma, 0.0), r),
               paperPrintedPassageWork(sigma, r, 1.0), 100.0 * (ratio - 1.0));

    plot("plot_capillary_energy.py",
         {(o.outputDir / "capillary_energy.csv").string(),
          (o.outputDir / "capillary_energy.png").string(), fmt::format("{:.10g}", r),
          fmt::format("{:.10g}", kCapillaryDensity), fmt::format("{:.10g}", sigma)});
    return checks;
}

} // namespace granula
