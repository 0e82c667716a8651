// `granula validate dem`: MODEL.md §1 against analytic and independent references.
#include "io/plot.hpp"
#include "particles/cohesion.hpp"
#include "validation/dem_scenarios.hpp"
#include "validation/validation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>

namespace granula {

// Independent reference for the damped impact: the 1-D contact ODE
//   m* delta'' = -(2/3) Ebar sqrt(rbar) delta^{3/2} - gamma sqrt(rbar delta) delta'
// integrated by classical RK4 with a tiny step; returns |delta'| at separation / v.
static double restitutionReference(const Material& m, double r, double v) {
    const double mass = m.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const double ms = 0.5 * mass, rb = 0.5 * r, eb = m.effectiveModulus(), g = m.damping;
    auto acc = [&](double d, double dd) {
        if (d <= 0) return 0.0;
        const double s = std::sqrt(rb * d);
        return (-(2.0 / 3.0) * eb * s * d - g * s * dd) / ms;
    };
    const double h = hertzContactTime(m, r, v) / 2e5;
    double d = 0, dd = v;
    for (long i = 0; i < 10000000; ++i) {
        const double k1 = dd, l1 = acc(d, dd);
        const double k2 = dd + 0.5 * h * l1, l2 = acc(d + 0.5 * h * k1, k2);
        const double k3 = dd + 0.5 * h * l2, l3 = acc(d + 0.5 * h * k2, k3);
        const double k4 = dd + h * l3, l4 = acc(d + h * k3, k4);
        const double dn = d + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        const double ddn = dd + h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
        if (i > 0 && dn <= 0) return std::abs(ddn) / v;
        d = dn, dd = ddn;
    }
    return NAN;
}

// Cohesive equilibrium of an equal pair: (2/3) Ebar sqrt(rbar) delta^{3/2} = omega pi a^2,
// a^2 from the exact intersection of the spheres; bisection on the stable root.
static double cohesiveEquilibrium(const Material& m, double r) {
    const double rb = 0.5 * r;
    auto f = [&](double d) {
        const double dist = 2 * r - d;
        return (2.0 / 3.0) * m.effectiveModulus() * std::sqrt(rb) * std::pow(d, 1.5) -
               m.cohesionDry * std::numbers::pi * intersectionRadius2(r, r, dist * dist);
    };
    double lo = 1e-6 * r, hi = r; // f(lo) < 0 (cohesion wins), f(hi) > 0 (Hertz wins)
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (f(mid) < 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

std::vector<Check> validateDem(const ValidationOptions& o) {
    std::vector<Check> checks;
    const double r = kTableTwoRadius, v = 1.0;
    const int res = o.reduced ? 60 : 400;
    std::ofstream csv(o.outputDir / "dem_validation.csv");
    csv << "check,measured,reference,rel_error,tolerance\n";
    auto row = [&](const std::string& n, double meas, double ref, double tol) {
        const double err = meas / ref - 1.0;
        csv << fmt::format("{},{:.10g},{:.10g},{:.4e},{:.1e}\n", n, meas, ref, err, tol);
        checks.push_back(makeCheck(n, err, tol, fmt::format("{:.6g} vs {:.6g}", meas, ref)));
    };

    // 1. Elastic head-on impact against Hertz.
    Material elastic = tableTwoMaterial();
    elastic.damping = 0, elastic.cohesionDry = elastic.cohesionWet = 0, elastic.friction = 0;
    const double tc = hertzContactTime(elastic, r, v);
    const auto hit = headOnCollision(elastic, r, v, res);
    row("Hertz contact time (rel.)", hit.contactTime, tc, 1e-2);
    checks.push_back(makeCheck("kinetic energy recovered (rel.)", hit.energyRatio - 1.0, 1e-4));
    // Verlet is second order: the contact-time error falls ~4x per halving of dt.
    double errs[3];
    const int base = o.reduced ? 20 : 40;
    std::ofstream conv(o.outputDir / "dem_convergence.csv"); // closed before the plot reads it
    conv << "steps_per_contact,dt,contact_time_error,energy_error\n";
    for (int k = 0; k < 3; ++k) {
        const auto c = headOnCollision(elastic, r, v, base << k);
        errs[k] = std::abs(c.contactTime / tc - 1.0);
        conv << fmt::format("{},{:.6e},{:.6e},{:.6e}\n", base << k, c.dt, errs[k],
                            std::abs(c.energyRatio - 1.0));
    }
    const double order = std::log2(std::sqrt(errs[0] / errs[1] * errs[1] / errs[2]));
    csv << fmt::format("verlet_order,{:.4f},2,,\n", order);
    checks.push_back(makeCheck("Verlet convergence order - 2", order - 2.0, 0.3,
                               fmt::format("order {:.2f}; errors {:.2e} {:.2e} {:.2e}", order,
                                           errs[0], errs[1], errs[2])));

    // 2. Damped impact: restitution against the independent 1-D integration.
    Material damped = elastic;
    damped.damping = tableTwoMaterial().damping;
    row("restitution with damping (rel.)", headOnCollision(damped, r, v, res).restitution,
        restitutionReference(damped, r, v), 5e-3);
    // The whole curve e(v) for the figure: the sqrt(delta) damping makes e fall with speed.
    {
        std::ofstream rest(o.outputDir / "dem_restitution.csv");
        rest << "impact_speed,restitution,reference\n";
        for (double s : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0})
            rest << fmt::format("{},{:.8f},{:.8f}\n", s,
                                headOnCollision(damped, r, s, o.reduced ? 60 : 200).restitution,
                                restitutionReference(damped, r, s));
    }

    // 3. A cohesive pair settles at the force balance; without cohesion it separates.
    Material cohesive = tableTwoMaterial();
    cohesive.friction = 0;
    const double dtFrac = o.reduced ? 0.1 : 0.02;
    const auto rest = cohesivePairAtRest(cohesive, r, 0.02 * r, 2e-4, dtFrac);
    row("cohesive pair rest overlap (rel.)", rest.overlap, cohesiveEquilibrium(cohesive, r), 5e-3);
    Material loose = cohesive;
    loose.cohesionDry = loose.cohesionWet = 0;
    const auto apart = cohesivePairAtRest(loose, r, 0.02 * r, 2e-4, dtFrac);
    checks.push_back(makeCheck("without cohesion: overlap left / r",
                               std::max(0.0, 2 * r - apart.distance) / r, 0.0,
                               fmt::format("gap {:.3g} m, separating at {:.3g} m/s",
                                           apart.distance - 2 * r, apart.separatingSpeed)));

    // 4. Friction at a wall: stick below mu F_n, slide with mu F_n above it.
    Material fr = tableTwoMaterial();
    const double fn = 1e-6, mu = fr.friction;
    const double kt =
        8.0 * fr.effectiveShearModulus() *
        std::sqrt(r *
                  std::pow(fn / ((2.0 / 3.0) * fr.effectiveModulus() * std::sqrt(r)), 2.0 / 3.0));
    const double dur = o.reduced ? 4e-4 : 1e-3;
    const auto stick = slidingOnWall(fr, r, fn, 0.3 * mu * fn, dur, dtFrac);
    // Sticking, the tangential spring stretches at most 2 F/kt (it starts from rest).
    const double bound = 2 * 0.3 * mu * fn / kt;
    checks.push_back(makeCheck("stick at 0.3 mu F_n: slip / (2 F / kt)", stick.slip / bound, 1.0,
                               fmt::format("slip {:.3g} m, bound {:.3g} m", stick.slip, bound)));
    const auto slide = slidingOnWall(fr, r, fn, 1.5 * mu * fn, dur, dtFrac);
    row("slide: tangential force / (mu F_n)", slide.tangentialForce, mu * fn, 5e-3);
    conv.close();
    plot("plot_dem_validation.py", {(o.outputDir / "dem_convergence.csv").string(),
                                    (o.outputDir / "dem_restitution.csv").string(),
                                    (o.outputDir / "dem_validation.png").string()});
    return checks;
}

} // namespace granula
