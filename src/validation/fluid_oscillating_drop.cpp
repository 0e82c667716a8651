// `granula validate oscillating-drop`: MODEL.md §3, surface tension against inertia. A drop
// deformed by a small mode-2 perturbation, r = R (1 + ε P2(cos θ)), oscillates at Lamb's
// frequency
//     ω² = 24 σ / ((3 ρ_l + 2 ρ_g) R³)
// and, at low viscosity, decays at the rate γ = 5 ν_l / R² (Lamb, Hydrodynamics §275, §355).
// Measured from the second moment M(t) = ∫ α (z² − (x² + y²)/2) dV about the drop centre,
// which is linear in ε: its extrema give the half periods and the decay.
#include "fluid/fluid_solver.hpp"
#include "fluid/shapes.hpp"
#include "io/plot.hpp"
#include "io/progress.hpp"
#include "validation/validation.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>

namespace granula {

std::vector<Check> validateOscillatingDrop(const ValidationOptions& o) {
    std::vector<Check> checks;
    // R in cells; the box leaves 1/3 R of gas to the walls (ρ_g/ρ_l = 1e-3: the confinement
    // changes ω by ~(ρ_g/ρ_l)(R/wall)^5, negligible). The damping needs R = 16 at least: at
    // R = 8 the oscillation grows, at 12 it damps at a third of Lamb's rate, at 16 within 7 to
    // 20 % depending on where the drop sits in its cell (on a vertex, an even box: the better),
    // at 20 within 2 to 7 % (docs/VALIDATION.md). The reduced run: R = 16 on a vertex, over
    // 1.6 periods (three half swings).
    const int Rc = o.reduced ? 16 : 20;
    const int n = o.reduced ? 42 : 54;
    const double R = 0.5e-3, dx = R / Rc, eps = 0.05, periods = o.reduced ? 1.6 : 3.6;
    FluidProperties f;
    f.liquidDensity = 1000, f.gasDensity = 1.0;
    f.surfaceTension = 0.07;
    f.liquidViscosity = 3e-3, f.gasViscosity = 3e-6;
    Grid g;
    g.nx = g.ny = g.nz = n;
    g.dx = dx;
    const Vec3 c = 0.5 * g.extent();
    FluidOptions fo;
    fo.momentumBudget = true; // and the energy ledger: where the oscillation's energy goes
    FluidSolver s(g, f, fo);
    fillLevelSet(
        g,
        [&](const Vec3& x) {
            const Vec3 d = x - c;
            const double r = norm(d);
            const double mu = r > 0 ? d.z / r : 1.0;
            return r - R * (1 + eps * 0.5 * (3 * mu * mu - 1));
        },
        s.alphaMutable(), 16);
    s.interfaceChanged();
    const double V = s.liquidVolume();
    const double Req = std::cbrt(3 * V / (4 * std::numbers::pi));
    const double omega = std::sqrt(24 * f.surfaceTension /
                                   ((3 * f.liquidDensity + 2 * f.gasDensity) * std::pow(Req, 3)));
    const double gamma = 5 * f.liquidViscosity / f.liquidDensity / (Req * Req);
    const double endTime = periods * 2 * std::numbers::pi / omega;
    auto moment = [&]() {
        double m = 0;
        for (int k = 0; k < g.nz; ++k)
            for (int j = 0; j < g.ny; ++j)
                for (int i = 0; i < g.nx; ++i) {
                    const Vec3 d = g.cellCentre(i, j, k) - c;
                    m += s.alpha()[g.index(i, j, k)] * (d.z * d.z - 0.5 * (d.x * d.x + d.y * d.y));
                }
        return m * g.cellVolume();
    };
    std::vector<double> t{0.0}, M{moment()};
    // The energy: kinetic, surface σA, and the kinetic energy's ledger by step part.
    std::ofstream energy(o.outputDir / "oscillating_drop_energy.csv");
    energy << "time,kinetic,surface,outside,interface,advection,viscous,surface_tension,"
              "pressure\n";
    auto writeEnergy = [&] {
        const EnergyBudget& b = s.energyBudget();
        energy << fmt::format("{:.6e},{:.6e},{:.9e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}\n",
                              s.time(), s.kineticEnergy(), f.surfaceTension * s.interfaceArea(),
                              b.outside, b.interface, b.advection, b.viscous, b.surface,
                              b.pressure);
    };
    writeEnergy();
    const auto t0 = std::chrono::steady_clock::now();
    Progress progress(endTime);
    while (s.time() < endTime) {
        s.step(s.stableTimeStep());
        progress.update(s.time(), fmt::format("step {}", s.steps()));
        t.push_back(s.time());
        M.push_back(moment());
        writeEnergy();
    }
    progress.finish();
    energy.close();
    {
        const EnergyBudget& b = s.energyBudget();
        fmt::print("  kinetic energy ledger (J): interface {:+.3e}, advection {:+.3e}, viscous "
                   "{:+.3e}, surface tension {:+.3e}, pressure {:+.3e}\n",
                   b.interface, b.advection, b.viscous, b.surface, b.pressure);
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Extrema by a parabola through each discrete extremum and its neighbours.
    std::vector<double> te, me;
    for (std::size_t i = 1; i + 1 < M.size(); ++i) {
        const bool mx = M[i] > M[i - 1] && M[i] >= M[i + 1];
        const bool mn = M[i] < M[i - 1] && M[i] <= M[i + 1];
        if (!mx && !mn) continue;
        const double h1 = t[i] - t[i - 1], h2 = t[i + 1] - t[i];
        // Parabola through three unequally spaced points.
        const double d1 = (M[i] - M[i - 1]) / h1, d2 = (M[i + 1] - M[i]) / h2;
        const double a = (d2 - d1) / (h1 + h2);
        // Vertex of the parabola p(τ) = M[i] + s1 τ + a τ² with s1 the centred slope.
        const double s1 = (d1 * h2 + d2 * h1) / (h1 + h2);
        const double tau = a != 0 ? -s1 / (2 * a) : 0.0;
        te.push_back(t[i] + tau);
        me.push_back(M[i] + s1 * tau + a * tau * tau);
    }
    std::ofstream csv(o.outputDir / "oscillating_drop.csv");
    csv << "time,moment,theory\n";
    const double amp0 = me.empty() ? 0.0 : 0.5 * std::abs(M[0] - (me.size() ? me[0] : 0.0));
    for (std::size_t i = 0; i < t.size(); ++i)
        csv << fmt::format("{:.6e},{:.6e},{:.6e}\n", t[i], M[i],
                           0.5 * (M[0] + (me.empty() ? 0.0 : me[0])) +
                               amp0 * std::exp(-gamma * t[i]) * std::cos(omega * t[i]));
    csv.close();
    fmt::print("  R = {} cells, {} steps in {:.1f} s, {} extrema\n", Rc, s.steps(), wall,
               te.size());
    // Three half swings at least (the reduced run's 1.6 periods hold them wherever the
    // frequency passes its check): fewer would fit the damping through two points.
    if (te.size() < 3) {
        checks.push_back(makeCheck("extrema found (>= 3)", 1.0, 0.0));
        return checks;
    }
    // Include t = 0 (the initial extremum): half periods between successive extrema.
    std::vector<double> tt{0.0}, mm{M[0]};
    for (std::size_t i = 0; i < te.size(); ++i) tt.push_back(te[i]), mm.push_back(me[i]);
    for (std::size_t i = 0; i < tt.size(); ++i)
        fmt::print("    extremum {}: t = {:.5e} s, M = {:+.5e}\n", i, tt[i], mm[i]);
    // The frequency from the first full period; the later ones drift (see the docs: the
    // oscillation gains energy over a few periods on these grids).
    const double omegaMeasured = 2 * std::numbers::pi /
                                 (tt[std::min<std::size_t>(2, tt.size() - 1)] - tt[0]) *
                                 (std::min<std::size_t>(2, tt.size() - 1) / 2.0);
    // Amplitudes from successive half peak-to-peak swings (independent of the baseline).
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int m = 0;
    for (std::size_t i = 0; i + 1 < tt.size(); ++i) {
        const double x = 0.5 * (tt[i] + tt[i + 1]), y = std::log(0.5 * std::abs(mm[i + 1] - mm[i]));
        sx += x, sy += y, sxx += x * x, sxy += x * y, ++m;
    }
    const double gammaMeasured = m >= 2 ? -(m * sxy - sx * sy) / (m * sxx - sx * sx) : NAN;
    fmt::print("  omega = {:.5g} 1/s vs Lamb {:.5g}; damping {:.4g} 1/s vs 5 nu/R^2 = {:.4g}\n",
               omegaMeasured, omega, gammaMeasured, gamma);
    checks.push_back(makeCheck("mode-2 frequency vs Lamb (rel.)", omegaMeasured / omega - 1,
                               o.reduced ? 0.05 : 0.03,
                               fmt::format("{:.5g} vs {:.5g} rad/s", omegaMeasured, omega)));
    checks.push_back(makeCheck("damping rate vs 5 nu_l / R^2 (rel.)", gammaMeasured / gamma - 1,
                               0.15, fmt::format("{:.4g} vs {:.4g} 1/s", gammaMeasured, gamma)));
    plot("plot_series.py",
         {(o.outputDir / "oscillating_drop.csv").string(),
          (o.outputDir / "oscillating_drop.png").string(), "--x", "time", "--y", "moment", "--ref",
          "theory", "--ylabel", "second moment M (m^5)", "--title", "Oscillating drop (mode 2)"});
    return checks;
}

} // namespace granula
