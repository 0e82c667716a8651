// `granula validate static-drop`: MODEL.md §3, a drop at rest (the paper's box and drop).
// Balanced-force surface tension with height-function curvature must leave the Laplace jump
// 2σ/R and only parasitic currents, Ca = η_l |u|max / σ, that decay; the VoF conserves the
// volume to round-off.
#include "io/plot.hpp"
#include "validation/fluid_scenarios.hpp"
#include "validation/validation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>

namespace granula {

namespace {

struct DropCase {
    std::string name;
    int cells;
    double sigma, etaL, endTime;
    bool laplaceOnly = false; // the finest grid: a short run for the pressure jump
};

} // namespace

std::vector<Check> validateStaticDrop(const ValidationOptions& o) {
    std::vector<Check> checks;
    const double R = 2.5e-4; // the paper's drop
    auto tvc = [&](double eta, double sigma) { return eta * R / sigma; };
    std::vector<DropCase> cases;
    if (o.reduced) {
        cases = {{"20^3 sigma=70.7mN/m eta=0.1", 20, 0.0707, 0.1, 12 * tvc(0.1, 0.0707)},
                 {"20^3 sigma=70.7mN/m eta=1e-3", 20, 0.0707, 1e-3, 2e-3}};
    } else {
        for (double sigma : {0.0707, 0.00707}) {
            cases.push_back({fmt::format("30^3 sigma={:.3g}mN/m eta=0.1", sigma * 1e3), 30, sigma,
                             0.1, std::max(2e-3, 12 * tvc(0.1, sigma))});
            cases.push_back({fmt::format("30^3 sigma={:.3g}mN/m eta=1e-3", sigma * 1e3), 30, sigma,
                             1e-3, 2e-3});
        }
        cases.push_back({"60^3 sigma=70.7mN/m eta=0.1", 60, 0.0707, 0.1, 5e-4});
        cases.push_back({"120^3 sigma=70.7mN/m eta=0.1", 120, 0.0707, 0.1, 2e-5, true});
    }
    std::ofstream csv(o.outputDir / "static_drop.csv");
    csv << "case,time,ca,laplace_rel_error\n";
    std::ofstream sum(o.outputDir / "static_drop_summary.csv");
    sum << "case,cells,steps,wall_s,cell_steps_per_s,laplace_Pa,exact_Pa,laplace_rel_error,"
           "ca_max,ca_end,volume_drift\n";
    for (const auto& dc : cases) {
        StaticDropConfig c;
        c.cells = dc.cells;
        c.radius = R;
        c.fluid.surfaceTension = dc.sigma;
        c.fluid.liquidViscosity = dc.etaL;
        c.endTime = dc.endTime;
        c.samples = 200;
        const StaticDropResult r = runStaticDrop(c);
        for (std::size_t i = 0; i < r.time.size(); ++i)
            csv << fmt::format("\"{}\",{:.6e},{:.6e},{:.6e}\n", dc.name, r.time[i],
                               r.capillaryNumber[i], r.laplaceError[i]);
        const double caMax = *std::max_element(r.capillaryNumber.begin(), r.capillaryNumber.end());
        const double caEnd = r.capillaryNumber.back();
        const double lap = r.laplaceMeasured / r.laplaceExact - 1;
        sum << fmt::format("\"{}\",{},{},{:.3f},{:.4e},{:.6g},{:.6g},{:.4e},{:.4e},{:.4e},{:.3e}\n",
                           dc.name, dc.cells, r.steps, r.wallSeconds, r.cellStepsPerSecond,
                           r.laplaceMeasured, r.laplaceExact, lap, caMax, caEnd, r.volumeDrift);
        fmt::print("  {}: {} steps in {:.2f} s, Ca max {:.2e} end {:.2e}, jump {:+.3f} %\n",
                   dc.name, r.steps, r.wallSeconds, caMax, caEnd, 100 * lap);
        const double lapTol = dc.cells >= 60 ? 0.01 : 0.03;
        checks.push_back(makeCheck(
            dc.name + ": Laplace jump (rel.)", lap, lapTol,
            fmt::format("{:.2f} vs 2σ/R = {:.2f} Pa", r.laplaceMeasured, r.laplaceExact)));
        checks.push_back(makeCheck(dc.name + ": volume drift (rel.)", r.volumeDrift, 1e-10));
        if (dc.laplaceOnly) continue;
        // Decaying: the envelope (max over the last quarter of the run) below the first
        // quarter's. At low viscosity the currents are capillary waves damped on R²/ν.
        const std::size_t n = r.time.size(), q = std::max<std::size_t>(1, n / 4);
        const double firstMax =
            *std::max_element(r.capillaryNumber.begin(), r.capillaryNumber.begin() + q);
        const double lastMax =
            *std::max_element(r.capillaryNumber.end() - q, r.capillaryNumber.end());
        checks.push_back(
            makeCheck(dc.name + ": Ca last/first quarter (decaying)", lastMax / firstMax, 0.7));
        const double t10 = 10 * tvc(dc.etaL, dc.sigma);
        if (dc.etaL >= 0.1 && dc.endTime > t10) {
            // After 10 visco-capillary times: at most 1e-5, and still falling unless already
            // at the round-off floor of the balance (Ca ~ 1e-11 here).
            double after = 0, atT10 = 0;
            for (std::size_t i = 0; i < n; ++i)
                if (r.time[i] >= t10) {
                    if (atT10 == 0) atT10 = r.capillaryNumber[i];
                    after = std::max(after, r.capillaryNumber[i]);
                }
            checks.push_back(makeCheck(dc.name + ": Ca max after 10 eta R/sigma", after,
                                       dc.cells < 30 ? 2e-5 : 1e-5));
            constexpr double floor = 1e-9;
            checks.push_back(makeCheck(
                dc.name + ": Ca end / max(Ca at 10 eta R/sigma, 1e-9)",
                caEnd / std::max(atT10, floor), 1.0,
                fmt::format("Ca {:.2e} at 10 eta R/sigma, {:.2e} at the end", atT10, caEnd)));
        }
    }
    csv.close();
    plot("plot_series.py",
         {(o.outputDir / "static_drop.csv").string(), (o.outputDir / "static_drop_ca.png").string(),
          "--x", "time", "--y", "ca", "--group", "case", "--logy", "--ylabel",
          "Ca = eta_l |u|max / sigma", "--title", "Static drop: parasitic currents"});
    plot("plot_series.py",
         {(o.outputDir / "static_drop.csv").string(),
          (o.outputDir / "static_drop_laplace.png").string(), "--x", "time", "--y",
          "laplace_rel_error", "--group", "case", "--ylabel", "(dp - 2 sigma/R) / (2 sigma/R)",
          "--title", "Static drop: Laplace jump error"});
    return checks;
}

} // namespace granula
